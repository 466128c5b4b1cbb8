"""The force stop: the force limit enforced at the command rate. Pure numpy;
`systems.force_stop.ForceStop` is its LeafSystem.

The supervisor judges the force limit every 10 ms and stops through the pose source, the diff IK
and the command ramp: 15-25 ms from a force sample to a moving command. A blade that jams at
speed (the variant edge-aim caught it on the stack's edge at 0.91 of the joint speed limit) kept
the force over the 40 N limit for 18 ms that way, more than the one control period the safety
criterion allows. So, at every command step (`force_stop_update`): the raw sensor force |F| over
`limit_N` for `trip_ticks` steps in a row latches the stop, and from then on the joint command
goes from where it was to the joint positions measured at that step, in `ramp_ticks` steps, and
holds them (`force_stop_command`): the arm's servo stops pushing, and the contact pushes the arm
back until the servo holds it, at a fraction of the force (the servo is far softer than the
contact). The stop is final; the supervisor stops the run at its
next step. The supervisor's own hold request (tracking lost, its rule 2b) latches it the same way
at the step it arrives. Shorter spikes pass: an impact's (1-2 ms over the limit, the most in every campaign) is
what the criterion's one period allows, and a stop there would end a pick that is safe.
"""

from typing import NamedTuple

import numpy as np

# The command steps |F| must stay over the limit for the stop to latch, at the Panda's 1 kHz: half
# the 10 ms control period the criterion allows over the limit, the other half for the relief.
FORCE_STOP_TICKS = 5
# The command steps the stop takes from the command at the latch to the measured positions: a
# smoothstep, so the command stays continuous (the servo's desired velocity is the command's
# derivative: a step there spiked the force to 58.7 N in one millisecond).
FORCE_STOP_RAMP_TICKS = 5


class ForceStopRules(NamedTuple):
    """limit_N: the supervisor's force limit, N; trip_ticks: command steps over it that latch;
    ramp_ticks: command steps from the command at the latch to the held positions."""
    limit_N: float = 40.0
    trip_ticks: int = FORCE_STOP_TICKS
    ramp_ticks: int = FORCE_STOP_RAMP_TICKS


class ForceStopState(NamedTuple):
    """over: command steps in a row with |F| over the limit, the last at step `last_over`; tripped:
    the stop latched, at step `tripped_at`; q_from (7,): the command then, q_hold (7,): the joint
    positions measured then, rad. Steps are command steps since the start (the time over the step).
    As a vector: [over, last_over, tripped, tripped_at, q_from (7), q_hold (7)]. A step under the
    limit changes nothing (the next over-limit step starts a new count), so the state changes only
    while the force is over the limit."""
    over: int = 0
    last_over: int = -2
    tripped: bool = False
    tripped_at: int = 0
    q_from: np.ndarray = np.zeros(7)
    q_hold: np.ndarray = np.zeros(7)

    def as_vector(self):
        return np.concatenate([[self.over, self.last_over, float(self.tripped), self.tripped_at], self.q_from,
                               self.q_hold])

    @classmethod
    def from_vector(cls, v):
        v = np.asarray(v, dtype=float)
        return cls(int(v[0]), int(v[1]), bool(v[2]), int(v[3]), v[4:11], v[11:18])


def over_limit(rules, F_S_S):
    """The raw sensor force |F| of F_S_S (6,) is over the limit (the supervisor's rule, in squares
    of Python floats: it runs at every command step)."""
    fx, fy, fz = float(F_S_S[0]), float(F_S_S[1]), float(F_S_S[2])
    return fx * fx + fy * fy + fz * fz > rules.limit_N * rules.limit_N


def force_stop_update(rules, state, step, F_S_S, q_measured, q_command, hold=False):
    """Command step `step`: the next ForceStopState from the raw sensor wrench F_S_S (6,), N and
    N*m, the measured joint positions q_measured (7,) and the joint command q_command (7,), rad;
    hold: the supervisor asks for the joints held (latches at this step, whatever the force)."""
    if state.tripped:
        return state
    over = state.over
    if over_limit(rules, F_S_S):
        over = state.over + 1 if state.last_over == step - 1 else 1
        if over < rules.trip_ticks and not hold:
            return state._replace(over=over, last_over=step)
    elif not hold:
        return state
    return ForceStopState(over, step, True, step, np.array(q_command, dtype=float),
                          np.array(q_measured[:7], dtype=float))


def force_stop_command(rules, state, step, q_command):
    """The joint command (7,) the arm gets at command step `step`: q_command as it is until the stop
    latched, then from the command at the latch to the held positions along a smoothstep of
    `ramp_ticks` steps, and the held positions after."""
    if not state.tripped:
        return q_command
    s = min((step - state.tripped_at) / rules.ramp_ticks, 1.0) if rules.ramp_ticks > 0 else 1.0
    return state.q_from + (3.0 * s * s - 2.0 * s * s * s) * (state.q_hold - state.q_from)
