"""The three systems wired as the controller will wire them: no algebraic loop (every output
comes from discrete state), and a short simulation of a free-space approach."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource
from scipy.spatial.transform import Rotation

from drake_lfd.robot import rig
from drake_lfd.preprocess.frames import tool_load_wrench_S
from drake_lfd.systems.gmr_pose_source import GmrPoseSource
from drake_lfd.systems.primitive_switcher import PrimitiveSwitcher
from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.execution.supervision import SupervisorRules
from drake_lfd.systems.supervisor import Supervisor


def test_wired_systems_simulate_without_loops(skill):
    X_WT = RigidTransform(RollPitchYaw(0.0, 0.1, 0.0), [0.5, 0.0, 0.3])
    R_WS = X_WT.rotation().matrix() @ rig.X_ST[:3, :3].T
    at_rest = tool_load_wrench_S(Rotation.from_matrix(R_WS), rig.TOOL_MASS, rig.p_SGcm_S)[0]
    builder = DiagramBuilder()
    switcher = builder.AddSystem(PrimitiveSwitcher(skill))
    source = builder.AddSystem(GmrPoseSource(skill, X_WT))
    supervisor = builder.AddSystem(Supervisor(SupervisorRules(watchdog_timeout_s=None), switcher.period))
    wrench = builder.AddSystem(ConstantVectorSource(at_rest))
    pose = builder.AddSystem(ConstantValueSource(AbstractValue.Make(X_WT)))
    for system in (switcher, supervisor):
        builder.Connect(wrench.get_output_port(), system.GetInputPort("ft_sensor.wrench"))
    for system in (switcher, source):
        builder.Connect(pose.get_output_port(), system.GetInputPort("X_WT_measured"))
        builder.Connect(supervisor.GetOutputPort("mode"), system.GetInputPort("supervisor_mode"))
    builder.Connect(switcher.GetOutputPort("primitive"), source.GetInputPort("primitive"))
    builder.Connect(switcher.GetOutputPort("primitive"), supervisor.GetInputPort("primitive"))
    builder.Connect(switcher.GetOutputPort("wrench_T"), supervisor.GetInputPort("wrench_T"))
    builder.ExportOutput(source.GetOutputPort("X_WT_desired"), "X_WT_desired")
    diagram = builder.Build()
    # Build() rejects algebraic loops; none can form, since no output feeds through from an input.
    assert not any(s.HasAnyDirectFeedthrough() for s in (switcher, source, supervisor))
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.5)
    context = simulator.get_context()
    # At rest in free space the tare leaves zero: the skill stays in its approach.
    np.testing.assert_allclose(switcher.GetOutputPort("wrench_T").Eval(switcher.GetMyContextFromRoot(context)),
                               0.0, atol=1e-9)
    assert switcher.GetOutputPort("primitive").Eval(switcher.GetMyContextFromRoot(context))[0] == 1
    assert supervisor.GetOutputPort("mode").Eval(supervisor.GetMyContextFromRoot(context))[0] == SupervisorMode.RUN
    assert np.all(np.isfinite(diagram.GetOutputPort("X_WT_desired").Eval(context).GetAsMatrix4()))
