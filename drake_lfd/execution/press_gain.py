"""The press law's gain from the loop it closes, not by hand (pure numpy).

While sliding, the press offset integrates the normal-force error
(execution.sequencer.press_step): d offset / dt = g (F_desired - F). The offset moves the
commanded pose into the stack along the blade's normal n; the force answers through the arm's
position servo and the contact. Linearized at the contact pose, with the arm's mass matrix M,
the servo's joint stiffness K and damping D (its desired velocity the command's derivative, as
both the sim station's and the Panda's joint controllers take it), the contact a spring k_c
along n at the tool point (translational Jacobian J_v):

    G(s) = k_c n^T J_v (M s^2 + D s + K + k_c J_v^T n n^T J_v)^-1 (K + D s) dq,

dq the joint motion the diff IK commands per metre along n (J^+ [0; n], the orientation held).
G(0) is the servo's stiffness along n in series with the contact's; above a few hertz the
arm's modes in contact and the servo's velocity term lift it. With T the loop's dead time (the
wrench's low-pass, the controller's sampling and command path) the open loop is
L(s) = g G(s) e^(-sT) / s, and the gain is the largest that keeps the textbook margins: a gain
margin of 2 (6 dB) at the phase crossover and a phase margin of 60 deg at the gain crossover.

In a kinesthetic demo nobody holds the arm's servo, so the demos measure the contact alone
(learning.contact_profile); the servo comes from the robot's driver.
"""

from typing import NamedTuple, Optional

import numpy as np
from scipy import signal

GAIN_MARGIN = 2.0
PHASE_MARGIN_DEG = 60.0
# The frequencies the margins are searched over, rad/s (0.1 rad/s .. 500 Hz).
FREQUENCIES = np.logspace(-1.0, np.log10(2 * np.pi * 500.0), 4000)
# A contact no demo showed a stiffness for is taken as this many times the servo's stiffness.
RIGID = 1e3


class ServoGains(NamedTuple):
    """A joint position servo: stiffness (7,) N*m/rad, damping (7,) N*m*s/rad; command_lag, s:
    the time constant of a first-order low-pass the command passes before it (a robot driver's;
    0: none)."""
    stiffness: tuple
    damping: tuple
    command_lag: float = 0.0


class ContactLoop(NamedTuple):
    """The linearized arm at the contact pose: M (n, n) kg*m^2, J6 (6, n) the tool point's
    spatial Jacobian [angular; translational] in W, normal (3,) the blade's normal in W,
    servo: ServoGains, contact_stiffness (N/m, None: rigid)."""
    M: np.ndarray
    J6: np.ndarray
    normal: np.ndarray
    servo: ServoGains
    contact_stiffness: Optional[float]


class PressGain(NamedTuple):
    """The derivation, for the record: servo_stiffness and contact_stiffness (N/m, None: rigid)
    along the normal; loop_stiffness G(0), N/m; filter_delay + command_delay = dead_time, s;
    phase_crossover, Hz, and critical_gain (m/(N*s): the gain margin 1 there); gain
    (m/(N*s)) and which margin set it ("gain" or "phase")."""
    servo_stiffness: float
    contact_stiffness: Optional[float]
    loop_stiffness: float
    filter_delay: float
    command_delay: float
    dead_time: float
    phase_crossover: float
    critical_gain: float
    gain: float
    limited_by: str


def task_stiffness(J_v, joint_stiffness, direction):
    """The stiffness (N/m) a joint-space servo of stiffness joint_stiffness (n,) N*m/rad shows
    to a force along `direction` (3,) at a point whose translational Jacobian is J_v (3, n):
    1 / (u^T J_v K^-1 J_v^T u), u the unit direction."""
    u = np.asarray(direction, dtype=float)
    u = u / np.linalg.norm(u)
    J_v = np.asarray(J_v, dtype=float)
    compliance = J_v @ np.diag(1.0 / np.asarray(joint_stiffness, dtype=float)) @ J_v.T
    return float(1.0 / (u @ compliance @ u))


def series_stiffness(*stiffnesses):
    """Springs in series, N/m (None: rigid, left out)."""
    return float(1.0 / sum(1.0 / k for k in stiffnesses if k is not None))


def contact_response(loop, frequencies):
    """G(j w) (module doc) at `frequencies` (rad/s): N of normal force per m of commanded offset
    along the normal. A rigid contact (None) is a spring RIGID times the servo's stiffness."""
    n = np.asarray(loop.normal, dtype=float) / np.linalg.norm(loop.normal)
    J6 = np.asarray(loop.J6, dtype=float)
    row = n @ J6[3:]
    K, D = np.diag(np.asarray(loop.servo.stiffness, float)), np.diag(np.asarray(loop.servo.damping, float))
    k_c = (RIGID * task_stiffness(J6[3:], loop.servo.stiffness, n) if loop.contact_stiffness is None
           else float(loop.contact_stiffness))
    stiff = K + k_c * np.outer(row, row)
    dq = np.linalg.pinv(J6) @ np.concatenate([np.zeros(3), n])
    return np.array([k_c * row @ np.linalg.solve(loop.M * (1j * w) ** 2 + D * 1j * w + stiff, (K + D * 1j * w) @ dq)
                     for w in frequencies])


def low_pass_delay(cutoff_hz, order, rate_hz):
    """The group delay at DC of the Butterworth low-pass (order, cutoff) run at rate_hz, s."""
    b, a = signal.butter(order, cutoff_hz, fs=rate_hz, output="ba")
    _, delay = signal.group_delay((b, a), w=[1e-6 * rate_hz], fs=rate_hz)
    return float(delay[0]) / rate_hz


def _first_crossing(phase, level):
    below = np.flatnonzero(phase <= level)
    return int(below[0]) if len(below) else None


def press_gain(loop, filter_delay, command_delay, gain_margin=GAIN_MARGIN, phase_margin_deg=PHASE_MARGIN_DEG,
               frequencies=FREQUENCIES):
    """The PressGain of a ContactLoop with the loop's dead time filter_delay + command_delay (s)
    (module doc)."""
    dead_time = filter_delay + command_delay
    w = np.asarray(frequencies, dtype=float)
    per_gain = contact_response(loop, w) * np.exp(-1j * w * dead_time) / (1j * w)   # L / g
    if loop.servo.command_lag > 0:
        per_gain = per_gain / (1.0 + 1j * w * loop.servo.command_lag)
    phase = np.unwrap(np.angle(per_gain))
    at_180 = _first_crossing(phase, -np.pi)
    critical = 1.0 / abs(per_gain[at_180])
    at_margin = _first_crossing(phase, np.radians(phase_margin_deg) - np.pi)
    by_phase = 1.0 / abs(per_gain[at_margin])
    gain, limited_by = min((critical / gain_margin, "gain"), (by_phase, "phase"))
    servo = task_stiffness(np.asarray(loop.J6)[3:], loop.servo.stiffness, loop.normal)
    return PressGain(servo, loop.contact_stiffness, float(contact_response(loop, [0.0])[0].real),
                     float(filter_delay), float(command_delay), float(dead_time), float(w[at_180] / (2 * np.pi)),
                     float(critical), float(gain), limited_by)
