"""Joint command safety for the hardware path: position limits, and a command libfranka accepts.

`guarded_step(last, desired, stale)` is the pure rule: the desired positions clamped to the joint
limits, then shaped within 0.9 x libfranka's velocity, acceleration and jerk limits
(execution/command_shaping.py: a command the controller already shaped passes as it is but for
a step's sag); while the watchdog reports stale inputs, the command brakes to rest within the same
limits and stays there, and once they are fresh it is shaped back onto the desired. (A command
frozen at once, or let jump back at the velocity limit, is a step that libfranka's rate limiter
rings on: tests/hardware/test_driver_command_path.py.) `JointCommandLimiter` runs it every
period from the measured position at rest (a command never jumps at start-up).
"""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.execution.command_shaping import ShapedCommand, at_rest, brake_step, shape_step
from drake_lfd.robot import panda_params


def guarded_step(last, desired, stale, period, q_min=panda_params.Q_MIN, q_max=panda_params.Q_MAX):
    """The next ShapedCommand, `period` s after `last`, toward `desired` (7), or braking to rest
    while `stale` (module doc)."""
    target = np.clip(desired, q_min, q_max)
    return brake_step(last, target, period=period) if stale else shape_step(last, target, period=period)


class JointCommandLimiter(LeafSystem):
    """Inputs: desired (7), measured (7), stale (1, nonzero: brake to rest). Output: command (7).

    State (28): the last ShapedCommand, at rest at the measured position when the simulator
    initializes; every `period` s (the control period) it takes guarded_step of the inputs. The
    command is the state's position (one period behind the desired input, as a sample)."""

    def __init__(self, period):
        super().__init__()
        self._period = period
        self._desired = self.DeclareVectorInputPort("desired", 7)
        self._measured = self.DeclareVectorInputPort("measured", 7)
        self._stale = self.DeclareVectorInputPort("stale", 1)
        self.DeclareDiscreteState(28)
        self.DeclareVectorOutputPort("command", BasicVector(7), self._calc_command,
                                     prerequisites_of_calc={self.xd_ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)

    def _initialize(self, context, discrete_state):
        discrete_state.set_value(np.concatenate(at_rest(self._measured.Eval(context))))

    def _update(self, context, discrete_state):
        x = context.get_discrete_state_vector().value()
        last = ShapedCommand(x[:7], x[7:14], x[14:21], x[21:])
        discrete_state.set_value(np.concatenate(guarded_step(last, self._desired.Eval(context),
                                                             bool(self._stale.Eval(context)[0]), self._period)))

    def _calc_command(self, context, output):
        output.SetFromVector(context.get_discrete_state_vector().value()[:7])
