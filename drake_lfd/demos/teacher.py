"""A simulated kinesthetic teacher: scoops the way a person guiding the robot by hand would.

Each demonstration is one scripted scoop (`run_scripted_scoop`) through the simulated
station, so the forces are the simulated ones; only the motion is drawn per demo, from a
seeded numpy Generator: every phase duration, the via-points (touch offset, overshoot,
lift height, lateral offset), blade pitch and tilt-back, and the press depth within what
picks every object (3-5 mm: the wooden block needs 3 mm or more). The first demo on an
object is clumsier (`CLUMSY`: wider spread, the thesis's outliers). With probability
`MISS_PROBABILITY` the first slide misses the object beside it and is redone as a fresh
attempt. A demo counts only when the ground truth says the object was lifted on the scoop;
otherwise the teacher draws again, up to `max_attempts` times.

With a `hand` (demos/human_hand.HandModel: the human teacher) each attempt also carries a
person's tremor, uneven stroke speeds, a hesitation, press wander and the odd re-grasp, drawn
from a separate Generator (`hand_rng`), so the steady teacher's draws stay as they were.
"""

import dataclasses as dc

import numpy as np

from drake_lfd.demos.scoop_motion import ScoopMotion
from drake_lfd.demos.scripted import run_scripted_scoop
from drake_lfd.errors import ScenarioError
from drake_lfd.robot.rig import BLADE_HALF_WIDTH
from drake_lfd.station.objects import OBJECT_SPECS

DURATION_FIELDS = ("approach_duration", "descend_duration", "settle_duration", "slide_duration",
                   "close_duration", "first_lift_duration", "lift_duration", "hold_duration")
VIA_POINT_FIELDS = ("touch_offset", "overshoot", "lift_height", "lateral_offset")
# Press depths that pick all five objects (the wooden block needs 3 mm or more).
PRESS_DEPTH_RANGE = (0.003, 0.005)
# Where the tip may touch down, m behind the stack's near edge: on the stack top (a touch in
# front of the edge drives the blade into the stack's side) and in front of the object,
# whose near edge is 20 mm behind the stack's (Scenario.object_edge_gap).
VIA_POINT_BOUNDS = {"touch_offset": (0.002, 0.016)}
MISS_PROBABILITY = 0.15
# Beyond half the blade's width, a margin: a slide this far beside the object misses it.
MISS_MARGIN = 0.01
MAX_ATTEMPTS = 5


@dc.dataclass(frozen=True)
class Variation:
    """How far a teacher strays from the nominal motion; uniform draws within +-these."""

    timing: float = 0.20          # relative, per phase duration
    via_point: float = 0.01       # m, per via-point field
    pitch_deg: float = 2.0
    tilt_deg: float = 3.0


STEADY = Variation()
CLUMSY = Variation(timing=0.30, via_point=0.015, pitch_deg=3.0, tilt_deg=4.5)


@dc.dataclass
class Attempt:
    """One try at a demo: what was commanded and how it ended."""

    motion: ScoopMotion
    kind: str                 # "draw" or "miss" (a deliberately missed first slide)
    sensor_seed: int
    success: bool
    lift_height: float
    reason: str

    def summary(self):
        return {"kind": self.kind, "sensor_seed": self.sensor_seed, "success": self.success,
                "lift_height": self.lift_height, "reason": self.reason,
                "motion": dc.asdict(self.motion)}


@dc.dataclass
class FailedAttempt:
    scenario: object          # the attempt's scenario (its sensor seed)
    run: object               # its scripted.ScoopRun (the lift was empty or dropped the object)
    attempt: Attempt


@dc.dataclass
class TaughtDemo:
    scenario: object          # the scenario of the successful attempt (its sensor seed)
    run: object               # scripted.ScoopRun of the successful attempt
    attempts: list            # [Attempt], the successful one last
    failures: list = dc.field(default_factory=list)   # [FailedAttempt], in order

    @property
    def motion(self):
        return self.attempts[-1].motion


def draw_motion(rng, variation=STEADY, nominal=ScoopMotion()):
    """A ScoopMotion drawn around `nominal`: durations x U(1 -+ timing), via-points and
    angles + U(-+ spread) (within VIA_POINT_BOUNDS where given), press depth
    U(PRESS_DEPTH_RANGE)."""
    def around(value, spread, bounds=None):
        lo, hi = bounds or (-np.inf, np.inf)
        return float(rng.uniform(max(value - spread, lo), min(value + spread, hi)))

    changes = {name: getattr(nominal, name) * around(1.0, variation.timing) for name in DURATION_FIELDS}
    changes.update({name: around(getattr(nominal, name), variation.via_point, VIA_POINT_BOUNDS.get(name))
                    for name in VIA_POINT_FIELDS})
    changes["pitch_deg"] = around(nominal.pitch_deg, variation.pitch_deg)
    changes["tilt_back_deg"] = around(nominal.tilt_back_deg, variation.tilt_deg)
    changes["press_depth"] = float(rng.uniform(*PRESS_DEPTH_RANGE))
    return dc.replace(nominal, **changes)


def miss_motion(motion, object_name, rng):
    """`motion` with its slide line beside the object (random side): the blade misses it."""
    offset = OBJECT_SPECS[object_name].width / 2 + BLADE_HALF_WIDTH + MISS_MARGIN
    return dc.replace(motion, lateral_offset=float(rng.choice([-1.0, 1.0]) * offset))


def teach_miss(scenario, rng, variation=STEADY):
    """One deliberately missed slide of scenario.object (the teacher's miss, on its own) ->
    FailedAttempt (or its run lifted the object after all: success True)."""
    motion = miss_motion(draw_motion(rng, variation), scenario.object, rng)
    return FailedAttempt(*_attempt(scenario, motion, "miss", rng))


def _attempt(scenario, motion, kind, rng, hand=None, hand_rng=None):
    seed = int(rng.integers(2**31))
    scenario = dc.replace(scenario, sensor=dc.replace(scenario.sensor, seed=seed))
    run = run_scripted_scoop(scenario, motion, hand=None if hand is None else hand.draw(hand_rng))
    result = run.result
    return scenario, run, Attempt(motion, kind, seed, bool(result.success),
                                  float(result.lift_height), result.reason)


def teach_demo(scenario, rng, clumsy=False, max_attempts=MAX_ATTEMPTS, hand=None, hand_rng=None):
    """Demonstrates one scoop of scenario.object; returns the TaughtDemo of the first
    successful attempt (with the failed ones before it). hand: a HandModel (the human
    teacher) drawn from hand_rng per attempt, or None. Raises ScenarioError when
    max_attempts draws all fail."""
    variation = CLUMSY if clumsy else STEADY
    attempts, failures = [], []
    if rng.random() < MISS_PROBABILITY:
        missed = miss_motion(draw_motion(rng, variation), scenario.object, rng)
        failures.append(FailedAttempt(*_attempt(scenario, missed, "miss", rng, hand, hand_rng)))
        attempts.append(failures[-1].attempt)
    for _ in range(max_attempts):
        attempt_scenario, run, attempt = _attempt(scenario, draw_motion(rng, variation), "draw", rng, hand, hand_rng)
        attempts.append(attempt)
        if attempt.success:
            return TaughtDemo(attempt_scenario, run, attempts, failures)
        failures.append(FailedAttempt(attempt_scenario, run, attempt))
    reasons = "; ".join(a.reason for a in attempts)
    raise ScenarioError(f"object {scenario.object}: no successful scoop in {len(attempts)} "
                        f"attempt(s) ({reasons})")
