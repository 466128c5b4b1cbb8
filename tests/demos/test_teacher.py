"""The teacher's draws (seeded, in range, clumsier first demo) and its attempt loop, without simulating."""

import dataclasses as dc
import types

import numpy as np
import pytest

from drake_lfd.demos import teacher
from drake_lfd.demos.recording import demo_rng
from drake_lfd.demos.scoop_motion import ScoopMotion
from drake_lfd.demos.teacher import (
    BLADE_HALF_WIDTH, CLUMSY, DURATION_FIELDS, PRESS_DEPTH_RANGE, STEADY, VIA_POINT_BOUNDS,
    VIA_POINT_FIELDS, draw_motion, miss_motion, teach_demo)
from drake_lfd.errors import ScenarioError
from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.scenario import OBJECTS, Scenario

NOMINAL = ScoopMotion()


def draws(variation, n=2000, seed=1):
    rng = np.random.default_rng(seed)
    return [draw_motion(rng, variation) for _ in range(n)]


def column(motions, name):
    return np.array([getattr(m, name) for m in motions])


def test_draws_are_reproducible_from_the_seed():
    assert draw_motion(demo_rng(0, "plate", 2)) == draw_motion(demo_rng(0, "plate", 2))
    assert draw_motion(demo_rng(0, "plate", 2)) != draw_motion(demo_rng(1, "plate", 2))
    assert draw_motion(demo_rng(0, "plate", 2)) != draw_motion(demo_rng(0, "book", 2))


@pytest.mark.parametrize("variation", [STEADY, CLUMSY], ids=["steady", "clumsy"])
def test_draws_stay_in_their_documented_ranges(variation):
    motions = draws(variation)
    for name in DURATION_FIELDS:
        ratio = column(motions, name) / getattr(NOMINAL, name)
        assert ratio.min() >= 1 - variation.timing and ratio.max() <= 1 + variation.timing
        # Uniform: the draws fill the range (2000 draws leave < 1 % at each end empty).
        assert ratio.min() < 1 - 0.98 * variation.timing and ratio.max() > 1 + 0.98 * variation.timing
    for name in VIA_POINT_FIELDS:
        lo, hi = VIA_POINT_BOUNDS.get(name, (-np.inf, np.inf))
        values = column(motions, name)
        nominal = getattr(NOMINAL, name)
        assert values.min() >= max(nominal - variation.via_point, lo) - 1e-12
        assert values.max() <= min(nominal + variation.via_point, hi) + 1e-12
    pitch = column(motions, "pitch_deg") - NOMINAL.pitch_deg
    tilt = column(motions, "tilt_back_deg") - NOMINAL.tilt_back_deg
    assert np.abs(pitch).max() <= variation.pitch_deg and np.abs(tilt).max() <= variation.tilt_deg
    press = column(motions, "press_depth")
    assert press.min() >= PRESS_DEPTH_RANGE[0] and press.max() <= PRESS_DEPTH_RANGE[1]
    # Fields a hand does not vary keep their nominal values.
    assert set(column(motions, "finger_closure")) == {NOMINAL.finger_closure}


def test_steady_ranges_are_the_briefed_ones():
    assert (STEADY.timing, STEADY.via_point, STEADY.pitch_deg, STEADY.tilt_deg) == (0.20, 0.01, 2.0, 3.0)
    # Touch-down stays on the stack top and in front of the object (edge gap 2 cm).
    lo, hi = VIA_POINT_BOUNDS["touch_offset"]
    assert 0 < lo < NOMINAL.touch_offset < hi < Scenario().object_edge_gap


def test_the_first_demo_varies_more():
    steady, clumsy = draws(STEADY), draws(CLUMSY)
    for name in DURATION_FIELDS + ("overshoot", "lift_height", "lateral_offset", "pitch_deg",
                                   "tilt_back_deg"):
        # Uniform on +-s has std s / sqrt(3): the ratio of stds is the ratio of spreads (1.5).
        ratio = column(clumsy, name).std() / column(steady, name).std()
        assert ratio == pytest.approx(1.5, rel=0.08), name


@pytest.mark.parametrize("object_name", OBJECTS)
def test_a_missed_slide_passes_beside_the_object(object_name):
    rng = np.random.default_rng(3)
    sides = set()
    for _ in range(20):
        missed = miss_motion(NOMINAL, object_name, rng)
        # The blade's near edge clears the object's side.
        assert abs(missed.lateral_offset) - BLADE_HALF_WIDTH > OBJECT_SPECS[object_name].width / 2
        assert dc.replace(missed, lateral_offset=0.0) == NOMINAL
        sides.add(np.sign(missed.lateral_offset))
    assert sides == {-1.0, 1.0}


class FakeSimulation:
    """Stands in for run_scripted_scoop: succeeds on the listed calls (1-based), or on every
    draw (not a miss) when successes is None."""

    def __init__(self, successes):
        self.successes, self.calls = successes, []

    def __call__(self, scenario, motion, hand=None):
        self.calls.append((scenario, motion))
        self.hands = getattr(self, "hands", []) + [hand]
        missed = abs(motion.lateral_offset) > BLADE_HALF_WIDTH
        ok = not missed if self.successes is None else len(self.calls) in self.successes
        result = types.SimpleNamespace(success=ok, lift_height=0.12 if ok else 0.0,
                                       reason="lifted on the scoop" if ok else "object not on the scoop")
        return types.SimpleNamespace(result=result)


def rng_with_first_uniform(below_miss_probability):
    """A seeded Generator whose first uniform draw decides a miss (or not)."""
    for seed in range(1000):
        first = np.random.default_rng(seed).random()
        if (first < teacher.MISS_PROBABILITY) == below_miss_probability:
            return np.random.default_rng(seed)


def test_retries_with_new_draws_until_the_ground_truth_says_success(monkeypatch):
    fake = FakeSimulation(successes={3})
    monkeypatch.setattr(teacher, "run_scripted_scoop", fake)
    taught = teach_demo(Scenario(object="book"), rng_with_first_uniform(False))
    assert [a.success for a in taught.attempts] == [False, False, True]
    assert [a.kind for a in taught.attempts] == ["draw"] * 3
    motions = [motion for _, motion in fake.calls]
    assert motions[0] != motions[1] != motions[2]
    # Each attempt has its own sensor noise seed; the demo keeps the successful one's scenario.
    seeds = [scenario.sensor.seed for scenario, _ in fake.calls]
    assert len(set(seeds)) == 3 and taught.scenario.sensor.seed == seeds[-1]
    assert taught.motion == motions[-1]


def test_a_missed_first_slide_is_redone_as_a_fresh_attempt(monkeypatch):
    fake = FakeSimulation(successes={2})
    monkeypatch.setattr(teacher, "run_scripted_scoop", fake)
    taught = teach_demo(Scenario(object="plate"), rng_with_first_uniform(True))
    assert [a.kind for a in taught.attempts] == ["miss", "draw"]
    assert abs(taught.attempts[0].motion.lateral_offset) > OBJECT_SPECS["plate"].width / 2


def test_misses_happen_at_the_briefed_rate(monkeypatch):
    monkeypatch.setattr(teacher, "run_scripted_scoop", FakeSimulation(successes=None))
    n = 600
    kinds = [[a.kind for a in teach_demo(Scenario(object="book"), demo_rng(0, "book", k)).attempts]
             for k in range(n)]
    assert all(k in (["draw"], ["miss", "draw"]) for k in kinds)
    rate = np.mean([k[0] == "miss" for k in kinds])
    # Binomial(600, 0.15): std 0.0146; 4 std.
    assert teacher.MISS_PROBABILITY == 0.15 and rate == pytest.approx(0.15, abs=0.058)


def test_gives_up_after_max_attempts_with_the_reasons(monkeypatch):
    monkeypatch.setattr(teacher, "run_scripted_scoop", FakeSimulation(successes=set()))
    with pytest.raises(ScenarioError, match="wooden_block.*2 attempt.*object not on the scoop"):
        teach_demo(Scenario(object="wooden_block"), rng_with_first_uniform(False), max_attempts=2)


def test_the_human_teacher_moves_as_the_steady_one_plus_a_hand_of_its_own(monkeypatch):
    from drake_lfd.demos.human_hand import HandModel, HandMotion

    scenario = load_scenario(default_scenario_path("book"))
    runs = {}
    for name, hand in (("steady", None), ("human", HandModel())):
        fake = FakeSimulation(successes={2})
        monkeypatch.setattr(teacher, "run_scripted_scoop", fake)
        teacher.teach_demo(scenario, rng_with_first_uniform(False), hand=hand, hand_rng=np.random.default_rng(9))
        runs[name] = fake
    assert [m for _, m in runs["human"].calls] == [m for _, m in runs["steady"].calls]   # the same motions
    assert runs["steady"].hands == [None, None]
    first, second = runs["human"].hands                          # a new hand draw per attempt
    assert isinstance(first, HandMotion) and first.warps != second.warps
