"""The default dataset in data/demos/: 15 demos, 3 per object, each a ground-truth success."""

from collections import Counter

import numpy as np
import pytest

from drake_lfd.io.rosbag.demo_bags import load_demonstration
from drake_lfd.paths import DATA_DIR
from drake_lfd.station.scenario import OBJECTS

DATA = DATA_DIR / "demos"
BAGS = sorted(DATA.glob("demo_*.bag"))

pytestmark = pytest.mark.skipif(not BAGS, reason=f"no shipped demos in {DATA}")


@pytest.fixture(scope="module")
def demos():
    return [load_demonstration(path) for path in BAGS]


def test_fifteen_demos_three_per_object(demos):
    assert len(demos) == 15
    assert Counter(d.sidecar["object"] for d in demos) == {name: 3 for name in OBJECTS}
    assert all(d.name.endswith(d.sidecar["object"]) for d in demos)


def test_every_demo_is_verified_against_its_digest(demos):
    """The sidecars carry each topic's digest: a damaged checkout is refused, not learned from."""
    for demo in demos:
        assert sorted(demo.source["verified_topics"]) == sorted(demo.source["topics"].values()), demo.name


def test_every_demo_succeeded_with_ordered_phases(demos):
    for demo in demos:
        sidecar = demo.sidecar
        assert sidecar["success"] is True and sidecar["lift_height"] >= 0.05, demo.name
        assert sidecar["attempts"] == len(sidecar["attempt_log"]) >= 1
        assert sidecar["attempt_log"][-1]["success"] is True
        phases = sidecar["phases"]
        assert demo.pose_t[0] < phases["approach_end"] < phases["sliding_end"] < demo.pose_t[-1]
        assert np.allclose(np.diff(demo.wrench_t), 0.001, atol=1e-6)


def test_demos_differ_like_a_persons(demos):
    durations = np.array([d.duration for d in demos])
    pitches = np.array([d.sidecar["motion"]["pitch_deg"] for d in demos])
    assert durations.std() > 0.1 and pitches.std() > 0.5
