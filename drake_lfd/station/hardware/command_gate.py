"""The emulator's command gate: drops the Panda commands drake-franka-driver would not execute.

`command_rejection(message, now_utime, expire_usec)` is the pure rule: a command is rejected
when its control_mode_expected is not position, or when its utime is further than
`expire_usec` from the wall clock (the driver's --expire_sec). The real driver throws on a
wrong control mode and leaves the arm at its last command on an expired one; the emulator
drops both and counts them.

`PandaCommandGate` (LeafSystem): C++ lcmt_panda_command in (the subscriber's latest message)
-> the latest accepted one out. Every `period` it looks at the input; a message it has not
seen before (new utime) is accepted or dropped. Before any accepted command its output is
the default (empty) message, which PandaCommandReceiver treats as "hold the measured
position".
"""

import time

from drake import lcmt_panda_command, lcmt_panda_status
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_lfd.station.hardware.lcm_codecs import cpp_serializer, wall_clock_utime

STALE, WRONG_MODE = "stale utime", "control mode not position"


def command_rejection(message, now_utime, expire_usec):
    """None if the driver would execute `message` (a Python lcmt_panda_command), else why not."""
    if message.control_mode_expected != lcmt_panda_status.CONTROL_MODE_POSITION:
        return WRONG_MODE
    if abs(now_utime - message.utime) > expire_usec:
        return STALE
    return None


class PandaCommandGate(LeafSystem):
    def __init__(self, period, expire_sec, clock=time.time):
        super().__init__()
        self._clock, self._expire_usec = clock, expire_sec * 1e6
        self._serializer = cpp_serializer(lcmt_panda_command)
        self._empty = lcmt_panda_command().encode()
        self.DeclareAbstractInputPort("command", self._serializer.CreateDefaultValue())
        # (bytes of the accepted command, utime of the last message seen, {reason: count}).
        self._gate = self.DeclareAbstractState(AbstractValue.Make((self._empty, None, {})))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)
        self.DeclareAbstractOutputPort("accepted", self._serializer.CreateDefaultValue,
                                       self._calc_accepted,
                                       prerequisites_of_calc={self.abstract_state_ticket(self._gate)})

    def _update(self, context, state):
        accepted, last_utime, dropped = context.get_abstract_state(self._gate).get_value()
        raw = self._serializer.Serialize(self.get_input_port().EvalAbstract(context))
        if raw == self._empty:
            return
        message = lcmt_panda_command.decode(raw)
        if message.utime == last_utime:
            return
        why = command_rejection(message, wall_clock_utime(self._clock), self._expire_usec)
        if why is None:
            accepted = raw
        else:
            dropped = {**dropped, why: dropped.get(why, 0) + 1}
        state.get_mutable_abstract_state(self._gate).set_value((accepted, message.utime, dropped))

    def _calc_accepted(self, context, output):
        self._serializer.Deserialize(context.get_abstract_state(self._gate).get_value()[0], output)

    def dropped(self, context):
        """{reason: number of commands dropped} so far."""
        return dict(context.get_abstract_state(self._gate).get_value()[2])
