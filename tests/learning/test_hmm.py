"""GmmHmm against hmmlearn's GMMHMM with the same parameters, and on synthetic phases."""

import numpy as np
import pytest
from hmmlearn.hmm import GMMHMM
from threadpoolctl import threadpool_limits

from drake_lfd.learning.features import ForceFeatures, feature_indices
from drake_lfd.learning.hmm import GmmHmm, fit_best_single_demo


def sequences(dataset, split, n_features=2):
    train = dataset.split == "train"
    features = ForceFeatures.fit(dataset.wrench[train], feature_indices(n_features))
    chosen = dataset.split == split
    return [features(w) for w in dataset.wrench[chosen]], [l - 1 for l in dataset.labels[chosen]]


@pytest.fixture(scope="module")
def trained(synthetic_dataset):
    X, states = sequences(synthetic_dataset, "train", 3)
    return GmmHmm.fit(X, states, 2), synthetic_dataset


def hmmlearn_at(model):
    reference = GMMHMM(model.n_states, model.n_mixtures, covariance_type="full", init_params="", params="")
    reference.startprob_ = model.startprob
    reference.transmat_ = model.transmat
    reference.weights_ = model.weights
    reference.means_ = model.means
    reference.covars_ = model.covariances
    return reference


def test_likelihood_posteriors_and_viterbi_match_hmmlearn(trained):
    model, dataset = trained
    reference = hmmlearn_at(model)
    X, _ = sequences(dataset, "test", 3)
    for x in X:
        assert model.log_likelihood(x) == pytest.approx(reference.score(x), rel=1e-9)
        np.testing.assert_allclose(model.posteriors(x), reference.predict_proba(x), atol=1e-9)
        path, log_prob = model.viterbi(x)
        ref_log_prob, ref_path = reference.decode(x, algorithm="viterbi")
        np.testing.assert_array_equal(path, ref_path)
        assert log_prob == pytest.approx(ref_log_prob, rel=1e-9)


def test_filter_step_repeated_equals_batch_forward_filter(trained):
    model, dataset = trained
    x = sequences(dataset, "test", 3)[0][0]
    belief, online = None, []
    for sample in x:
        belief = model.filter_step(belief, sample)
        online.append(belief)
    np.testing.assert_allclose(np.array(online), model.filter(x), rtol=1e-10, atol=1e-14)
    # The filter's last belief is the smoothed posterior of the last sample.
    np.testing.assert_allclose(model.filter(x)[-1], model.posteriors(x)[-1], atol=1e-12)


def test_training_keeps_left_to_right_topology_and_increases_likelihood(trained):
    model, _ = trained
    assert np.all(np.tril(model.transmat, -1) == 0.0)
    np.testing.assert_array_equal(model.startprob, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(model.transmat.sum(axis=1), 1.0)
    trace = np.array(model.fit_report.log_likelihood_trace)
    assert np.all(np.diff(trace) >= -1e-9 * np.abs(trace[1:]))


def test_baum_welch_matches_hmmlearn_one_iteration(trained):
    model, dataset = trained
    X = sequences(dataset, "train", 3)[0][:2]
    start = GmmHmm(model.startprob, np.array([[0.9, 0.1, 0.0], [0.0, 0.9, 0.1], [0.0, 0.0, 1.0]]),
                   model.weights, model.means, model.covariances)
    ours = start.baum_welch(X, reg_covar=1e-6, max_iter=1, tol=0.0)
    reference = hmmlearn_at(start)
    reference.params, reference.n_iter, reference.min_covar = "tmcw", 1, 1e-6
    with threadpool_limits(1):      # hmmlearn runs k-means even with init_params=""; keep it quick
        reference.fit(np.concatenate(X), [len(x) for x in X])
    np.testing.assert_allclose(ours.transmat, reference.transmat_, atol=1e-8)
    np.testing.assert_allclose(ours.weights, reference.weights_, atol=1e-8)
    np.testing.assert_allclose(ours.means, reference.means_, atol=1e-8)
    # hmmlearn scatters around the previous means; the exact M-step centers on the new ones:
    # Σ_new = S_old/N - (μ_new - μ_old)(μ_new - μ_old)ᵀ, plus our additive reg_covar.
    shift = ours.means - start.means
    exact = reference.covars_ - shift[..., :, None] * shift[..., None, :] + 1e-6 * np.eye(3)
    np.testing.assert_allclose(ours.covariances, exact, atol=1e-9)


@pytest.mark.parametrize("n_features", [2, 3, 6])
def test_synthetic_phases_are_recognized(synthetic_dataset, n_features):
    X, states = sequences(synthetic_dataset, "train", n_features)
    model = GmmHmm.fit(X, states, 2)
    X_test, states_test = sequences(synthetic_dataset, "test", n_features)
    for x, s in zip(X_test, states_test):
        assert np.mean(model.viterbi(x)[0] == s) >= 0.99
        assert np.mean(model.filter(x).argmax(axis=1) == s) >= 0.99


def test_thesis_variant_keeps_the_best_single_demo_model(synthetic_dataset):
    X, states = sequences(synthetic_dataset, "train", 2)
    model = fit_best_single_demo(X, states, 1)
    totals = [sum(GmmHmm.fit([x], [s], 1).log_likelihood(y) for y in X) for x, s in zip(X, states)]
    assert sum(model.log_likelihood(y) for y in X) == pytest.approx(max(totals), rel=1e-12)
    assert np.mean(model.viterbi(X[1])[0] == states[1]) >= 0.99
