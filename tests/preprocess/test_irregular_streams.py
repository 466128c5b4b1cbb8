"""Irregular stamps (a wrist sensor over a busy bus: ~160 Hz on average, 10 % of the intervals
8-36 ms) are put on uniform stamps at their mean rate before the Butterworth, and the header
says so; regular streams are left alone."""

import dataclasses

import numpy as np

from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.pipeline import condition, run_pipeline
from drake_lfd.preprocess.sync import interval_stats, resample_linear
from drake_lfd.preprocess.synthetic import synthetic_demonstration, synthetic_demonstrations


def irregular_wrench(demo, seed=0):
    """The demo's wrench re-sampled at stamps 5 ms apart, 10 % of them 8-36 ms apart."""
    rng = np.random.default_rng(seed)
    span = demo.wrench_t[-1] - demo.wrench_t[0]
    dt = np.where(rng.random(4000) < 0.1, rng.uniform(0.008, 0.036, 4000), 0.005)
    t = demo.wrench_t[0] + np.concatenate([[0.0], np.cumsum(dt)])
    t = t[t <= demo.wrench_t[0] + span]
    return dataclasses.replace(demo, wrench_t=t, F_S=resample_linear(demo.wrench_t, demo.F_S, t))


def test_an_irregular_wrench_is_resampled_at_its_mean_rate():
    demo = synthetic_demonstration(seed=2, noise_std=0.0)
    bumpy = irregular_wrench(demo)
    stats = interval_stats(bumpy.wrench_t)
    assert stats.jitter > 0.5 and stats.median_rate_hz > 1.2 * stats.mean_rate_hz  # the median misleads
    c = condition(bumpy, PreprocessConfig())
    assert c.resampled["wrench"]["mean_rate_hz"] == stats.mean_rate_hz and "pose" not in c.resampled
    assert abs(c.wrench_rate_hz - stats.mean_rate_hz) < 1e-6 * stats.mean_rate_hz
    assert np.allclose(np.diff(c.wrench_t), 1.0 / stats.mean_rate_hz, rtol=1e-6)
    # The slide's steady force, away from the impact and the lift, is what the regular stream gives.
    regular = condition(demo, PreprocessConfig())
    steady = (c.t > c.t[0] + 2.5) & (c.t < c.t[0] + 3.8)
    assert np.abs(c.wrench[steady, 2] - regular.wrench[steady, 2]).max() < 0.05  # N, of ~8 N


def test_a_regular_stream_is_left_alone_and_the_header_lists_resampling():
    demos = synthetic_demonstrations(3, seed=4)
    assert condition(demos[0], PreprocessConfig()).resampled == {}
    demos[1] = irregular_wrench(demos[1])
    pose_t = demos[2].pose_t + np.random.default_rng(1).uniform(-0.004, 0.004, len(demos[2].pose_t))
    demos[2] = dataclasses.replace(demos[2], pose_t=pose_t)
    header = run_pipeline(demos).dataset.header
    resampled = header["resampled_to_uniform_rate"]
    assert set(resampled) == {"demo02", "demo03"}
    assert set(resampled["demo02"]) == {"wrench"} and set(resampled["demo03"]) == {"pose"}
    assert abs(resampled["demo03"]["pose"]["mean_rate_hz"] - 100.0) < 0.5
