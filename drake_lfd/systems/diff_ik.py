"""Differential IK of the scoop tool frame onto Panda joint positions, within the Panda's limits.

`DiffIkIntegrator`: Drake's DoDifferentialInverseKinematics QP on the controller's own robot
model (arm + sensor + gripper, no environment) every 10 ms, integrated into joint positions, as
Drake's DifferentialInverseKinematicsIntegrator does, bit for bit, on every step with a solution.
Chosen over DifferentialInverseKinematicsSystem: one pose input and one position output are all
the controller needs; the QP keeps the commanded positions within the joint position limits
(JOINT_LIMIT_MARGIN inside) and velocity limits at every step. Two departures from Drake's
integrator: a step without a solution brakes the arm's last velocity within the Panda's
acceleration limits instead of holding its positions (execution/ik_step.py: the hold was a
velocity step), and it has no robot_state input (Drake's re-seeds its positions from the measured
state at initialization, undoing a start brought inside the limits: `start_joint_command`).

OSQP's default cap of 4000 iterations left a step without a solution in one retry (teacher
session 7, injected misses, plate 13): the retry's blend ran at 0.73 of joint 6's speed limit, and
its QP needed ~7,800 iterations. `OSQP_MAX_ITERATIONS` raises the cap. A QP that converges within
4000 iterations stops at the same iteration with the same solution, bit for bit.

`status_changes()` records every step at which the integrator stops finding solutions ("no
solution": it brakes; "stuck": it barely moves, as on a joint limit).
"""

import contextlib
import logging
import re

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (DifferentialInverseKinematicsParameters,
                                                  DifferentialInverseKinematicsStatus, DoDifferentialInverseKinematics)
from pydrake.solvers import OsqpSolver
from pydrake.systems.framework import LeafSystem

from drake_lfd.execution.ik_step import ik_step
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


_STATUS_NAMES = {DifferentialInverseKinematicsStatus.kSolutionFound: "solution",
                 DifferentialInverseKinematicsStatus.kNoSolutionFound: "no solution",
                 DifferentialInverseKinematicsStatus.kStuck: "stuck"}
_STATUS_CODES = {status: float(code) for code, status in enumerate(_STATUS_NAMES)}
_SOLVED = _STATUS_CODES[DifferentialInverseKinematicsStatus.kSolutionFound]
_LOG = logging.getLogger("drake_lfd.diff_ik")


class DiffIkIntegrator(LeafSystem):
    """Every `time_step`: the QP's joint velocity for the pose X_AE_desired from the integrator's
    own joint positions (not the measured ones: Drake's integrator's open loop), integrated over
    the step (execution/ik_step.py; without a solution, the last velocity braked). Logs a warning
    on the logger "drake_lfd.diff_ik" when its status changes (`status_changes`).

    Input port: X_AE_desired (abstract RigidTransform): frame E's desired pose in the world.
    Output port: joint_positions (n): the integrated positions, rad (the state group, from C++).
    Discrete state: q (n); [v (n): the last step's velocity, status (1): its code].
    Set the start with SetPositions.
    """

    def __init__(self, robot_model, frame_E, time_step, parameters):
        super().__init__()
        self.robot_model, self.frame_E, self.parameters = robot_model, frame_E, parameters
        self.time_step = float(time_step)
        self._n = robot_model.num_positions()
        limits = parameters.get_joint_position_limits()
        self._q_limits = tuple(np.asarray(limit) for limit in limits) if limits else (-np.inf, np.inf)
        self._scratch = robot_model.CreateDefaultContext()
        self._pose = self.DeclareAbstractInputPort("X_AE_desired", AbstractValue.Make(RigidTransform()))
        self._q = self.DeclareDiscreteState(self._n)
        self._v_status = self.DeclareDiscreteState(np.concatenate([np.zeros(self._n), [_SOLVED]]))
        self.DeclarePeriodicDiscreteUpdateEvent(self.time_step, 0.0, self._integrate)
        self.DeclareStateOutputPort("joint_positions", self._q)

    def SetPositions(self, context, q):
        """Starts the integrator at joint positions q, at rest."""
        context.SetDiscreteState(self._q, q)
        context.SetDiscreteState(self._v_status, np.concatenate([np.zeros(self._n), [_SOLVED]]))

    def _integrate(self, context, discrete_state):
        q = context.get_discrete_state(self._q).value()
        v_status = context.get_discrete_state(self._v_status).value()
        self.robot_model.SetPositions(self._scratch, q)
        result = DoDifferentialInverseKinematics(self.robot_model, self._scratch, self._pose.Eval(context),
                                                 self.frame_E, self.parameters)
        solved = result.status != DifferentialInverseKinematicsStatus.kNoSolutionFound
        q_next, v_next = ik_step(q, v_status[:self._n], result.joint_velocities if solved else None, self.time_step,
                                 self._q_limits)
        code = _STATUS_CODES[result.status]
        if code != v_status[self._n] and code != _SOLVED:
            _LOG.warning('Differential IK started returning status:"%s" at time %s.', _STATUS_NAMES[result.status],
                         context.get_time())
        discrete_state.set_value(self._q, q_next)
        discrete_state.set_value(self._v_status, np.concatenate([v_next, [code]]))


def make_diff_ik(robot_model, time_step, q_nominal):
    """A DiffIkIntegrator driving frame T of `robot_model` (the controller's)."""
    return DiffIkIntegrator(robot_model, robot_model.GetFrameByName(TOOL_FRAME), time_step,
                            diff_ik_parameters(time_step, q_nominal))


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
    """Within the block, collects (time s, status) each time a DiffIkIntegrator in this process
    starts returning a status other than a solution ("no solution", "stuck"), from the warnings
    it logs then (on changes only). Yields the list, filled as they come."""
    handler = _StatusChanges()
    _LOG.addHandler(handler)
    try:
        yield handler.changes
    finally:
        _LOG.removeHandler(handler)
