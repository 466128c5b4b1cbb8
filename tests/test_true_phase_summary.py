"""The run summary's true phase: switch times, the belief's and the decided primitive's frames
against the truth, from
synthetic logs (10 ms frames, the sim driver's), a retry included."""

import numpy as np

from drake_lfd.app.run_loop import true_phase_summary


def test_the_belief_is_scored_per_frame_and_attempt():
    t = np.round(np.arange(12) * 0.01, 2)
    force = np.array([0, 0, 3, 3, 3, 0, 0, 0, 2, 2, 0, 0], float)   # touches at 0.02 and 0.08
    executed = np.array([1, 1, 1, 2, 3, 3, 1, 1, 1, 2, 3, 3], float)  # retried at 0.06
    decoded = np.array([1, 1, 1, 2, 3, 3, 3, 1, 2, 2, 2, 3])           # frames 2, 6 and 10 wrong
    belief = np.eye(3)[decoded - 1] * 0.8 + 0.2 / 3
    decided = np.array([1, 1, 2, 2, 3, 3, 3, 1, 1, 2, 3, 3], float)   # the switcher's: frames 6 and 8 wrong
    logs = {"truth_phase": (t, np.column_stack([force, np.zeros(12)])), "primitive": (t, executed[:, None]),
            "belief": (t, belief)}
    events = [(0.06, "RETRY", "the lift carries no load")]
    assert "decision_frame_accuracy" not in true_phase_summary(logs, events)   # older logs: no field
    logs["primitive_sensed"] = (t, decided[:, None])
    summary = true_phase_summary(logs, events)
    assert summary["true_touch_s"] == 0.02 and summary["executed_slide_s"] == 0.03
    assert summary["executed_lift_s"] == 0.04 and summary["true_on_blade_s"] is None
    # Truth: 1 1 2 2 3 3 | 1 1 2 2 3 3 (the second attempt from the retry's onset).
    np.testing.assert_array_equal(summary["true_phase_confusion"], [[3, 0, 1], [1, 3, 0], [0, 1, 3]])
    assert summary["hmm_frame_accuracy"] == 9 / 12
    # The decided primitive against the same truth, frame by frame.
    np.testing.assert_array_equal(summary["decision_phase_confusion"], [[3, 0, 1], [1, 3, 0], [0, 0, 4]])
    assert summary["decision_frame_accuracy"] == 10 / 12


def test_the_first_touch_of_the_object_is_its_own_time():
    t = np.round(np.arange(6) * 0.01, 2)
    logs = {"truth_phase": (t, np.zeros((6, 2))), "primitive": (t, np.ones((6, 1))),
            "truth_object_contact": (t, np.array([[0.0], [0.2], [0.7], [4.0], [0.0], [0.0]]))}
    summary = true_phase_summary(logs)
    assert summary["true_object_touch_s"] == 0.02 and summary["true_touch_s"] is None   # 0.5 N: a touch
    del logs["truth_object_contact"]
    assert "true_object_touch_s" not in true_phase_summary(logs)    # older logs: no field


def test_a_hardware_run_has_no_true_phase():
    assert true_phase_summary({"primitive": (np.zeros(1), np.ones((1, 1)))}) == {}
