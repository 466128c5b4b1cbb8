"""ToolPoseFromState: the measured tool pose and the tool's velocity at its centre of mass from
the arm's state, against the model's forward kinematics and a central difference of them, per
context (its scratch kinematics context is shared: each output reads its own context's input)."""

import numpy as np

from drake_lfd.robot import rig
from drake_lfd.robot.robot_model import Q_SCOOP_READY, SENSOR_FRAME, TOOL_FRAME, make_controller_plant
from drake_lfd.systems.tool_pose import ToolPoseFromState

Q = np.array(Q_SCOOP_READY) + np.array([0.05, -0.1, 0.02, 0.1, 0.0, -0.05, 0.3])
V = np.array([0.3, -0.2, 0.4, 0.5, -0.6, 0.2, 0.7])   # rad/s


def _kinematics(robot_model, q):
    """(X_WT, X_WS) at joint positions q, from a fresh context."""
    plant_context = robot_model.CreateDefaultContext()
    robot_model.SetPositions(plant_context, q)
    return tuple(robot_model.CalcRelativeTransform(plant_context, robot_model.world_frame(),
                                                   robot_model.GetFrameByName(name))
                 for name in (TOOL_FRAME, SENSOR_FRAME))


def test_the_pose_and_the_centre_of_mass_velocity_follow_each_contexts_state():
    robot_model = make_controller_plant()
    system = ToolPoseFromState(robot_model)
    moving, resting = system.CreateDefaultContext(), system.CreateDefaultContext()
    system.get_input_port().FixValue(moving, np.r_[Q, V])
    system.get_input_port().FixValue(resting, np.r_[Q_SCOOP_READY, np.zeros(7)])
    X_WT = system.GetOutputPort("X_WT_measured").Eval(moving)
    V_WGcm = system.GetOutputPort("V_WGcm_measured").Eval(moving)
    # The other context, evaluated in between, reads its own state, and the first one's outputs hold.
    X_ready = system.GetOutputPort("X_WT_measured").Eval(resting)
    np.testing.assert_array_equal(system.GetOutputPort("V_WGcm_measured").Eval(resting), np.zeros(6))
    np.testing.assert_array_equal(X_ready.GetAsMatrix4(), _kinematics(robot_model, Q_SCOOP_READY)[0].GetAsMatrix4())
    np.testing.assert_array_equal(X_WT.GetAsMatrix4(), _kinematics(robot_model, Q)[0].GetAsMatrix4())
    np.testing.assert_array_equal(system.GetOutputPort("V_WGcm_measured").Eval(moving), V_WGcm)
    # Against a central difference of the sensor frame's pose along q + v t (h = 1e-6 s: the
    # truncation error ~h^2 |d3p/dt3| ~1e-12, the rounding ~1e-16 / h ~1e-10).
    h = 1e-6
    (_, X_plus), (_, X_minus) = (_kinematics(robot_model, Q + s * h * V) for s in (1.0, -1.0))
    p_WGcm = [X @ rig.p_SGcm_S for X in (X_plus, X_minus)]
    v_WGcm = (p_WGcm[0] - p_WGcm[1]) / (2 * h)
    R_delta = X_plus.rotation() @ X_minus.rotation().transpose()   # Rot(w_WS * 2h)
    w_WS = R_delta.ToAngleAxis().axis() * R_delta.ToAngleAxis().angle() / (2 * h)
    np.testing.assert_allclose(V_WGcm[3:], v_WGcm, rtol=0, atol=1e-8)
    np.testing.assert_allclose(V_WGcm[:3], w_WS, rtol=0, atol=1e-8)
