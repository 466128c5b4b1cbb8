"""Which primitive is running: the skill's HMM forward-filtered online on the sensed wrench.
Pure numpy (the wrench pipeline is execution.wrench_features), no Drake;
`systems.primitive_switcher.PrimitiveSwitcher` is its LeafSystem.

Every filter tick, `switcher_step`:
1. Settle: before `settle_s` seconds the inputs are ignored and the state is kept (before its
   first sample a sensor driver, and the simulated plant before its first step, reports zeros).
2. Tare and shift: the sensor wrench F_S_S is tared of the tool's weight at the sensor's
   orientation R_WS = R_WT R_TS (R_WT of the measured tool pose, W's z up) and shifted to T
   (OnlineWrenchFeatures.tool_wrench).
3. Low-pass: one causal Butterworth step with the carried filter state
   (OnlineWrenchFeatures.filter_step); with `prefiltered` the input was low-passed upstream
   (systems.wrench_filter) and is taken as it is, the filter state untouched.
4. Every `ticks_per_step` ticks (every tick if prefiltered; the first at tick 0) one HMM
   forward step on the filtered wrench's features (GmmHmm.filter_step), the first from the
   HMM's start probabilities. On the step where the supervisor's mode turns to RETRY (it was
   not RETRY at the previous step), the belief is first reset to primitive 1: the scoop
   backs off and must find contact again.

The outputs are functions of the state alone (`switcher_outputs`): the belief, the active
primitive (its argmax, 1-based) and the filtered tool wrench.
"""

from typing import NamedTuple

import numpy as np

from drake_lfd.errors import ConfigError
from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.execution.wrench_features import OnlineWrenchFeatures


class SwitcherRules(NamedTuple):
    """ticks_per_step: filter ticks per HMM step (>= 1); prefiltered: the wrench comes
    low-passed (every tick is a step); settle_s (s): nothing is read before this time."""
    ticks_per_step: int = 1
    prefiltered: bool = False
    settle_s: float = 0.0


class SwitcherModel(NamedTuple):
    """What the rules read from the skill (`switcher_model` makes it): the online wrench
    pipeline, the HMM (n_states, startprob, filter_step) and R_TS (3, 3) the sensor's
    orientation in T."""
    wrench: OnlineWrenchFeatures
    hmm: object
    R_TS: np.ndarray


class SwitcherState(NamedTuple):
    """filter_state (OnlineWrenchFeatures.filter_state_size,): the low-pass's; wrench_T (6,)
    the last filtered tool wrench, N and N*m; belief (K,) p(primitive | wrench so far);
    tick: filter ticks read so far; last_mode: the SupervisorMode read at the last HMM step.

    As Drake discrete state groups (`as_groups`, `from_groups`): filter_state, wrench_T,
    belief, [tick, last_mode].
    """
    filter_state: np.ndarray
    wrench_T: np.ndarray
    belief: np.ndarray
    tick: int = 0
    last_mode: int = SupervisorMode.RUN

    def as_groups(self):
        return (self.filter_state, self.wrench_T, self.belief, np.array([self.tick, self.last_mode], dtype=float))

    @classmethod
    def from_groups(cls, filter_state, wrench_T, belief, counters):
        return cls(np.array(filter_state, dtype=float), np.array(wrench_T, dtype=float),
                   np.array(belief, dtype=float), int(counters[0]), int(counters[1]))


class SwitcherInputs(NamedTuple):
    """One tick's inputs: time (s); F_S_S (6,) the sensor wrench [Fx Fy Fz Tx Ty Tz] in S, N
    and N*m (low-passed if the rules say prefiltered); R_WT (3, 3) the measured tool
    orientation; mode: SupervisorMode."""
    time: float
    F_S_S: np.ndarray
    R_WT: np.ndarray
    mode: int = SupervisorMode.RUN


class SwitcherOutputs(NamedTuple):
    """primitive: the active primitive 1, 2, 3 (argmax of the belief); belief (K,); wrench_T
    (6,) the tared, filtered wrench about T in T, N and N*m."""
    primitive: int
    belief: np.ndarray
    wrench_T: np.ndarray


def filter_ticks(period, filter_rate_hz):
    """Filter ticks per HMM step of `period` s at `filter_rate_hz`; ConfigError unless whole."""
    ticks = round(period * filter_rate_hz)
    # Recorded stamps (epoch seconds) carry ~0.2 us of jitter: 1 % of a tick is "whole".
    if ticks < 1 or abs(ticks - period * filter_rate_hz) > 0.01:
        raise ConfigError(f"PrimitiveSwitcher: period {period} s must be a whole number of filter "
                          f"ticks at {filter_rate_hz} Hz")
    return int(ticks)


def switcher_model(skill, filter_rate_hz, tare_tool_weight=True):
    """The SwitcherModel of a Skill (hmm, X_ST, features, preprocessing) with its low-pass
    designed for `filter_rate_hz`."""
    return SwitcherModel(OnlineWrenchFeatures(skill, filter_rate_hz, tare_tool_weight), skill.hmm,
                         np.asarray(skill.X_ST, dtype=float)[:3, :3].T)


def initial_state(model):
    """Before the first tick: filter at rest, zero wrench, the HMM's start probabilities."""
    return SwitcherState(model.wrench.initial_filter_state(), np.zeros(6),
                         np.array(model.hmm.startprob, dtype=float))


def active_primitive(belief):
    """The most probable primitive, 1-based."""
    return int(np.argmax(belief)) + 1


def switcher_outputs(state):
    """The SwitcherOutputs of a state (what the LeafSystem's output ports read)."""
    return SwitcherOutputs(active_primitive(state.belief), state.belief, state.wrench_T)


def switcher_step(rules, model, state, inputs):
    """One filter tick (module doc, 1-4): (new SwitcherState, its SwitcherOutputs)."""
    if inputs.time < rules.settle_s:
        return state, switcher_outputs(state)
    wrench_T = model.wrench.tool_wrench(inputs.F_S_S, inputs.R_WT @ model.R_TS)
    if rules.prefiltered:
        filtered, filter_state = wrench_T, state.filter_state   # tared at the current pose
    else:
        filtered, filter_state = model.wrench.filter_step(wrench_T, state.filter_state)
    tick = state.tick
    if not rules.prefiltered and tick % rules.ticks_per_step:
        state = state._replace(filter_state=filter_state, wrench_T=filtered, tick=tick + 1)
        return state, switcher_outputs(state)
    belief = None if tick == 0 else state.belief
    if inputs.mode == SupervisorMode.RETRY and state.last_mode != SupervisorMode.RETRY:
        belief = np.eye(model.hmm.n_states)[0]
    belief = model.hmm.filter_step(belief, model.wrench(filtered))
    state = SwitcherState(filter_state, filtered, belief, tick + 1, int(inputs.mode))
    return state, switcher_outputs(state)
