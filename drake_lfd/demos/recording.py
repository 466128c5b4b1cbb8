"""Recording taught demos as a real rig would, and writing them as bags with a JSON sidecar.

What the rig records: the flange pose O_T_EE in the robot base frame at 100 Hz (franka_ros
computes it by forward kinematics of the measured joints; here FK of the logged joint
positions on the robot model), the F/T sensor's wrench at 1 kHz in its own frame, and the
joint positions at 100 Hz. Stamps are on a wall-clock-like epoch: demo i (from 1) starts at
STAMP_EPOCH + 100 s * i (float seconds near 1.7e9 resolve 0.24 us, far below 1 ms).
The sidecar holds the true phase boundaries on that same clock.

Failed attempts (a missed slide, a dropped object) can be recorded too, each as its own bag
with `"success": false` in its sidecar: the failure model of the retry (an empty lift) learns
from them. The teacher's own failures before demo i are stamped from STAMP_EPOCH + 100 s * i
- 50 s + 10 s * n (its n-th, from 0); deliberate extra misses (`record_misses`) from
MISS_EPOCH.
"""

import dataclasses as dc
from pathlib import Path

import numpy as np
from tqdm import tqdm

from drake_lfd.demos.human_hand import HandModel
from drake_lfd.demos.teacher import teach_demo, teach_miss
from drake_lfd.io.rosbag.demo_bags import write_demo_bag
from drake_lfd.preprocess.demonstration import Demonstration
from drake_lfd.robot.robot_model import flange_poses
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario
from drake_lfd.station.sim.ground_truth import carried_rise

STAMP_EPOCH = 1.7e9
# A failed attempt whose object rose this much in its lift was carried, then lost, m.
DROPPED_RISE = 0.003
STAMP_SPACING = 100.0
MISS_EPOCH = 1.8e9
# The random stream of the extra misses (the demos' are [seed, object, k]) and of the human
# teacher's hand ([seed, object, k, HAND_STREAM]).
MISS_STREAM = 1000
HAND_STREAM = 2000
# The teachers `record_demos` knows: the scripted teacher's steady hand, or a person's.
TEACHERS = {"steady": None, "human": HandModel()}


def _recorded(scenario, run, motion, t0, sidecar):
    """The Demonstration a rig would record of one scripted run, stamped from t0."""
    q = run.state[:, :7]
    p_BF, quat_BF = flange_poses(q)
    phases = run.plan.phases
    sidecar = {"object": scenario.object, **sidecar, "stamp_origin": t0, "scenario": dc.asdict(scenario),
               "motion": dc.asdict(motion), "success": bool(run.result.success),
               "lift_height": float(run.result.lift_height), "reason": run.result.reason,
               "phases": {name: t0 + float(phases[name]) for name in ("approach_end", "sliding_end", "end")},
               **({"hand": run.plan.hand} if run.plan.hand else {})}
    return Demonstration(pose_t=t0 + run.state_t, p_BF=p_BF, quat_BF=quat_BF,
                         wrench_t=t0 + run.wrench_t, F_S=run.wrench,
                         joints_t=t0 + run.state_t, q=q, sidecar=sidecar)


def demonstration_of(taught, t0, seed, index):
    """The Demonstration a rig would record of a TaughtDemo, stamped from t0, with its sidecar."""
    return _recorded(taught.scenario, taught.run, taught.motion, t0,
                     {"seed": seed, "demo_index": index, "attempts": len(taught.attempts),
                      "attempt_log": [a.summary() for a in taught.attempts]})


def failure_of(failed, t0, seed, index, attempt_number):
    """The Demonstration of a FailedAttempt (before demo `index`, its `attempt_number`-th from 0);
    its sidecar's `failure` says how it failed, by ground truth: "empty lift" (the object never
    rose with the blade) or "dropped" (it rose at least DROPPED_RISE, then was lost)."""
    run = failed.run
    rise = carried_rise(run.object_t, run.object_state, run.plan.phases["sliding_end"])
    return _recorded(failed.scenario, run, failed.attempt.motion, t0,
                     {"seed": seed, "demo_index": index, "attempt_number": attempt_number,
                      "kind": failed.attempt.kind, "failure": "dropped" if rise >= DROPPED_RISE else "empty lift",
                      "object_rise_m": rise})


def demo_rng(seed, object_name, k):
    """The Generator of the k-th demo (from 0) on an object: independent of which others run."""
    return np.random.default_rng([seed, OBJECTS.index(object_name), k])


def bag_name(index, object_name, storage):
    return f"demo_{index:02d}_{object_name}" + (".bag" if storage == "ros1" else "")


def _row(path, demo, attempts, kinds):
    return {"path": path, "object": demo.sidecar["object"], "attempts": attempts, "kinds": kinds,
            "success": demo.sidecar["success"], "lift_height": demo.sidecar["lift_height"]}


def record_demos(out_dir, objects=OBJECTS, per_object=3, seed=0, storage="ros1",
                 compression=None, progress=True, failures_dir=None, teacher="steady"):
    """Teaches and writes per_object demos of each object into out_dir, and each demo's failed
    attempts into failures_dir (if given); teacher: a name of TEACHERS. Returns one row per bag
    written: {"path", "object", "attempts", "kinds", "success", "lift_height"}."""
    hand = TEACHERS[teacher]
    plan = [(obj, k) for obj in objects for k in range(per_object)]
    rows = []
    for index, (obj, k) in enumerate(tqdm(plan, desc="demos", unit="demo", disable=not progress), 1):
        scenario = load_scenario(default_scenario_path(obj))
        taught = teach_demo(scenario, demo_rng(seed, obj, k), clumsy=(k == 0), hand=hand,
                            hand_rng=np.random.default_rng([seed, OBJECTS.index(obj), k, HAND_STREAM]))
        demo = demonstration_of(taught, STAMP_EPOCH + STAMP_SPACING * index, seed, index)
        path = write_demo_bag(out_dir / bag_name(index, obj, storage), demo, storage=storage,
                              compression=compression)
        rows.append(_row(path, demo, len(taught.attempts), [a.kind for a in taught.attempts]))
        for n, failed in enumerate(taught.failures if failures_dir is not None else []):
            t0 = STAMP_EPOCH + STAMP_SPACING * index - STAMP_SPACING / 2 + 10.0 * n
            failure = failure_of(failed, t0, seed, index, n)
            name = bag_name(index, obj, storage).replace("demo_", "failed_", 1).replace(obj, f"{obj}_{n}", 1)
            path = write_demo_bag(Path(failures_dir) / name, failure, storage=storage, compression=compression)
            rows.append(_row(path, failure, 1, [failed.attempt.kind]))
    return rows


def record_misses(out_dir, objects=OBJECTS, per_object=2, seed=0, storage="ros1", compression=None,
                  progress=True):
    """Deliberately missed slides (the teacher's miss, on its own), per_object of each object,
    into out_dir (the empty lifts the retry's failure model learns from); one row per bag."""
    plan = [(obj, k) for obj in objects for k in range(per_object)]
    rows = []
    for index, (obj, k) in enumerate(tqdm(plan, desc="misses", unit="miss", disable=not progress), 1):
        scenario = load_scenario(default_scenario_path(obj))
        failed = teach_miss(scenario, np.random.default_rng([seed, OBJECTS.index(obj), MISS_STREAM, k]))
        demo = failure_of(failed, MISS_EPOCH + STAMP_SPACING * index, seed, index, 0)
        path = write_demo_bag(Path(out_dir) / bag_name(index, obj, storage).replace("demo_", "miss_", 1), demo,
                              storage=storage, compression=compression)
        rows.append(_row(path, demo, 1, ["miss"]))
    return rows
