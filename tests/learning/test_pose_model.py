"""Per-primitive pose GMMs, their merge, and the boundary jump of GMR."""

import numpy as np
import pytest

from drake_lfd.learning.gmm import fit_gmm
from drake_lfd.learning.pose_model import (boundary_jumps, fit_pose_model, merge_gmms,
                                           primitive_training_data, resample, split_merged)


@pytest.fixture(scope="module")
def training(synthetic_dataset):
    d = synthetic_dataset
    train = d.split == "train"
    data = primitive_training_data(d.time, d.pose[train], d.labels[train], d.primitive_lengths)
    return d, data, fit_pose_model(data, components=6, seed=0)


def test_training_data_tiles_the_reference_time_axis(training):
    d, data, _ = training
    n_train = np.sum(d.split == "train")
    assert [len(rows) for rows in data] == [n_train * L for L in d.primitive_lengths]
    starts = [rows[0, 0] for rows in data]
    np.testing.assert_allclose(starts, d.time[[0, 89, 89 + 172]])


def test_resample_is_exact_on_a_cubic():
    s = np.linspace(0, 1, 30)
    samples = np.column_stack([s ** 3 - s, 2 * s ** 2])
    u = np.linspace(0, 1, 71)
    np.testing.assert_allclose(resample(samples, 71), np.column_stack([u ** 3 - u, 2 * u ** 2]), atol=1e-12)


def test_merge_weighs_primitives_by_sample_count():
    rng = np.random.default_rng(0)
    a = fit_gmm(rng.normal(size=(100, 2)), 2)
    b = fit_gmm(rng.normal(size=(300, 2)) + 5, 3)
    merged = merge_gmms([a, b], [100, 300])
    np.testing.assert_allclose(merged.weights, np.concatenate([a.weights * 0.25, b.weights * 0.75]))
    np.testing.assert_array_equal(merged.means, np.concatenate([a.means, b.means]))
    back = split_merged(merged, [2, 3])
    np.testing.assert_allclose(back[1].weights, b.weights, rtol=1e-12)
    np.testing.assert_array_equal(back[0].covariances, a.covariances)
    # The merged mixture is the sample-weighted mixture of the two densities.
    x = rng.normal(size=(10, 2)) + 2
    expected = np.log(0.25 * np.exp(a.score_samples(x)) + 0.75 * np.exp(b.score_samples(x)))
    np.testing.assert_allclose(merged.score_samples(x), expected, rtol=1e-12)


def test_merged_gmr_is_smoother_across_boundaries(training):
    d, _, model = training
    naive, merged = boundary_jumps(model.primitive_gmms, model.merged, d.time, d.primitive_lengths)
    assert naive.shape == merged.shape == (2,)
    assert np.all(merged < naive)


def test_classification_scores_match_sklearn():
    from sklearn.metrics import accuracy_score, precision_recall_fscore_support

    from drake_lfd.learning.metrics import classification_scores

    rng = np.random.default_rng(0)
    true = rng.integers(1, 4, size=200)
    predicted = np.where(rng.random(200) < 0.8, true, rng.integers(1, 4, size=200))
    scores = classification_scores(true, predicted, [1, 2, 3])
    p, r, f, _ = precision_recall_fscore_support(true, predicted, average="macro", zero_division=0)
    assert scores["accuracy"] == pytest.approx(accuracy_score(true, predicted))
    assert (scores["precision"], scores["recall"], scores["f1"]) == pytest.approx((p, r, f), rel=1e-12)
