"""The pose source: one GMM per primitive over [t, pose(6)], merged into one model for GMR.

Each demo's samples of primitive k are resampled (cubic spline) to the reference's length
L_k and paired with the reference's time stamps of that primitive, time[o_k : o_k + L_k],
so the three primitives tile one time axis (o_k = L_1 + ... + L_{k-1}). `merge_gmms` weighs
each primitive's mixture by its share of the training samples (n_demos·L_k, i.e. by
duration, since all demos share the reference's sample rate).
"""

from dataclasses import dataclass

import numpy as np

from drake_lfd.learning.gmm import Gmm, fit_gmm
from drake_lfd.learning.gmr import gmr
from drake_lfd.learning.model_selection import select_by_bic


def primitive_index_ranges(primitive_lengths):
    """[(start, stop)] sample ranges of each primitive on the reference's time vector."""
    edges = np.concatenate([[0], np.cumsum(primitive_lengths)]).astype(int)
    return list(zip(edges[:-1], edges[1:]))


def resample(samples, length):
    """Cubic-spline resampling of samples (n, d) onto `length` evenly spaced points."""
    if len(samples) == length:
        return samples.copy()
    if len(samples) < 4:
        raise ValueError(f"a primitive has {len(samples)} samples; at least 4 are needed")
    from scipy.interpolate import CubicSpline  # here: ~0.4 s to import, which `drake-lfd --help` needs not

    source = np.linspace(0.0, 1.0, len(samples))
    return CubicSpline(source, samples, axis=0)(np.linspace(0.0, 1.0, length))


def primitive_training_data(time, pose, labels, primitive_lengths):
    """For each primitive k: rows [t, pose] (n_demos·L_k, 7) over the given demos.

    time (S,), pose (N, S, 6), labels (N, S) in {1, ..., K}.
    """
    data = []
    for k, (start, stop) in enumerate(primitive_index_ranges(primitive_lengths), start=1):
        t = time[start:stop]
        rows = [np.column_stack([t, resample(p[l == k], stop - start)]) for p, l in zip(pose, labels)]
        data.append(np.concatenate(rows))
    return data


def merge_gmms(gmms, sample_counts):
    """One Gmm from per-primitive ones: weights scaled by each primitive's sample share, then
    concatenated (they sum to one); means and covariances stacked."""
    shares = np.asarray(sample_counts, dtype=float) / np.sum(sample_counts)
    weights = np.concatenate([g.weights * s for g, s in zip(gmms, shares)])
    return Gmm(weights / weights.sum(), np.concatenate([g.means for g in gmms]),
               np.concatenate([g.covariances for g in gmms]))


@dataclass(frozen=True)
class PoseModel:
    """Per-primitive GMMs, their merge, and the BIC curves (None where K was fixed)."""

    primitive_gmms: list
    merged: Gmm
    bic_curves: list


def fit_pose_model(data, components="auto", *, candidates=range(3, 36), progress=None, **fit_options):
    """Fits one GMM per primitive (K by BIC over `candidates` when components == "auto",
    else K = components) and merges them."""
    gmms, curves = [], []
    for k, rows in enumerate(data, start=1):
        if components == "auto":
            wrap = None if progress is None else (lambda it, k=k: progress(it, desc=f"BIC primitive {k}"))
            gmm, curve = select_by_bic(rows, candidates, progress=wrap, **fit_options)
        else:
            gmm, curve = fit_gmm(rows, int(components), **fit_options), None
        gmms.append(gmm)
        curves.append(curve)
    return PoseModel(gmms, merge_gmms(gmms, [len(rows) for rows in data]), curves)


def split_merged(merged, components_per_primitive):
    """The per-primitive GMMs back from a merged one (weights renormalized in each part)."""
    edges = np.concatenate([[0], np.cumsum(components_per_primitive)]).astype(int)
    return [Gmm(merged.weights[a:b] / merged.weights[a:b].sum(), merged.means[a:b], merged.covariances[a:b])
            for a, b in zip(edges[:-1], edges[1:])]


def concatenated_and_merged(primitive_gmms, merged, time, primitive_lengths):
    """The two GMR trajectories over the time vector (T, D-1) and the boundary indices: naive
    concatenates each primitive's own GMR over its time slice; merged runs GMR of the merged
    model over the whole time vector."""
    out = list(range(1, merged.dim))
    ranges = primitive_index_ranges(primitive_lengths)
    naive = np.concatenate([gmr(g, [0], out).predict_mean(time[a:b])
                            for g, (a, b) in zip(primitive_gmms, ranges)])
    smooth = gmr(merged, [0], out).predict_mean(time[:ranges[-1][1]])
    return naive, smooth, np.array([b for _, b in ranges[:-1]])


def boundary_jumps(primitive_gmms, merged, time, primitive_lengths):
    """Pose jump (Euclidean, normalized units) across each primitive boundary of the GMR
    trajectory: (naive, merged), each (K-1,) (see `concatenated_and_merged`)."""
    naive, smooth, edges = concatenated_and_merged(primitive_gmms, merged, time, primitive_lengths)
    step = lambda trajectory: np.linalg.norm(trajectory[edges] - trajectory[edges - 1], axis=1)
    return step(naive), step(smooth)
