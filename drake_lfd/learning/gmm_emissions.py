"""Gaussian-mixture emission densities of a hidden state model, one mixture per state, and
what the HMM (learning/hmm.py) and the explicit-duration HMM (learning/hsmm.py) share around
them: the densities of a stack of samples in log space, a fast path for one sample (the online
filter step, a dozen small products on precomputed factors), the M-step from responsibilities,
the models' emission properties and the EM loop over equal-length groups of sequences.
"""

import numpy as np

from drake_lfd.learning.gaussian import log_gaussians, log_sum_exp, precision_factors
from drake_lfd.learning.gmm import scatter_basis, weighted_moments

LOG_FLOOR = -700.0
FLOOR = float(np.exp(LOG_FLOOR))


class GmmEmissions:
    """weights (K, M), means (K, M, D), covariances (K, M, D, D): state k's density is
    Σ_m w_km N(x; μ_km, Σ_km)."""

    def __init__(self, weights, means, covariances):
        self.weights = np.asarray(weights, dtype=float)
        self.means = np.asarray(means, dtype=float)
        self.covariances = np.asarray(covariances, dtype=float)
        k, m, d = self.means.shape
        inverse_chol, log_norm = precision_factors(self.covariances.reshape(k * m, d, d))
        self._inverse_chol = inverse_chol
        with np.errstate(divide="ignore"):
            self._log_prior = np.log(self.weights).reshape(-1) + log_norm
        self._flat_means = self.means.reshape(k * m, d)
        # One sample: z = W x - c for all K·M components at once, scaled by 1/√2.
        self._whiten = inverse_chol.reshape(k * m * d, d) * np.sqrt(0.5)
        self._whiten_offset = np.einsum("kij,kj->ki", inverse_chol, self._flat_means).reshape(-1) * np.sqrt(0.5)
        self._sum_dims = np.kron(np.eye(k * m), np.ones((d, 1)))        # (K·M·D, K·M): Σ over d
        self._sum_mixtures = np.kron(np.eye(k), np.ones((m, 1)))        # (K·M, K): Σ over m

    @property
    def n_states(self) -> int:
        return self.weights.shape[0]

    @property
    def n_mixtures(self) -> int:
        return self.weights.shape[1]

    @property
    def dim(self) -> int:
        return self.means.shape[2]

    def repeated(self, counts):
        """The emissions with state k repeated counts[k] times (an expanded state space)."""
        return GmmEmissions(*(np.repeat(a, counts, axis=0) for a in (self.weights, self.means, self.covariances)))

    def component_log_densities(self, X):
        """log w_km + log N(x_t; μ_km, Σ_km), shape (T, K, M)."""
        X = np.asarray(X, dtype=float)
        flat = log_gaussians(X, self._flat_means, self._inverse_chol, self._log_prior)
        return flat.reshape(len(X), self.n_states, self.n_mixtures)

    def log_densities(self, X):
        """log p(x_t | state k), shape (T, K)."""
        return log_sum_exp(self.component_log_densities(X), axis=2)

    def scaled_density(self, x):
        """One sample x (D,): (e (K,), peak) with p(x | k) = e_k exp(peak), max_k e_k = 1 and
        e_k floored at e^-700 (a state the sample calls impossible stays barely possible)."""
        z = self._whiten @ x - self._whiten_offset
        log_c = self._log_prior - (z * z) @ self._sum_dims
        peak = log_c.max()
        e = np.exp(log_c - peak) @ self._sum_mixtures
        top = e.max()
        return np.maximum(e / top, FLOOR), peak + np.log(top)

    def maximized(self, X, resp, reg_covar, basis):
        """M-step: new GmmEmissions from component responsibilities resp (N, K, M) of X (N, D)."""
        weights, means, covariances = (np.empty_like(self.weights), np.empty_like(self.means),
                                       np.empty_like(self.covariances))
        for k in range(self.n_states):
            weights[k], means[k], covariances[k] = weighted_moments(X, resp[:, k, :], reg_covar, basis)
        return GmmEmissions(weights, means, covariances)


class WithGmmEmissions:
    """The emission properties of a model holding `self.emissions` (a GmmEmissions)."""
    weights = property(lambda self: self.emissions.weights)
    means = property(lambda self: self.emissions.means)
    covariances = property(lambda self: self.emissions.covariances)
    n_states = property(lambda self: self.emissions.n_states)
    n_mixtures = property(lambda self: self.emissions.n_mixtures)
    dim = property(lambda self: self.emissions.dim)


def expectation_maximization(model, sequences, step, tol, max_iter):
    """EM over sequences (T_i, D), stacked in groups of equal length: `step(model, groups, X,
    basis)` -> (log-likelihood of `model`, the next model) until the relative change of the
    log-likelihood is at most `tol` or `max_iter` steps. Returns (model, trace, converged): on
    convergence the model whose likelihood converged, else the last one reached."""
    by_length = {}
    for s in sequences:
        by_length.setdefault(len(s), []).append(np.asarray(s, dtype=float))
    groups = [np.stack(g) for g in by_length.values()]
    X = np.concatenate([g.reshape(-1, g.shape[-1]) for g in groups])
    basis = scatter_basis(X)
    trace = []
    for _ in range(max_iter):
        total, following = step(model, groups, X, basis)
        trace.append(total)
        if len(trace) > 1 and abs(trace[-1] - trace[-2]) <= tol * abs(trace[-1]):
            return model, trace, True
        model = following
    return model, trace, False
