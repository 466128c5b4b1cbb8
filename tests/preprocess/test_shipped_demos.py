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
    # The impact is the moment the blade touches: within 2 % of the demo (measured: 0.2 %, 13 ms
    # at most), but for one hesitating book demo (demo_02: the impact found 414 ms, 8 %, late).
    late = np.flatnonzero(error[:, 0] > 0.02)
    assert [d.demo_names[i] for i in late] == ["demo_02_book"] and error[late, 0] < 0.1, error[:, 0]
    # The teacher's sliding_end is its lift *command*; the force event (the normal force
    # changing sign) follows when the blade has unloaded from the stack, 59-130 ms later,
    # i.e. 1-2.5 % of a 5.4 s demo: within 3 %, and always after the command.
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
    # The teacher's 7 failed attempts before a demo (3 missed first slides, a dropped plate, 3
    # wooden blocks lifted 0.5 cm and lost) and 10 deliberate misses, 2 per object.
    assert len(failures) == 17 and sum("miss" in p for p in failed) == 10
    d = preprocess_demonstrations(demos, failures=failures)
    assert d.header["failed_attempts_not_empty"] == [
        "failed_12_plate_0", "failed_13_wooden_block_0", "failed_14_wooden_block_0", "failed_15_wooden_block_0"]
    # With the tool's inertia compensated (the default) an empty lift reads ~0 N.
    assert d.empty_lift_loads.shape == (13,) and np.all(np.abs(d.empty_lift_loads) < 0.11)
    model = fit_lift_load_model(d.lift_loads, d.empty_lift_loads)
    assert all(empty_posterior(model, load) >= 0.5 for load in d.empty_lift_loads)
    # The heavy objects' lifts are loaded; of the light ones (clamp and plate, ~0.5 N) two read
    # ~0 N 0.5 s into the person's lift (measured: 0.12 N and -0.05 N) and are taken for empty.
    heavy = np.isin(d.objects, ["book", "notebook", "wooden_block"])
    assert all(empty_posterior(model, load) < 0.5 for load in d.lift_loads[heavy])
    assert sum(empty_posterior(model, load) >= 0.5 for load in d.lift_loads[~heavy]) <= 2


def test_without_the_inertia_compensation_an_empty_lift_reads_the_scoops_acceleration():
    from drake_lfd.preprocess.config import PreprocessConfig

    failures = [load_demonstration(p) for p in sorted(glob.glob(str(DATA_DIR / "failed_attempts" / "miss_*.bag")))]
    demos = [load_demonstration(p) for p in BAGS]
    d = preprocess_demonstrations(demos, PreprocessConfig(compensate_tool_inertia=False), failures=failures)
    # Measured: 0.16-0.32 N, the hand threshold (0.3 N) lets some through.
    assert np.all(d.empty_lift_loads > 0.1) and np.sum(d.empty_lift_loads >= 0.3) >= 1
