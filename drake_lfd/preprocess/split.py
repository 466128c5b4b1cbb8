"""Deterministic train/test splits: seeded with outliers spread over both sets, stratified by
object (every object in the test set), or one object left out (the test set)."""

import numpy as np

from drake_lfd.errors import ConfigError


SPLITS = ("seeded", "stratified", "leave-out-object")


def split_demos(names, outlier, test_fraction=0.3, seed=0, train=(), test=(), strategy="seeded", objects=None,
                test_object=""):
    """(N,) array of "train"/"test".

    Demos named in `train` / `test` go there; the rest by `strategy`:
    "seeded": the test set holds about `test_fraction` of all demos and of the outliers, drawn with
    a seeded generator; "stratified": about `test_fraction` of each object's demos (at least one
    of every object with two or more), drawn per object; "leave-out-object": the demos of
    `test_object` are the test set. objects (N,): each demo's object ("" unknown), for the last two.
    """
    names = list(names)
    if strategy != "seeded":
        missing = [n for n, o in zip(names, objects if objects is not None else [""] * len(names)) if not o]
        if missing:
            raise ConfigError(f"preprocess config: field 'split' = {strategy!r}: the demos {missing} have no "
                              f"object (their sidecars' \"object\")")
    unknown = sorted((set(train) | set(test)) - set(names))
    if unknown:
        raise ConfigError(f"preprocess config: fields 'train'/'test': unknown demo names {unknown}; "
                          f"expected some of {names}")
    fixed = {n: "train" for n in train} | {n: "test" for n in test}
    split = np.array([fixed.get(n, "train") for n in names], dtype="<U5")
    free = np.array([n not in fixed for n in names])
    rng = np.random.default_rng(seed)
    if strategy == "leave-out-object":
        if test_object not in set(objects):
            raise ConfigError(f"preprocess config: field 'test_object' = {test_object!r}: expected one of the demos' "
                              f"objects {sorted(set(objects))}")
        split[free & (np.asarray(objects) == test_object)] = "test"
        return split
    if strategy == "stratified":
        for name in sorted(set(objects)):
            group = np.flatnonzero(free & (np.asarray(objects) == name))
            n_test = min(len(group) - 1, max(1, int(round(test_fraction * len(group))))) if len(group) > 1 else 0
            split[rng.permutation(group)[:n_test]] = "test"
        return split
    outlier = np.asarray(outlier, dtype=bool)
    n_test_total = int(round(test_fraction * len(names))) - int(np.sum(split == "test"))
    free_outliers = np.flatnonzero(free & outlier)
    free_inliers = np.flatnonzero(free & ~outlier)
    n_test_outliers = min(len(free_outliers), int(round(test_fraction * len(free_outliers))))
    n_test_inliers = min(len(free_inliers), max(0, n_test_total - n_test_outliers))
    split[rng.permutation(free_outliers)[:n_test_outliers]] = "test"
    split[rng.permutation(free_inliers)[:n_test_inliers]] = "test"
    return split
