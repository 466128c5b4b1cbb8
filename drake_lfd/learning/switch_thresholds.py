"""When the switcher decides: the online decision rule, and its thresholds learned on the
training demos.

The rule (`decision_step`, run by execution/switcher.py every HMM step): one forward step of
the skill's model (GmmHsmm or GmmHmm), then primitive j+1 starts (the decision latches upwards,
one primitive per step) once the belief of having reached it, P(state >= j | wrench so far), is
at least thresholds[j-1] (and the caller allows it: the controller's contact force guard). The
model is then conditioned on the decision (the states before the decided primitive get no
mass): the controller executes that primitive now, and a belief drifting back into the
approach would leave the pending decision to a state that can no longer be.

Two kinds of boundary (`COMMANDED`): contact comes by itself (the approach runs into the stack
whatever the controller decides), so its evidence is the wrench; the lift does not: the
controller holds the slide until it decides to lift, and a lift's wrench cannot appear before
that. While such a decision is pending, the later states score each sample with the current
state's density (evidence-neutral between them), so their belief is the duration model's:
when the slide, begun at the sensed contact, would have ended.

The thresholds are chosen in turn (the contact's, then the lift's given it) from
THRESHOLD_GRID by one criterion: the least mean absolute error, in samples, between the rule's
decision and the labelled boundary over the training demos (a demo where the decision never
comes counts the rest of its length). Ties go to the threshold nearest 1/2 (the most probable
primitive's own switch: the most margin for evidence either way); with a `tolerance` (samples),
every threshold whose error is within it of the least is tied.
"""

import functools
from typing import NamedTuple, Optional

import numpy as np

THRESHOLD_GRID = tuple(float(v) for v in np.round(np.arange(0.05, 0.951, 0.05), 2))
# Per boundary (1 -> 2, 2 -> 3): does the next primitive's wrench appear only once the
# controller switches to it?
COMMANDED = (False, True)


class DecisionState(NamedTuple):
    """filter_state: the model's (None before the first sample); decided: primitive 1..K;
    pending: the belief the last step compared with the pending threshold (0 once all are
    decided)."""
    filter_state: Optional[np.ndarray] = None
    decided: int = 1
    pending: float = 0.0


class ThresholdChoice(NamedTuple):
    """thresholds (K-1,); errors (K-1,) the chosen thresholds' mean absolute decision error,
    samples; grid_errors (K-1, len(grid)) every candidate's."""
    thresholds: np.ndarray
    errors: np.ndarray
    grid_errors: np.ndarray


@functools.lru_cache(maxsize=None)
def emission_map(n_states, decided, commanded=COMMANDED):
    """(K,) the density each state scores a sample with while `decided` is current: the later
    states take the current one's when the pending decision is commanded; None: their own.
    Memoized (every decision step asks), so read-only."""
    if decided >= n_states or not commanded[decided - 1]:
        return None
    states = np.arange(n_states)
    states[decided:] = decided - 1
    states.setflags(write=False)
    return states


def decision_step(model, thresholds, state, x, commanded=COMMANDED, may_decide=True):
    """One sample x (Dx,) of features: the next DecisionState (module doc). may_decide=False
    holds the decided primitive where it is (the filter still steps)."""
    n_states = model.n_states
    filter_state = model.filter_step(state.filter_state, x, emission_map(n_states, state.decided, commanded))
    decided = state.decided
    pending = float(model.state_belief(filter_state)[decided:].sum()) if decided < n_states else 0.0
    if may_decide and decided < n_states and pending >= thresholds[decided - 1]:
        decided += 1
    if decided > 1:
        filter_state = model.restricted(filter_state, decided - 1)
    return DecisionState(filter_state, decided, pending)


def decisions(model, thresholds, X, commanded=COMMANDED):
    """(T,) decided primitive after each sample of X (T, Dx), and (T,) the belief of reaching
    the primitive after the one decided before the sample (the value its threshold is compared
    with; 0 once all are decided)."""
    state, decided, pending = DecisionState(), [], []
    for x in X:
        state = decision_step(model, thresholds, state, x, commanded)
        decided.append(state.decided)
        pending.append(state.pending)
    return np.array(decided), np.array(pending)


def _first(condition, start=0):
    hits = np.flatnonzero(condition[start:])
    return start + int(hits[0]) if len(hits) else None


def _boundary_error(at, boundary, length):
    return abs((length if at is None else at) - (length if boundary is None else boundary))


def decision_errors(model, thresholds, sequences, labels, commanded=COMMANDED):
    """(N, K-1) |decision - labelled boundary| in samples per demo and boundary."""
    rows = []
    for X, label in zip(sequences, labels):
        decided, _ = decisions(model, thresholds, X, commanded)
        label = np.asarray(label)
        rows.append([_boundary_error(_first(decided >= j), _first(label >= j), len(label))
                     for j in range(2, model.n_states + 1)])
    return np.array(rows, dtype=float)


def learn_thresholds(model, sequences, labels, commanded=COMMANDED, grid=THRESHOLD_GRID, tolerance=0.0):
    """ThresholdChoice for `model` from the training demos' features (T, Dx) and labels (T,)
    (1-based). One pass per demo and boundary: the belief of the pending primitive, with the
    earlier boundaries decided at their chosen thresholds and this one never. `tolerance`:
    samples of mean error within which thresholds tie (module doc)."""
    n_states = model.n_states
    chosen = np.full(n_states - 1, np.inf)
    grid_errors = np.empty((n_states - 1, len(grid)))
    for boundary in range(n_states - 1):
        primitive = boundary + 2
        traces = []
        for X, label in zip(sequences, labels):
            decided, pending = decisions(model, chosen, X, commanded)
            waiting = np.concatenate([[1], decided[:-1]]) == primitive - 1    # decided before the sample
            traces.append((np.where(waiting, pending, 0.0), _first(np.asarray(label) >= primitive), len(label)))
        for i, value in enumerate(grid):
            grid_errors[boundary, i] = np.mean([_boundary_error(_first(trace >= value), truth, length)
                                                for trace, truth, length in traces])
        best = grid_errors[boundary].min()
        ties = [v for v, e in zip(grid, grid_errors[boundary]) if e <= best + max(tolerance, 1e-12)]
        chosen[boundary] = min(ties, key=lambda v: abs(v - 0.5))
    errors = decision_errors(model, chosen, sequences, labels, commanded).mean(axis=0)
    return ThresholdChoice(chosen, errors, grid_errors)
