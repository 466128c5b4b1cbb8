"""GmmHsmm against the same model expanded into an ordinary GmmHmm over (state, elapsed)
pairs, against a GmmHmm where the durations are geometric, and EM on sequences sampled from
a known model."""

import numpy as np
import pytest

from drake_lfd.learning.hmm import GmmHmm
from drake_lfd.learning.hsmm import (GmmHsmm, gaussian_hazard, geometric_hazard, left_to_right_next_state,
                                     segment_lengths)

MAX_DURATION = 30


def emissions(rng, n_states=3, n_mixtures=2, dim=2):
    means = np.array([[[3.0 * k + rng.normal(0, 0.3), rng.normal(0, 0.5)] for _ in range(n_mixtures)]
                      for k in range(n_states)])[..., :dim]
    covariances = np.array([[np.diag(rng.uniform(0.5, 1.5, dim)) for _ in range(n_mixtures)]
                            for _ in range(n_states)])
    weights = rng.dirichlet(np.ones(n_mixtures), n_states)
    return weights, means, covariances


def gaussian_model(rng, mean=(8.0, 12.0, np.nan), std=(2.0, 3.0, np.nan)):
    return GmmHsmm.with_gaussian_durations(np.eye(3)[0], left_to_right_next_state(3), mean, std, MAX_DURATION,
                                           *emissions(rng))


def sample(model, length, rng):
    """(X (T, Dx), states (T,)) drawn from the model: durations from the hazard table."""
    states, k, elapsed = [], int(rng.choice(model.n_states, p=model.startprob)), 0
    while len(states) < length:
        states.append(k)
        if rng.random() < model.hazard[k, min(elapsed, model.max_duration - 1)]:
            k, elapsed = int(rng.choice(model.n_states, p=model.next_state[k])), 0
        else:
            elapsed += 1
    states = np.array(states)
    X = np.empty((length, model.dim))
    for t, k in enumerate(states):
        m = rng.choice(model.n_mixtures, p=model.weights[k])
        X[t] = rng.multivariate_normal(model.means[k, m], model.covariances[k, m])
    return X, states


def expanded_hmm(model):
    """The same model as an ordinary GmmHmm over K·D states (k, d) -> k·D + d."""
    k_count, d_count = model.n_states, model.max_duration
    size = k_count * d_count
    transmat = np.zeros((size, size))
    for k in range(k_count):
        for d in range(d_count):
            stay_to = k * d_count + min(d + 1, d_count - 1)
            transmat[k * d_count + d, stay_to] += 1.0 - model.hazard[k, d]
            for j in range(k_count):
                if j != k or not model.absorbing[k]:
                    transmat[k * d_count + d, j * d_count] += model.hazard[k, d] * model.next_state[k, j]
    startprob = np.zeros(size)
    startprob[::d_count] = model.startprob
    repeated = model.emissions.repeated(d_count)
    return GmmHmm(startprob, transmat, repeated.weights, repeated.means, repeated.covariances)


@pytest.fixture(scope="module")
def model_and_data():
    rng = np.random.default_rng(4)
    model = gaussian_model(rng)
    return model, [sample(model, 45, rng) for _ in range(3)]


def test_the_hsmm_equals_its_expansion_into_an_hmm_over_state_and_duration(model_and_data):
    model, data = model_and_data
    expanded = expanded_hmm(model)
    for X, _ in data:
        marginal = expanded.filter(X).reshape(len(X), model.n_states, model.max_duration).sum(axis=2)
        np.testing.assert_allclose(model.filter(X), marginal, atol=1e-9)
        np.testing.assert_allclose(model.filter_joint(X).reshape(len(X), -1), expanded.filter(X), atol=1e-9)
        smoothed = expanded.posteriors(X).reshape(len(X), model.n_states, -1).sum(axis=2)
        np.testing.assert_allclose(model.posteriors(X), smoothed, atol=1e-9)
        assert model.log_likelihood(X) == pytest.approx(expanded.log_likelihood(X), rel=1e-10)
        path, log_prob = model.viterbi(X)
        expanded_path, expanded_log_prob = expanded.viterbi(X)
        np.testing.assert_array_equal(path, expanded_path // model.max_duration)
        assert log_prob == pytest.approx(expanded_log_prob, rel=1e-10)


def test_with_geometric_durations_the_hsmm_is_the_ordinary_hmm():
    rng = np.random.default_rng(7)
    transmat = np.array([[0.9, 0.08, 0.02], [0.0, 0.85, 0.15], [0.0, 0.0, 1.0]])
    weights, means, covariances = emissions(rng)
    hmm = GmmHmm(np.eye(3)[0], transmat, weights, means, covariances)
    next_state = np.array([[0.0, 0.8, 0.2], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    hazard = np.array([geometric_hazard(a, 5) for a in np.diagonal(transmat)])
    hsmm = GmmHsmm(np.eye(3)[0], next_state, hazard, weights, means, covariances)
    X, _ = sample(hsmm, 80, rng)
    np.testing.assert_allclose(hsmm.filter(X), hmm.filter(X), atol=1e-9)
    np.testing.assert_allclose(hsmm.posteriors(X), hmm.posteriors(X), atol=1e-9)
    assert hsmm.log_likelihood(X) == pytest.approx(hmm.log_likelihood(X), rel=1e-10)
    np.testing.assert_array_equal(hsmm.viterbi(X)[0], hmm.viterbi(X)[0])
    # Closed form: in state 0 (any elapsed), the segment ends within n samples w.p. 1 - a^n.
    assert hsmm.ends_within(hsmm.starting_at(0, 3), 0, 6) == pytest.approx(1.0 - 0.9 ** 6, rel=1e-12)


def test_the_online_step_repeated_equals_the_batch_filter(model_and_data):
    model, data = model_and_data
    X = data[0][0]
    alpha, online = None, []
    for x in X:
        alpha = model.filter_step(alpha, x)
        online.append(model.state_belief(alpha))
    np.testing.assert_allclose(np.array(online), model.filter(X), atol=1e-10)


def test_the_gaussian_hazard_gives_the_discretized_gaussian_durations():
    hazard = gaussian_hazard(10.0, 2.0, 40)
    survive = np.concatenate([[1.0], np.cumprod(1.0 - hazard)])
    pmf = survive[:-1] * hazard                    # P(duration = d), d = 1..40
    d = np.arange(1, 41)
    assert pmf.sum() == pytest.approx(1.0, abs=1e-12)
    # The mass below d = 1/2 (z < -4.75, 1e-6) is dropped and renormalized: 1e-5 of shift.
    assert pmf @ d == pytest.approx(10.0, abs=1e-4)
    assert np.sqrt(pmf @ d ** 2 - (pmf @ d) ** 2) == pytest.approx(np.sqrt(4.0 + 1.0 / 12.0), rel=1e-3)


def test_em_recovers_the_durations_and_raises_the_likelihood():
    rng = np.random.default_rng(11)
    truth = GmmHsmm.with_gaussian_durations(np.eye(3)[0], left_to_right_next_state(3), (14.0, 20.0, np.nan),
                                            (2.0, 3.0, np.nan), 60, *emissions(rng))
    data = [sample(truth, 70, rng) for _ in range(40)]
    X = [x for x, _ in data]
    noisy = []   # labels off by a few samples, as a segmentation would give them
    for _, states in data:
        shifted = np.roll(states, int(rng.integers(-3, 4)))
        shifted[:3] = 0
        noisy.append(np.maximum.accumulate(shifted))
    initial = GmmHsmm.from_labels(X, noisy, 2, max_duration=60)
    fitted = initial.baum_welch(X, tol=1e-8, max_iter=30)
    trace = np.array(fitted.fit_report.log_likelihood_trace)
    assert np.all(np.diff(trace) >= -1e-6 * np.abs(trace[1:]))
    np.testing.assert_allclose(fitted.duration_mean[:2], [14.0, 20.0], atol=1.0)
    np.testing.assert_allclose(fitted.duration_std[:2], [2.0, 3.0], atol=1.0)
    accuracy = np.mean(np.concatenate([fitted.viterbi(x)[0] == s for x, s in data]))
    assert accuracy > 0.97
    held = initial.baum_welch(X, tol=1e-8, max_iter=5, update_durations=False)
    np.testing.assert_array_equal(held.hazard, initial.hazard)


def test_segment_lengths_are_the_label_runs():
    assert segment_lengths([0, 0, 1, 1, 1, 2]) == [(0, 2), (1, 3), (2, 1)]
