"""A human hand on the robot: what a person guiding the Panda adds to the teacher's keyframes.

The scripted teacher (demos/teacher.py) moves through its keyframes with one minimum-jerk bell
per stroke, the profile of a practised point-to-point reach (Flash & Hogan 1985, "The
coordination of arm movements: an experimentally confirmed mathematical model", J. Neurosci.
5(7)). A person adds, and `HandModel` draws per demonstration:

- physiological tremor: a band-limited oscillation at 8-12 Hz in every healthy hand (McAuley &
  Marsden 2000, "Physiological and pathological tremors and rhythmic central motor control",
  Brain 123(8); Elble & Koller 1990, "Tremor", Johns Hopkins University Press), displacements
  of a fraction of a millimetre for a hand held out (Elble & Koller). On the handle of an arm
  in gravity compensation the hand drives the robot's apparent mass of a few kg, which low-passes
  a tremor force x = F / (m (2 pi f)^2): the tool moves less than the free hand. `tremor_rms` is
  0.1 mm (and 0.05 deg) per axis, imposed kinematically on the commanded pose, even in contact,
  which is the hard case: at 0.3 mm the clumsy first demo of the clamp failed six attempts in a
  row (the blade's press chatters at 10 Hz), which no teacher who can feel the scoop would do;
- speed that varies within a stroke: each stroke's bell skewed by up to +-25 % (`warp`), as
  hand-guided strokes are neither symmetric nor alike (kinesthetic demonstrations vary in speed
  from stroke to stroke and demo to demo: Calinon, Guenter & Billard 2007, "On learning,
  representing and generalizing a task in a humanoid robot", IEEE T-SMC B 37(2), whose
  demonstrations are the reason for DTW and GMM in this method);
- a hesitation above the touch point before coming down (the delicate part);
- press-force variation: the depth the person presses the blade down wanders slowly (0.5-2 Hz)
  by +-30 % of the press while sliding: a person holds force by feel, not to a set point;
- an occasional re-grasp of the handle during the approach: the motion stops, the hand lets
  go and takes hold again, and the tool is nudged by ~2 mm, which the person corrects by the
  end of the approach.

`HandMotion.applied_to(plan)` inserts the holds into a ScoopPlan (the true phases move with
them) and gives the continuous offsets (tremor, press wander, re-grasp nudge) as a function of
time; `demos.scripted` runs the result. All draws come from the demo's own Generator stream,
so the steady teacher's demos do not change when the hand is off.
"""

import dataclasses as dc

import numpy as np

from drake_lfd.execution.profiles import minimum_jerk

# The scoop keyframes (demos/scoop_motion.scoop_keyframes): 0 start, 1 above the touch point,
# 2 pressed down, 3 settled, 4 slid under, 5 fingers closed, 6 first lift, 7 lifted, 8 held.
ABOVE_TOUCH, SETTLED, SLID = 1, 3, 4
SEGMENTS = 8


@dc.dataclass(frozen=True)
class HandModel:
    """How much a person adds to the keyframes (module doc); the defaults are the human teacher's."""

    tremor_rms: float = 0.0001                  # m, per axis
    tremor_rms_deg: float = 0.05                # deg, per axis
    tremor_band_hz: tuple = (8.0, 12.0)
    warp: float = 0.25                          # a stroke's speed x (1 +- this) within it
    hesitation_probability: float = 0.5
    hesitation_s: tuple = (0.15, 0.5)
    press_variation: float = 0.3                # of the press depth, rms
    press_band_hz: tuple = (0.5, 2.0)
    regrasp_probability: float = 0.15
    regrasp_s: tuple = (0.4, 0.8)
    regrasp_nudge: float = 0.002                # m
    # Sinusoids summed per channel (band-limited noise).
    components: int = 12

    def draw(self, rng):
        """One demo's HandMotion from the Generator rng."""
        def band(n_channels, band_hz, rms):
            freqs = rng.uniform(*band_hz, size=(n_channels, self.components))
            phases = rng.uniform(0.0, 2.0 * np.pi, size=(n_channels, self.components))
            amplitude = np.asarray(rms, dtype=float)[:, None] * np.sqrt(2.0 / self.components)
            return freqs, phases, np.broadcast_to(amplitude, freqs.shape).copy()

        tremor = band(6, self.tremor_band_hz, [self.tremor_rms] * 3 + [np.radians(self.tremor_rms_deg)] * 3)
        press = band(1, self.press_band_hz, [self.press_variation])
        warps = tuple(float(a) for a in rng.uniform(-self.warp, self.warp, size=SEGMENTS))
        hesitation = float(rng.uniform(*self.hesitation_s)) if rng.random() < self.hesitation_probability else 0.0
        regrasp = ()
        if rng.random() < self.regrasp_probability:
            direction = rng.normal(size=3)
            regrasp = (float(rng.uniform(0.3, 0.7)), float(rng.uniform(*self.regrasp_s)),
                       tuple(float(v) for v in self.regrasp_nudge * direction / np.linalg.norm(direction)))
        return HandMotion(tremor, press, warps, hesitation, regrasp)


@dc.dataclass(frozen=True)
class HandMotion:
    """One demo's draws: tremor and press sinusoids (freqs Hz, phases rad, amplitudes; per
    channel), each stroke's warp, the hesitation above the touch point (s, 0 = none) and the
    re-grasp (fraction of the approach, hold s, nudge (3,) m; () = none)."""

    tremor: tuple
    press: tuple
    warps: tuple
    hesitation: float
    regrasp: tuple

    def summary(self):
        """What a sidecar records of it."""
        return {"warps": list(self.warps), "hesitation_s": self.hesitation,
                "regrasp": {"fraction": self.regrasp[0], "hold_s": self.regrasp[1], "nudge_m": list(self.regrasp[2])}
                if self.regrasp else None}

    def applied_to(self, plan, trajectory, press_depth):
        """(times, poses, warps, phases, close_start, close_end, offsets) of the ScoopPlan `plan`
        moved by the hand: the re-grasp splits the approach at its fraction (the pose there from
        `trajectory`, the plan's KeyframeTrajectory) and holds, the hesitation holds above the
        touch point, later times shift by each hold; offsets(t) -> (dp_W (3,), drot_W (3,))."""
        times, poses = list(plan.times), list(plan.X_WT)
        warps = list(self.warps)
        shifts = []                                      # (plan time, hold s): later times move
        if self.regrasp:
            fraction, hold, _ = self.regrasp
            t_split = times[0] + fraction * (times[ABOVE_TOUCH] - times[0])
            # Split the first stroke in two bells along the same path, with a hold between.
            warps[0:1] = [warps[0], 0.0, warps[0]]
            poses[1:1] = [trajectory.GetPose(t_split), trajectory.GetPose(t_split)]
            times[1:1] = [t_split, t_split + hold]
            times[3:] = [t + hold for t in times[3:]]
            shifts.append((t_split, hold))
        above = ABOVE_TOUCH + (2 if self.regrasp else 0)
        if self.hesitation:
            poses.insert(above + 1, poses[above])
            times.insert(above + 1, times[above] + self.hesitation)
            times[above + 2:] = [t + self.hesitation for t in times[above + 2:]]
            warps.insert(above, 0.0)
            shifts.append((plan.times[ABOVE_TOUCH], self.hesitation))

        def moved(t):
            return t + sum(hold for at, hold in shifts if t > at + 1e-12)

        phases = {name: moved(t) for name, t in plan.phases.items()}
        # The touch happens where the descent's bell has covered the same distance: on a
        # warped bell at the warped time.
        t_above, t_down = plan.times[ABOVE_TOUCH], plan.times[ABOVE_TOUCH + 1]
        tau = unwarped_time((plan.phases["approach_end"] - t_above) / (t_down - t_above), self.warps[ABOVE_TOUCH])
        phases["approach_end"] = moved(t_down) - (1.0 - tau) * (t_down - t_above)
        press_window = (moved(plan.times[SETTLED - 1]), moved(plan.times[SLID]))
        regrasp = None
        if self.regrasp:
            regrasp = (times[2], moved(plan.times[ABOVE_TOUCH]), np.asarray(self.regrasp[2]))

        def offsets(t):
            return _offsets(self, t, press_window, press_depth, regrasp)

        return times, poses, warps, phases, moved(plan.close_start), moved(plan.close_end), offsets


def warped(tau, a):
    """A stroke's warped phase: tau + a sin(2 pi tau) / (2 pi), monotone for |a| < 1, fixed ends."""
    return tau + a * np.sin(2.0 * np.pi * tau) / (2.0 * np.pi)


def unwarped_time(u, a):
    """The tau in [0, 1] with warped(tau, a) = u (bisection)."""
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if warped(mid, a) < u else (lo, mid)
    return 0.5 * (lo + hi)


def _sinusoids(table, t):
    freqs, phases, amplitudes = table
    return np.sum(amplitudes * np.sin(2.0 * np.pi * freqs * t + phases), axis=1)


def _window(t, start, end, ramp=0.1):
    """1 inside [start, end], 0 outside, minimum-jerk ramps of `ramp` s inside the edges."""
    if t <= start or t >= end:
        return 0.0
    return minimum_jerk(min((t - start) / ramp, 1.0)) * minimum_jerk(min((end - t) / ramp, 1.0))


def _offsets(hand, t, press_window, press_depth, regrasp):
    tremor = _sinusoids(hand.tremor, t)
    dp, drot = tremor[:3].copy(), tremor[3:]
    dp[2] -= press_depth * _sinusoids(hand.press, t)[0] * _window(t, *press_window)
    if regrasp is not None:
        start, end, nudge = regrasp
        if start < t < end:   # in by 0.15 s after taking hold again, corrected by the approach's end
            dp += nudge * minimum_jerk(min((t - start) / 0.15, 1.0)) * (1.0 - minimum_jerk((t - start) / (end - start)))
    return dp, drot
