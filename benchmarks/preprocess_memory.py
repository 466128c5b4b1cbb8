"""Benchmark: `drake-lfd preprocess` on 15 recordings of 60 s each (pose 100 Hz, wrench 1 kHz, joints
100 Hz; ROS1 bags of synthetic scoops slowed to a minute), its peak memory (the child process's
maximum resident set, getrusage) and wall time, against a baseline in the same run: a child that
only loads the same 15 bags with `load_demonstration`. The target is a peak <= 1 GiB.

    python benchmarks/preprocess_memory.py [--out benchmarks/results/preprocess_memory]
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from drake_lfd.io.rosbag.demo_bags import write_demo_bag
from drake_lfd.preprocess.synthetic import synthetic_demonstration

RECORDINGS = 15
LOAD_ONLY = ("import sys\nfrom drake_lfd.io.rosbag.demo_bags import load_demonstration\n"
             "demos = [load_demonstration(p) for p in sys.argv[1:]]\nprint(sum(len(d.wrench_t) for d in demos))\n")


def write_recordings(folder):
    paths = []
    for i in range(RECORDINGS):
        approach, slide = 20.0 + 0.3 * i, 24.0 - 0.2 * i
        demo = synthetic_demonstration(name=f"minute_{i:02d}", seed=i, durations=(approach, slide, 60.0 - approach - slide))
        paths.append(write_demo_bag(Path(folder) / f"minute_{i:02d}.bag", demo))
    return paths


def peak_of(argv):
    """(wall s, peak RSS bytes) of a child process; each call runs in a fresh child of its own
    (ru_maxrss of RUSAGE_CHILDREN is the largest child so far, so the lighter child goes first)."""
    started = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - started, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/preprocess_memory"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        paths = [str(p) for p in write_recordings(folder)]
        size = sum(Path(p).stat().st_size for p in paths)
        load_s, load_peak = peak_of([sys.executable, "-c", LOAD_ONLY, *paths])
        run_s, run_peak = peak_of([sys.executable, "-m", "drake_lfd.cli", "preprocess", *paths,
                                   "-o", str(Path(folder) / "dataset.npz")])
    gib = 1024 ** 3
    result = {"recordings": RECORDINGS, "seconds_each": 60.0, "bag_bytes": size,
              "load_only": {"wall_s": load_s, "peak_rss_bytes": load_peak},
              "preprocess": {"wall_s": run_s, "peak_rss_bytes": run_peak},
              "peak_ratio_preprocess_over_load": run_peak / load_peak, "time_ratio_preprocess_over_load": run_s / load_s,
              "target_peak_bytes": gib, "target_met": run_peak <= gib}
    text = (f"15 recordings x 60 s (pose 100 Hz, wrench 1 kHz, joints 100 Hz), {size / 1e6:.0f} MB of ROS1 bags:\n"
            f"- load only: {load_s:.1f} s, peak {load_peak / 2**20:.0f} MiB\n"
            f"- drake-lfd preprocess: {run_s:.1f} s, peak {run_peak / 2**20:.0f} MiB "
            f"({run_peak / gib:.2f} GiB; target <= 1 GiB: {'met' if run_peak <= gib else 'MISSED'})\n"
            f"- ratios preprocess / load only: peak {run_peak / load_peak:.2f}, time {run_s / load_s:.2f}\n")
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "preprocess_memory.md").write_text(text)
    (args.out / "preprocess_memory.json").write_text(json.dumps(result, indent=1))
    return 0 if run_peak <= gib else 1


if __name__ == "__main__":
    sys.exit(main())
