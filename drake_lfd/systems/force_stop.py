"""The force stop's LeafSystem: `execution.force_stop` at every command step."""

from pydrake.systems.framework import LeafSystem

from drake_lfd.execution.force_stop import ForceStopRules, ForceStopState, force_stop_command, force_stop_update


class ForceStop(LeafSystem):
    """The joint command, brought to the joint positions measured when the raw force had stayed
    over the limit for `rules.trip_ticks` steps of `time_step`, and held there (execution/force_stop.py).

    Input ports:
      ft_sensor.wrench (6): raw F_S_S, N and N*m.
      panda.state_estimated (14): [q, v] of the arm.
      command (7): the joint command (diff IK, interpolated, clamped to the limits).
    Output ports:
      panda.position (7): the command as it is, or once tripped its ramp to the held positions.
      tripped (1): 1 once the stop has latched (the supervisor stops the run).
    Discrete state: ForceStopState.as_vector() (17).
    """

    def __init__(self, rules=ForceStopRules(), time_step=0.001):
        super().__init__()
        self.rules = rules
        self._wrench = self.DeclareVectorInputPort("ft_sensor.wrench", 6)
        self._robot_state = self.DeclareVectorInputPort("panda.state_estimated", 14)
        self._command = self.DeclareVectorInputPort("command", 7)
        self._state = self.DeclareDiscreteState(ForceStopState().as_vector())
        self.DeclarePeriodicDiscreteUpdateEvent(float(time_step), 0.0, self._update)
        self.DeclareVectorOutputPort("panda.position", 7, self._calc_command)
        self.DeclareVectorOutputPort("tripped", 1, self._calc_tripped,
                                     prerequisites_of_calc={self.discrete_state_ticket(self._state)})

    def _update(self, context, discrete_state):
        state = ForceStopState.from_vector(context.get_discrete_state(self._state).value())
        new = force_stop_update(self.rules, state, self._wrench.Eval(context), self._robot_state.Eval(context),
                                self._command.Eval(context))
        if new is not state:   # discrete_state comes holding the current values
            discrete_state.set_value(self._state, new.as_vector())

    def _calc_command(self, context, output):
        state = ForceStopState.from_vector(context.get_discrete_state(self._state).value())
        output.SetFromVector(force_stop_command(self.rules, state, self._command.Eval(context)))

    def _calc_tripped(self, context, output):
        output.SetAtIndex(0, context.get_discrete_state(self._state).GetAtIndex(1))
