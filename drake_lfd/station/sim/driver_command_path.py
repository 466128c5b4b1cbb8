"""What drake-franka-driver and libfranka do to a joint position command before the Panda's servo.

drake-franka-driver (position mode) hands every received command to libfranka's
`Robot::control(callback, kJointImpedance, limit_rate=true, --low_pass_freq)` (30 Hz by default;
libfranka 0.9.0, the Panda's, pinned by the driver's `libfranka_v4`). Every 1 ms libfranka then
(`ControlLoop<JointPositions>::convertMotion`):
1. low-passes the command against the last desired position q_d, unless the cutoff is at least
   1 kHz (`lowpassFilter`: gain = dt / (dt + 1 / (2 pi f_c)));
2. with `limit_rate`, limits it so the desired trajectory stays within the joint velocity,
   acceleration and jerk limits (`limitRate`: the jerk the command asks for is clipped, its
   acceleration clipped to what still lets the velocity stop at its limit, and the velocity and
   position integrated from it).
The result is the desired state (q_d, dq_d, ddq_d) the robot's joint impedance controller tracks,
and whose derivatives the robot checks at 1 kHz (a violation aborts the motion with a
discontinuity error). dq_d and ddq_d, which the robot reports back and the next cycle limits
from, are taken here as q_d's differences per cycle. The sim station's servo tracks what this
returns, so the arm moves as the real one would be told to. The limiter tracks a position
through its velocity: a step command alone makes it ring (a limit cycle that never settles);
the low-pass before it is what settles one.

`driver_command_step(desired, q_commanded, interface)` is the pure rule (`interface`: the
scenario's CommandInterface), `driver_path(commands, interface)` the same over a sequence (for
offline checks); `DriverCommandPath` runs it every millisecond, in the sim station
when the scenario's command_interface is active (the robot emulator's is the hardware config's
driver settings). The limits are libfranka 0.9.0's for the Panda (robot/libfranka.py).
"""

from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.robot import libfranka
from drake_lfd.station.scenario import NO_LOW_PASS_HZ, ROBOT_DRIVER

FRANKA_PERIOD, V_LIMIT, A_LIMIT, J_LIMIT = libfranka.PERIOD, libfranka.V_LIMIT, libfranka.A_LIMIT, libfranka.J_LIMIT


class DesiredState(NamedTuple):
    """The desired trajectory libfranka last commanded the robot: q_d, dq_d, ddq_d (7 each)."""
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray


def at_rest(q):
    """The desired state when a motion starts: the measured position, at rest."""
    q = np.asarray(q, dtype=float)
    return DesiredState(q.copy(), np.zeros_like(q), np.zeros_like(q))


def low_pass(q_commanded, q_last, cutoff_hz, dt=FRANKA_PERIOD):
    """libfranka's first-order low-pass of a command against the last desired value."""
    gain = dt / (dt + 1.0 / (2.0 * np.pi * cutoff_hz))
    return gain * q_commanded + (1.0 - gain) * q_last


def limit_rate(q_commanded, desired, v_max=V_LIMIT, a_max=A_LIMIT, j_max=J_LIMIT, dt=FRANKA_PERIOD):
    """The position libfranka's limitRate lets through toward q_commanded from `desired`."""
    v_asked = (q_commanded - desired.q) / dt
    jerk = ((v_asked - desired.v) / dt - desired.a) / dt
    a = desired.a + np.clip(jerk, -j_max, j_max) * dt
    a_upper = np.minimum(j_max / a_max * (v_max - desired.v), a_max)
    a_lower = np.maximum(j_max / a_max * (-v_max - desired.v), -a_max)
    v = desired.v + np.clip(a, a_lower, a_upper) * dt
    return desired.q + v * dt


def driver_command_step(desired, q_commanded, interface=ROBOT_DRIVER, dt=FRANKA_PERIOD):
    """The next DesiredState when the driver receives q_commanded (7) one period after `desired`."""
    q = np.asarray(q_commanded, dtype=float)
    if not np.isfinite(q).all():
        raise ValueError(f"joint position command is not finite: {q}")
    if interface.low_pass_hz < NO_LOW_PASS_HZ:
        q = low_pass(q, desired.q, interface.low_pass_hz, dt)
    if interface.limit_rate:
        q = limit_rate(q, desired, dt=dt)
    v = (q - desired.q) / dt
    return DesiredState(q, v, (v - desired.v) / dt)


def driver_path(commands, interface=ROBOT_DRIVER, dt=FRANKA_PERIOD):
    """The DesiredStates, stacked (q, v, a: (n, 7) each), for the commands (n, 7) received one
    period apart, starting at rest at the first."""
    desired, rows = at_rest(commands[0]), []
    for q in commands:
        desired = driver_command_step(desired, q, interface, dt)
        rows.append(desired)
    return DesiredState(*(np.array(column) for column in zip(*rows)))


class DriverCommandPath(LeafSystem):
    """Inputs: commanded (7, the joint position command the driver receives), measured_state
    (14, the arm's [q, v]). Outputs:
    desired_state (21: q_d, dq_d, ddq_d) and desired_position (7, q_d: what the robot's servo
    tracks), both of this period's command (direct feedthrough, as libfranka's callback feeds
    the same cycle).

    State (21): the last period's desired state, initialized at rest at the measured position;
    every FRANKA_PERIOD s it takes the desired_state output (driver_command_step on the
    commanded input)."""

    def __init__(self, interface=ROBOT_DRIVER):
        super().__init__()
        self._interface = interface
        self._commanded = self.DeclareVectorInputPort("commanded", 7)
        self._measured = self.DeclareVectorInputPort("measured_state", 14)
        self.DeclareDiscreteState(21)
        inputs = {self.xd_ticket(), self._commanded.ticket()}
        self._desired = self.DeclareVectorOutputPort("desired_state", BasicVector(21), self._calc_desired,
                                                     prerequisites_of_calc=inputs)
        self.DeclareVectorOutputPort("desired_position", BasicVector(7), self._calc_position,
                                     prerequisites_of_calc={self._desired.cache_entry().ticket()})
        self.DeclarePeriodicDiscreteUpdateEvent(FRANKA_PERIOD, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)

    def _initialize(self, context, discrete_state):
        discrete_state.set_value(np.concatenate(at_rest(self._measured.Eval(context)[:7])))

    def _calc_desired(self, context, output):
        x = context.get_discrete_state_vector().value()
        last = DesiredState(x[:7], x[7:14], x[14:])
        output.SetFromVector(np.concatenate(driver_command_step(last, self._commanded.Eval(context),
                                                                self._interface)))

    def _calc_position(self, context, output):
        output.SetFromVector(self._desired.Eval(context)[:7])

    def _update(self, context, discrete_state):
        discrete_state.set_value(self._desired.Eval(context))
