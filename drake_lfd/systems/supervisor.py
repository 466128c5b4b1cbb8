"""The supervisor's LeafSystem: `execution.supervision.supervise_step` every period."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.execution.supervision import SupervisorRules, SupervisorState, supervise_step

# The output ports' entries of SupervisorState.as_vector().
_MODE, _RETRIES, _HOLD_JOINTS = (SupervisorState._fields.index(name) for name in ("mode", "retries", "hold_joints"))


class Supervisor(LeafSystem):
    """`supervise_step` every `period` seconds (first at `offset`).

    Input ports:
      ft_sensor.wrench (6): raw F_S_S, for the force limit and the watchdog.
      wrench_T (6): tared, filtered tool wrench (the switcher's wrench_T), for the load.
      primitive (1): the switcher's active primitive 1, 2, 3.
      force_stop (1, optional): 1 once the force stop has latched (systems/force_stop.py).
      tracking_lag (1, optional): how far the diff IK's tool trails its target while the arm is
        not at speed, m (systems/tracking_lag.py).
      command_lag (1, optional): how far the shaped command is from the controller's, rad
        (systems/command_shaper.py).
    Output ports:
      mode (1): SupervisorMode as a number (RUN 0, RETRY 1, HOLD 2, STOP 3).
      retries (1): retries commanded so far.
      hold_joints (1): 1 once tracking is lost or the command is beyond the robot's limits (rules 2b,
        2c): the force stop holds the joints.
    `events`: Python list of (time, decision, reason), appended at each decision.
    Discrete state: SupervisorState's vector and the last raw wrench. Forced discrete
    updates run one step.
    """

    def __init__(self, rules=SupervisorRules(), period=0.01, offset=0.0):
        super().__init__()
        self.rules = rules
        self.period = float(period)
        self.events = []
        self._wrench_S = self.DeclareVectorInputPort("ft_sensor.wrench", 6)
        self._wrench_T = self.DeclareVectorInputPort("wrench_T", 6)
        self._primitive = self.DeclareVectorInputPort("primitive", 1)
        self._force_stop = self.DeclareVectorInputPort("force_stop", 1)
        self._tracking_lag = self.DeclareVectorInputPort("tracking_lag", 1)
        self._command_lag = self.DeclareVectorInputPort("command_lag", 1)
        self._state = self.DeclareDiscreteState(SupervisorState().as_vector())
        self._last_wrench = self.DeclareDiscreteState(np.full(6, np.nan))
        self.DeclarePeriodicDiscreteUpdateEvent(self.period, float(offset), self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)
        state_ticket = {self.discrete_state_ticket(self._state)}
        self.DeclareVectorOutputPort("mode", 1, lambda c, o: self._output(c, o, _MODE),
                                     prerequisites_of_calc=state_ticket)
        self.DeclareVectorOutputPort("retries", 1, lambda c, o: self._output(c, o, _RETRIES),
                                     prerequisites_of_calc=state_ticket)
        self.DeclareVectorOutputPort("hold_joints", 1, lambda c, o: self._output(c, o, _HOLD_JOINTS),
                                     prerequisites_of_calc=state_ticket)

    def _update(self, context, discrete_state):
        state = SupervisorState.from_vector(context.get_discrete_state(self._state).value())
        wrench_S = np.asarray(self._wrench_S.Eval(context), dtype=float)
        changed = not np.array_equal(wrench_S, context.get_discrete_state(self._last_wrench).value())
        force_stopped = self._force_stop.HasValue(context) and self._force_stop.Eval(context)[0] > 0.5
        lag = float(self._tracking_lag.Eval(context)[0]) \
            if self.rules.max_tracking_lag_m is not None and self._tracking_lag.HasValue(context) else 0.0
        command_lag = float(self._command_lag.Eval(context)[0]) \
            if self.rules.max_command_lag_rad is not None and self._command_lag.HasValue(context) else 0.0
        state, decisions = supervise_step(self.rules, state, int(round(self._primitive.Eval(context)[0])),
                                          wrench_S, self._wrench_T.Eval(context), changed, self.period,
                                          force_stopped, lag, command_lag)
        discrete_state.set_value(self._state, state.as_vector())
        discrete_state.set_value(self._last_wrench, wrench_S)
        self.events.extend((context.get_time(), decision, reason) for decision, reason in decisions)

    def _output(self, context, output: BasicVector, index):
        output.SetAtIndex(0, context.get_discrete_state(self._state).GetAtIndex(index))
