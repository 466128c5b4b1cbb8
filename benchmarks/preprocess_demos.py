"""Benchmark: preprocess 15 synthetic demos (~6 s, 100 Hz pose / 1 kHz wrench), and our DTW
against dtaidistance's pure-python DTW on the same series, in the same run.

    /work/venv/bin/python benchmarks/preprocess_demos.py
"""

import time

import numpy as np
from dtaidistance import dtw

from drake_lfd.preprocess.dtw import dtw_cost
from drake_lfd.preprocess.pipeline import run_pipeline
from drake_lfd.preprocess.synthetic import synthetic_demonstrations


def main():
    demos = synthetic_demonstrations(15, seed=0)
    start = time.perf_counter()
    result = run_pipeline(demos)
    pipeline_s = time.perf_counter() - start
    d = result.dataset
    print(f"pipeline: {len(demos)} demos -> {d.pose.shape} in {pipeline_s:.2f} s "
          f"(reference {d.demo_names[d.reference_index]}, primitives {d.primitive_lengths.tolist()})")

    pairs = [(result.dtw_features[0][:, 0], result.dtw_features[k][:, 0]) for k in (1, 2, 3)]
    start = time.perf_counter()
    ours = [dtw_cost(a, b) for a, b in pairs]
    ours_s = time.perf_counter() - start
    start = time.perf_counter()
    theirs = [dtw.distance(a, b, use_c=False) for a, b in pairs]
    theirs_s = time.perf_counter() - start
    assert np.allclose(np.sqrt(ours), theirs, rtol=1e-9)
    n = len(pairs[0][0])
    print(f"DTW, {len(pairs)} pairs of ~{n} samples: ours {ours_s:.3f} s, dtaidistance pure python "
          f"{theirs_s:.3f} s, ratio ours/theirs = {ours_s / theirs_s:.3f}")


if __name__ == "__main__":
    main()
