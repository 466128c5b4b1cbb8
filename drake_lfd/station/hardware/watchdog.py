"""Watchdog over the hardware station's incoming LCM streams.

`MessageWatchdog` watches the time stamps of N streams (one vector input each, s,
NO_MESSAGE = nothing received yet). Every `period` it notes when each stamp last changed, in the
diagram's time (the hardware diagram runs in real time). Output `stale` (1) is 1 while any
stream has not changed for longer than its timeout. At initialization, a stream marked
required must already have a message, else `HardwareLinkError` names the stream.
"""

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_lfd.errors import DrakeLfdError
from drake_lfd.station.hardware.lcm_codecs import NO_MESSAGE


class HardwareLinkError(DrakeLfdError):
    """The robot or a sensor does not answer on its LCM channel."""


class MessageWatchdog(LeafSystem):
    def __init__(self, names, timeouts, period, required_at_start=()):
        super().__init__()
        self._names, self._timeouts = list(names), np.asarray(timeouts, float)
        self._required = set(required_at_start)
        self._stamps = [self.DeclareVectorInputPort(f"{name}.stamp", 1) for name in self._names]
        n = len(self._names)
        # State: [last stamp seen (n), diagram time it changed (n)].
        self._state = self.DeclareDiscreteState(2 * n)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)
        self.DeclareVectorOutputPort("stale", 1, self._calc_stale,
                                     prerequisites_of_calc={self.time_ticket(),
                                                            self.discrete_state_ticket(self._state)})

    def _read_stamps(self, context):
        return np.array([port.Eval(context)[0] for port in self._stamps])

    def _initialize(self, context, discrete_state):
        stamps = self._read_stamps(context)
        for name, stamp in zip(self._names, stamps):
            if name in self._required and stamp == NO_MESSAGE:
                raise HardwareLinkError(f"no message on {name} at start-up (is the robot "
                                        "driver / emulator running on the same LCM URL?)")
        discrete_state.set_value(np.concatenate([stamps, np.full(len(stamps), context.get_time())]))

    def _update(self, context, discrete_state):
        n = len(self._names)
        state = context.get_discrete_state_vector().value().copy()
        stamps = self._read_stamps(context)
        changed = stamps != state[:n]
        state[:n][changed] = stamps[changed]
        state[n:][changed] = context.get_time()
        discrete_state.set_value(state)

    def stale_ages(self, context):
        """{name: s since its stamp last changed} of the streams older than their timeout."""
        n = len(self._names)
        ages = context.get_time() - context.get_discrete_state_vector().value()[n:]
        return {name: float(age) for name, age, timeout in zip(self._names, ages, self._timeouts)
                if age > timeout}

    def stale_streams(self, context):
        """Names of the streams currently older than their timeout."""
        return list(self.stale_ages(context))

    def _calc_stale(self, context, output):
        output.SetAtIndex(0, float(bool(self.stale_streams(context))))
