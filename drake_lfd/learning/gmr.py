"""Gaussian mixture regression: E[y | x] and Cov[y | x] of a GMM over [x, y].

`gmr(gmm, in_dims, out_dims)` precomputes, per component k, the input precision factor,
the regression matrix A_k = Σ_oi Σ_ii⁻¹, the offset b_k = μ_o - A_k μ_i and the conditional
covariance C_k = Σ_oo - A_k Σ_io, so a query costs a few small matrix products. The
conditional is a mixture; predict() returns its moment-matched mean and covariance.
"""

import numpy as np

from drake_lfd.learning.gaussian import precision_factors


class GmrRegressor:
    """Conditional of a GMM; build with gmr()."""

    def __init__(self, gmm, in_dims, out_dims):
        in_dims = np.asarray(in_dims, dtype=int)
        out_dims = np.asarray(out_dims, dtype=int)
        sigma = gmm.covariances
        sigma_ii = sigma[:, in_dims][:, :, in_dims]
        sigma_oi = sigma[:, out_dims][:, :, in_dims]
        sigma_oo = sigma[:, out_dims][:, :, out_dims]
        inverse_chol, log_norm = precision_factors(sigma_ii)
        mu_i = gmm.means[:, in_dims]
        mu_o = gmm.means[:, out_dims]
        sigma_ii_inv = inverse_chol.transpose(0, 2, 1) @ inverse_chol
        self.regression = sigma_oi @ sigma_ii_inv                          # (K, do, di)
        self.offsets = mu_o - np.einsum("koi,ki->ko", self.regression, mu_i)
        self.conditional_covariances = sigma_oo - self.regression @ sigma_oi.transpose(0, 2, 1)
        n_components, n_in = mu_i.shape
        n_out = len(out_dims)
        self.n_in, self.n_out = n_in, n_out
        # Stacked forms for one-BLAS-call queries: z = x Wᵀ - c, m = x Aᵀ + b.
        self._whiten = inverse_chol.reshape(n_components * n_in, n_in)
        self._whiten_offset = np.einsum("kij,kj->ki", inverse_chol, mu_i).reshape(-1)
        self._stacked_regression = self.regression.reshape(n_components * n_out, n_in)
        with np.errstate(divide="ignore"):
            self._log_prior = np.log(gmm.weights) + log_norm
        self._flat_cov = self.conditional_covariances.reshape(n_components, n_out * n_out)
        # One query with d_in > 1: v = [z/√2; rows g_k = (1, m_k, vec C_k)] = affine x + offset.
        self._n_whitened = n_components * n_in
        row_maps = np.zeros((n_components, 1 + n_out + n_out * n_out, n_in))
        row_maps[:, 1:1 + n_out] = self.regression
        row_offsets = np.concatenate([np.ones((n_components, 1)), self.offsets, self._flat_cov], axis=1)
        self._affine = np.vstack([self._whiten * np.sqrt(0.5), row_maps.reshape(-1, n_in)])
        self._affine_offset = np.concatenate([-self._whiten_offset * np.sqrt(0.5), row_offsets.reshape(-1)])
        if n_in == 1:
            self._prepare_scalar_queries()

    def _prepare_scalar_queries(self):
        """For d_in == 1 both log h_k(x) and g_k(x) = [1, m_k, vec(C_k + m_k m_kᵀ)] are
        quadratics in x: precompute their coefficients for p = [x², x, 1]."""
        n_components, n_out = self.offsets.shape
        w = self._whiten[:, 0] * np.sqrt(0.5)
        c = self._whiten_offset * np.sqrt(0.5)
        self._log_h_coefficients = np.column_stack([-w * w, 2 * w * c, self._log_prior - c * c])
        a, b = self.regression[:, :, 0], self.offsets
        outer = lambda u, v: (u[:, :, None] * v[:, None, :]).reshape(n_components, -1)
        zeros = np.zeros((n_components, 1))
        g2 = np.hstack([zeros, np.zeros_like(a), outer(a, a)])
        g1 = np.hstack([zeros, a, outer(a, b) + outer(b, a)])
        g0 = np.hstack([np.ones((n_components, 1)), b, self._flat_cov + outer(b, b)])
        self._row_coefficients = np.hstack([g2, g1, g0])             # (K, 3·F): Σ_k h_k [G2 G1 G0]

    def _predict_scalar(self, x):
        """One query with d_in == 1: a 3-vector, two matrix-vector products, no einsum."""
        p = np.array((x * x, x, 1.0))
        log_h = self._log_h_coefficients @ p
        h = np.exp(log_h)
        first = p @ (h @ self._row_coefficients).reshape(3, -1)
        if not first[0] > 1e-250:                   # far from every component: rescale h
            h = np.exp(log_h - log_h.max())
            first = p @ (h @ self._row_coefficients).reshape(3, -1)
        first /= first[0]
        n_out = self.n_out
        mean = first[1:1 + n_out]
        cov = first[1 + n_out:].reshape(n_out, n_out) - mean[:, None] * mean
        return mean, cov

    def responsibilities(self, x_in):
        """h_k(x) = p(k | x) for queries x_in (Q, di) → (Q, K)."""
        x_in = np.atleast_2d(np.asarray(x_in, dtype=float))
        z = (x_in @ self._whiten.T - self._whiten_offset).reshape(len(x_in), -1, self.n_in)
        log_h = self._log_prior - 0.5 * np.einsum("qki,qki->qk", z, z)
        log_h -= log_h.max(axis=1, keepdims=True)
        h = np.exp(log_h)
        return h / h.sum(axis=1, keepdims=True)

    def _queries(self, x_in):
        """(queries (Q, di), whether x_in was one query). A scalar, or a (di,) vector when
        di > 1, is one query; with di == 1 a 1-D array is Q queries (a time vector)."""
        x_arr = np.asarray(x_in, dtype=float)
        single = x_arr.ndim == 0 or (x_arr.ndim == 1 and self.n_in > 1)
        return x_arr.reshape(-1, self.n_in), single

    def _component_means(self, queries):
        means = (queries @ self._stacked_regression.T).reshape(len(queries), -1, self.n_out)
        return means + self.offsets                                          # (Q, K, do)

    def _predict_one(self, x):
        """One query with d_in > 1: one affine map gives z_k/√2 and the rows
        g_k = [1, m_k(x), vec C_k]; h·g then holds Σh, Σh m and Σh vec C at once."""
        v = self._affine @ x + self._affine_offset
        z = v[:self._n_whitened]
        squared = (z * z).reshape(-1, self.n_in).sum(axis=1)
        h = np.exp(self._log_prior - squared)
        rows = v[self._n_whitened:].reshape(len(h), -1)
        first = h @ rows
        if not first[0] > 1e-250:                   # far from every component: rescale h
            log_h = self._log_prior - squared
            h = np.exp(log_h - log_h.max())
            first = h @ rows
        n_out, total = self.n_out, first[0]
        means = rows[:, 1:1 + n_out]
        cov = (first[1 + n_out:].reshape(n_out, n_out) + (means.T * h) @ means) / total
        mean = first[1:1 + n_out] / total
        cov -= mean[:, None] * mean
        return mean, cov

    def predict(self, x_in):
        """Conditional mean and covariance: one query → ((do,), (do, do)); Q → ((Q, do), (Q, do, do))."""
        if self.n_in == 1 and isinstance(x_in, (float, int)):
            return self._predict_scalar(float(x_in))
        queries, single = self._queries(x_in)
        if single:
            return self._predict_scalar(queries[0, 0]) if self.n_in == 1 else self._predict_one(queries[0])
        h = self.responsibilities(queries)                                  # (Q, K)
        component_means = self._component_means(queries)
        mean = np.einsum("qk,qko->qo", h, component_means)
        cov = (h @ self._flat_cov).reshape(-1, self.n_out, self.n_out)
        cov += np.einsum("qk,qko,qkp->qop", h, component_means, component_means)
        cov -= mean[:, :, None] * mean[:, None, :]
        return mean, cov

    def predict_mean(self, x_in):
        """Conditional mean only: one query → (do,); Q queries → (Q, do)."""
        queries, single = self._queries(x_in)
        mean = np.einsum("qk,qko->qo", self.responsibilities(queries), self._component_means(queries))
        return mean[0] if single else mean


def gmr(gmm, in_dims, out_dims):
    """GaussianMixture regression of out_dims on in_dims for `gmm` (a Gmm or anything with
    weights, means, covariances)."""
    return GmrRegressor(gmm, in_dims, out_dims)
