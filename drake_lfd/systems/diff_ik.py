"""Differential IK of the scoop tool frame onto Panda joint positions, within the Panda's limits.

Drake's DifferentialInverseKinematicsIntegrator on the controller's own robot model (arm +
sensor + gripper, no environment). Chosen over DifferentialInverseKinematicsSystem: one
pose input and one position output are all the controller needs; the integrator keeps the
commanded positions within the joint position limits and velocity limits at every step.
"""

import numpy as np
from pydrake.multibody.inverse_kinematics import (DifferentialInverseKinematicsIntegrator,
                                                  DifferentialInverseKinematicsParameters)

from drake_lfd.robot import panda_params
from drake_lfd.robot.robot_model import TOOL_FRAME

# Velocity margin: command at most 90 % of the Panda's joint speed limits.
VELOCITY_FRACTION = 0.9


def make_diff_ik(robot_model, time_step, q_nominal):
    """A DifferentialInverseKinematicsIntegrator driving frame T of `robot_model`.

    Input ports: X_AE_desired (abstract RigidTransform, T in the world), robot_state (14),
      use_robot_state (abstract bool: re-sync the integrator to the measured state).
    Output port: joint_positions (7), to the station's panda.position.
    """
    params = DifferentialInverseKinematicsParameters(7, 7)
    params.set_time_step(time_step)
    params.set_joint_position_limits((panda_params.Q_MIN, panda_params.Q_MAX))
    v_max = VELOCITY_FRACTION * panda_params.V_MAX
    params.set_joint_velocity_limits((-v_max, v_max))
    params.set_nominal_joint_position(np.asarray(q_nominal))
    params.set_joint_centering_gain(0.01 * np.eye(7))
    ik = DifferentialInverseKinematicsIntegrator(
        robot_model, robot_model.GetFrameByName(TOOL_FRAME), time_step, params)
    return ik
