"""Pressing the scoop onto the stack: the sensed wrench is the hydroelastic contact force."""

import numpy as np
import pytest
from pydrake.math import RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve
from pydrake.systems.analysis import Simulator

from drake_lfd.rig import TOOL_MASS
from drake_lfd.station.robot_model import Q_SCOOP_READY, TOOL_FRAME, make_controller_plant
from drake_lfd.station.sim import build_sim_station

from .conftest import quiet_scenario

G = 9.81


def _ik(p_WT, pitch_deg):
    plant = make_controller_plant()
    ik = InverseKinematics(plant)
    T = plant.GetFrameByName(TOOL_FRAME)
    ik.AddPositionConstraint(T, [0, 0, 0], plant.world_frame(), p_WT, p_WT)
    ik.AddOrientationConstraint(T, RotationMatrix(), plant.world_frame(),
                                RotationMatrix.MakeYRotation(np.radians(pitch_deg)), 0.0)
    ik.prog().AddQuadraticErrorCost(np.eye(7), Q_SCOOP_READY, ik.q())
    ik.prog().SetInitialGuess(ik.q(), Q_SCOOP_READY)
    result = Solve(ik.prog())
    assert result.is_success()
    return result.GetSolution(ik.q())


def test_pressing_on_the_stack_sensor_equals_contact_force():
    scenario = quiet_scenario("")
    top = scenario.stack_position[2]
    q_press = _ik(np.array([0.53, 0.0, top - 0.003]), 4.0)
    station = build_sim_station(scenario)
    simulator = Simulator(station)
    context = simulator.get_mutable_context()
    station.GetInputPort("panda.position").FixValue(context, q_press)
    station.GetInputPort("gripper.command").FixValue(context, [0.0])
    simulator.AdvanceTo(1.0)

    plant = station.GetSubsystemByName("plant")
    pc = plant.GetMyContextFromRoot(context)
    results = station.GetOutputPort("truth.contact_results").Eval(context)
    assert results.num_hydroelastic_contacts() >= 1
    inspector = station.GetSubsystemByName("scene_graph").get_query_output_port().Eval(
        station.GetSubsystemByName("scene_graph").GetMyContextFromRoot(context)).inspector()
    gripper_bodies = {plant.GetBodyByName(n).index() for n in ("scoop_base", "scoop_fingers")}
    f_tool_W = np.zeros(3)
    for i in range(results.num_hydroelastic_contacts()):
        info = results.hydroelastic_contact_info(i)
        surface = info.contact_surface()
        assert surface.total_area() > 0
        body_M = plant.GetBodyFromFrameId(inspector.GetFrameId(surface.id_M())).index()
        sign = 1.0 if body_M in gripper_bodies else -1.0
        f_tool_W += sign * info.F_Ac_W().translational()
    assert f_tool_W[2] > 2.0, "the blade should be pressed up by the stack"

    R_SW = plant.CalcRelativeRotationMatrix(pc, plant.GetFrameByName("ft_sensor_frame"),
                                            plant.world_frame())
    reading = station.GetOutputPort("ft_sensor.wrench").Eval(context)[:3]
    # Load on the sensor = contact force on the tool + the tool's weight (static tool).
    load_from_contact = reading - R_SW @ np.array([0, 0, -TOOL_MASS * G])
    np.testing.assert_allclose(load_from_contact, R_SW @ f_tool_W,
                               atol=0.05 * np.linalg.norm(f_tool_W))
    # The arm feels it too: external joint torques are no longer zero.
    assert np.linalg.norm(station.GetOutputPort("panda.torque_external").Eval(context)) > 0.1
