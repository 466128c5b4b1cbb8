"""The force stop's LeafSystem (`execution.force_stop` at every command step) and its wiring: a
C++ PortSwitch passes the joint command until the stop latches, then the stop's held command."""

import math

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus, InputPortIndex, LeafSystem
from pydrake.systems.primitives import PortSwitch

from drake_lfd.execution.force_stop import (ForceStopRules, ForceStopState, force_stop_command, force_stop_update,
                                            over_limit)

# The PortSwitch's inputs, by index (0 is its selector).
_COMMAND, _HELD = InputPortIndex(1), InputPortIndex(2)
_NOTHING = EventStatus.DidNothing()


class ForceStop(LeafSystem):
    """Counts the command steps of `time_step` the raw force stays over the limit; once
    `rules.trip_ticks` in a row latch the stop, its command ramps to the joint positions measured
    then and holds (execution/force_stop.py). Python runs only the limit's check: a step under the
    limit reads and changes no state, and the command passes through C++ (`add_force_stop`) until
    the stop latches.

    Input ports:
      ft_sensor.wrench (6): raw F_S_S, N and N*m.
      panda.state_estimated (14): [q, v] of the arm.
      command (7): the joint command (diff IK, interpolated, clamped to the limits).
      hold (1, optional): > 0.5 latches the stop at this step (the supervisor's hold_joints).
    Output ports:
      held_command (7): the stop's command (its ramp, then the held positions; read once tripped).
      selector (abstract InputPortIndex): the PortSwitch's input, the command's or held_command's.
      tripped (1): 1 once the stop has latched (the supervisor stops the run).
    Discrete state: ForceStopState.as_vector() (18).
    """

    def __init__(self, rules=ForceStopRules(), time_step=0.001):
        super().__init__()
        self.rules = rules
        self.time_step = float(time_step)
        self._wrench = self.DeclareVectorInputPort("ft_sensor.wrench", 6)
        self._robot_state = self.DeclareVectorInputPort("panda.state_estimated", 14)
        self._command = self.DeclareVectorInputPort("command", 7)
        self._hold = self.DeclareVectorInputPort("hold", 1)
        self._state = self.DeclareDiscreteState(ForceStopState().as_vector())
        self.DeclarePeriodicDiscreteUpdateEvent(self.time_step, 0.0, self._update)
        state = {self.discrete_state_ticket(self._state)}
        self.DeclareVectorOutputPort("held_command", 7, self._calc_held,
                                     prerequisites_of_calc=state | {self.time_ticket()})
        self.DeclareAbstractOutputPort("selector", lambda: AbstractValue.Make(_COMMAND), self._calc_selector,
                                       prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("tripped", 1, self._calc_tripped, prerequisites_of_calc=state)

    def _step(self, context):
        """The last command step at or before the context's time (floating point puts k steps' time
        a hair either side of k * time_step)."""
        return int(math.floor(context.get_time() / self.time_step + 1e-6))

    def _read(self, context):
        return ForceStopState.from_vector(context.get_discrete_state(self._state).value())

    def _update(self, context, discrete_state):
        wrench = self._wrench.Eval(context)
        hold = self._hold.HasValue(context) and self._hold.Eval(context)[0] > 0.5
        if not hold and not over_limit(self.rules, wrench):
            return _NOTHING   # the common case: under the limit nothing changes
        state = self._read(context)
        new = force_stop_update(self.rules, state, self._step(context), wrench, self._robot_state.Eval(context),
                                self._command.Eval(context), hold)
        if new is state:
            return _NOTHING
        discrete_state.set_value(self._state, new.as_vector())
        return EventStatus.Succeeded()

    def _calc_held(self, context, output):
        output.SetFromVector(force_stop_command(self.rules, self._read(context), self._step(context),
                                                self._command.Eval(context)))

    def _calc_selector(self, context, output):
        output.set_value(_HELD if context.get_discrete_state(self._state).GetAtIndex(2) else _COMMAND)

    def _calc_tripped(self, context, output):
        output.SetAtIndex(0, context.get_discrete_state(self._state).GetAtIndex(2))


def add_force_stop(builder, command, rules=ForceStopRules(), time_step=0.001):
    """Adds "force_stop" (its command input from the output port `command`) and the C++ PortSwitch
    "force_stop_switch" after it. Connect force_stop's ft_sensor.wrench and panda.state_estimated
    (and its hold, optional).
    Returns (force_stop, the joint command output port: `command` bit for bit until the stop)."""
    force_stop = builder.AddNamedSystem("force_stop", ForceStop(rules, time_step))
    switch = builder.AddNamedSystem("force_stop_switch", PortSwitch(7))
    assert switch.DeclareInputPort("command").get_index() == _COMMAND
    assert switch.DeclareInputPort("held_command").get_index() == _HELD
    builder.Connect(command, force_stop.GetInputPort("command"))
    builder.Connect(command, switch.GetInputPort("command"))
    builder.Connect(force_stop.GetOutputPort("held_command"), switch.GetInputPort("held_command"))
    builder.Connect(force_stop.GetOutputPort("selector"), switch.get_port_selector_input_port())
    return force_stop, switch.get_output_port()
