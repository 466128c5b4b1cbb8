"""Segmentation of the shipped demonstrations against the simulated teacher's true phases."""

import glob

import numpy as np
import pytest

from drake_lfd.io.rosbag.demo_bags import load_demonstration
from drake_lfd.paths import DATA_DIR
from drake_lfd.preprocess.pipeline import preprocess_demonstrations

BAGS = sorted(glob.glob(str(DATA_DIR / "demos" / "*.bag")))


@pytest.fixture(scope="module")
def shipped_dataset():
    if len(BAGS) != 15:
        pytest.skip("the shipped demos are not in data/demos")
    return preprocess_demonstrations([load_demonstration(p) for p in BAGS])


def test_segmentation_agrees_with_the_teachers_phases(shipped_dataset):
    d = shipped_dataset
    durations = np.array([load_demonstration(p).duration for p in BAGS])
    error = np.abs(d.event_times - d.true_event_times) / durations[:, None]
    # The impact is the moment the blade touches: within 2 % of the demo (measured: 0.2 %).
    assert np.all(error[:, 0] <= 0.02), error[:, 0]
    # The teacher's sliding_end is its lift *command*; the force event (the normal force
    # changing sign) follows when the blade has unloaded from the stack, 75-120 ms later,
    # i.e. 1.4-2.2 % of a 5.4 s demo: within 3 %, and always after the command.
    assert np.all(error[:, 1] <= 0.03), error[:, 1]
    assert np.all(d.event_times[:, 1] >= d.true_event_times[:, 1])


def test_the_reference_splits_into_three_real_primitives(shipped_dataset):
    lengths = shipped_dataset.primitive_lengths
    assert np.all(lengths > 100) and lengths.sum() == shipped_dataset.pose.shape[1]


def test_the_shipped_failed_attempts_are_empty_lifts_the_failure_model_tells_apart():
    from drake_lfd.learning.lift_check import empty_posterior, fit_lift_load_model

    failed = sorted(glob.glob(str(DATA_DIR / "failed_attempts" / "*.bag")))
    demos = [load_demonstration(p) for p in BAGS]
    failures = [load_demonstration(p) for p in failed]
    # 5 of the teacher's own failed attempts before a demo (3 missed first slides, 2 plates
    # left off the scoop) and 10 deliberate misses, 2 per object.
    assert len(failures) == 15 and sum("miss" in p for p in failed) == 10
    d = preprocess_demonstrations(demos, failures=failures)
    model = fit_lift_load_model(d.lift_loads, d.empty_lift_loads)
    assert all(empty_posterior(model, load) >= 0.5 for load in d.empty_lift_loads)
    assert all(empty_posterior(model, load) < 0.5 for load in d.lift_loads)
    # Without the inertia compensation an empty lift still reads the scoop's upward
    # acceleration: the hand threshold (0.3 N) lets several through.
    assert np.sum(d.empty_lift_loads >= 0.3) >= 3
