"""GMR against the gmr package's conditional GMM collapsed to one Gaussian."""

import numpy as np
import pytest
from gmr import GMM

from drake_lfd.learning.gmm import fit_gmm
from drake_lfd.learning.gmr import gmr


@pytest.fixture(scope="module")
def gmm():
    rng = np.random.default_rng(0)
    t = np.linspace(0, 4, 600)
    X = np.column_stack([t, np.sin(t), np.cos(2 * t), 0.1 * t ** 2, np.sin(3 * t)])
    return fit_gmm(X + 0.02 * rng.normal(size=X.shape), 12, seed=0)


def reference(gmm, in_dims, x):
    model = GMM(gmm.n_components, priors=gmm.weights, means=gmm.means, covariances=gmm.covariances)
    return model.condition(in_dims, x).to_mvn()


@pytest.mark.parametrize("t", [0.0, 1.3, 3.99, 40.0])
def test_single_query_matches_gmr_package(gmm, t):
    mean, cov = gmr(gmm, [0], [1, 2, 3, 4]).predict(t)
    expected = reference(gmm, [0], [t])
    np.testing.assert_allclose(mean, expected.mean, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(cov, expected.covariance, rtol=1e-9, atol=1e-12)


def test_batch_equals_single_queries_and_reference(gmm):
    regressor = gmr(gmm, [0], [1, 2, 3, 4])
    times = np.linspace(-0.5, 4.5, 17)
    means, covs = regressor.predict(times)
    np.testing.assert_allclose(regressor.predict_mean(times), means, rtol=1e-12, atol=1e-14)
    for t, mean, cov in zip(times, means, covs):
        expected = reference(gmm, [0], [t])
        np.testing.assert_allclose(mean, expected.mean, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(cov, expected.covariance, rtol=1e-9, atol=1e-12)


def test_multidimensional_input(gmm):
    x = np.array([1.0, 0.8])
    mean, cov = gmr(gmm, [0, 1], [2, 3, 4]).predict(x)
    expected = reference(gmm, [0, 1], x)
    np.testing.assert_allclose(mean, expected.mean, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(cov, expected.covariance, rtol=1e-9, atol=1e-12)
    batch_mean, _ = gmr(gmm, [0, 1], [2, 3, 4]).predict(x[None])
    np.testing.assert_allclose(batch_mean[0], mean, rtol=1e-12)
