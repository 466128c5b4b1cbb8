"""Putting the pose (~100 Hz) and wrench (~1 kHz) streams on one time base."""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Slerp

from drake_lfd.errors import DemoFormatError
from drake_lfd.preprocess.frames import continuous_quaternions, rotation_from_wxyz, wxyz_from_rotation


def check_stamps(name, field, stamps, min_samples=4):
    """Raises DemoFormatError unless `stamps` is a strictly increasing 1-D array."""
    stamps = np.asarray(stamps, dtype=float)
    if stamps.ndim != 1 or len(stamps) < min_samples:
        raise DemoFormatError(f"{name}: field '{field}': expected at least {min_samples} stamps, "
                              f"got shape {stamps.shape}")
    if not np.all(np.isfinite(stamps)) or np.any(np.diff(stamps) <= 0):
        raise DemoFormatError(f"{name}: field '{field}': expected strictly increasing finite stamps")
    return stamps


def time_base(pose_t, wrench_t, rate_hz=0.0):
    """The common stamps: the pose stamps (rate 0) or a fixed rate, inside both streams' span."""
    start, stop = max(pose_t[0], wrench_t[0]), min(pose_t[-1], wrench_t[-1])
    if rate_hz > 0:
        return start + np.arange(int(np.floor((stop - start) * rate_hz)) + 1) / rate_hz
    return pose_t[(pose_t >= start) & (pose_t <= stop)]


def interpolate_pose(pose_t, p, quat_wxyz, t):
    """Position linear, orientation slerp, from stamps `pose_t` onto `t` (inside their span)."""
    p_t = np.column_stack([np.interp(t, pose_t, p[:, k]) for k in range(3)])
    slerp = Slerp(pose_t, rotation_from_wxyz(quat_wxyz))
    return p_t, continuous_quaternions(wxyz_from_rotation(slerp(t)))


def resample_wrench(wrench_t, W, t, method="mean"):
    """Wrench (Nw, 6) onto stamps `t`.

    "mean": average over each target sample's cell [midpoints to its neighbours] (a box
    anti-alias on top of the low-pass); cells holding no wrench sample fall back to
    "linear": interpolation at the stamps.
    """
    W = np.asarray(W, dtype=float)
    linear = np.column_stack([np.interp(t, wrench_t, W[:, k]) for k in range(W.shape[1])])
    if method == "linear" or len(t) < 2:
        return linear
    mid = 0.5 * (t[1:] + t[:-1])
    edges = np.concatenate([[t[0] - (mid[0] - t[0])], mid, [t[-1] + (t[-1] - mid[-1])]])
    idx = np.searchsorted(wrench_t, edges)
    csum = np.vstack([np.zeros((1, W.shape[1])), np.cumsum(W, axis=0)])
    counts = np.diff(idx)
    sums = csum[idx[1:]] - csum[idx[:-1]]
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = sums / counts[:, None]
    return np.where(counts[:, None] > 0, mean, linear)


@dataclass(frozen=True)
class IntervalStats:
    """How regular a stream's stamps are: mean and median rate (Hz), jitter = std / mean of the
    intervals, the longest interval (s)."""
    mean_rate_hz: float
    median_rate_hz: float
    jitter: float
    max_interval_s: float


def interval_stats(t):
    """IntervalStats of increasing stamps t (at least two)."""
    dt = np.diff(np.asarray(t, dtype=float))
    return IntervalStats(float(len(dt) / (t[-1] - t[0])), float(1.0 / np.median(dt)),
                         float(np.std(dt) / np.mean(dt)), float(dt.max()))


def uniform_stamps(t):
    """As many stamps as t, evenly spaced over its span (its mean rate)."""
    return t[0] + np.arange(len(t)) * ((t[-1] - t[0]) / (len(t) - 1))


def resample_linear(t, x, t_new):
    """x (N, d) at stamps t, linearly interpolated at t_new."""
    x = np.asarray(x, dtype=float)
    return np.column_stack([np.interp(t_new, t, x[:, k]) for k in range(x.shape[1])])
