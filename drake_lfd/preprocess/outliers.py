"""Outlier scoring: five-number summaries per feature and a composite score per demo.

Each demo's feature is summarized by (min, Q1, median, Q3, max). For every feature and
statistic, demos are compared by a robust z-score: distance to the median over demos in
units of the scaled median absolute deviation (with a floor of 1 % of the feature's range,
so a feature all demos share exactly does not blow up). The composite score of a demo is
the mean of its z-scores; a demo is flagged when its score lies above the upper Tukey fence
Q3 + k IQR of all scores -- the box-plot rule applied to the composite. Flag, never drop.
"""

import numpy as np

MAD_TO_SIGMA = 1.4826


def five_number_summary(x):
    """(d, 5) [min, Q1, median, Q3, max] of each column of x (T, d)."""
    return np.percentile(np.asarray(x, dtype=float), [0, 25, 50, 75, 100], axis=0).T


def composite_scores(summaries):
    """(N,) composite score from summaries (N, d, 5) of N demos."""
    summaries = np.asarray(summaries, dtype=float)
    center = np.median(summaries, axis=0)
    spread = MAD_TO_SIGMA * np.median(np.abs(summaries - center), axis=0)
    feature_range = summaries[..., 4].max(axis=0) - summaries[..., 0].min(axis=0)
    floor = np.maximum(0.01 * feature_range, np.finfo(float).tiny)[:, None]
    return (np.abs(summaries - center) / np.maximum(spread, floor)).mean(axis=(1, 2))


def flag_outliers(scores, fence=1.5):
    """(N,) bool: scores above Q3 + fence * IQR."""
    q1, q3 = np.percentile(scores, [25, 75])
    return np.asarray(scores) > q3 + fence * (q3 - q1)
