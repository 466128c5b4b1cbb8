import numpy as np
import pytest

from drake_lfd.errors import ConfigError
from drake_lfd.preprocess.outliers import composite_scores, five_number_summary, flag_outliers
from drake_lfd.preprocess.pipeline import condition, outlier_summaries
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.split import split_demos
from drake_lfd.preprocess.synthetic import synthetic_demonstrations


def test_five_number_summary_matches_sorted_values():
    x = np.arange(1.0, 102.0)[:, None] * [1, -2]
    s = five_number_summary(x)
    assert s[0].tolist() == [1, 26, 51, 76, 101]
    assert s[1].tolist() == [-202, -152, -102, -52, -2]


def test_injected_noisy_demo_ranks_last_and_is_flagged():
    demos = synthetic_demonstrations(8, seed=3, noisy=(5,), noisy_std=3.0)
    scores = composite_scores(outlier_summaries([condition(d, PreprocessConfig()) for d in demos]))
    assert int(np.argmax(scores)) == 5
    flagged = flag_outliers(scores)
    assert flagged[5] and flagged.sum() <= 2


def test_split_is_deterministic_proportional_and_spreads_outliers():
    names = [f"d{i}" for i in range(15)]
    outlier = np.zeros(15, bool)
    outlier[[0, 3, 6, 14]] = True
    a = split_demos(names, outlier, 0.3, seed=7)
    assert np.array_equal(a, split_demos(names, outlier, 0.3, seed=7))
    assert (a == "test").sum() == 4 or (a == "test").sum() == 5
    assert 1 <= ((a == "test") & outlier).sum() <= 2 and ((a == "train") & outlier).sum() >= 2
    fixed = split_demos(names, outlier, 0.3, seed=7, train=["d1"], test=["d2", "d9"])
    assert fixed[1] == "train" and fixed[2] == "test" and fixed[9] == "test"


OBJECTS = ["book"] * 3 + ["plate"] * 3 + ["clamp"] * 3 + ["notebook"] * 2 + ["wooden_block"] * 4


def test_stratified_split_tests_every_object():
    names = [f"d{i}" for i in range(len(OBJECTS))]
    split = split_demos(names, np.zeros(len(names), bool), 0.3, seed=0, strategy="stratified", objects=OBJECTS)
    tested = {o for o, s in zip(OBJECTS, split) if s == "test"}
    assert tested == set(OBJECTS)
    per_object = {o: sum(s == "test" for oo, s in zip(OBJECTS, split) if oo == o) for o in set(OBJECTS)}
    assert per_object == {"book": 1, "plate": 1, "clamp": 1, "notebook": 1, "wooden_block": 1}
    assert all(sum(s == "train" for oo, s in zip(OBJECTS, split) if oo == o) >= 1 for o in set(OBJECTS))
    assert np.array_equal(split, split_demos(names, np.zeros(len(names), bool), 0.3, seed=0, strategy="stratified",
                                             objects=OBJECTS))


def test_leave_one_object_out():
    names = [f"d{i}" for i in range(len(OBJECTS))]
    split = split_demos(names, np.zeros(len(names), bool), strategy="leave-out-object", objects=OBJECTS,
                        test_object="plate")
    assert [n for n, s in zip(names, split) if s == "test"] == ["d3", "d4", "d5"]
    with pytest.raises(ConfigError, match=r"field 'test_object' = 'mug': expected one of the demos' objects"):
        split_demos(names, np.zeros(len(names), bool), strategy="leave-out-object", objects=OBJECTS, test_object="mug")
    with pytest.raises(ConfigError, match=r"field 'split' = 'stratified': the demos \['d1'\] have no object"):
        split_demos(names[:3], np.zeros(3, bool), strategy="stratified", objects=["book", "", "book"])
