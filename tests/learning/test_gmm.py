"""fit_gmm / Gmm against scikit-learn's GaussianMixture evaluated at the same parameters."""

import numpy as np
import pytest
from sklearn.mixture import GaussianMixture

from drake_lfd.learning.gmm import fit_gmm
from drake_lfd.learning.model_selection import select_by_bic


def blobs(seed=0, n=300):
    rng = np.random.default_rng(seed)
    centers = np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 1.0], [0.0, 5.0, -2.0]])
    A = rng.normal(size=(3, 3, 3)) * 0.4
    return np.concatenate([c + rng.normal(size=(n, 3)) @ a for c, a in zip(centers, A)])


def sklearn_at(gmm):
    reference = GaussianMixture(gmm.n_components, covariance_type="full")
    reference.weights_ = gmm.weights
    reference.means_ = gmm.means
    reference.covariances_ = gmm.covariances
    reference.precisions_cholesky_ = np.linalg.inv(np.linalg.cholesky(gmm.covariances)).transpose(0, 2, 1)
    return reference


@pytest.fixture(scope="module")
def data_and_model():
    X = blobs()
    return X, fit_gmm(X, 3, n_init=2, seed=1)


def test_log_likelihood_and_responsibilities_match_sklearn(data_and_model):
    X, gmm = data_and_model
    reference = sklearn_at(gmm)
    np.testing.assert_allclose(gmm.score_samples(X), reference.score_samples(X), rtol=1e-9)
    np.testing.assert_allclose(gmm.responsibilities(X), reference.predict_proba(X), rtol=1e-9, atol=1e-12)
    assert gmm.bic(X) == pytest.approx(reference.bic(X), rel=1e-9)
    assert gmm.aic(X) == pytest.approx(reference.aic(X), rel=1e-9)
    assert gmm.log_likelihood == pytest.approx(gmm.total_log_likelihood(X), rel=1e-9)


def test_em_never_decreases_the_likelihood(data_and_model):
    X = np.vstack([data_and_model[0], np.random.default_rng(3).uniform(-3, 6, size=(100, 3))])
    gmm = fit_gmm(X, 6, tol=1e-12, max_iter=300, seed=2)
    trace = np.array(gmm.log_likelihood_trace)
    assert len(trace) > 5
    assert np.all(np.diff(trace) >= -1e-9 * np.abs(trace[1:]))


def test_em_recovers_the_clusters_as_well_as_sklearn(data_and_model):
    X, gmm = data_and_model
    reference = GaussianMixture(3, covariance_type="full", reg_covar=1e-8, tol=1e-10, n_init=2,
                                random_state=0).fit(X)
    assert gmm.converged
    assert gmm.log_likelihood >= reference.score(X) * len(X) - 1e-6 * abs(gmm.log_likelihood)
    np.testing.assert_allclose(np.sort(gmm.weights), np.full(3, 1 / 3), atol=1e-3)


def test_regularization_keeps_degenerate_data_positive_definite():
    X = np.column_stack([np.linspace(0, 1, 50), np.zeros(50)])     # zero variance in y
    gmm = fit_gmm(X, 2, reg_covar=1e-8)
    assert np.all(np.linalg.eigvalsh(gmm.covariances) >= 0.9e-8)


def test_select_by_bic_finds_three_clusters(data_and_model):
    X, _ = data_and_model
    best, curve = select_by_bic(X, range(1, 7), n_init=2)
    assert best.n_components == 3
    assert curve.n_components[np.argmin(curve.bic)] == 3
    assert curve.bic.shape == curve.log_likelihood.shape == (6,)
