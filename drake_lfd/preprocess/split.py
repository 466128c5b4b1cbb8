"""Deterministic train/test split with outliers spread proportionally over both sets."""

import numpy as np

from drake_lfd.errors import ConfigError


def split_demos(names, outlier, test_fraction=0.3, seed=0, train=(), test=()):
    """(N,) array of "train"/"test".

    Demos named in `train` / `test` go there; the rest are split so the test set holds about
    `test_fraction` of all demos and of the outliers, drawn with a seeded generator.
    """
    names = list(names)
    unknown = sorted((set(train) | set(test)) - set(names))
    if unknown:
        raise ConfigError(f"preprocess config: fields 'train'/'test': unknown demo names {unknown}; "
                          f"expected some of {names}")
    fixed = {n: "train" for n in train} | {n: "test" for n in test}
    split = np.array([fixed.get(n, "train") for n in names], dtype="<U5")
    free = np.array([n not in fixed for n in names])
    outlier = np.asarray(outlier, dtype=bool)
    rng = np.random.default_rng(seed)
    n_test_total = int(round(test_fraction * len(names))) - int(np.sum(split == "test"))
    free_outliers = np.flatnonzero(free & outlier)
    free_inliers = np.flatnonzero(free & ~outlier)
    n_test_outliers = min(len(free_outliers), int(round(test_fraction * len(free_outliers))))
    n_test_inliers = min(len(free_inliers), max(0, n_test_total - n_test_outliers))
    split[rng.permutation(free_outliers)[:n_test_outliers]] = "test"
    split[rng.permutation(free_inliers)[:n_test_inliers]] = "test"
    return split
