"""Monte Carlo campaigns: many randomized closed-loop episodes, in parallel, with a report.

A campaign is a `CampaignSpec` (app/campaign_spec.py). Each episode draws an object (in turn),
moves the stack (standard: up to +-3 cm in x and y, +-2 cm in height) and the object on it
(+-1 cm, +-10 deg), and, as the spec says, turns the stack, scales the object's mass, the
friction and the stack's stiffness, and draws the sensor's bias and dropouts. The controller is
told the stack's x/y (and yaw) as a user would measure them (with the spec's error) and the
nominal height: it finds the real height by contact. Optionally the first slide is shifted
beside the object (an injected miss).

The draws of the first version (stack, object, believed stack, sensor seed, miss) come from one
generator of `seed`, in episode order, so the standard campaign repeats the committed ones;
everything the spec added is drawn from a generator of (seed, index). Both are drawn up front,
in the driver (`draw_episodes`), so an episode's draws never depend on where it runs.
"""

import dataclasses as dc
import math

import numpy as np

from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.scenario import default_scenario_path, load_scenario

# Dropouts are drawn over this much simulated time when the spec has no max_time, s: longer
# than an episode of the shipped skill with every retry.
DROPOUT_HORIZON = 60.0


@dc.dataclass(frozen=True)
class EpisodeSpec:
    index: int
    object: str
    stack_position: tuple
    object_edge_gap: float
    object_lateral_offset: float
    object_yaw_deg: float
    believed_stack_position: tuple
    sensor_seed: int
    miss_offset_y: float             # m; 0 = no injected miss
    stack_yaw_deg: float = 0.0
    believed_stack_yaw_deg: float = 0.0
    object_mass_scale: float = 1.0
    friction_scale: float = 1.0
    stack_stiffness_scale: float = 1.0
    force_bias: tuple = (0.0, 0.0, 0.0)  # N, added to the scenario's
    dropouts: tuple = ()             # ((start, duration), ...), s


def draw_episodes(spec):
    """spec.episodes EpisodeSpecs of a CampaignSpec: objects in turn (balanced), everything else
    drawn from spec.seed (module doc)."""
    rng = np.random.default_rng(spec.seed)
    p = spec.perturbations
    episodes = []
    for i in range(spec.episodes):
        name = spec.objects[i % len(spec.objects)]
        base = load_scenario(default_scenario_path(name))
        stack = np.asarray(base.stack_position) + rng.uniform(-1, 1, 3) * [p.stack_xy, p.stack_xy, p.stack_height]
        believed = [stack[0] + rng.uniform(-1, 1) * p.believed_stack_xy,
                    stack[1] + rng.uniform(-1, 1) * p.believed_stack_xy, base.stack_position[2]]
        miss = 0.0
        if spec.inject_miss:
            # Clear of the object by 3 cm: beyond its +-1 cm / +-10 deg perturbation.
            miss = rng.choice([-1.0, 1.0]) * (OBJECT_SPECS[name].width / 2 + 0.07 + 0.03)
        episodes.append(EpisodeSpec(
            index=i, object=name, stack_position=tuple(float(v) for v in stack),
            object_edge_gap=float(max(base.object_edge_gap + rng.uniform(-1, 1) * p.object_xy, p.min_edge_gap)),
            object_lateral_offset=float(base.object_lateral_offset + rng.uniform(-1, 1) * p.object_xy),
            object_yaw_deg=float(base.object_yaw_deg + rng.uniform(-1, 1) * p.object_yaw_deg),
            believed_stack_position=tuple(float(v) for v in believed),
            sensor_seed=int(rng.integers(2 ** 31)), miss_offset_y=float(miss),
            **_draw_extras(spec, i, base.stack_yaw_deg)))
    return episodes


def _draw_extras(spec, index, base_yaw_deg):
    """The draws the spec added to the first version's, from a generator of (seed, index); every
    one is drawn in every campaign (a zero range gives its neutral value), in a fixed order."""
    rng = np.random.default_rng([spec.seed, index])
    p, faults = spec.perturbations, spec.sensor_faults
    yaw = base_yaw_deg + rng.uniform(-1, 1) * p.stack_yaw_deg
    believed_yaw = yaw + rng.uniform(-1, 1) * p.believed_stack_yaw_deg
    mass, friction = rng.uniform(*p.object_mass_scale), rng.uniform(*p.friction_scale)
    stiffness = math.exp(rng.uniform(*np.log(p.stack_stiffness_scale)))
    direction = rng.normal(size=3)
    bias = direction / np.linalg.norm(direction) * rng.uniform(0.0, faults.force_bias_max)
    dropouts, t = [], 0.0
    horizon = spec.max_time or DROPOUT_HORIZON
    while faults.dropout_rate > 0:
        t += rng.exponential(1.0 / faults.dropout_rate)
        if t >= horizon:
            break
        duration = float(rng.uniform(*faults.dropout_duration))
        dropouts.append((float(t), duration))
        t += duration
    return dict(stack_yaw_deg=float(yaw), believed_stack_yaw_deg=float(believed_yaw),
                object_mass_scale=float(mass), friction_scale=float(friction),
                stack_stiffness_scale=float(stiffness), force_bias=tuple(float(v) for v in bias),
                dropouts=tuple(dropouts))


def scenario_of(spec, episode):
    """The Scenario of one episode of a CampaignSpec."""
    scenario = load_scenario(default_scenario_path(episode.object))
    faults, sensor = spec.sensor_faults, scenario.sensor
    scenario.stack_position = list(episode.stack_position)
    scenario.stack_yaw_deg = episode.stack_yaw_deg
    scenario.object_edge_gap = episode.object_edge_gap
    scenario.object_lateral_offset = episode.object_lateral_offset
    scenario.object_yaw_deg = episode.object_yaw_deg
    scenario.object_mass_scale = episode.object_mass_scale
    scenario.friction_scale = episode.friction_scale
    scenario.stack_stiffness_scale = episode.stack_stiffness_scale
    scenario.command_interface = spec.command_interface
    scenario.sensor = dc.replace(
        sensor, seed=episode.sensor_seed, force_noise_std=sensor.force_noise_std * faults.noise_scale,
        torque_noise_std=sensor.torque_noise_std * faults.noise_scale,
        force_bias=[float(a + b) for a, b in zip(sensor.force_bias, episode.force_bias)],
        delay=faults.delay, dropouts=[list(window) for window in episode.dropouts],
        lowpass_time_constant=(sensor.lowpass_time_constant if faults.lowpass_time_constant is None
                               else faults.lowpass_time_constant))
    return scenario.validate(where=f"episode {episode.index}")


_SKILLS = {}


def run_spec(spec, episode):
    """One episode of a CampaignSpec (in a worker process) with the controller of its ablation
    (app/ablations.py): a plain dict of the draws and the outcome."""
    from drake_lfd.app.run_loop import run_summary
    from drake_lfd.io.skill_file import load_skill

    if spec.skill not in _SKILLS:  # once per worker process
        _SKILLS[spec.skill] = load_skill(spec.skill)
    return {**dc.asdict(episode), **run_summary(episode_run(spec, episode, _SKILLS[spec.skill]))}


def episode_run(spec, episode, skill, log_period=None):
    """The run (outcome, events and logs: app/sim_driver.run_episode) of one episode of a
    CampaignSpec with `skill`, on the controller of the spec's ablation (log_period: every log at
    this period)."""
    from pydrake.math import RigidTransform, RollPitchYaw

    from drake_lfd.app.ablations import ablated_options
    from drake_lfd.app.controller import ControllerOptions
    from drake_lfd.app.sim_driver import run_episode

    X_WK_believed = RigidTransform(RollPitchYaw(0, 0, math.radians(episode.believed_stack_yaw_deg)),
                                   list(episode.believed_stack_position))
    options = ablated_options(spec.ablation, ControllerOptions(first_attempt_offset_W=(0.0, episode.miss_offset_y, 0.0)))
    return run_episode(scenario_of(spec, episode), skill, X_WK_believed=X_WK_believed, options=options,
                       max_time=spec.max_time or None, log_period=log_period)


def wilson_interval(successes, n, z=1.959963984540054):
    """95 % Wilson score interval of a binomial proportion (lo, hi); (0, 1) for n = 0."""
    if n == 0:
        return 0.0, 1.0
    phat = successes / n
    denominator = 1 + z * z / n
    centre = (phat + z * z / (2 * n)) / denominator
    half = z * math.sqrt(phat * (1 - phat) / n + z * z / (4 * n * n)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def summarize(results):
    """One row per object and one for all: episodes, successes, rate, Wilson 95 %, mean
    attempts, failure reasons with counts."""
    rows = []
    for name in sorted({r["object"] for r in results}) + ["all"]:
        group = [r for r in results if name == "all" or r["object"] == name]
        k = sum(r["success"] for r in group)
        lo, hi = wilson_interval(k, len(group))
        reasons = {}
        for r in group:
            if not r["success"]:
                reasons[r["reason"]] = reasons.get(r["reason"], 0) + 1
        rows.append({"object": name, "episodes": len(group), "successes": k,
                     "success_rate": k / len(group) if group else float("nan"),
                     "wilson_lo": lo, "wilson_hi": hi,
                     "mean_attempts": float(np.mean([r["attempts"] for r in group])) if group else float("nan"),
                     "failures": "; ".join(f"{why} ({n})" for why, n in sorted(reasons.items())) or "-"})
    return rows
