"""Gaussian mixture models: EM with k-means++ initialization, restarts, BIC/AIC.

Covariance regularization `reg_covar` is ABSOLUTE: it is added to the diagonal of every
covariance after each M-step (as in scikit-learn and the thesis's Calinon-based code, 1e-8).
Convergence: the relative change of the total log-likelihood, |ΔL| <= tol·|L|.
"""

from dataclasses import dataclass, field

import numpy as np

from drake_lfd.learning.gaussian import exp_normal, log_gaussians, log_sum_exp, precision_factors


@dataclass(frozen=True)
class Gmm:
    """weights (K,), means (K, D), covariances (K, D, D), and how EM ended."""

    weights: np.ndarray
    means: np.ndarray
    covariances: np.ndarray
    log_likelihood: float = float("nan")
    n_iter: int = 0
    converged: bool = False
    log_likelihood_trace: tuple = field(default=(), repr=False)

    @property
    def n_components(self) -> int:
        return len(self.weights)

    @property
    def dim(self) -> int:
        return self.means.shape[1]

    @property
    def n_parameters(self) -> int:
        """Free parameters: K-1 weights, K·D means, K·D(D+1)/2 covariance entries."""
        k, d = self.means.shape
        return (k - 1) + k * d + k * d * (d + 1) // 2

    def weighted_log_densities(self, X):
        """log w_k + log N(x_n; μ_k, Σ_k), shape (N, K)."""
        inverse_chol, log_norm = precision_factors(self.covariances)
        with np.errstate(divide="ignore"):
            log_w = np.log(self.weights)
        return log_w + log_gaussians(X, self.means, inverse_chol, log_norm)

    def score_samples(self, X):
        """log p(x_n) for each row of X, shape (N,)."""
        return log_sum_exp(self.weighted_log_densities(X), axis=1)

    def total_log_likelihood(self, X) -> float:
        return float(self.score_samples(X).sum())

    def responsibilities(self, X):
        """p(k | x_n), shape (N, K)."""
        weighted = self.weighted_log_densities(X)
        return np.exp(weighted - log_sum_exp(weighted, axis=1)[:, None])

    def bic(self, X) -> float:
        """-2 log L + p log N."""
        return -2.0 * self.total_log_likelihood(X) + self.n_parameters * np.log(len(X))

    def aic(self, X) -> float:
        """-2 log L + 2 p."""
        return -2.0 * self.total_log_likelihood(X) + 2.0 * self.n_parameters


def scatter_basis(X):
    """(center, outer) for weighted_moments: the data's mean and the outer products of the
    centered rows (N, D·D), so every component's scatter is one matrix product."""
    center = X.mean(axis=0)
    centered = X - center
    return center, (centered[:, :, None] * centered[:, None, :]).reshape(len(X), -1)


def weighted_moments(X, resp, reg_covar, basis=None):
    """M-step: (weights, means, covariances) from responsibilities resp (N, K).

    Σ_k = E_k[(x-c)(x-c)ᵀ] - (μ_k-c)(μ_k-c)ᵀ with c the data mean: on centered data the
    cancellation costs at most a few digits, far below reg_covar.
    """
    center, outer = scatter_basis(X) if basis is None else basis
    counts = resp.sum(axis=0) + 10.0 * np.finfo(float).eps
    means = (resp.T @ X) / counts[:, None]
    dim = X.shape[1]
    shifted = means - center
    covariances = (resp.T @ outer).reshape(-1, dim, dim) / counts[:, None, None]
    covariances -= shifted[:, :, None] * shifted[:, None, :]
    covariances = 0.5 * (covariances + covariances.transpose(0, 2, 1))
    covariances += reg_covar * np.eye(dim)
    return counts / counts.sum(), means, covariances


def greedy_kmeans_plus_plus(X, n_clusters, rng):
    """Initial centers by greedy k-means++ (Arthur & Vassilvitskii; 2 + log k candidates per
    center, keeping the one that lowers the potential most, as scikit-learn does)."""
    n_trials = 2 + int(np.log(n_clusters))
    centers = [X[rng.integers(len(X))]]
    closest = ((X - centers[0]) ** 2).sum(axis=1)
    for _ in range(1, n_clusters):
        candidates = rng.choice(len(X), size=n_trials, p=closest / closest.sum())
        distances = ((X[None, :, :] - X[candidates][:, None, :]) ** 2).sum(axis=2)
        potentials = np.minimum(closest, distances).sum(axis=1)
        best = int(np.argmin(potentials))
        centers.append(X[candidates[best]])
        closest = np.minimum(closest, distances[best])
    return np.array(centers)


def _kmeans_responsibilities(X, n_components, rng):
    """Hard responsibilities from k-means (greedy k-means++ seeds, then Lloyd by scipy kmeans2)."""
    from scipy.cluster.vq import kmeans2  # here: it imports scipy.stats (~0.5 s), which `drake-lfd --help` needs not

    seeds = greedy_kmeans_plus_plus(X, n_components, rng)
    _, labels = kmeans2(X, seeds, minit="matrix", iter=30)
    resp = np.zeros((len(X), n_components))
    resp[np.arange(len(X)), labels] = 1.0
    return resp


def _quadratic_features(X, basis):
    """Φ = [vec((x-c)(x-c)ᵀ), x-c] (N, D²+D): every component's log-density is then Φ θ_k + const."""
    center, outer = basis
    return np.hstack([outer, X - center])


def _weighted_log_densities_fast(phi, center, weights, means, covariances):
    """log w_k + log N(x_n; μ_k, Σ_k) (N, K) as one product Φ Θ; the expansion of the quadratic
    form on centered data loses a few digits only for extremely tight components."""
    inverse_chol, log_norm = precision_factors(covariances)
    precisions = inverse_chol.transpose(0, 2, 1) @ inverse_chol
    shifted = means - center
    linear = np.einsum("kij,kj->ki", precisions, shifted)
    theta = np.hstack([-0.5 * precisions.reshape(len(means), -1), linear]).T
    constant = np.log(weights) + log_norm - 0.5 * np.einsum("ki,ki->k", shifted, linear)
    return phi @ theta + constant


def _em(X, resp, reg_covar, tol, max_iter):
    basis = scatter_basis(X)
    phi = _quadratic_features(X, basis)
    trace = []
    previous = -np.inf
    converged = False
    for iteration in range(1, max_iter + 1):
        weights, means, covariances = weighted_moments(X, resp, reg_covar, basis)
        weighted = _weighted_log_densities_fast(phi, basis[0], weights, means, covariances)
        per_sample = log_sum_exp(weighted, axis=1)
        current = float(per_sample.sum())
        trace.append(current)
        resp = exp_normal(weighted - per_sample[:, None])
        if abs(current - previous) <= tol * abs(current):
            converged = True
            break
        previous = current
    return Gmm(weights, means, covariances, current, iteration, converged, tuple(trace))


def fit_gmm(X, n_components, *, reg_covar=1e-8, tol=1e-10, max_iter=500, n_init=1, seed=0):
    """Fits a full-covariance GMM to X (N, D) by EM; keeps the best of `n_init` k-means++ restarts.

    The returned Gmm's log_likelihood is that of its parameters (the last E-step), and its
    log_likelihood_trace is monotone non-decreasing up to round-off.
    """
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or len(X) < n_components:
        raise ValueError(f"need (N, D) data with N >= {n_components}, got shape {X.shape}")
    rng = np.random.default_rng(seed)
    best = None
    for _ in range(n_init):
        model = _em(X, _kmeans_responsibilities(X, n_components, rng), reg_covar, tol, max_iter)
        if best is None or model.log_likelihood > best.log_likelihood:
            best = model
    return best
