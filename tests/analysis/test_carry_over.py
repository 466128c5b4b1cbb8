"""benchmarks/carry_over.py's rules: which episodes run again (any retry, or a run that ended at
its duration, or whose first slide was decided late or never) and when a carried record counts
as equal to its re-run."""

import importlib.util
from pathlib import Path

_PATH = Path(__file__).resolve().parents[2] / "benchmarks" / "carry_over.py"
_spec = importlib.util.spec_from_file_location("carry_over", _PATH)
carry_over = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(carry_over)

PICKED = {"outcome": "lift complete", "events": [[4.2, "RUN", "lift carries a load: 1.5 N"]]}
RETRIED = {"outcome": "lift complete", "events": [[4.3, "RETRY", "slide failed: load 0.00 N, retry 1 of 2"]]}
RAN_OUT = {"outcome": "supervisor stopped",
           "events": [[6.0, "RETRY", "approach ran out: no contact 6.04 s into the approach, retry 1 of 2"]]}
TIMED_OUT = {"outcome": "duration", "events": []}


def test_any_retry_or_a_run_to_its_duration_runs_again():
    pattern = carry_over.ANY_RETRY
    assert [carry_over.reached(r, pattern) for r in (PICKED, RETRIED, RAN_OUT, TIMED_OUT)] == [False, True, True, True]
    # A narrower pattern: only the approach's retries (a run to its duration still runs again).
    narrow = "approach ran out|approach blocked"
    assert [carry_over.reached(r, narrow) for r in (PICKED, RETRIED, RAN_OUT, TIMED_OUT)] == [False, False, True, True]


def test_a_record_equals_its_rerun_as_json_values_but_the_wall_time_and_new_fields():
    old = {"index": 3, "stack_position": [0.5, 0.0, 0.4], "success": True, "wall_time": 30.1}
    new = {"index": 3, "stack_position": (0.5, 0.0, 0.4), "success": True, "wall_time": 28.7,
           "true_object_touch_s": 1.9}   # a tuple as the fresh record has it; a field logged since
    assert carry_over.differing_fields(old, new) == []
    assert carry_over.differing_fields(old, {**new, "stack_position": (0.5, 0.0, 0.41)}) == ["stack_position"]


def test_the_verified_episodes_are_spread_over_the_carried_ones():
    assert carry_over.evenly_spaced([7, 1, 3], 5) == [1, 3, 7]
    assert carry_over.evenly_spaced(range(100), 4) == [0, 33, 66, 99]


def test_a_bound_on_the_slide_s_time_runs_the_late_and_the_missing_slides_again():
    records = {0: {"executed_slide_s": 1.95}, 1: {"executed_slide_s": 2.3}, 2: {"executed_slide_s": None},
               3: {"executed_slide_s": 1.99}, 4: {"executed_slide_s": 1.90}}
    assert [i for i, r in records.items() if carry_over.slide_from(r, 2.0)] == [1, 2]
    assert not any(carry_over.slide_from(r, None) for r in records.values())   # no bound: none
    # The verified carried ones are those decided last, nearest the bound.
    assert carry_over.verified_episodes(records, {0, 3, 4}, 2, 2.0) == [0, 3]
    assert carry_over.verified_episodes(records, {0, 3, 4}, 2) == [0, 4]


def test_a_bound_on_the_joints_margin_runs_the_episodes_near_a_limit_again():
    records = {0: {"joint_margin_rad": 0.09, "executed_slide_s": 1.95},
               1: {"joint_margin_rad": 0.003, "executed_slide_s": 1.5},
               2: {"joint_margin_rad": -4e-11, "executed_slide_s": 1.2},
               3: {"joint_margin_rad": 0.06, "executed_slide_s": 1.6},
               4: {"joint_margin_rad": 0.2, "executed_slide_s": 1.99}}
    assert [i for i, r in records.items() if carry_over.near_joint_limit(r, 0.05)] == [1, 2]
    assert not any(carry_over.near_joint_limit(r, None) for r in records.values())
    carried = {0, 3, 4}
    assert carry_over.verified_episodes(records, carried, 1, joint_margin=0.05) == [3]   # nearest the limit
    # With both bounds the verified ones are taken in turn: the latest decided, the nearest a limit.
    assert carry_over.verified_episodes(records, carried, 2, 2.0, 0.05) == [3, 4]
    assert carry_over.verified_episodes(records, carried, 3, 2.0, 0.05) == [0, 3, 4]
