"""The emulator's lost link: from a time on, its status and wrench streams fall silent while it
keeps executing every command it receives (the controller's side of the link is then what
stops the arm: its watchdog holds the command, then the run gives up).

`publishes(t, silent_after)` is the rule; `SilencedPublisher` publishes an LCM message port
periodically, as LcmPublisherSystem does, while the rule holds (only in an emulator asked to
fall silent: a Python publisher costs a few microseconds a step).
"""

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.station.hardware.lcm_codecs import cpp_serializer


def publishes(t, silent_after):
    """True while the stream still publishes at time t: before `silent_after` s."""
    return t < silent_after


class SilencedPublisher(LeafSystem):
    """Input `message` (a C++ lcmtype with `cpp`, else a Python one); every `period` s it is
    published on `channel` of `lcm`, until the numeric parameter silent_at (default
    `silent_after`, s of emulator time; `silence_at` moves it), and on a forced publish."""

    def __init__(self, lcm, channel, lcm_type, period, silent_after, cpp=True):
        super().__init__()
        self._lcm, self._channel = lcm, channel
        self._silent_at = self.DeclareNumericParameter(BasicVector([float(silent_after)]))
        self._serializer = cpp_serializer(lcm_type) if cpp else None
        self.DeclareAbstractInputPort("lcm_message", self._serializer.CreateDefaultValue() if cpp
                                      else AbstractValue.Make(lcm_type()))
        self.DeclarePeriodicPublishEvent(period, 0.0, self._publish)
        self.DeclareForcedPublishEvent(self._publish)   # the lockstep's waiting for a first command

    def _publish(self, context):
        if not publishes(context.get_time(), context.get_numeric_parameter(self._silent_at).GetAtIndex(0)):
            return
        value = self.get_input_port().EvalAbstract(context)
        data = self._serializer.Serialize(value) if self._serializer else value.get_value().encode()
        self._lcm.Publish(self._channel, data, context.get_time())

    def silence_at(self, context, t):
        """Falls silent from emulator time t on."""
        context.get_mutable_numeric_parameter(self._silent_at).SetAtIndex(0, float(t))
