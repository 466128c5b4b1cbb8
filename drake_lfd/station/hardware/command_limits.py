"""Joint command safety for the hardware path: position limits and a per-tick rate limit.

`limit_joint_command` is the pure rule; `JointCommandLimiter` holds the last command sent
as discrete state, starts from the measured position (a command never jumps at start-up)
and holds it while the watchdog reports stale inputs.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_lfd.robot import panda_params


def limit_joint_command(q_last, q_desired, dt, q_min=panda_params.Q_MIN,
                        q_max=panda_params.Q_MAX, v_max=panda_params.V_MAX):
    """The next command from q_last toward q_desired: q_desired clamped to [q_min, q_max],
    then the change limited to v_max*dt per joint."""
    target = np.clip(q_desired, q_min, q_max)
    step = np.clip(target - q_last, -v_max * dt, v_max * dt)
    return q_last + step


class JointCommandLimiter(LeafSystem):
    """Inputs: desired (7), measured (7), stale (1, nonzero = hold). Output: command (7).

    Every `period` s: command <- limit_joint_command(command, desired, period), or unchanged
    while stale. Initialized to the measured position when the simulator initializes."""

    def __init__(self, period):
        super().__init__()
        self._period = period
        self._desired = self.DeclareVectorInputPort("desired", 7)
        self._measured = self.DeclareVectorInputPort("measured", 7)
        self._stale = self.DeclareVectorInputPort("stale", 1)
        state = self.DeclareDiscreteState(7)
        self.DeclareStateOutputPort("command", state)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)

    def _initialize(self, context, discrete_state):
        discrete_state.set_value(self._measured.Eval(context))

    def _update(self, context, discrete_state):
        if self._stale.Eval(context)[0]:
            return
        q_last = context.get_discrete_state_vector().value()
        discrete_state.set_value(limit_joint_command(q_last, self._desired.Eval(context),
                                                     self._period))
