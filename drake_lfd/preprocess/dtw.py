"""Dynamic time warping with the standard step pattern (match, insertion, deletion).

Local cost: squared Euclidean distance between samples; accumulated cost
D(i, j) = c(i, j) + min(D(i-1, j-1), D(i-1, j), D(i, j-1)). The DTW cost is D(n-1, m-1),
the sum of squared differences along the best path (dtaidistance reports its square root).
"""

import numpy as np
from scipy.interpolate import CubicSpline


def local_costs(a, b):
    """(n, m) squared Euclidean distances between the rows of a (n, d) and b (m, d)."""
    a = np.asarray(a, dtype=float).reshape(len(a), -1)
    b = np.asarray(b, dtype=float).reshape(len(b), -1)
    return ((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1)


def accumulated_costs(c):
    """D from local costs c (n, m), one vectorized row at a time.

    Within row i, D(i, j) = min(a_j, D(i, j-1) + c(i, j)) with a_j = c(i, j) + min(D(i-1, j-1),
    D(i-1, j)); unrolled, D(i, j) = C_j + min_{k<=j}(a_k - C_k) with C the running sum of
    c(i, :), a prefix minimum that numpy computes in one pass.
    """
    n, m = c.shape
    D = np.empty((n, m))
    D[0] = np.cumsum(c[0])
    for i in range(1, n):
        previous = D[i - 1]
        a = c[i].copy()
        a[0] += previous[0]
        a[1:] += np.minimum(previous[:-1], previous[1:])
        C = np.cumsum(c[i])
        D[i] = C + np.minimum.accumulate(a - C)
    return D


def dtw_cost(a, b):
    """DTW cost (sum of squared differences along the best path) between two series."""
    return float(accumulated_costs(local_costs(a, b))[-1, -1])


def dtw_path(a, b):
    """(cost, path): path (L, 2) int pairs (i in a, j in b) from (0, 0) to (n-1, m-1).

    Backtracking prefers the diagonal, then a step back in `a`, then in `b` (dtaidistance's order).
    """
    D = accumulated_costs(local_costs(a, b))
    i, j = D.shape[0] - 1, D.shape[1] - 1
    path = [(i, j)]
    while i > 0 and j > 0:
        step = int(np.argmin((D[i - 1, j - 1], D[i - 1, j], D[i, j - 1])))
        i, j = (i - 1, j - 1) if step == 0 else (i - 1, j) if step == 1 else (i, j - 1)
        path.append((i, j))
    path.extend((k, 0) for k in range(i - 1, -1, -1))
    path.extend((0, k) for k in range(j - 1, -1, -1))
    return float(D[-1, -1]), np.array(path[::-1], dtype=int)


def pairwise_costs(series):
    """Symmetric (N, N) matrix of DTW costs between all pairs of a list of series."""
    n = len(series)
    costs = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            costs[i, j] = costs[j, i] = dtw_cost(series[i], series[j])
    return costs


def choose_reference(series, candidates=None):
    """Index of the candidate with the least total DTW cost to the other series."""
    costs = pairwise_costs(series)
    candidates = np.arange(len(series)) if candidates is None else np.asarray(candidates)
    return int(candidates[np.argmin(costs[candidates].sum(axis=1))]), costs


def warping_function(path, reference_length):
    """For each reference sample, the mean index of the demo samples the path matches to it.

    path pairs are (reference index, demo index); the result is non-decreasing.
    """
    sums = np.bincount(path[:, 0], weights=path[:, 1], minlength=reference_length)
    counts = np.bincount(path[:, 0], minlength=reference_length)
    return sums / counts


def warp(x, demo_index):
    """Cubic interpolation of x (n, d) at fractional sample indices `demo_index`."""
    x = np.asarray(x, dtype=float)
    return CubicSpline(np.arange(len(x)), x, axis=0)(demo_index)
