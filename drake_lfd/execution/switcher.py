"""Which primitive runs: the skill's switcher (GmmHsmm or GmmHmm) filtered online on the
sensed wrench, and its decisions. Pure numpy (the wrench pipeline is execution.wrench_features,
the decision rule learning.switch_thresholds), no Drake; `systems.primitive_switcher.
PrimitiveSwitcher` is its LeafSystem.

Every filter tick, `switcher_update` (the new state; `switcher_step` adds its outputs):
1. Settle: before `settle_s` seconds the inputs are ignored and the state is kept (before its
   first sample a sensor driver, and the simulated plant before its first step, reports zeros).
2. Tare and shift: the sensor wrench F_S_S is tared of the tool's weight at the sensor's
   orientation R_WS = R_WT R_TS (R_WT of the measured tool pose, W's z up), and of its
   inertial load (m a_WGcm, I alpha) when the skill's was, and shifted to T
   (OnlineWrenchFeatures.tool_wrench). The start tare: over the first `tare_ticks` ticks read
   (the tool at rest in free space, before the skill moves) the load-free wrench's mean is the
   sensor's own offset, and it is subtracted from every tick on (wrench_features.start_tare:
   components below the least offsets are left alone); during those ticks the running mean
   is subtracted, so the model never sees the offset.
3. Low-pass: one causal Butterworth step with the carried filter state
   (OnlineWrenchFeatures.filter_step); with `prefiltered` the input was low-passed upstream
   (systems.wrench_filter) and is taken as it is, the filter state untouched.
4. Every `ticks_per_step` ticks (every tick if prefiltered; the first at tick 0) one decision
   step (learning.switch_thresholds.decision_step): a forward step of the model on the
   filtered wrench's features, then the decided primitive moves up by one once the belief of
   having reached the next one is at least the skill's learned threshold (the lift's, a
   commanded switch, from the duration model while the slide is held). The contact force
   guard (a named safety guard, `contact_force` N, 0 = off) holds the contact decision back
   while the blade is not pushed up by that much (`guarding` says so): the approach's end
   decelerates the tool, and its inertial wrench, in the pitch torque the demos teach tight
   (std 0.04 N*m), can look like the slide's. The fingers close (`closing`, latched) once the
   model expects the commanded switch within `close_lead_steps` with at least that
   threshold's probability, or it is decided.
5. Retry: on the step where the supervisor's mode turns to RETRY, and for `lockout_steps`
   steps after it (the scoop backs off and blends back onto the approach: what it touches
   then is not the contact), the model restarts in primitive 1 at the approach's phase the
   sequencer restarts at (`restart_elapsed_steps`, advancing), undecided and open.

The outputs are functions of the state alone (`switcher_outputs`): the decided primitive, the
belief p(primitive | wrench so far), closing and the filtered tool wrench.
"""

import functools
from typing import NamedTuple, Optional

import numpy as np

from drake_lfd.errors import ConfigError
from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.execution.wrench_features import OnlineWrenchFeatures, start_tare
from drake_lfd.learning.switch_thresholds import COMMANDED, DecisionState, decision_step


class SwitcherRules(NamedTuple):
    """ticks_per_step: filter ticks per decision step (>= 1); prefiltered: the wrench comes
    low-passed (every tick is a step); settle_s (s): nothing is read before this time;
    restart_elapsed_steps: the approach's elapsed steps where a retry restarts it;
    lockout_steps: steps after a retry's start during which the model stays restarted;
    push_steps: of those, the first ones a push back takes before the approach restarts (a
    retry after a decided slide; any other retry starts its lockout that far in);
    close_lead_steps: how far ahead the fingers' closing looks, steps; tare_ticks: ticks the
    start tare averages (0 = no tare); tare_least_force (N), tare_least_torque (N*m): offsets
    below these are not tared."""
    ticks_per_step: int = 1
    prefiltered: bool = False
    settle_s: float = 0.0
    restart_elapsed_steps: int = 1
    lockout_steps: int = 0
    close_lead_steps: int = 0
    tare_ticks: int = 0
    tare_least_force: float = 0.0
    tare_least_torque: float = 0.0
    push_steps: int = 0


class SwitcherModel(NamedTuple):
    """What the rules read from the skill (`switcher_model` makes it): the online wrench
    pipeline, the model (GmmHsmm or GmmHmm: n_states, filter_state_shape, filter_step,
    state_belief, starting_at, ends_within), R_TS (3, 3) the sensor's orientation in T, the
    learned thresholds (K-1,), which boundaries are commanded (K-1,), the contact force guard's
    least normal force (N, 0 = no guard) and the normal force's wrench index."""
    wrench: OnlineWrenchFeatures
    hmm: object
    R_TS: np.ndarray
    thresholds: np.ndarray
    commanded: tuple = COMMANDED
    contact_force: float = 0.0
    normal_index: int = 2


class SwitcherState(NamedTuple):
    """filter_state (OnlineWrenchFeatures.filter_state_size,): the low-pass's; wrench_T (6,)
    the last filtered tool wrench, N and N*m; model_state: the model's filter state, flat
    (meaningless before the first step, tick 0); decided: primitive 1..K; closing: the fingers
    close; tick: filter ticks read so far; last_mode: the SupervisorMode at the last step;
    since_retry: steps since the last retry began (-1: none pending); guarding: the contact
    force guard held the contact decision back at the last step; tare_total (6,): the sum of the
    start tare's load-free wrenches about S, N and N*m, over `tared` ticks.

    As Drake discrete state groups (`as_groups`, `from_groups`): filter_state, wrench_T,
    model_state, tare_total, [decided, closing, tick, last_mode, since_retry, guarding, tared].
    """
    filter_state: np.ndarray
    wrench_T: np.ndarray
    model_state: np.ndarray
    decided: int = 1
    closing: bool = False
    tick: int = 0
    last_mode: int = SupervisorMode.RUN
    since_retry: int = -1
    guarding: bool = False
    tare_total: np.ndarray = np.zeros(6)
    tared: int = 0

    def as_groups(self):
        """The state as (filter_state, wrench_T, model_state, tare_total, counters): the groups the
        LeafSystem keeps, the counters' fields in the order of COUNTERS, as floats."""
        return (self.filter_state, self.wrench_T, self.model_state, self.tare_total,
                np.array([self.decided, self.closing, self.tick, self.last_mode, self.since_retry, self.guarding,
                          self.tared], dtype=float))

    @classmethod
    def from_groups(cls, filter_state, wrench_T, model_state, tare_total, counters, copy=True):
        """The state of `as_groups`' groups; copy=False keeps float arrays as they are (the
        LeafSystem's read-only views of its context: `switcher_update` replaces, never writes)."""
        decided, closing, tick, last_mode, since_retry, guarding, tared = map(int, np.asarray(counters).tolist())
        array = np.array if copy else np.asarray
        return cls(array(filter_state, dtype=float), array(wrench_T, dtype=float),
                   array(model_state, dtype=float), decided, bool(closing), tick, last_mode, since_retry,
                   bool(guarding), array(tare_total, dtype=float), tared)


# The counters group of SwitcherState.as_groups(), by field: what an output port reads alone.
COUNTERS = ("decided", "closing", "tick", "last_mode", "since_retry", "guarding", "tared")
MODEL_STATE_GROUP, COUNTERS_GROUP = 2, 4


class SwitcherInputs(NamedTuple):
    """One tick's inputs: time (s); F_S_S (6,) the sensor wrench [Fx Fy Fz Tx Ty Tz] in S, N
    and N*m (low-passed if the rules say prefiltered); R_WT (3, 3) the measured tool
    orientation; mode: SupervisorMode; A_WGcm_W (6,): the tool's spatial acceleration at its
    centre of mass in W, [alpha rad/s^2, a m/s^2] (read only when the skill's wrench is free of
    the tool's inertial load)."""
    time: float
    F_S_S: np.ndarray
    R_WT: np.ndarray
    mode: int = SupervisorMode.RUN
    A_WGcm_W: Optional[np.ndarray] = None


class SwitcherOutputs(NamedTuple):
    """primitive: the decided primitive 1, 2, 3; belief (K,) p(primitive | wrench so far);
    closing: the fingers close; wrench_T (6,) the tared, filtered wrench about T in T, N and N*m;
    guarding: the contact force guard holds the contact decision back."""
    primitive: int
    belief: np.ndarray
    closing: bool
    wrench_T: np.ndarray
    guarding: bool = False


def filter_ticks(period, filter_rate_hz):
    """Filter ticks per HMM step of `period` s at `filter_rate_hz`; ConfigError unless whole."""
    ticks = round(period * filter_rate_hz)
    # Recorded stamps (epoch seconds) carry ~0.2 us of jitter: 1 % of a tick is "whole".
    if ticks < 1 or abs(ticks - period * filter_rate_hz) > 0.01:
        raise ConfigError(f"PrimitiveSwitcher: period {period} s must be a whole number of filter "
                          f"ticks at {filter_rate_hz} Hz")
    return int(ticks)


def hmm_step_period(sample_period, time_step):
    """The switcher's step on the command grid, s: a skill's sample period as a whole number
    of command steps (ConfigError unless it is one within 1 %). A recorded time axis is not
    exact (stamp jitter, float32 rounding: the shipped skill's period reads 0.00999999 s); taken
    as it is, a 10 ms step drifts 9.5 ns a cycle off a 1 kHz plant's grid, and each of its
    events then costs the simulator a step of its own."""
    return filter_ticks(sample_period, 1.0 / time_step) * time_step


def slide_forces(skill):
    """The demonstrated normal force over the slide's samples, N (the skill's profile)."""
    profile = np.asarray(skill.preprocessing.normal_force_profile, dtype=float)
    time = np.asarray(skill.time)
    return profile[(time >= skill.primitive_offsets[1]) & (time < skill.primitive_offsets[2])]


def sliding_force(skill):
    """The median demonstrated normal force while sliding, N."""
    return float(np.median(slide_forces(skill)))


def switcher_model(skill, filter_rate_hz, tare_tool_weight=True, contact_force_fraction=None):
    """The SwitcherModel of a Skill (hmm, switch_thresholds, X_ST, features, preprocessing) with
    its low-pass designed for `filter_rate_hz`; contact_force_fraction: the contact force guard's
    least normal force as a fraction of `sliding_force` (None: no guard)."""
    contact_force = 0.0 if contact_force_fraction is None else contact_force_fraction * sliding_force(skill)
    return SwitcherModel(OnlineWrenchFeatures(skill, filter_rate_hz, tare_tool_weight), skill.hmm,
                         np.asarray(skill.X_ST, dtype=float)[:3, :3].T,
                         np.asarray(skill.switch_thresholds, dtype=float), COMMANDED, float(contact_force),
                         int(skill.preprocessing.normal_force_index))


def initial_state(model):
    """Before the first tick: filter at rest, zero wrench, primitive 1 decided, open."""
    return SwitcherState(model.wrench.initial_filter_state(), np.zeros(6),
                         np.zeros(int(np.prod(model.hmm.filter_state_shape))))


def _model_state(model, state):
    return None if state.tick == 0 else state.model_state.reshape(model.hmm.filter_state_shape)


def switcher_belief(model, model_state, tick):
    """p(primitive | wrench so far) (K,) from the model's flat filter state after `tick` ticks."""
    if tick == 0:
        return np.eye(model.hmm.n_states)[0]
    return model.hmm.state_belief(np.asarray(model_state).reshape(model.hmm.filter_state_shape))


def switcher_outputs(model, state):
    """The SwitcherOutputs of a state (what the LeafSystem's output ports read)."""
    belief = switcher_belief(model, state.model_state, state.tick)
    return SwitcherOutputs(state.decided, belief, state.closing, state.wrench_T, state.guarding)


def _closing(model, rules, decided, model_state):
    """The fingers close: the commanded last switch decided, or expected within the lead."""
    last = model.hmm.n_states
    if decided == last:
        return True
    if decided != last - 1 or not model.commanded[last - 2] or rules.close_lead_steps <= 0:
        return False
    expected = model.hmm.ends_within(model_state, last - 2, rules.close_lead_steps)
    return expected >= model.thresholds[last - 2]


@functools.lru_cache(maxsize=64)
def _tare_offset(total_S, count, least_force, least_torque):
    """start_tare of the sum `total_S` (a tuple of 6 floats), None when it is zero. Memoized: once
    the start tare is done it is the same every tick; so read-only."""
    offset_S = start_tare(np.array(total_S), count, least_force, least_torque)
    if not offset_S.any():
        return None
    offset_S.setflags(write=False)
    return offset_S


def switcher_step(rules, model, state, inputs):
    """One filter tick (module doc, 1-5): (new SwitcherState, its SwitcherOutputs)."""
    state = switcher_update(rules, model, state, inputs)
    return state, switcher_outputs(model, state)


def settled(rules, time):
    """Rule 1: the inputs are read from `settle_s` on."""
    return time >= rules.settle_s


def switcher_update(rules, model, state, inputs):
    """One filter tick (module doc, 1-5): the new SwitcherState alone (what the LeafSystem
    keeps; its output ports compute the outputs when they are read). `switcher_sense` then,
    on a decision tick, `switcher_decide`."""
    if not settled(rules, inputs.time):
        return state
    sensed = switcher_sense(rules, model, state, inputs)
    if not rules.prefiltered and state.tick % rules.ticks_per_step:
        return sensed._replace(tick=state.tick + 1)
    return switcher_decide(rules, model, sensed, inputs.mode)


def switcher_sense(rules, model, state, inputs):
    """Rules 2-3 of a settled tick: the state with the tick's tared, filtered tool wrench
    (wrench_T), the start tare's sum and the low-pass's state; the tick not yet counted."""
    load_free_S = model.wrench.load_free_wrench(inputs.F_S_S, inputs.R_WT @ model.R_TS, inputs.A_WGcm_W)
    tare_total, tared = state.tare_total, state.tared
    if tared < rules.tare_ticks:
        tare_total, tared = tare_total + load_free_S, tared + 1
    if tared:
        offset_S = _tare_offset(tuple(tare_total.tolist()), tared, rules.tare_least_force, rules.tare_least_torque)
        if offset_S is not None:
            load_free_S = load_free_S - offset_S
    wrench_T = model.wrench.to_tool(load_free_S)
    if rules.prefiltered:
        return state._replace(wrench_T=wrench_T, tare_total=tare_total, tared=tared)   # tared at the current pose
    filtered, filter_state = model.wrench.filter_step(wrench_T, state.filter_state)
    return state._replace(filter_state=filter_state, wrench_T=filtered, tare_total=tare_total, tared=tared)


def switcher_decide(rules, model, state, mode):
    """Rules 4-5 on a sensed state (`switcher_sense`'s, its wrench_T this tick's) and the
    supervisor's mode: the decision step, or the retry's restart; the tick counted."""
    filter_state, filtered, tick = state.filter_state, state.wrench_T, state.tick
    tare_total, tared = state.tare_total, state.tared
    mode = int(mode)
    since_retry = state.since_retry
    if mode == SupervisorMode.RETRY and state.last_mode != SupervisorMode.RETRY:
        since_retry = 0 if state.decided >= 2 else rules.push_steps   # a push back follows a slide only
    if 0 <= since_retry <= rules.lockout_steps:
        restarted = model.hmm.starting_at(0, rules.restart_elapsed_steps + since_retry - rules.push_steps)
        return SwitcherState(filter_state, filtered, restarted.reshape(-1), 1, False, tick + 1, mode,
                             since_retry + 1 if since_retry < rules.lockout_steps else -1, False, tare_total, tared)
    held = state.decided == 1 and float(filtered[model.normal_index]) < model.contact_force
    decision = decision_step(model.hmm, model.thresholds, DecisionState(_model_state(model, state), state.decided),
                             model.wrench(filtered), model.commanded, may_decide=not held)
    guarding = held and decision.pending >= model.thresholds[0]
    closing = state.closing or _closing(model, rules, decision.decided, decision.filter_state)
    return SwitcherState(filter_state, filtered, decision.filter_state.reshape(-1), decision.decided,
                         closing, tick + 1, mode, -1, guarding, tare_total, tared)
