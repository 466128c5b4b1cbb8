"""Dynamic time warping with the standard step pattern (match, insertion, deletion).

Local cost: squared Euclidean distance between samples; accumulated cost
D(i, j) = c(i, j) + min(D(i-1, j-1), D(i-1, j), D(i, j-1)). The DTW cost is D(n-1, m-1),
the sum of squared differences along the best path (dtaidistance reports its square root).

In bounded memory: one row of D at a time (the local costs of a row from the two series, never
an n x m x d array), and for the path one byte per cell, the step each cell's best
predecessor took (diagonal, then a step back in `a`, then in `b` on ties: dtaidistance's
order), walked back from the end. `window` (samples) limits the cells to dtaidistance's
Sakoe-Chiba band, |i - j| < window + |n - m|, and the memory to n (2 window + |n - m|) bytes;
`window_for` sizes it from a fraction of the longer series. `MAX_PATH_CELLS` bounds a path's
lattice: beyond it one ConfigError says how many cells the recordings need and what to set.
"""

import math

import numpy as np
from scipy.interpolate import CubicSpline

from drake_lfd.errors import ConfigError

# The most lattice cells (bytes of back-trace) one DTW path may take: 400 MB.
MAX_PATH_CELLS = 400_000_000
_DIAGONAL, _UP, _LEFT = 0, 1, 2


def window_for(n, m, fraction):
    """The band's half-width, samples, for a fraction of the longer series (None: no band)."""
    return None if fraction is None else max(1, math.ceil(fraction * max(n, m)))


def band(n, m, window=None):
    """(lo, hi) (n,) ints: row i may use columns lo[i] <= j < hi[i] (dtaidistance's band)."""
    rows = np.arange(n)
    if window is None:
        return np.zeros(n, dtype=int), np.full(n, m, dtype=int)
    lo = np.maximum(0, rows - max(0, n - m) - window + 1)
    hi = np.minimum(m, rows + max(0, m - n) + window)
    return lo, hi


def _rows(a, b, window, keep_steps):
    """Runs the recursion row by row: (D(n-1, m-1), per-row steps (or None), lo)."""
    a = np.asarray(a, dtype=float).reshape(len(a), -1)
    b = np.asarray(b, dtype=float).reshape(len(b), -1)
    n, m = len(a), len(b)
    lo, hi = band(n, m, window)
    if keep_steps and int(np.sum(hi - lo)) > MAX_PATH_CELLS:
        raise ConfigError(f"DTW of {n} x {m} samples needs {int(np.sum(hi - lo)):,} lattice cells (bytes), over "
                          f"{MAX_PATH_CELLS:,}: set the preprocess config's dtw_window_fraction (e.g. 0.1) or a "
                          f"lower time_base_rate_hz")
    previous = np.full(m, np.inf)
    current = np.full(m, np.inf)
    steps = [] if keep_steps else None
    for i in range(n):
        j0, j1 = lo[i], hi[i]
        c = ((b[j0:j1] - a[i]) ** 2).sum(axis=-1)
        if i == 0:
            current[j0:j1] = np.cumsum(c)
        else:
            # Within the row, D(i, j) = min(a_j, D(i, j-1) + c(i, j)) with a_j = c(i, j) +
            # min(D(i-1, j-1), D(i-1, j)); unrolled, D(i, j) = C_j + min_{k<=j}(a_k - C_k) with C the
            # running sum of c(i, j0..j): a prefix minimum numpy computes in one pass.
            diagonal = previous[j0 - 1:j1 - 1] if j0 > 0 else np.concatenate([[np.inf], previous[:j1 - 1]])
            up = previous[j0:j1]
            C = np.cumsum(c)
            current[j0:j1] = C + np.minimum.accumulate(c + np.minimum(diagonal, up) - C)
            if keep_steps:
                left = np.concatenate([[np.inf], current[j0:j1 - 1]])
                steps.append(np.argmin(np.stack([diagonal, up, left]), axis=0).astype(np.uint8))
        if keep_steps and i == 0:
            steps.append(np.full(j1 - j0, _LEFT, dtype=np.uint8))
        previous, current = current, previous
        current[:] = np.inf
    return float(previous[m - 1]), steps, lo


def dtw_cost(a, b, window=None):
    """DTW cost (sum of squared differences along the best path) between two series."""
    return _rows(a, b, window, keep_steps=False)[0]


def dtw_path(a, b, window=None):
    """(cost, path): path (L, 2) int pairs (i in a, j in b) from (0, 0) to (n-1, m-1).

    Backtracking prefers the diagonal, then a step back in `a`, then in `b` (dtaidistance's order).
    """
    cost, steps, lo = _rows(a, b, window, keep_steps=True)
    i, j = len(steps) - 1, len(np.asarray(b)) - 1
    path = [(i, j)]
    while i > 0 and j > 0:
        step = steps[i][j - lo[i]]
        i, j = (i - 1, j - 1) if step == _DIAGONAL else (i - 1, j) if step == _UP else (i, j - 1)
        path.append((i, j))
    path.extend((k, 0) for k in range(i - 1, -1, -1))
    path.extend((0, k) for k in range(j - 1, -1, -1))
    return cost, np.array(path[::-1], dtype=int)


def pairwise_costs(series, window_fraction=None):
    """Symmetric (N, N) matrix of DTW costs between all pairs of a list of series."""
    n = len(series)
    costs = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            window = window_for(len(series[i]), len(series[j]), window_fraction)
            costs[i, j] = costs[j, i] = dtw_cost(series[i], series[j], window)
    return costs


def choose_reference(series, candidates=None, window_fraction=None):
    """Index of the candidate with the least total DTW cost to the other series."""
    costs = pairwise_costs(series, window_fraction)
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
