"""GMM-emission hidden Markov model with left-to-right topology (one state per primitive).

States are 0-based here (primitive label = state + 1). Emissions are evaluated in log space;
the forward/backward recursions are scaled (Rabiner): per sample the emission densities are
divided by their maximum over states, then α is renormalized, so nothing underflows and the
log-likelihood is Σ log c_t + Σ max_t. A state whose emission density is below e^-700 times
the best state's is floored there (this only matters for samples the model calls impossible).

Training (`GmmHmm.fit`) initializes from segmentation labels (per-state GMMs on the labelled
samples, transitions from label counts) and runs Baum–Welch over all sequences jointly. The
start distribution is fixed to state 0; transitions below the diagonal are structurally zero
(EM keeps zeros at zero, and the mask is re-applied).
"""

from dataclasses import dataclass

import numpy as np

from drake_lfd.learning.gaussian import exp_normal, log_sum_exp
from drake_lfd.learning.gmm import fit_gmm
from drake_lfd.learning.gmm_emissions import LOG_FLOOR as _LOG_FLOOR, GmmEmissions, WithGmmEmissions, \
    expectation_maximization


def left_to_right_mask(n_states):
    """True where a transition i → j is allowed (j >= i)."""
    return np.triu(np.ones((n_states, n_states), dtype=bool))


@dataclass
class HmmFitReport:
    """How Baum–Welch ended: total log-likelihood per iteration."""

    log_likelihood_trace: list
    converged: bool


class GmmHmm(WithGmmEmissions):
    """startprob (K,), transmat (K, K), weights (K, M), means (K, M, D), covariances (K, M, D, D)."""

    def __init__(self, startprob, transmat, weights, means, covariances):
        self.startprob = np.asarray(startprob, dtype=float)
        self.transmat = np.asarray(transmat, dtype=float)
        self.emissions = GmmEmissions(weights, means, covariances)
        self.fit_report = None

    # --- emissions -----------------------------------------------------------------------
    def component_log_densities(self, X):
        """log w_km + log N(x_t; μ_km, Σ_km), shape (T, K, M)."""
        return self.emissions.component_log_densities(X)

    def log_emissions(self, X):
        """log p(x_t | state k), shape (T, K)."""
        return self.emissions.log_densities(X)

    # --- recursions ----------------------------------------------------------------------
    @staticmethod
    def _scaled_emissions(log_e):
        peak = log_e.max(axis=-1, keepdims=True)
        return np.exp(np.maximum(log_e - peak, _LOG_FLOOR)), peak[..., 0]

    def _forward(self, e):
        """Scaled forward over a stack of equal-length sequences e (N, T, K) → (α̂, c).

        The loop runs over time-major copies so each step touches contiguous (N, K) rows.
        """
        e_t = np.ascontiguousarray(e.transpose(1, 0, 2))
        alpha = np.empty_like(e_t)
        scale = np.empty(e_t.shape[:2])
        transmat = self.transmat
        a = self.startprob * e_t[0]
        for t in range(len(e_t)):
            if t:
                a = alpha[t - 1] @ transmat
                a *= e_t[t]
            c = a.sum(axis=1)
            np.divide(a, c[:, None], out=alpha[t])
            scale[t] = c
        return alpha.transpose(1, 0, 2), scale.T

    def _backward(self, e, scale):
        weighted = np.ascontiguousarray((e / scale[:, :, None]).transpose(1, 0, 2))   # e_t / c_t
        beta = np.empty_like(weighted)
        beta[-1] = 1.0
        transposed = self.transmat.T.copy()
        for t in range(len(beta) - 2, -1, -1):
            np.matmul(weighted[t + 1] * beta[t + 1], transposed, out=beta[t])
        return beta.transpose(1, 0, 2)

    def _forward_one(self, X):
        e, peak = self._scaled_emissions(self.log_emissions(X))
        alpha, scale = self._forward(e[None])
        return alpha[0], scale[0], e, peak

    def log_likelihood(self, X) -> float:
        """log p(x_1..x_T) of one sequence X (T, D)."""
        _, scale, _, peak = self._forward_one(X)
        return float(np.log(scale).sum() + peak.sum())

    def filter(self, X):
        """Online (forward-filtered) state beliefs p(s_t | x_1..x_t), shape (T, K)."""
        return self._forward_one(X)[0]

    def posteriors(self, X):
        """Smoothed state posteriors p(s_t | x_1..x_T), shape (T, K)."""
        alpha, scale, e, _ = self._forward_one(X)
        gamma = alpha * self._backward(e[None], scale[None])[0]
        return gamma / gamma.sum(axis=1, keepdims=True)

    def viterbi(self, X):
        """Most probable state path (T,) (0-based) and its log-probability."""
        log_e = self.log_emissions(X)
        with np.errstate(divide="ignore"):
            log_a = np.log(self.transmat)
            delta = np.log(self.startprob) + log_e[0]
        back = np.zeros(log_e.shape, dtype=int)
        for t in range(1, len(log_e)):
            candidates = delta[:, None] + log_a
            back[t] = candidates.argmax(axis=0)
            delta = candidates[back[t], np.arange(self.n_states)] + log_e[t]
        path = np.empty(len(log_e), dtype=int)
        path[-1] = int(delta.argmax())
        for t in range(len(log_e) - 1, 0, -1):
            path[t - 1] = back[t, path[t]]
        return path, float(delta.max())

    def filter_step(self, belief, x, emission_of=None):
        """One online forward step: belief p(s_{t-1} | x_..t-1) (K,) or None at t = 0 → p(s_t | x_..t).
        emission_of (K,) ints: state k scores x with state emission_of[k]'s density (None: its own).

        Equal to `filter(X)[t]` when fed the samples one by one (same floor). A dozen small
        products on precomputed factors; no scipy, no per-call allocation of factors.
        """
        e, _ = self.emissions.scaled_density(x)
        if emission_of is not None:
            e = e[emission_of]
        a = (self.startprob if belief is None else belief @ self.transmat) * e
        return a / a.sum()

    # --- the online filter's interface (shared with GmmHsmm) --------------------------------
    @property
    def filter_state_shape(self):
        return (self.n_states,)

    def state_belief(self, belief):
        """p(s_t | x_..t) (K,) of the filter state (here the belief itself)."""
        return np.asarray(belief)

    def starting_at(self, state, elapsed):
        """The filter state certainly in `state` (0-based); `elapsed` is not tracked here."""
        return np.eye(self.n_states)[state]

    def restricted(self, belief, first):
        """The belief conditioned on the state being `first` (0-based) or later."""
        belief = np.where(np.arange(self.n_states) >= first, belief, 0.0)
        total = belief.sum()
        return belief / total if total > 0 else np.eye(self.n_states)[first]

    def ends_within(self, belief, state, steps):
        """P(state k's segment ends within the next `steps` samples | evidence so far):
        belief_k (1 - a_kk^steps), the geometric duration's closed form."""
        return float(belief[state] * (1.0 - self.transmat[state, state] ** steps))

    # --- training ------------------------------------------------------------------------
    @classmethod
    def from_labels(cls, sequences, states, n_mixtures, *, reg_covar=1e-6, seed=0):
        """Initial model from labelled sequences: per-state GMMs, transitions from label counts."""
        n_states = int(max(s.max() for s in states)) + 1
        X = np.concatenate(sequences)
        labels = np.concatenate(states)
        weights, means, covariances = [], [], []
        for k in range(n_states):
            gmm = fit_gmm(X[labels == k], n_mixtures, reg_covar=reg_covar, tol=1e-4, max_iter=100, seed=seed)
            weights.append(gmm.weights)
            means.append(gmm.means)
            covariances.append(gmm.covariances)
        counts = np.zeros((n_states, n_states))
        for s in states:
            np.add.at(counts, (s[:-1], s[1:]), 1.0)
        counts[~left_to_right_mask(n_states)] = 0.0
        counts += np.eye(n_states) * 1e-3                      # every state may persist
        transmat = counts / counts.sum(axis=1, keepdims=True)
        startprob = np.eye(n_states)[0]
        return cls(startprob, transmat, np.array(weights), np.array(means), np.array(covariances))

    @classmethod
    def fit(cls, sequences, states, n_mixtures, *, reg_covar=1e-6, tol=1e-6, max_iter=100, seed=0):
        """Label-initialized Baum–Welch over all sequences jointly (tol: relative log-likelihood)."""
        model = cls.from_labels(sequences, states, n_mixtures, reg_covar=reg_covar, seed=seed)
        return model.baum_welch(sequences, reg_covar=reg_covar, tol=tol, max_iter=max_iter)

    def baum_welch(self, sequences, *, reg_covar=1e-6, tol=1e-6, max_iter=100):
        """Runs EM from the current parameters; returns a new fitted GmmHmm (with .fit_report)."""
        mask = left_to_right_mask(self.n_states)

        def step(model, groups, X, basis):
            total, resp, xi = model._expectations(groups)
            return total, model._maximize(X, basis, resp, xi, mask, reg_covar)

        model, trace, converged = expectation_maximization(self, sequences, step, tol, max_iter)
        model.fit_report = HmmFitReport(trace, converged)
        return model

    def _expectations(self, groups):
        """E-step over groups of equal-length sequences: (log L, component resp (ΣT, K, M), ξ sums)."""
        total, resps = 0.0, []
        xi = np.zeros((self.n_states, self.n_states))
        for group in groups:
            n, t_len, d = group.shape
            log_c = self.component_log_densities(group.reshape(-1, d))
            log_e = log_sum_exp(log_c, axis=2)
            e, peak = self._scaled_emissions(log_e.reshape(n, t_len, -1))
            alpha, scale = self._forward(e)
            beta = self._backward(e, scale)
            total += float(np.log(scale).sum() + peak.sum())
            gamma = alpha * beta
            gamma /= gamma.sum(axis=2, keepdims=True)
            within = exp_normal(log_c - log_e[:, :, None])
            resps.append(gamma.reshape(-1, self.n_states)[:, :, None] * within)
            weighted_next = e[:, 1:] * beta[:, 1:] / scale[:, 1:, None]
            xi += np.einsum("nti,ntj->ij", alpha[:, :-1], weighted_next) * self.transmat
        return total, np.concatenate(resps), xi

    def _maximize(self, X, basis, resp, xi, mask, reg_covar):
        transmat = np.where(mask, xi, 0.0)
        transmat /= transmat.sum(axis=1, keepdims=True)
        emissions = self.emissions.maximized(X, resp, reg_covar, basis)
        return GmmHmm(self.startprob, transmat, emissions.weights, emissions.means, emissions.covariances)


def fit_best_single_demo(sequences, states, n_mixtures, **fit_options):
    """The thesis's variant: one GmmHmm per training demo, keeping the one whose total
    log-likelihood over ALL training sequences is highest (its own demo alone would favour
    overfitted models)."""
    best, best_score = None, -np.inf
    for sequence, labels in zip(sequences, states):
        model = GmmHmm.fit([sequence], [labels], n_mixtures, **fit_options)
        score = sum(model.log_likelihood(s) for s in sequences)
        if score > best_score:
            best, best_score = model, score
    return best
