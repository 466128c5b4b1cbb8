"""Gaussian log-densities through Cholesky factors, shared by the GMM, GMR and HMM code."""

import numpy as np

LOG_2PI = float(np.log(2.0 * np.pi))


def cholesky_lower(covariances):
    """Lower Cholesky factors of a stack of covariances (..., D, D); ValueError if one is not PD."""
    try:
        return np.linalg.cholesky(covariances)
    except np.linalg.LinAlgError as error:
        raise ValueError("covariance is not positive definite") from error


def precision_factors(covariances):
    """(W, log_norm) with W = L^-1 for each covariance Σ = L Lᵀ, so (x-μ)ᵀΣ⁻¹(x-μ) = |W(x-μ)|².

    log_norm (...,) is the log normalizer -D/2 log 2π - log|L| of each Gaussian.
    """
    covariances = np.asarray(covariances, dtype=float)
    chol = cholesky_lower(covariances)
    dim = covariances.shape[-1]
    eye = np.broadcast_to(np.eye(dim), covariances.shape)
    inverse = np.linalg.solve(chol, eye)
    log_det_half = np.log(np.diagonal(chol, axis1=-2, axis2=-1)).sum(axis=-1)
    return inverse, -0.5 * dim * LOG_2PI - log_det_half


def log_gaussians(X, means, inverse_chol, log_norm):
    """log N(x_n; μ_k, Σ_k) for X (N, D) and K Gaussians → (N, K), one BLAS product for all k."""
    X = np.asarray(X, dtype=float)
    n_components, dim = means.shape
    # z[n, k, :] = L_k^-1 (x_n - μ_k) = x_n W_kᵀ - W_k μ_k, with the W_kᵀ side by side (D, K*D).
    W = inverse_chol.transpose(2, 0, 1).reshape(dim, n_components * dim)
    offsets = np.einsum("kij,kj->ki", inverse_chol, means).reshape(-1)
    z = (X @ W - offsets).reshape(len(X), n_components, dim)
    return log_norm - 0.5 * np.einsum("nkd,nkd->nk", z, z)


def log_sum_exp(values, axis=-1):
    """log Σ exp(values) along `axis`, stable; rows of all -inf give -inf."""
    peak = np.max(values, axis=axis, keepdims=True)
    peak = np.where(np.isfinite(peak), peak, 0.0)
    with np.errstate(divide="ignore"):
        summed = np.log(np.sum(np.exp(values - peak), axis=axis))
    return summed + np.squeeze(peak, axis=axis)


def exp_normal(log_values):
    """exp(log_values) with results below e^-230 (1e-100) set to exactly 0. Such weights carry
    no probability mass, but their products with small data values underflow to subnormal
    floats, which make the following matrix products many times slower."""
    values = np.exp(log_values)
    values[log_values < -230.0] = 0.0
    return values
