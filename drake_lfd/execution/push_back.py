"""The push back before a retry (an option, `SequencerRules.retry_push`): pure numpy, no Drake.

A slide that lifted nothing because the blade came down on the object's top (an object that
overhangs the stack's near edge, or comes nearer it than the touchdown) fails the same way at
every retry aimed at the stack's top. Before such a retry's approach, the tip pushes the object
back: it rises `over_height` above the touched height (clear of the tallest object beside a slide
that touched the stack's top), goes over to `in_front` in front of the believed stack's near edge,
comes down to
`below_top` under the height the failed attempt touched (the object's top: every object of the
thesis stands at least 12 mm, so the tip passes over the stack's top), pushes along the slide
direction until it is `behind` the edge, and rises again; the approach then comes back from its
start onto the stack in front of the object. If the tip meets something rigid on the way (the
touch was the stack's own top: the tip is then below it and meets the stack's side), the force
reaches `abort_force_N` and the push stops there and rises. The push takes `total_s` whatever
happens (the switcher, the supervisor and the run's duration count it in).

`push_pose(rules, plan, tau)` is the commanded pose `tau` s into the push. Positions move by
minimum jerk between the keyframes; the orientation turns from the retry's start to the nominal
contact orientation over the first two segments.
"""

import dataclasses as dc
from typing import NamedTuple

import numpy as np

from drake_lfd.execution.profiles import minimum_jerk
from drake_lfd.preprocess.orientation import rotation_matrix, rotvec_from_matrix


@dc.dataclass(frozen=True)
class PushBackRules:
    # The push line is this far below the height the failed attempt touched, m.
    below_top: float = 0.006
    # The tip comes down this far in front of the believed stack's near edge, m ...
    in_front: float = 0.03
    # ... and pushes until it is this far behind it, m (the demos' objects lay 20 mm behind it).
    behind: float = 0.025
    # The way over runs at least this far above the touched height, m (the retry's hop: the
    # wooden block stands 5 cm; 2.4 cm over a slide beside a block swept it off the stack) ...
    over_height: float = 0.08
    # ... and after the push (or its abort) the tip rises this much, m.
    clearance: float = 0.03
    # The segments' durations, s: rise, over to the point in front, down, push, rise.
    durations: tuple = (1.0, 1.5, 1.0, 1.5, 0.4)
    # A tool force at least this large while pushing stops the push, N (the objects slide at 1-3 N).
    abort_force_N: float = 10.0

    @property
    def total_s(self):
        return float(sum(self.durations))


PUSH_SEGMENT = 3   # the index of the segment that pushes (the abort watches it)


class PushPlan(NamedTuple):
    """Where a push goes: keyframes (6, 3) m in W (the start, then the end of each segment),
    R_start, R_push (3, 3): the orientation at the start and from the end of the second segment."""
    keyframes: np.ndarray
    R_start: np.ndarray
    R_push: np.ndarray


def push_plan(rules, p_start_W, R_start, touched_z, edge_W, slide_W, R_push):
    """The PushPlan from the pose (p_start_W, R_start) at the retry, for a failed attempt that
    touched at height touched_z (m); edge_W (3,): the believed stack's near edge on the nominal
    slide line; slide_W (3,): the unit horizontal slide direction; R_push: the nominal contact
    orientation."""
    line = touched_z - rules.below_top
    up = line + rules.clearance
    p_start = np.asarray(p_start_W, dtype=float)
    over = max(p_start[2], touched_z + rules.over_height)
    front = np.asarray(edge_W, dtype=float) - rules.in_front * np.asarray(slide_W, dtype=float)
    behind = np.asarray(edge_W, dtype=float) + rules.behind * np.asarray(slide_W, dtype=float)
    keyframes = np.array([p_start, [p_start[0], p_start[1], over], [front[0], front[1], over],
                          [front[0], front[1], line], [behind[0], behind[1], line], [behind[0], behind[1], up]])
    return PushPlan(keyframes, np.asarray(R_start, dtype=float), np.asarray(R_push, dtype=float))


def _segment(rules, tau):
    """(segment index, fraction 0..1 of it) at `tau` s into the push (the last one held after)."""
    ends = np.cumsum(rules.durations)
    k = int(min(np.searchsorted(ends, tau, side="right"), len(ends) - 1))
    start = ends[k] - rules.durations[k]
    return k, min(max((tau - start) / rules.durations[k], 0.0), 1.0)


def _orientation(rules, plan, tau):
    turn_s = rules.durations[0] + rules.durations[1]
    w = minimum_jerk(min(max(tau / turn_s, 0.0), 1.0))
    return rotation_matrix(w * rotvec_from_matrix(plan.R_push @ plan.R_start.T), "rotvec") @ plan.R_start


def _position(rules, plan, tau):
    k, s = _segment(rules, tau)
    a, b = plan.keyframes[k], plan.keyframes[k + 1]
    return a + minimum_jerk(s) * (b - a)


def push_pose(rules, plan, tau, aborted_at=np.inf):
    """(p (3,), R (3, 3)) the commanded pose `tau` s into the push; aborted_at (s into the push):
    from there the tip rises `clearance` over the last segment's duration and holds."""
    if tau < aborted_at:
        return _position(rules, plan, tau), _orientation(rules, plan, tau)
    p = _position(rules, plan, aborted_at)
    rise = minimum_jerk(min(max((tau - aborted_at) / rules.durations[-1], 0.0), 1.0)) * rules.clearance
    return p + np.array([0.0, 0.0, rise]), _orientation(rules, plan, tau)


def pushing(rules, tau):
    """The tip is in the push segment at `tau` (the abort watches the force only there)."""
    return _segment(rules, tau)[0] == PUSH_SEGMENT and tau < rules.total_s


def push_end_pose(rules, plan, aborted_at=np.inf):
    """The pose the push ends at (the retry's approach blends from it)."""
    return push_pose(rules, plan, rules.total_s, aborted_at)
