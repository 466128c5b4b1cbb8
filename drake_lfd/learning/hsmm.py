"""Explicit-duration (hidden semi-Markov) model with GMM emissions, left-to-right.

A state k lasts a random number of samples d >= 1 drawn from its duration model, then hands
over to a later state j with probability next_state[k, j]; an absorbing state (next_state[k, k]
= 1) lasts for ever. The duration model enters as a hazard table: hazard[k, d-1] = P(the
segment ends after exactly d samples | it has lasted d), for d = 1 .. D (`max_duration`); from
D samples on the hazard is held at hazard[k, D-1], so the last bin means "D or more" and a
geometric duration (constant hazard 1 - a_kk) is exact: the model then equals the ordinary
GmmHmm whose self-transition is a_kk. Parametric durations as in pbdlib's HSMM: a Gaussian over
d (truncated to d >= 1) per state, `gaussian_hazard`.

The recursions run over the pairs (state k, elapsed d). The online step (`filter_step`, the
switcher's) carries α_t(k, d) = p(s_t = k, in it for d+1 samples | x_1..t), normalized per
sample, in the linear domain (as the ordinary GmmHmm carries its belief):
    leave_k  = Σ_d α(k, d) h(k, d)
    α'(j, 0) = Σ_k leave_k next_state[k, j]                       (a new segment starts)
    α'(k, d+1) = α(k, d) (1 - h(k, d)), the last bin also keeping its own mass
    α' *= p(x_t | k) / max_k p(x_t | k), renormalized.
The prediction conserves mass and the densities are floored at e^-700 of their peak, so the
normalizer stays a normal float; bins below 1e-308 underflow to 0, which no sum can notice.
The batch forward-backward (offline filtering, posteriors, EM) is the same recursion in the
scaled linear domain (Rabiner's scaling: no exp or log per step); `viterbi` is the max-product
in log space over the same lattice; `baum_welch` (EM over all sequences):
the emissions from the state posteriors, the next-state table from the expected hand-overs,
and, unless held, each non-absorbing state's Gaussian duration from the expected segment
ends (a segment still running at a sequence's end is censored and not counted).

States are 0-based (primitive = state + 1).
"""

from dataclasses import dataclass

import numpy as np

from drake_lfd.learning.gaussian import exp_normal, log_sum_exp
from drake_lfd.learning.gmm import fit_gmm
from drake_lfd.learning.gmm_emissions import LOG_FLOOR, GmmEmissions, WithGmmEmissions, expectation_maximization

# The least duration spread a Gaussian duration model may have, samples.
MIN_DURATION_STD = 1.0


def _log(values):
    with np.errstate(divide="ignore"):
        return np.log(values)


def gaussian_hazard(mean, std, max_duration):
    """(D,) hazard of a Gaussian duration N(mean, std²) over d = 1, 2, ... (samples),
    truncated to d >= 1: h(d) = P(d) / P(>= d), from the survival function in log space (no
    0/0 far in the tail)."""
    from scipy import stats  # here: scipy.stats takes ~0.5 s to import, and `drake-lfd --help` needs none of it

    d = np.arange(1, max_duration + 1, dtype=float)
    dist = stats.norm(mean, max(std, MIN_DURATION_STD))
    # Discretized: duration d covers (d - 1/2, d + 1/2]; the mass below 1/2 is dropped.
    log_survive_before = dist.logsf(d - 0.5)       # P(duration >= d)
    log_survive_after = dist.logsf(d + 0.5)        # P(duration > d)
    hazard = -np.expm1(log_survive_after - log_survive_before)
    return np.clip(np.nan_to_num(hazard, nan=1.0), 0.0, 1.0)


def geometric_hazard(stay_probability, max_duration):
    """(D,) the constant hazard 1 - a of a geometric duration (an ordinary HMM's self-loop a)."""
    return np.full(max_duration, 1.0 - float(stay_probability))


def left_to_right_next_state(n_states):
    """next_state of a chain 0 -> 1 -> ... -> K-1, the last state absorbing."""
    table = np.zeros((n_states, n_states))
    table[np.arange(n_states - 1), np.arange(1, n_states)] = 1.0
    table[-1, -1] = 1.0
    return table


def segment_lengths(states):
    """[(state, length)] of the runs of equal labels in one label sequence (0-based)."""
    states = np.asarray(states)
    edges = np.flatnonzero(np.diff(states)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(states)]])
    return [(int(states[s]), int(e - s)) for s, e in zip(starts, ends)]


@dataclass
class HsmmFitReport:
    """How EM ended: total log-likelihood per iteration."""

    log_likelihood_trace: list
    converged: bool


class GmmHsmm(WithGmmEmissions):
    """startprob (K,); next_state (K, K) the hand-over at a segment's end (zero diagonal except
    absorbing rows, zero below the diagonal); hazard (K, D) per state and elapsed samples;
    weights (K, M), means (K, M, Dx), covariances (K, M, Dx, Dx) the emissions."""

    def __init__(self, startprob, next_state, hazard, weights, means, covariances):
        self.startprob = np.asarray(startprob, dtype=float)
        self.next_state = np.asarray(next_state, dtype=float)
        self.absorbing = np.isclose(np.diagonal(self.next_state), 1.0)
        self.hazard = np.where(self.absorbing[:, None], 0.0, np.asarray(hazard, dtype=float))
        self.emissions = GmmEmissions(weights, means, covariances)
        self.fit_report = None
        self._log_start = _log(self.startprob)
        self._log_end = _log(self.hazard)
        self._log_stay = _log(1.0 - self.hazard)
        self.stay = 1.0 - self.hazard
        self._stay_head, self._stay_last = self.stay[:, :-1], self.stay[:, -1]
        self.handover = np.where(self.absorbing[:, None], 0.0, self.next_state)   # at a segment's end
        self._log_next = _log(self.handover)
        self._ending_cache = {}

    max_duration = property(lambda self: self.hazard.shape[1])

    def duration_pmf(self):
        """(K, D) P(a segment of k lasts d = 1..D samples), the last bin "D or more"."""
        survive = np.concatenate([np.ones((self.n_states, 1)), np.cumprod(1.0 - self.hazard, axis=1)], axis=1)
        pmf = survive[:, :-1] * self.hazard
        pmf[:, -1] += survive[:, -1]
        return pmf

    @property
    def duration_mean(self):
        """(K,) mean duration of each state, samples (nan for absorbing states)."""
        d = np.arange(1, self.max_duration + 1)
        return np.where(self.absorbing, np.nan, self.duration_pmf() @ d)

    @property
    def duration_std(self):
        """(K,) duration standard deviation of each state, samples (nan for absorbing states)."""
        d = np.arange(1, self.max_duration + 1)
        pmf = self.duration_pmf()
        variance = pmf @ d ** 2 - (pmf @ d) ** 2
        return np.where(self.absorbing, np.nan, np.sqrt(np.maximum(variance, 0.0)))

    @classmethod
    def with_gaussian_durations(cls, startprob, next_state, duration_mean, duration_std, max_duration,
                                weights, means, covariances):
        """A model whose non-absorbing states last N(mean, std²) samples."""
        mean = np.asarray(duration_mean, dtype=float)
        std = np.maximum(np.asarray(duration_std, dtype=float), MIN_DURATION_STD)
        absorbing = np.isclose(np.diagonal(np.asarray(next_state, dtype=float)), 1.0)
        hazard = np.array([np.zeros(max_duration) if a else gaussian_hazard(m, s, max_duration)
                           for a, m, s in zip(absorbing, mean, std)])
        return cls(startprob, next_state, hazard, weights, means, covariances)

    # --- the lattice ----------------------------------------------------------------------
    def initial_alpha(self):
        """α before any sample: every state at elapsed 0 with its start probability (the first
        `filter_step` adds the first sample's evidence only)."""
        alpha = np.zeros((self.n_states, self.max_duration))
        alpha[:, 0] = self.startprob
        return alpha

    def _predict(self, alpha):
        """p(s_t, d_t | x_..t-1) (K, D) from the normalized α_{t-1} (K, D)."""
        out = np.empty_like(alpha)
        out[:, 0] = (alpha * self.hazard).sum(axis=-1) @ self.handover
        np.multiply(alpha[:, :-1], self._stay_head, out=out[:, 1:])
        out[:, -1] += alpha[:, -1] * self._stay_last
        return out

    # Batch recursions (EM, offline filtering) in the scaled linear domain (Rabiner): the
    # emissions divided by their per-sample maximum, α renormalized per sample, β scaled by the
    # same constants; no exp or log per step. The online step stays in log space.
    def _scaled_emissions(self, log_e):
        peak = log_e.max(axis=-1, keepdims=True)
        return np.exp(np.maximum(log_e - peak, LOG_FLOOR)), peak[..., 0]

    def _forward(self, e):
        """Over a stack of equal-length sequences of scaled emissions e (N, T, K): α̂ (N, T, K, D),
        each sample's normalized p(s_t, d_t | x_..t), and the scale c (N, T)."""
        n, t_len, k = e.shape
        alpha = np.empty((n, t_len, k, self.max_duration))
        scale = np.empty((n, t_len))
        stay, end, after_end = self.stay, self.hazard, self.handover
        a = np.zeros((n, k, self.max_duration))
        a[:, :, 0] = self.startprob * e[:, 0]
        for t in range(t_len):
            if t:
                previous = alpha[:, t - 1]
                a = np.empty_like(previous)
                a[..., 0] = (previous * end).sum(axis=-1) @ after_end
                a[..., 1:] = previous[..., :-1] * stay[:, :-1]
                a[..., -1] += previous[..., -1] * stay[:, -1]
                a *= e[:, t, :, None]
            c = a.sum(axis=(1, 2))
            alpha[:, t] = a / c[:, None, None]
            scale[:, t] = c
        return alpha, scale

    def _backward(self, e, scale):
        """β̂ (N, T, K, D): p(x_t+1..T | s_t, d_t) over the product of the later scales."""
        n, t_len, k = e.shape
        beta = np.empty((n, t_len, k, self.max_duration))
        beta[:, -1] = 1.0
        stay, end, after_end = self.stay, self.hazard, self.handover
        for t in range(t_len - 2, -1, -1):
            after = beta[:, t + 1] * e[:, t + 1, :, None]                   # (N, K, D) at t+1
            start_next = after[..., 0] @ after_end.T                           # (N, K)
            b = np.empty_like(after)
            b[..., :-1] = stay[:, :-1] * after[..., 1:]
            b[..., -1] = stay[:, -1] * after[..., -1]
            b += end * start_next[..., None]
            beta[:, t] = b / scale[:, t + 1, None, None]
        return beta

    def _batch(self, X):
        """(α̂, c, e, peak) of one sequence X (T, Dx)."""
        e, peak = self._scaled_emissions(self.emissions.log_densities(X)[None])
        alpha, scale = self._forward(e)
        return alpha, scale, e, peak

    # --- inference ------------------------------------------------------------------------
    def log_likelihood(self, X) -> float:
        """log p(x_1..x_T) of one sequence X (T, Dx)."""
        _, scale, _, peak = self._batch(X)
        return float(np.log(scale).sum() + peak.sum())

    def filter_joint(self, X):
        """p(s_t = k, elapsed d+1 | x_1..t), shape (T, K, D)."""
        return self._batch(X)[0][0]

    def filter(self, X):
        """Online state beliefs p(s_t | x_1..t), shape (T, K)."""
        return self.filter_joint(X).sum(axis=-1)

    def posteriors(self, X):
        """Smoothed state posteriors p(s_t | x_1..x_T), shape (T, K)."""
        alpha, scale, e, _ = self._batch(X)
        gamma = (alpha * self._backward(e, scale))[0].sum(axis=-1)
        return gamma / gamma.sum(axis=1, keepdims=True)

    def filter_step(self, alpha, x, emission_of=None):
        """One online forward step: the normalized α (K, D) of the samples so far, or None before
        the first -> α after x (Dx,). Equal to filter_joint(X)[t] fed sample by sample.
        emission_of (K,) ints: state k scores x with state emission_of[k]'s density (None: its own)."""
        e, _ = self.emissions.scaled_density(np.asarray(x, dtype=float))
        if emission_of is not None:
            e = e[emission_of]
        joint = self.initial_alpha() if alpha is None else self._predict(np.asarray(alpha))
        joint *= e[:, None]
        joint /= joint.sum()
        return joint

    @property
    def filter_state_shape(self):
        return (self.n_states, self.max_duration)

    def state_belief(self, alpha):
        """p(s_t = k | x_..t) (K,) of a normalized α."""
        return np.asarray(alpha).sum(axis=-1)

    def restricted(self, alpha, first):
        """The normalized α conditioned on the state being `first` (0-based) or later."""
        alpha = np.array(alpha, dtype=float)
        alpha[:first] = 0.0
        total = alpha.sum()
        if total > 0:
            alpha /= total
            return alpha
        return self.starting_at(first, 1)

    def ends_within(self, alpha, state, steps):
        """P(state k's segment ends within the next `steps` samples, given the evidence so far
        and no more), (0..1): Σ_d α(k, d) (1 - S_k(d + steps) / S_k(d)) with the hazards'
        survival products; 0 when state k is not current."""
        return float(np.asarray(alpha)[state] @ self._ending_within(state, steps))

    def _ending_within(self, state, steps):
        """(D,) 1 - S_k(d + steps) / S_k(d) for every elapsed index d, the last bin held (memoized:
        the switcher asks for the same `steps` every tick)."""
        key = (state, steps)
        if key not in self._ending_cache:
            d = np.arange(self.max_duration)
            index = np.minimum(d[:, None] + np.arange(steps)[None, :], self.max_duration - 1)
            self._ending_cache[key] = -np.expm1(self._log_stay[state][index].sum(axis=1))
        return self._ending_cache[key]

    def starting_at(self, state, elapsed):
        """A normalized α: certainly in `state` (0-based), in it for `elapsed` samples (>= 1)."""
        alpha = np.zeros((self.n_states, self.max_duration))
        alpha[state, min(max(int(elapsed), 1), self.max_duration) - 1] = 1.0
        return alpha

    def viterbi(self, X):
        """Most probable state path (T,) (0-based) and its log-probability."""
        log_e = self.emissions.log_densities(X)
        k, dmax = self.n_states, self.max_duration
        delta = np.full((k, dmax), -np.inf)
        delta[:, 0] = self._log_start + log_e[0]
        back = np.zeros((len(log_e), k, dmax), dtype=int)      # flat index k * D + d of the predecessor
        flat = np.arange(k * dmax).reshape(k, dmax)
        for t in range(1, len(log_e)):
            new = np.full((k, dmax), -np.inf)
            ending = (delta + self._log_end).reshape(-1)                       # (K·D,)
            candidates = ending[:, None] + np.repeat(self._log_next, dmax, axis=0)   # (K·D, K)
            best = candidates.argmax(axis=0)
            new[:, 0] = candidates[best, np.arange(k)]
            back[t, :, 0] = best
            stay = delta + self._log_stay
            new[:, 1:] = stay[:, :-1]
            back[t, :, 1:] = flat[:, :-1]
            keep_last = stay[:, -1] > new[:, -1]
            new[keep_last, -1] = stay[keep_last, -1]
            back[t, keep_last, -1] = flat[keep_last, -1]
            delta = new + log_e[t][:, None]
        index = int(delta.argmax())
        log_prob = float(delta.reshape(-1)[index])
        path = np.empty(len(log_e), dtype=int)
        for t in range(len(log_e) - 1, -1, -1):
            path[t] = index // dmax
            index = back[t].reshape(-1)[index]
        return path, log_prob

    # --- training -------------------------------------------------------------------------
    @classmethod
    def from_labels(cls, sequences, states, n_mixtures, *, max_duration, durations=None, reg_covar=1e-6,
                    seed=0):
        """Initial left-to-right model from labelled sequences: per-state GMMs on the labelled
        samples; Gaussian durations from the label runs, or from `durations` (a list per state of
        segment lengths in samples) when the labels' own runs are not the real ones (e.g. after
        time alignment)."""
        n_states = int(max(s.max() for s in states)) + 1
        X = np.concatenate(sequences)
        labels = np.concatenate(states)
        gmms = [fit_gmm(X[labels == k], n_mixtures, reg_covar=reg_covar, tol=1e-4, max_iter=100, seed=seed)
                for k in range(n_states)]
        if durations is None:
            durations = [[] for _ in range(n_states)]
            for s in states:
                for k, length in segment_lengths(s)[:-1]:   # the last run is cut by the sequence's end
                    durations[k].append(length)
        mean = np.array([np.mean(d) if len(d) else np.nan for d in durations])
        std = np.array([np.std(d) if len(d) else np.nan for d in durations])
        return cls.with_gaussian_durations(np.eye(n_states)[0], left_to_right_next_state(n_states), mean, std,
                                           max_duration, np.array([g.weights for g in gmms]),
                                           np.array([g.means for g in gmms]), np.array([g.covariances for g in gmms]))

    def baum_welch(self, sequences, *, reg_covar=1e-6, tol=1e-6, max_iter=100, update_durations=True):
        """EM from the current parameters over all sequences jointly; returns a new fitted
        GmmHsmm (with .fit_report). update_durations=False holds the duration models (and the
        hazard table) as they are."""
        def step(model, groups, X, basis):
            total, resp, hand_overs, ends = model._expectations(groups)
            return total, model._maximize(X, basis, resp, hand_overs, ends, reg_covar, update_durations)

        model, trace, converged = expectation_maximization(self, sequences, step, tol, max_iter)
        model.fit_report = HsmmFitReport(trace, converged)
        return model

    def _expectations(self, groups):
        """E-step: (log L, component responsibilities (ΣT, K, M), expected hand-overs (K, K),
        expected segment ends (K, D) by duration)."""
        total, resps = 0.0, []
        hand_overs = np.zeros((self.n_states, self.n_states))
        ends = np.zeros((self.n_states, self.max_duration))
        for group in groups:
            n, t_len, dim = group.shape
            log_comp = self.emissions.component_log_densities(group.reshape(-1, dim))
            log_e_flat = log_sum_exp(log_comp, axis=2)
            e, peak = self._scaled_emissions(log_e_flat.reshape(n, t_len, -1))
            alpha, scale = self._forward(e)
            beta = self._backward(e, scale)
            total += float(np.log(scale).sum() + peak.sum())
            gamma = (alpha * beta).sum(axis=-1)                               # (N, T, K)
            gamma /= gamma.sum(axis=-1, keepdims=True)
            within = exp_normal(log_comp - log_e_flat[:, :, None])
            resps.append(gamma.reshape(-1, self.n_states)[:, :, None] * within)
            # A segment of k ends at t with elapsed d and j starts at t+1.
            start_next = e[:, 1:] * beta[:, 1:, :, 0] / scale[:, 1:, None]       # (N, T-1, K)
            ending = alpha[:, :-1] * self.hazard                                # (N, T-1, K, D)
            hand_overs += np.einsum("ntk,kj,ntj->kj", ending.sum(axis=-1), self.handover, start_next)
            to_any = start_next @ self.handover.T                               # (N, T-1, K)
            ends += np.einsum("ntkd,ntk->kd", ending, to_any)
        return total, np.concatenate(resps), hand_overs, ends

    def _maximize(self, X, basis, resp, hand_overs, ends, reg_covar, update_durations):
        emissions = self.emissions.maximized(X, resp, reg_covar, basis)
        next_state = np.where(np.triu(np.ones_like(hand_overs), 1) > 0, hand_overs, 0.0)
        totals = next_state.sum(axis=1, keepdims=True)
        next_state = np.where(totals > 0, next_state / np.where(totals > 0, totals, 1.0), self.next_state)
        next_state[self.absorbing] = self.next_state[self.absorbing]
        args = (emissions.weights, emissions.means, emissions.covariances)
        if not update_durations:
            return GmmHsmm(self.startprob, next_state, self.hazard, *args)
        d = np.arange(1, self.max_duration + 1, dtype=float)
        counts = ends.sum(axis=1)
        safe = np.where(counts > 0, counts, 1.0)
        mean = np.where(counts > 0, ends @ d / safe, self.duration_mean)
        std = np.where(counts > 0, np.sqrt(np.maximum(ends @ d ** 2 / safe - mean ** 2, 0.0)), self.duration_std)
        return GmmHsmm.with_gaussian_durations(self.startprob, next_state, mean, std, self.max_duration, *args)
