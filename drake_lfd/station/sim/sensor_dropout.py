"""Sensor dropouts: over given time windows the wrench holds its last value, as a reader does
whose messages stop coming.

`in_dropout(t, windows)` is the rule; `DropoutHold` the LeafSystem over it (only in a station
whose scenario has dropouts: a Python system costs a few microseconds every step).
"""

import numpy as np
from pydrake.systems.framework import LeafSystem


def in_dropout(t, windows):
    """True when t (s) lies in one of `windows` ([start, duration] pairs, s), start included and
    end excluded."""
    return any(start <= t < start + duration for start, duration in windows)


class DropoutHold(LeafSystem):
    """Input wrench (size), output wrench: the input, except inside a dropout window, where it is
    the input's value at the last update (every `period` s) before the window."""

    def __init__(self, windows, period, size=6):
        super().__init__()
        self._windows = [(float(start), float(duration)) for start, duration in windows]
        self._input = self.DeclareVectorInputPort("wrench", size)
        self._held = self.DeclareDiscreteState(size)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareVectorOutputPort("wrench_held", size, self._calc,
                                     prerequisites_of_calc={self.time_ticket(), self.all_input_ports_ticket(),
                                                            self.discrete_state_ticket(self._held)})

    def _dropped(self, context):
        return in_dropout(context.get_time(), self._windows)

    def _update(self, context, discrete_state):
        if not self._dropped(context):
            discrete_state.set_value(self._input.Eval(context))

    def _calc(self, context, output):
        value = context.get_discrete_state_vector().value() if self._dropped(context) else self._input.Eval(context)
        output.SetFromVector(np.asarray(value))
