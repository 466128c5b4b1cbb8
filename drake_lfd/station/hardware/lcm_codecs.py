"""Small LeafSystems between LCM messages and the station's vector ports.

- `PandaCommandWallClock`: re-stamps `lcmt_panda_command.utime` with the wall clock.
  Drake's `PandaCommandSender` stamps the simulation time, but drake-franka-driver drops
  commands whose utime is far from its own clock, so every command leaving the station
  carries time.time() instead.
- `MessageStamp`: the time stamp of the last received message, s (NO_MESSAGE before any),
  for the watchdog.
- `ForceTorqueDecoder` / `ForceTorqueEncoder`: `lcmt_force_torque` <-> F_S_S (6).
- `GripperCommandDecoder` / `GripperCommandEncoder`: the scoop gripper's closure in an
  `lcmt_robot_state` with one joint named GRIPPER_JOINT_NAME (joint_position[0] = closure,
  0 open ... 1 closed; utime = wall clock, microseconds).

Messages on the Panda channels are the C++ types (PandaCommandSender & co. are C++
systems); Python reads them by serializing with Drake's C++ serializer (`_Serializer_`, the
same object `LcmPublisherSystem.Make(use_cpp_serializer=True)` uses) and decoding the bytes
with the Python lcmtype.
"""

import time

import numpy as np
from drake import lcmt_force_torque, lcmt_panda_command, lcmt_robot_state
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem
from pydrake.systems.lcm import _Serializer_

GRIPPER_JOINT_NAME = "scoop_gripper_closure"
# MessageStamp's output while the subscriber still holds its default (never received) message.
NO_MESSAGE = -1.0


def cpp_serializer(lcm_type):
    """Drake's C++ serializer of `lcm_type` (reads/writes the C++ message on a port)."""
    return _Serializer_[lcm_type]()


def wall_clock_utime(clock=time.time):
    return int(round(clock() * 1e6))


class PandaCommandWallClock(LeafSystem):
    """C++ lcmt_panda_command in -> the same message with utime = wall clock (us) out."""

    def __init__(self, clock=time.time):
        super().__init__()
        self._clock = clock
        self._serializer = cpp_serializer(lcmt_panda_command)
        self.DeclareAbstractInputPort("command", self._serializer.CreateDefaultValue())
        self.DeclareAbstractOutputPort("command_wall_clock", self._serializer.CreateDefaultValue,
                                       self._calc_command)

    def _calc_command(self, context, output):
        message = lcmt_panda_command.decode(
            self._serializer.Serialize(self.get_input_port().EvalAbstract(context)))
        message.utime = wall_clock_utime(self._clock)
        self._serializer.Deserialize(message.encode(), output)


class MessageStamp(LeafSystem):
    """Last received message (C++ or Python lcmtype) -> its time stamp (1), s.

    `field` names the stamp and `scale` converts it to seconds (utime: 1e-6)."""

    def __init__(self, lcm_type, field="utime", scale=1e-6, cpp=True):
        super().__init__()
        self._lcm_type, self._field, self._scale = lcm_type, field, scale
        self._default_bytes = lcm_type().encode()
        self._serializer = cpp_serializer(lcm_type) if cpp else None
        model = self._serializer.CreateDefaultValue() if cpp else AbstractValue.Make(lcm_type())
        self.DeclareAbstractInputPort("message", model)
        self.DeclareVectorOutputPort("stamp", 1, self._calc_stamp)

    def _calc_stamp(self, context, output):
        value = self.get_input_port().EvalAbstract(context)
        message = (self._lcm_type.decode(self._serializer.Serialize(value))
                   if self._serializer else value.get_value())
        received = message.encode() != self._default_bytes
        output.SetAtIndex(0, getattr(message, self._field) * self._scale if received else NO_MESSAGE)


class ForceTorqueDecoder(LeafSystem):
    """lcmt_force_torque -> F_S_S = [fx fy fz tx ty tz] (6), N and N*m."""

    def __init__(self):
        super().__init__()
        self.DeclareAbstractInputPort("message", AbstractValue.Make(lcmt_force_torque()))
        self.DeclareVectorOutputPort("wrench", 6, self._calc_wrench)

    def _calc_wrench(self, context, output):
        m = self.get_input_port().Eval(context)
        output.SetFromVector([m.fx, m.fy, m.fz, m.tx, m.ty, m.tz])


class ForceTorqueEncoder(LeafSystem):
    """F_S_S (6) -> lcmt_force_torque stamped with the wall clock (timestamp in ms)."""

    def __init__(self, clock=time.time):
        super().__init__()
        self._clock = clock
        self.DeclareVectorInputPort("wrench", 6)
        self.DeclareAbstractOutputPort("message", lambda: AbstractValue.Make(lcmt_force_torque()),
                                       self._calc_message)

    def _calc_message(self, context, output):
        message = lcmt_force_torque()
        message.timestamp = int(round(self._clock() * 1e3))
        message.fx, message.fy, message.fz, message.tx, message.ty, message.tz = (
            float(v) for v in self.get_input_port().Eval(context))
        output.set_value(message)


class GripperCommandEncoder(LeafSystem):
    """Closure (1), clamped to [0, 1] -> lcmt_robot_state (see the module doc)."""

    def __init__(self, clock=time.time):
        super().__init__()
        self._clock = clock
        self.DeclareVectorInputPort("closure", 1)
        self.DeclareAbstractOutputPort("message", lambda: AbstractValue.Make(lcmt_robot_state()),
                                       self._calc_message)

    def _calc_message(self, context, output):
        message = lcmt_robot_state()
        message.utime = wall_clock_utime(self._clock)
        message.num_joints = 1
        message.joint_name = [GRIPPER_JOINT_NAME]
        message.joint_position = [float(np.clip(self.get_input_port().Eval(context)[0], 0.0, 1.0))]
        output.set_value(message)


class GripperCommandDecoder(LeafSystem):
    """lcmt_robot_state -> closure (1); `initial_closure` until a message names the gripper."""

    def __init__(self, initial_closure=0.0):
        super().__init__()
        self._initial = float(initial_closure)
        self.DeclareAbstractInputPort("message", AbstractValue.Make(lcmt_robot_state()))
        self.DeclareVectorOutputPort("closure", 1, self._calc_closure)

    def _calc_closure(self, context, output):
        message = self.get_input_port().Eval(context)
        closure = self._initial
        if GRIPPER_JOINT_NAME in message.joint_name:
            closure = message.joint_position[message.joint_name.index(GRIPPER_JOINT_NAME)]
        output.SetAtIndex(0, float(np.clip(closure, 0.0, 1.0)))
