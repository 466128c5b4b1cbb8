"""Switch timing against the true phase: which episodes each figure compares."""

import numpy as np

from drake_lfd.analysis.switch_timing import frame_error_lines, frame_errors, on_object_line, switch_timing, timing_row


def episode(slide, touch, attempts=1, retries_at=(), lift=None, on_blade=None, guard=0.0):
    return {"true_touch_s": touch, "executed_slide_s": slide, "attempts": attempts, "executed_lift_s": lift,
            "true_on_blade_s": on_blade, "contact_guard_s": guard,
            "events": [[t, "RETRY", "slide failed"] for t in retries_at]}


def test_an_attempt_that_retried_still_counts_its_first_decision():
    episodes = [
        episode(2.02, 2.00, lift=4.0, on_blade=3.0),                   # 20 ms after the touch
        episode(1.90, 7.80, attempts=3, retries_at=(4.2, 6.5)),         # landed on the object first
        episode(1.86, None, attempts=3, retries_at=(4.2, 6.5)),         # never touched the stack
        episode(5.10, 5.05, attempts=2, retries_at=(3.0,)),             # blocked before any decision
        episode(2.05, 2.00, guard=0.02),
    ]
    timing = switch_timing(episodes)
    np.testing.assert_allclose(timing.contact_delay_s, [0.02, -5.9, -np.inf, 0.05])
    np.testing.assert_allclose(timing.lift_delay_s, [1.0])              # first attempts without a retry only
    assert timing.guarded == 1
    row = timing_row("c", timing)
    assert "| c | 4 | 35 (20 … 50) | 48 | 1 (25 %) | 2 (50 %) | - | 1.00 (1.00 … 1.00) | 0 | 1 | - | - |" == row


def test_a_decision_after_the_blade_touched_the_object_is_counted_apart():
    """Of the decisions before the stack's touch, those made once the blade touched the object
    (it came down on its top) against those made in the air."""
    episodes = [
        dict(episode(1.90, 7.80, attempts=3, retries_at=(4.2,)), true_object_touch_s=1.88),  # on the object
        dict(episode(1.86, None, attempts=3, retries_at=(4.2,)), true_object_touch_s=1.86),  # the same instant
        dict(episode(1.50, 2.00), true_object_touch_s=2.40),           # in the air: the object came later
        dict(episode(2.02, 2.00), true_object_touch_s=None),           # after the touch: not counted
    ]
    timing = switch_timing(episodes)
    assert timing.on_object == 2
    assert "| 3 (75 %) | 2 |" in timing_row("c", timing)
    np.testing.assert_allclose(timing.on_object_delay_s, [0.02, 0.0], atol=1e-12)
    assert on_object_line("c", timing) == "c: 2 decided on the object, 0-20 ms (median 10) after the blade first touched it"
    assert on_object_line("c", switch_timing([episode(2.02, 2.00)])) == ""


def test_the_belief_is_scored_on_every_frame_of_every_episode_that_logged_it():
    scored = [dict(episode(2.02, 2.00), true_phase_confusion=[[90, 0, 0], [2, 40, 8], [0, 0, 60]]),
              dict(episode(2.02, 2.00, attempts=2, retries_at=(3.0,)),
                   true_phase_confusion=[[50, 0, 0], [0, 50, 0], [0, 0, 100]])]
    timing = switch_timing(scored + [episode(2.02, 2.00)])
    np.testing.assert_allclose(timing.frame_accuracy, [190 / 200, 1.0])
    np.testing.assert_array_equal(timing.confusion, [[140, 0, 0], [2, 90, 8], [0, 0, 160]])
    assert timing_row("c", timing).endswith("| 0.975 (0.950) | - |")  # pooled: 390 of 400 frames
    # The decided primitive's frames, where logged.
    scored[0]["decision_phase_confusion"] = [[88, 2, 0], [0, 50, 0], [0, 0, 60]]
    timing = switch_timing(scored)
    np.testing.assert_allclose(timing.decision_accuracy, [198 / 200])
    assert timing_row("c", timing).endswith("| 0.975 (0.950) | 0.990 (0.990) |")


def test_campaigns_without_the_true_phase_have_no_timing():
    assert switch_timing([{"executed_slide_s": 2.0, "attempts": 1, "events": []}]) is None
    assert switch_timing([]) is None


def test_the_wrong_frames_are_split_by_first_attempts_and_retries():
    first = [dict(episode(2.02, 2.00), true_phase_confusion=[[90, 0, 0], [2, 40, 8], [0, 0, 60]]),
             dict(episode(2.02, 2.00), true_phase_confusion=[[100, 0, 0], [1, 40, 9], [0, 0, 50]])]
    retried = dict(episode(1.90, 7.80, attempts=2, retries_at=(4.2,)),
                   true_phase_confusion=[[50, 30, 0], [0, 50, 0], [0, 0, 70]])
    errors = frame_errors(first + [retried, episode(2.02, 2.00)])
    assert errors.first_attempt["episodes"] == 2 and errors.first_attempt["frames"] == 400
    assert errors.first_attempt["wrong"] == 20 and errors.first_attempt["accuracy"] == 380 / 400
    assert errors.first_attempt["worst"] == 190 / 200
    assert errors.retried == {"episodes": 1, "frames": 200, "wrong": 30, "accuracy": 170 / 200,
                              "median": 170 / 200, "worst": 170 / 200}
    assert errors.lift_early == (17, 8, 9) and errors.contact_late == (3, 1, 2)
    assert frame_error_lines(errors)[2].endswith("(true 2, decoded 3): 17 (8-9 per episode)")
    assert frame_errors([episode(2.02, 2.00)]) is None
