"""TrackingLag: the tool position at the diff IK's joint positions (forward kinematics on the
controller's model) against the pose the diff IK was given; stalled while the arm is not at speed."""

import numpy as np
from pydrake.math import RigidTransform

from drake_lfd.robot.panda_params import V_MAX
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME, make_controller_plant
from drake_lfd.systems.tracking_lag import TrackingLag


def test_the_lag_is_the_distance_from_the_commanded_tool_to_its_target(forced_step):
    robot_model = make_controller_plant()
    plant_context = robot_model.CreateDefaultContext()
    q = np.array(Q_SCOOP_READY) + np.array([0.05, -0.1, 0.02, 0.1, 0.0, -0.05, 0.3])
    robot_model.SetPositions(plant_context, q)
    X_WT = robot_model.CalcRelativeTransform(plant_context, robot_model.world_frame(),
                                             robot_model.GetFrameByName(TOOL_FRAME))
    system = TrackingLag(robot_model)
    context = system.CreateDefaultContext()
    system.GetInputPort("joint_positions").FixValue(context, q)
    system.GetInputPort("X_WT_target").FixValue(context, X_WT)
    system.GetInputPort("panda.state_estimated").FixValue(context, np.r_[q, np.zeros(7)])
    assert system.GetOutputPort("lag").Eval(context)[0] < 1e-12
    shifted = RigidTransform(X_WT.rotation(), X_WT.translation() + [0.003, -0.004, 0.012])
    system.GetInputPort("X_WT_target").FixValue(context, shifted)
    np.testing.assert_allclose(system.GetOutputPort("lag").Eval(context)[0], 0.013, rtol=1e-12)
    # The joints moved: the lag follows the new positions, not a stale cache.
    robot_model.SetPositions(plant_context, np.array(Q_SCOOP_READY))
    X_ready = robot_model.CalcRelativeTransform(plant_context, robot_model.world_frame(),
                                                robot_model.GetFrameByName(TOOL_FRAME))
    system.GetInputPort("joint_positions").FixValue(context, np.array(Q_SCOOP_READY))
    expected = np.linalg.norm(X_ready.translation() - shifted.translation())
    np.testing.assert_allclose(system.GetOutputPort("lag").Eval(context)[0], expected, rtol=1e-12)
    # The stall's lag is the sample's: the last one's until the next.
    assert system.GetOutputPort("stalled_lag").Eval(context)[0] == 0.0
    forced_step(system, context)
    np.testing.assert_allclose(system.GetOutputPort("stalled_lag").Eval(context)[0], expected, rtol=1e-12)
    # At speed (a joint at 0.9 of its limit, as the diff IK commands at most): the lag is the plan, slowed.
    moving = np.zeros(7)
    moving[3] = 0.9 * V_MAX[3]
    system.GetInputPort("panda.state_estimated").FixValue(context, np.r_[q, moving])
    assert system.GetOutputPort("stalled_lag").Eval(context)[0] == 0.0
    np.testing.assert_allclose(system.GetOutputPort("lag").Eval(context)[0], expected, rtol=1e-12)

