"""Differential IK of the scoop tool frame onto Panda joint positions, within the Panda's limits.

Drake's DifferentialInverseKinematicsIntegrator on the controller's own robot model (arm +
sensor + gripper, no environment). Chosen over DifferentialInverseKinematicsSystem: one
pose input and one position output are all the controller needs; the integrator keeps the
commanded positions POSITION_MARGIN_RAD inside the joint position limits and within 90 % of the
velocity limits at every step.
"""

import numpy as np
from pydrake.multibody.inverse_kinematics import (DifferentialInverseKinematicsIntegrator,
                                                  DifferentialInverseKinematicsParameters)

from drake_lfd.errors import ConfigError
from drake_lfd.robot import panda_params
from drake_lfd.robot.robot_model import TOOL_FRAME

# Velocity margin: command at most 90 % of the Panda's joint speed limits.
VELOCITY_FRACTION = 0.9
# Position margin: command every joint at least this far inside its position limits, rad.
# Under a push the arm lags its command: joint 4 sat on its limit with its command 6.3 mrad
# inside, at 29 N on the blade (the moved stack's plate 23 without the contact search,
# benchmarks/joint_margins.py; on the robot: a reflex stop), about 8.7 mrad at the 40 N force
# limit. 0.02 rad is 2.3x that. The integrator runs on its own commanded positions (use_robot_state is not connected), so
# a push cannot put them inside the margin; a start inside it is refused (check_start).
POSITION_MARGIN_RAD = 0.02


def commanded_position_limits():
    """(q_min, q_max) the diff IK keeps its commands within: the Panda's limits, narrowed by
    POSITION_MARGIN_RAD."""
    return panda_params.Q_MIN + POSITION_MARGIN_RAD, panda_params.Q_MAX - POSITION_MARGIN_RAD


def check_start(q_initial):
    """Raises ConfigError if a joint of q_initial lies outside commanded_position_limits(): the
    diff IK would have to leave the margin within one solve, and stalls instead."""
    q = np.asarray(q_initial, dtype=float)
    q_min, q_max = commanded_position_limits()
    outside = np.flatnonzero((q < q_min) | (q > q_max))
    if outside.size:
        j = int(outside[0])
        raise ConfigError(
            f"initial joint positions: panda_joint{j + 1} = {q[j]:.4f} rad is within {POSITION_MARGIN_RAD} rad "
            f"of its limits [{panda_params.Q_MIN[j]}, {panda_params.Q_MAX[j]}]; move the arm inside them first")


def make_diff_ik(robot_model, time_step, q_nominal):
    """A DifferentialInverseKinematicsIntegrator driving frame T of `robot_model`.

    Input ports: X_AE_desired (abstract RigidTransform, T in the world), robot_state (14),
      use_robot_state (abstract bool: re-sync the integrator to the measured state).
    Output port: joint_positions (7), to the station's panda.position.
    """
    check_start(q_nominal)
    params = DifferentialInverseKinematicsParameters(7, 7)
    params.set_time_step(time_step)
    params.set_joint_position_limits(commanded_position_limits())
    v_max = VELOCITY_FRACTION * panda_params.V_MAX
    params.set_joint_velocity_limits((-v_max, v_max))
    params.set_nominal_joint_position(np.asarray(q_nominal))
    params.set_joint_centering_gain(0.01 * np.eye(7))
    ik = DifferentialInverseKinematicsIntegrator(
        robot_model, robot_model.GetFrameByName(TOOL_FRAME), time_step, params)
    return ik
