"""Differential IK of the scoop tool frame onto Panda joint positions, within the Panda's limits.

Drake's DifferentialInverseKinematicsIntegrator on the controller's own robot model (arm +
sensor + gripper, no environment). Chosen over DifferentialInverseKinematicsSystem: one
pose input and one position output are all the controller needs; the integrator keeps the
commanded positions within the joint position limits (JOINT_LIMIT_MARGIN inside) and velocity
limits at every step.

A QP step without a solution makes the integrator hold its position for that step: a velocity
step from the arm's speed to zero within 10 ms. OSQP's default cap of 4000 iterations left such
a step in one retry (teacher session 7, injected misses, plate 13). The retry's blend there ran
at 0.73 of joint 6's speed limit, and its QP needed ~7,800 iterations. The arm's PD turned the
held step into a 50 N inertial wrench on the sensor (a force-limit stop) and 1.14 x joint 6's
speed limit. `OSQP_MAX_ITERATIONS` raises the cap. A QP that converges within 4000 iterations
stops at the same iteration with the same solution, bit for bit.

`status_changes()` records every step at which the integrator stops finding solutions ("no
solution": it holds; "stuck": it barely moves, as on a joint limit), from Drake's own log.
"""

import contextlib
import logging
import re

import numpy as np
from pydrake.multibody.inverse_kinematics import (DifferentialInverseKinematicsIntegrator,
                                                  DifferentialInverseKinematicsParameters)
from pydrake.solvers import OsqpSolver

from drake_lfd.robot import panda_params
from drake_lfd.robot.robot_model import TOOL_FRAME

# Velocity margin: command at most 90 % of the Panda's joint speed limits.
VELOCITY_FRACTION = 0.9
# Position margin, rad: command no nearer than this to a joint's position limit. The measured
# joint trails its command (by up to 0.005 rad in the quickstart's pick) and contact loads push it
# past the command; a command at the limit let a joint pass it (by 4e-11 rad, moved stack seed 1,
# plate 38). Twice the largest trailing keeps the measured joint inside.
JOINT_LIMIT_MARGIN = 0.01
# OSQP's iteration cap for the diff IK's QP (module doc). An iteration costs ~0.45 us here, so the
# cap bounds a step at ~7 ms, inside the 10 ms IK period; 2x the slowest QP seen.
OSQP_MAX_ITERATIONS = 16000


def commanded_joint_limits():
    """(q_min, q_max) (7,) each, rad: the Panda's position limits, JOINT_LIMIT_MARGIN inside."""
    return panda_params.Q_MIN + JOINT_LIMIT_MARGIN, panda_params.Q_MAX - JOINT_LIMIT_MARGIN


def diff_ik_parameters(time_step, q_nominal):
    """The DifferentialInverseKinematicsParameters of the controller's diff IK."""
    params = DifferentialInverseKinematicsParameters(7, 7)
    params.set_time_step(time_step)
    params.set_joint_position_limits(commanded_joint_limits())
    v_max = VELOCITY_FRACTION * panda_params.V_MAX
    params.set_joint_velocity_limits((-v_max, v_max))
    params.set_nominal_joint_position(np.asarray(q_nominal))
    params.set_joint_centering_gain(0.01 * np.eye(7))
    params.get_mutable_solver_options().SetOption(OsqpSolver.id(), "max_iter", OSQP_MAX_ITERATIONS)
    return params


def make_diff_ik(robot_model, time_step, q_nominal):
    """A DifferentialInverseKinematicsIntegrator driving frame T of `robot_model`.

    Input ports: X_AE_desired (abstract RigidTransform, T in the world), robot_state (14),
      use_robot_state (abstract bool: re-sync the integrator to the measured state).
    Output port: joint_positions (7), to the station's panda.position.
    """
    return DifferentialInverseKinematicsIntegrator(
        robot_model, robot_model.GetFrameByName(TOOL_FRAME), time_step, diff_ik_parameters(time_step, q_nominal))


_STATUS_CHANGE = re.compile(r'Differential IK started returning status:"([^"]+)" at time ([-+0-9.eE]+)')


class _StatusChanges(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.changes = []

    def emit(self, record):
        found = _STATUS_CHANGE.search(record.getMessage())
        if found:
            self.changes.append((float(found.group(2).rstrip(".")), found.group(1)))


@contextlib.contextmanager
def status_changes():
    """Within the block, collects (time s, status) each time a diff IK in this process starts
    returning a status other than a solution ("no solution", "stuck"), from the warnings Drake
    logs then (the integrators log on changes only). Yields the list, filled as they come."""
    handler = _StatusChanges()
    logger = logging.getLogger("drake")
    logger.addHandler(handler)
    try:
        yield handler.changes
    finally:
        logger.removeHandler(handler)
