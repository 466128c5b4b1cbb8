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
next step. Shorter spikes pass: an impact's (1-2 ms over the limit, the most in every campaign) is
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
    """over: command steps in a row with |F| over the limit; tripped: the stop latched; since:
    command steps since (up to the ramp's); q_from (7,): the command at the latch, q_hold (7,): the
    joint positions measured then, rad. As a vector: [over, tripped, since, q_from (7), q_hold (7)]."""
    over: int = 0
    tripped: bool = False
    since: int = 0
    q_from: np.ndarray = np.zeros(7)
    q_hold: np.ndarray = np.zeros(7)

    def as_vector(self):
        return np.concatenate([[self.over, float(self.tripped), self.since], self.q_from, self.q_hold])

    @classmethod
    def from_vector(cls, v):
        v = np.asarray(v, dtype=float)
        return cls(int(v[0]), bool(v[1]), int(v[2]), v[3:10], v[10:17])


def force_stop_update(rules, state, F_S_S, q_measured, q_command):
    """One command step: the next ForceStopState from the raw sensor wrench F_S_S (6,), N and
    N*m, the measured joint positions q_measured (7,) and the joint command q_command (7,), rad."""
    if state.tripped:
        return state if state.since >= rules.ramp_ticks else state._replace(since=state.since + 1)
    if float(np.linalg.norm(np.asarray(F_S_S)[:3])) <= rules.limit_N:
        return state if state.over == 0 else state._replace(over=0)
    over = state.over + 1
    if over < rules.trip_ticks:
        return state._replace(over=over)
    return ForceStopState(over, True, 0, np.array(q_command, dtype=float), np.array(q_measured[:7], dtype=float))


def force_stop_command(rules, state, q_command):
    """The joint command (7,) the arm gets: q_command as it is until the stop latched, then from the
    command at the latch to the held positions along a smoothstep of `ramp_ticks` steps."""
    if not state.tripped:
        return q_command
    s = min(state.since / rules.ramp_ticks, 1.0) if rules.ramp_ticks > 0 else 1.0
    return state.q_from + (3.0 * s * s - 2.0 * s * s * s) * (state.q_hold - state.q_from)
