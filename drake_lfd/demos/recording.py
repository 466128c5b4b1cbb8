"""Recording taught demos as a real rig would, and writing them as bags with a JSON sidecar.

What the rig records: the flange pose O_T_EE in the robot base frame at 100 Hz (franka_ros
computes it by forward kinematics of the measured joints; here FK of the logged joint
positions on the robot model), the F/T sensor's wrench at 1 kHz in its own frame, and the
joint positions at 100 Hz. Stamps are on a wall-clock-like epoch: demo i (from 1) starts at
STAMP_EPOCH + 100 s * i (float seconds near 1.7e9 resolve 0.24 us, far below 1 ms).
The sidecar holds the true phase boundaries on that same clock.
"""

import dataclasses as dc

import numpy as np
from tqdm import tqdm

from drake_lfd.demos.teacher import teach_demo
from drake_lfd.io.rosbag.demo_bags import write_demo_bag
from drake_lfd.preprocess.demonstration import Demonstration
from drake_lfd.robot.robot_model import flange_poses
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario

STAMP_EPOCH = 1.7e9
STAMP_SPACING = 100.0


def demonstration_of(taught, t0, seed, index):
    """The Demonstration a rig would record of a TaughtDemo, stamped from t0, with its sidecar."""
    run = taught.run
    q = run.state[:, :7]
    p_BF, quat_BF = flange_poses(q)
    phases = run.plan.phases
    sidecar = {
        "object": taught.scenario.object,
        "seed": seed,
        "demo_index": index,
        "stamp_origin": t0,
        "scenario": dc.asdict(taught.scenario),
        "motion": dc.asdict(taught.motion),
        "success": bool(run.result.success),
        "lift_height": float(run.result.lift_height),
        "attempts": len(taught.attempts),
        "attempt_log": [a.summary() for a in taught.attempts],
        "phases": {name: t0 + float(phases[name]) for name in ("approach_end", "sliding_end", "end")},
    }
    return Demonstration(pose_t=t0 + run.state_t, p_BF=p_BF, quat_BF=quat_BF,
                         wrench_t=t0 + run.wrench_t, F_S=run.wrench,
                         joints_t=t0 + run.state_t, q=q, sidecar=sidecar)


def demo_rng(seed, object_name, k):
    """The Generator of the k-th demo (from 0) on an object: independent of which others run."""
    return np.random.default_rng([seed, OBJECTS.index(object_name), k])


def bag_name(index, object_name, storage):
    return f"demo_{index:02d}_{object_name}" + (".bag" if storage == "ros1" else "")


def record_demos(out_dir, objects=OBJECTS, per_object=3, seed=0, storage="ros1",
                 compression=None, progress=True):
    """Teaches and writes per_object demos of each object into out_dir; returns one row per
    demo: {"path", "object", "attempts", "success", "lift_height"}."""
    plan = [(obj, k) for obj in objects for k in range(per_object)]
    rows = []
    for index, (obj, k) in enumerate(tqdm(plan, desc="demos", unit="demo", disable=not progress), 1):
        scenario = load_scenario(default_scenario_path(obj))
        taught = teach_demo(scenario, demo_rng(seed, obj, k), clumsy=(k == 0))
        demo = demonstration_of(taught, STAMP_EPOCH + STAMP_SPACING * index, seed, index)
        path = write_demo_bag(out_dir / bag_name(index, obj, storage), demo, storage=storage,
                              compression=compression)
        rows.append({"path": path, "object": obj, "attempts": len(taught.attempts),
                     "kinds": [a.kind for a in taught.attempts],
                     "success": demo.sidecar["success"], "lift_height": demo.sidecar["lift_height"]})
    return rows
