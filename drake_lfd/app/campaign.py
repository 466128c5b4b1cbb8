"""Monte Carlo campaigns: many randomized closed-loop episodes, in parallel, with a report.

Each episode draws an object, moves the stack (up to +-3 cm in x and y, +-2 cm in height)
and the object on it (+-1 cm, +-10 deg). The controller is told the stack's x/y as a user
would measure them (with +-5 mm error) and the nominal height: it finds the real height by
contact. Optionally the first slide is shifted beside the object (an injected miss).
"""

import dataclasses as dc
import math
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from drake_lfd.station.objects import OBJECT_SPECS
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario


@dc.dataclass(frozen=True)
class Perturbations:
    stack_xy: float = 0.03           # m, uniform +-
    stack_height: float = 0.02       # m, uniform +-
    object_xy: float = 0.01          # m, uniform +- (gap to the stack edge and lateral)
    object_yaw_deg: float = 10.0     # deg, uniform +-
    believed_stack_xy: float = 0.005  # m, the user's measurement error of the stack's x/y
    min_edge_gap: float = 0.005      # m, the object never overhangs the stack's near edge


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


def draw_episodes(n, objects=OBJECTS, seed=0, perturbations=Perturbations(), inject_miss=False):
    """n EpisodeSpecs, objects in turn (balanced), everything else drawn from `seed`."""
    rng = np.random.default_rng(seed)
    p = perturbations
    specs = []
    for i in range(n):
        name = objects[i % len(objects)]
        base = load_scenario(default_scenario_path(name))
        stack = np.asarray(base.stack_position) + rng.uniform(-1, 1, 3) * [p.stack_xy, p.stack_xy, p.stack_height]
        believed = [stack[0] + rng.uniform(-1, 1) * p.believed_stack_xy,
                    stack[1] + rng.uniform(-1, 1) * p.believed_stack_xy, base.stack_position[2]]
        miss = 0.0
        if inject_miss:
            # Clear of the object by 3 cm: beyond its +-1 cm / +-10 deg perturbation.
            miss = rng.choice([-1.0, 1.0]) * (OBJECT_SPECS[name].width / 2 + 0.07 + 0.03)
        specs.append(EpisodeSpec(
            index=i, object=name, stack_position=tuple(float(v) for v in stack),
            object_edge_gap=float(max(base.object_edge_gap + rng.uniform(-1, 1) * p.object_xy, p.min_edge_gap)),
            object_lateral_offset=float(base.object_lateral_offset + rng.uniform(-1, 1) * p.object_xy),
            object_yaw_deg=float(base.object_yaw_deg + rng.uniform(-1, 1) * p.object_yaw_deg),
            believed_stack_position=tuple(float(v) for v in believed),
            sensor_seed=int(rng.integers(2 ** 31)), miss_offset_y=float(miss)))
    return specs


def scenario_of(spec):
    scenario = load_scenario(default_scenario_path(spec.object))
    scenario.stack_position = list(spec.stack_position)
    scenario.object_edge_gap = spec.object_edge_gap
    scenario.object_lateral_offset = spec.object_lateral_offset
    scenario.object_yaw_deg = spec.object_yaw_deg
    scenario.sensor.seed = spec.sensor_seed
    return scenario.validate(where=f"episode {spec.index}")


_SKILLS = {}


def run_spec(skill_path, spec, ablation="full"):
    """One episode of a spec (in a worker process) with the controller of `ablation`
    (app/ablations.py): a plain dict of the outcome."""
    from pydrake.math import RigidTransform, RollPitchYaw

    from drake_lfd.app.ablations import ablated_options
    from drake_lfd.app.controller import ControllerOptions
    from drake_lfd.app.run_loop import run_summary
    from drake_lfd.app.sim_driver import run_episode
    from drake_lfd.io.skill_file import load_skill

    if str(skill_path) not in _SKILLS:  # once per worker process
        _SKILLS[str(skill_path)] = load_skill(skill_path)
    skill = _SKILLS[str(skill_path)]
    scenario = scenario_of(spec)
    X_WK_believed = RigidTransform(RollPitchYaw(0, 0, math.radians(scenario.stack_yaw_deg)),
                                   list(spec.believed_stack_position))
    options = ablated_options(ablation, ControllerOptions(first_attempt_offset_W=(0.0, spec.miss_offset_y, 0.0)))
    run = run_episode(scenario, skill, X_WK_believed=X_WK_believed, options=options)
    return {**dc.asdict(spec), **run_summary(run)}


def run_campaign(skill_path, specs, workers=None, progress=None, ablation="full"):
    """Runs the specs over `workers` processes (default: the machine's cores)."""
    workers = workers or os.cpu_count() or 1
    results = []
    if workers == 1:
        iterator = (run_spec(skill_path, spec, ablation) for spec in specs)
        for result in (progress(iterator, total=len(specs)) if progress else iterator):
            results.append(result)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = pool.map(run_spec, [skill_path] * len(specs), specs, [ablation] * len(specs))
            for result in (progress(futures, total=len(specs)) if progress else futures):
                results.append(result)
    return sorted(results, key=lambda r: r["index"])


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
