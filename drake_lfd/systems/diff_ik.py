"""Differential IK of the scoop tool frame onto Panda joint positions, within the Panda's limits.

Drake's DifferentialInverseKinematicsIntegrator on the controller's own robot model (arm +
sensor + gripper, no environment). Chosen over DifferentialInverseKinematicsSystem: one
pose input and one position output are all the controller needs; the integrator keeps the
commanded positions within the joint position limits (JOINT_LIMIT_MARGIN inside) and velocity
limits at every step.
"""

import numpy as np
from pydrake.multibody.inverse_kinematics import (DifferentialInverseKinematicsIntegrator,
                                                  DifferentialInverseKinematicsParameters)

from drake_lfd.robot import panda_params
from drake_lfd.robot.robot_model import TOOL_FRAME

# Velocity margin: command at most 90 % of the Panda's joint speed limits.
VELOCITY_FRACTION = 0.9
# Position margin, rad: command no nearer than this to a joint's position limit. The measured
# joint trails its command (by up to 0.005 rad in the quickstart's pick) and contact loads push it
# past the command; a command at the limit let a joint pass it (by 4e-11 rad, moved stack seed 1,
# plate 38). Twice the largest trailing keeps the measured joint inside.
JOINT_LIMIT_MARGIN = 0.01


def commanded_joint_limits():
    """(q_min, q_max) (7,) each, rad: the Panda's position limits, JOINT_LIMIT_MARGIN inside."""
    return panda_params.Q_MIN + JOINT_LIMIT_MARGIN, panda_params.Q_MAX - JOINT_LIMIT_MARGIN


def make_diff_ik(robot_model, time_step, q_nominal):
    """A DifferentialInverseKinematicsIntegrator driving frame T of `robot_model`.

    Input ports: X_AE_desired (abstract RigidTransform, T in the world), robot_state (14),
      use_robot_state (abstract bool: re-sync the integrator to the measured state).
    Output port: joint_positions (7), to the station's panda.position.
    """
    params = DifferentialInverseKinematicsParameters(7, 7)
    params.set_time_step(time_step)
    params.set_joint_position_limits(commanded_joint_limits())
    v_max = VELOCITY_FRACTION * panda_params.V_MAX
    params.set_joint_velocity_limits((-v_max, v_max))
    params.set_nominal_joint_position(np.asarray(q_nominal))
    params.set_joint_centering_gain(0.01 * np.eye(7))
    ik = DifferentialInverseKinematicsIntegrator(
        robot_model, robot_model.GetFrameByName(TOOL_FRAME), time_step, params)
    return ik
