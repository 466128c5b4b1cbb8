"""Benchmark: load a 60 s recording (1 kHz wrench, 100 Hz pose, 100 Hz joints) in each storage.

The baseline, in the same run and on the same file, is rosbags' own AnyReader iterating and
deserializing every message; the ratio load_demonstration / baseline is our overhead
(topic detection, extraction to arrays, checks, QoS probe).

    /work/venv/bin/python benchmarks/load_bag.py
"""

import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader

from drake_lfd.io.rosbag.demo_bags import load_demonstration, write_demo_bag
from drake_lfd.preprocess.demonstration import Demonstration

DURATION = 60.0
REPEATS = 3


def recording(seed=0):
    rng = np.random.default_rng(seed)
    pose_t = 1.7e9 + np.arange(0.0, DURATION, 0.01)
    wrench_t = 1.7e9 + 0.0004 + np.arange(0.0, DURATION, 0.001)
    quat = rng.normal(size=(len(pose_t), 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    return Demonstration(pose_t=pose_t, p_BF=rng.normal(size=(len(pose_t), 3)), quat_BF=quat,
                         wrench_t=wrench_t, F_S=rng.normal(size=(len(wrench_t), 6)),
                         joints_t=pose_t + 0.0002, q=rng.normal(size=(len(pose_t), 7)))


def rosbags_baseline(path):
    with AnyReader([path]) as reader:
        return sum(1 for c, _, raw in reader.messages() if reader.deserialize(raw, c.msgtype))


def best_time(function, *args):
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        function(*args)
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    demo = recording()
    with tempfile.TemporaryDirectory() as folder:
        for storage, name in [("ros1", "demo.bag"), ("sqlite3", "demo_sqlite3"), ("mcap", "demo_mcap")]:
            start = time.perf_counter()
            path = write_demo_bag(Path(folder) / name, demo, storage=storage)
            write_s = time.perf_counter() - start
            count = rosbags_baseline(path)
            baseline_s = best_time(rosbags_baseline, path)
            ours_s = best_time(load_demonstration, path)
            print(f"{storage:8s} {count} msgs: write {write_s:.2f} s, load_demonstration {ours_s:.3f} s, "
                  f"rosbags iterate+deserialize {baseline_s:.3f} s, ratio ours/baseline = "
                  f"{ours_s / baseline_s:.2f}")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
