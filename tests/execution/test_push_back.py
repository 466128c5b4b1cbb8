"""The push back before a retry (execution/push_back.py and its use by the pose command): the
path's keyframes, the abort on a rigid contact, and a retry's timing with and without it."""

import numpy as np
import pytest

from drake_lfd.execution.push_back import PushBackRules, push_end_pose, push_plan, push_pose, pushing
from drake_lfd.execution.sequencer import SequencerRules, SequencerState, SupervisorMode, retry_push_s, sequence_step

RULES = PushBackRules()
EDGE = np.array([0.50, 0.02, 0.40])
SLIDE = np.array([1.0, 0.0, 0.0])
R_PUSH = np.eye(3)


def plan(touched_z=0.415, start=(0.68, 0.02, 0.43)):
    R_start = np.array([[np.cos(0.2), 0, np.sin(0.2)], [0, 1, 0], [-np.sin(0.2), 0, np.cos(0.2)]])
    return push_plan(RULES, np.array(start), R_start, touched_z, EDGE, SLIDE, R_PUSH)


def test_the_path_goes_over_in_front_of_the_edge_and_pushes_below_the_touch():
    p = plan()
    ends = np.cumsum(RULES.durations)
    line = 0.415 - RULES.below_top
    np.testing.assert_allclose(push_pose(RULES, p, 0.0)[0], [0.68, 0.02, 0.43])
    over = 0.415 + RULES.over_height
    np.testing.assert_allclose(push_pose(RULES, p, ends[0])[0], [0.68, 0.02, over])   # up first
    np.testing.assert_allclose(push_pose(RULES, p, ends[1])[0], [0.47, 0.02, over])   # over, in front
    np.testing.assert_allclose(push_pose(RULES, p, ends[2])[0], [0.47, 0.02, line])                     # down
    np.testing.assert_allclose(push_pose(RULES, p, ends[3])[0], [0.525, 0.02, line])                    # pushed
    np.testing.assert_allclose(push_end_pose(RULES, p)[0], [0.525, 0.02, line + RULES.clearance])
    # The orientation turns to the contact's over the first two segments and stays.
    np.testing.assert_allclose(push_pose(RULES, p, ends[1])[1], R_PUSH, atol=1e-12)
    np.testing.assert_allclose(push_pose(RULES, p, ends[3])[1], R_PUSH, atol=1e-12)
    # The way over clears the tallest object (the wooden block, 5 cm) standing on the stack's top
    # beside a slide that touched that top; the push line never goes under the stack's top for an
    # object of 12 mm or more.
    assert over > EDGE[2] + 0.05
    assert push_pose(RULES, plan(start=(0.68, 0.02, 0.60)), ends[1])[0][2] == pytest.approx(0.60)   # never down first
    assert line > EDGE[2] + 0.012 - RULES.below_top - 1e-12
    assert [pushing(RULES, t) for t in (ends[2] - 0.01, ends[2] + 0.01, ends[3] - 0.01, ends[3] + 0.01)] == \
        [False, True, True, False]


def test_an_aborted_push_rises_from_where_it_stopped():
    p = plan()
    ends = np.cumsum(RULES.durations)
    at = ends[2] + 0.5
    stopped = push_pose(RULES, p, at)[0]
    assert stopped[0] < 0.525 - 0.01                                  # short of the full push
    later = push_pose(RULES, p, RULES.total_s, aborted_at=at)[0]
    np.testing.assert_allclose(later, stopped + [0.0, 0.0, RULES.clearance])
    np.testing.assert_allclose(push_end_pose(RULES, p, at)[0], later)


@pytest.mark.parametrize("push", [None, RULES])
def test_a_retry_starts_its_approach_after_the_push(push):
    rules = SequencerRules(retry_push=push)
    durations = np.array([2.0, 1.5, 2.0])
    state = SequencerState(3, 0.6, SupervisorMode.RUN)
    state = sequence_step(rules, durations, state, 3, SupervisorMode.RETRY, 0.01)
    assert state.primitive == 1 and state.elapsed == pytest.approx(-retry_push_s(rules))
    assert retry_push_s(rules) == (0.0 if push is None else sum(RULES.durations))


def test_only_a_retry_after_a_slide_waits_for_the_push():
    # A retry from the approach (it ran out, or was blocked) has no push back: its approach, the
    # supervisor's approach timer and the switcher's lockout start at once.
    rules = SequencerRules(retry_push=RULES)
    durations = np.array([2.0, 1.5, 2.0])
    state = sequence_step(rules, durations, SequencerState(1, 2.5, SupervisorMode.RUN), 1, SupervisorMode.RETRY, 0.01)
    assert state.primitive == 1 and state.elapsed == 0.0


def test_the_push_back_wants_the_retry_from_the_approachs_start():
    # The push plays while the approach's elapsed time runs up to 0; a backed-off restart would
    # skip its start (the backoff-retry ablation takes the push out).
    from drake_lfd.errors import ConfigError

    with pytest.raises(ConfigError, match="retry_backoff_s must be inf"):
        SequencerRules(retry_backoff_s=1.5)
    assert SequencerRules(retry_backoff_s=1.5, retry_push=None).retry_push is None
