"""execution.switcher alone, on a hand-made skill (a left-to-right 3-state GmmHmm over the
standardized [Fz, Ty] of the tool wrench, thresholds 0.5 and 0.6): the settle gate, the tick
count and the decision step every ticks_per_step ticks, the retry's restart through the
lockout, the fingers' closing, the forward step and the tool wrench against the pieces they
are made of.

Tolerances: 0 (assert_array_equal) where switcher_step must run the very operations of its
pieces (OnlineWrenchFeatures, GmmHmm.filter_step) on the same inputs: the LeafSystem's
bit-for-bit contract rests on it. 1e-12 (N, N*m) where the tared wrench is compared with an
independent closed form of the same physics (a few dozen roundings of O(10) numbers, each
~1e-15), and where the causal filter is compared with scipy's sosfilt (the same recurrence in
C, whose rounding order may differ: ~1e-15 per sample on O(10) values over 40 samples).
"""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy import signal
from scipy.spatial.transform import Rotation

from drake_lfd.errors import ConfigError
from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.execution.switcher import (SwitcherInputs, SwitcherRules, SwitcherState, filter_ticks, hmm_step_period,
                                          initial_state, switcher_model, switcher_outputs, switcher_step)
from drake_lfd.execution.wrench_features import start_tare
from drake_lfd.learning.features import ForceFeatures
from drake_lfd.learning.hmm import GmmHmm
from drake_lfd.learning.skill import Skill
from drake_lfd.learning.switch_thresholds import DecisionState, decision_step, emission_map
from drake_lfd.robot import rig

RATE = 200.0                                   # filter ticks per second
SCALES = np.repeat([20.0, 4.0], 3)             # force, torque scales
# Approach ~ no load; slide: pushed up along z_T, pitch torque < 0; lift: a load on the blade.
MEANS = np.array([[[0.0, 0.0]], [[1.5, -1.0]], [[-1.0, 1.0]]])
HMM = GmmHmm(startprob=[1.0, 0.0, 0.0],
             transmat=[[0.9, 0.1, 0.0], [0.0, 0.9, 0.1], [0.0, 0.0, 1.0]],
             weights=np.ones((3, 1)), means=MEANS, covariances=np.tile(0.2 * np.eye(2), (3, 1, 1, 1)))
THRESHOLDS = np.array([0.5, 0.6])
SKILL = SimpleNamespace(
    hmm=HMM, switch_thresholds=THRESHOLDS, X_ST=rig.X_ST, features=ForceFeatures(np.array([2, 4]), np.array([0.1, 0.0]), np.array([0.5, 0.1])),
    preprocessing=SimpleNamespace(cutoff_hz=5.0, order=4, wrench_scale_vector=SCALES, normal_force_index=2,
                                 tool_inertia_compensated=False))
MODEL = switcher_model(SKILL, RATE)
R_WT = Rotation.from_euler("xyz", [0.1, -0.3, 0.2]).as_matrix()
SLIDE_T = np.array([0.5, 0.1, 12.0, 0.05, -0.9, 0.0])     # a contact wrench about T in T


def sensor_reading(wrench_T, R_WT, weight=True):
    """F_S_S for a contact wrench about T in T plus (weight) the tool's weight, closed form:
    f_S = R_ST f_T, tau_S = R_ST tau_T + p_ST x f_S; weight m g (-z_W) at p_SGcm_S."""
    R_ST, p_ST = rig.X_ST[:3, :3], rig.X_ST[:3, 3]
    f_S = R_ST @ wrench_T[:3]
    tau_S = R_ST @ wrench_T[3:] + np.cross(p_ST, f_S)
    if weight:
        R_WS = R_WT @ R_ST.T
        f_weight = R_WS.T @ np.array([0.0, 0.0, -rig.TOOL_MASS * 9.81])
        f_S, tau_S = f_S + f_weight, tau_S + np.cross(rig.p_SGcm_S, f_weight)
    return np.concatenate([f_S, tau_S])


def step(rules, state, time, wrench_T=SLIDE_T, R=R_WT, mode=SupervisorMode.RUN):
    return switcher_step(rules, MODEL, state, SwitcherInputs(time, sensor_reading(wrench_T, R), R, mode))


def features(filtered):
    return MODEL.wrench(filtered)


def model_state(state):
    return state.model_state.reshape(MODEL.hmm.filter_state_shape)


def test_nothing_is_read_while_the_sensor_settles():
    rules = SwitcherRules(ticks_per_step=4, settle_s=0.05)
    state = initial_state(MODEL)
    for k in range(10):                                     # t = 0 ... 0.045 s
        after, outputs = step(rules, state, k / RATE, wrench_T=np.zeros(6))
        assert after is state                               # the very same state: nothing read
        assert outputs.primitive == 1 and outputs.wrench_T is state.wrench_T and not outputs.closing
        np.testing.assert_array_equal(outputs.belief, [1.0, 0.0, 0.0])
    after, _ = step(rules, state, 0.05)                     # the settle time itself: read
    assert after.tick == 1
    filtered, _ = MODEL.wrench.filter_step(MODEL.wrench.tool_wrench(sensor_reading(SLIDE_T, R_WT), R_WT @ MODEL.R_TS),
                                           state.filter_state)
    np.testing.assert_array_equal(after.wrench_T, filtered)
    np.testing.assert_array_equal(model_state(after), HMM.filter_step(None, features(filtered)))   # tick 0: a step


def test_the_model_steps_every_ticks_per_step_ticks_and_the_decision_latches():
    rules = SwitcherRules(ticks_per_step=4)
    rng = np.random.default_rng(3)
    wrenches = SLIDE_T + rng.normal(scale=[1.0, 1.0, 3.0, 0.2, 0.2, 0.2], size=(40, 6))
    state, decision, filtered = initial_state(MODEL), DecisionState(), []
    for k, w in enumerate(wrenches):
        before = state
        state, outputs = step(rules, state, k / RATE, wrench_T=w)
        assert state.tick == k + 1
        filtered.append(state.wrench_T)
        if k % 4:
            assert state.model_state is before.model_state and state.decided == before.decided   # held
        else:
            decision = decision_step(HMM, THRESHOLDS, decision, features(state.wrench_T))
            np.testing.assert_array_equal(model_state(state), decision.filter_state)
            assert state.decided == decision.decided
        again = switcher_outputs(MODEL, state)
        assert (outputs.primitive, outputs.closing) == (again.primitive, again.closing)
        np.testing.assert_array_equal(outputs.belief, again.belief)
    # The filter ran on every tick: sosfilt of the tared, shifted wrench (= the contact wrench).
    sos = signal.butter(4, 5.0, fs=RATE, output="sos")
    np.testing.assert_allclose(filtered, signal.sosfilt(sos, wrenches, axis=0), rtol=0, atol=1e-12)
    assert state.filter_state.shape == (MODEL.wrench.filter_state_size,)
    assert state.decided == 2                                  # the slide, pushed up along z_T
    # The lift is commanded: while it is pending the lift state scores the sample with the
    # slide's density, so the sliding wrench cannot hold the belief back from the duration's.
    np.testing.assert_array_equal(emission_map(3, 2), [0, 1, 1])
    assert emission_map(3, 1) is None and emission_map(3, 3) is None


def test_the_mode_is_read_at_the_steps_only():
    rules = SwitcherRules(ticks_per_step=4)
    state = initial_state(MODEL)._replace(model_state=np.eye(3)[1], decided=2, tick=1)   # sliding, after a step
    for k in (1, 2, 3):                                                    # not steps: RETRY unseen
        state, _ = step(rules, state, k / RATE, mode=SupervisorMode.RETRY)
        assert state.last_mode == SupervisorMode.RUN and state.decided == 2
    state, _ = step(rules, state, 4 / RATE, mode=SupervisorMode.RETRY)     # tick 4: a step
    assert state.last_mode == SupervisorMode.RETRY and state.tick == 5 and state.decided == 1


def test_a_retry_restarts_the_model_in_primitive_one_through_the_lockout():
    rules = SwitcherRules(prefiltered=True, restart_elapsed_steps=7, lockout_steps=3)
    lift = np.array([-0.1, 0.0, -8.0, -0.02, 1.2, 0.0])
    state = initial_state(MODEL)._replace(model_state=np.eye(3)[2], decided=3, closing=True, tick=5)
    state, outputs = step(rules, state, 0.1, wrench_T=lift)
    assert outputs.primitive == 3 and outputs.closing
    times = iter(np.arange(0.12, 1.0, 0.02))
    for k in range(4):                                      # the RETRY step and 3 lockout steps
        state, outputs = step(rules, state, next(times), wrench_T=SLIDE_T, mode=SupervisorMode.RETRY)
        assert (outputs.primitive, outputs.closing) == (1, False)
        np.testing.assert_array_equal(model_state(state), HMM.starting_at(0, 7 + k))
    assert state.since_retry == -1
    restarted = model_state(state)
    state, _ = step(rules, state, next(times), wrench_T=SLIDE_T, mode=SupervisorMode.RETRY)   # decisions again
    again = decision_step(HMM, THRESHOLDS, DecisionState(restarted, 1), features(state.wrench_T))
    np.testing.assert_array_equal(model_state(state), again.filter_state)
    assert state.decided == again.decided == 2
    state, _ = step(rules, state, next(times), wrench_T=SLIDE_T)       # RUN, then RETRY again: a new restart
    state, outputs = step(rules, state, next(times), wrench_T=SLIDE_T, mode=SupervisorMode.RETRY)
    assert outputs.primitive == 1 and state.since_retry == 1


def test_a_push_back_lengthens_the_lockout_of_a_retry_after_a_slide_only():
    # With a push back of 5 steps: after a decided slide the model stays restarted through the
    # push and the lockout, at the approach's phase minus the push's steps; a retry from the
    # approach skips the push's part (its approach starts at once).
    rules = SwitcherRules(prefiltered=True, restart_elapsed_steps=7, lockout_steps=8, push_steps=5)
    for decided, locked in ((3, 9), (1, 4)):
        state = initial_state(MODEL)._replace(model_state=np.eye(3)[decided - 1], decided=decided, tick=5)
        times = iter(np.arange(0.12, 1.0, 0.02))
        for k in range(locked):
            state, outputs = step(rules, state, next(times), wrench_T=SLIDE_T, mode=SupervisorMode.RETRY)
            assert outputs.primitive == 1
            np.testing.assert_array_equal(model_state(state), HMM.starting_at(0, 7 + k + 9 - locked - 5))
        assert state.since_retry == -1, decided


def test_the_fingers_close_when_the_lift_is_expected_within_the_lead():
    rules = SwitcherRules(prefiltered=True, close_lead_steps=10)
    state = initial_state(MODEL)._replace(model_state=np.eye(3)[1], decided=2, tick=5)
    before_closing = False
    for k in range(60):
        before = model_state(state)
        state, outputs = step(rules, state, 0.1 + 0.02 * k)
        belief = HMM.filter_step(before, features(state.wrench_T), emission_map(3, 2))
        expected = HMM.ends_within(belief, 1, 10) >= THRESHOLDS[1] or state.decided == 3
        if not before_closing:
            assert outputs.closing == expected
        before_closing = outputs.closing
        if outputs.closing:
            break
    assert outputs.closing
    # Geometric durations' closed form: P(the slide ends within n steps) = b_2 (1 - a^n).
    assert HMM.ends_within(np.array([0.0, 0.8, 0.2]), 1, 10) == pytest.approx(0.8 * (1 - 0.9 ** 10), rel=1e-12)


@pytest.mark.parametrize("euler", [[0.0, 0.0, 0.0], [0.1, -0.3, 0.2], [np.pi, 0.0, 0.5], [2.5, 1.4, -3.0]])
def test_the_tool_wrench_is_tared_at_R_WS_and_shifted_to_T(euler):
    R = Rotation.from_euler("xyz", euler).as_matrix()
    rules = SwitcherRules(prefiltered=True)                   # the step's wrench_T is the tared one
    F_S_S = sensor_reading(SLIDE_T, R)
    state, outputs = switcher_step(rules, MODEL, initial_state(MODEL), SwitcherInputs(0.0, F_S_S, R))
    np.testing.assert_array_equal(outputs.wrench_T, MODEL.wrench.tool_wrench(F_S_S, R @ MODEL.R_TS))
    np.testing.assert_allclose(outputs.wrench_T, SLIDE_T, rtol=0, atol=1e-12)   # the weight is gone
    np.testing.assert_array_equal(state.filter_state, initial_state(MODEL).filter_state)   # not filtered here
    untared = switcher_model(SKILL, RATE, tare_tool_weight=False)
    _, outputs = switcher_step(rules, untared, initial_state(untared), SwitcherInputs(0.0, F_S_S, R))
    weight_T = untared.wrench.tool_wrench(sensor_reading(np.zeros(6), R), np.eye(3))   # the weight alone, in T
    np.testing.assert_allclose(outputs.wrench_T, SLIDE_T + weight_T, rtol=0, atol=1e-12)
    assert abs(np.linalg.norm(weight_T[:3]) - rig.TOOL_MASS * 9.81) < 1e-12


def test_prefiltered_steps_every_tick_and_keeps_the_filter_state():
    rules = SwitcherRules(ticks_per_step=4, prefiltered=True)   # ticks_per_step does not apply
    state, decision = initial_state(MODEL), DecisionState()
    wrench_T = MODEL.wrench.tool_wrench(sensor_reading(SLIDE_T, R_WT), R_WT @ MODEL.R_TS)
    for k in range(3):
        state, _ = step(rules, state, k * 0.02)
        np.testing.assert_array_equal(state.wrench_T, wrench_T)
        decision = decision_step(HMM, THRESHOLDS, decision, features(wrench_T))
        np.testing.assert_array_equal(model_state(state), decision.filter_state)
    assert state.tick == 3 and not state.filter_state.any()


def test_state_groups_round_trip():
    state = SwitcherState(np.arange(48.0), np.arange(6.0), np.array([0.2, 0.5, 0.3]), 2, True, 17,
                          SupervisorMode.RETRY, 4, True, np.arange(6.0) + 0.5, 9)
    groups = state.as_groups()
    assert [len(g) for g in groups] == [48, 6, 3, 6, 7]
    again = SwitcherState.from_groups(*groups)
    assert (again.decided, again.closing, again.tick, again.last_mode, again.since_retry, again.guarding,
            again.tared) == (2, True, 17, SupervisorMode.RETRY, 4, True, 9)
    for a, b in zip(again.as_groups(), groups):
        np.testing.assert_array_equal(a, b)
    assert again.model_state is not state.model_state          # copies: the context's arrays stay its own
    initial = initial_state(MODEL)
    assert initial.tick == 0 and initial.last_mode == SupervisorMode.RUN and initial.decided == 1


def test_filter_ticks_must_be_whole():
    assert filter_ticks(0.02, 200.0) == 4
    assert filter_ticks(0.02 + 2e-7, 200.0) == 4              # a recorded stamp's jitter
    with pytest.raises(ConfigError, match="whole number of filter ticks"):
        filter_ticks(0.013, 200.0)
    with pytest.raises(ConfigError, match="whole number of filter ticks"):
        filter_ticks(0.001, 200.0)


def test_the_hmm_step_is_a_whole_number_of_command_steps():
    recorded = np.cumsum(np.full(50, np.float32(0.01)), dtype=float)  # a recorded axis: 0.00999999 s
    period = Skill.sample_period.fget(SimpleNamespace(time=recorded))
    assert period != 0.01 and hmm_step_period(period, 0.001) == 0.01
    jittered = np.concatenate([[0.0], 0.0098 + np.arange(40) * 0.01])
    assert Skill.sample_period.fget(SimpleNamespace(time=jittered)) == pytest.approx(0.01)  # the median interval
    with pytest.raises(ConfigError, match="whole number of filter ticks"):
        hmm_step_period(0.0105, 0.001)


def test_the_contact_force_guard_holds_the_contact_decision_until_the_blade_is_pushed_up():
    # The skill's slide pushes up with 12 N (its profile's median); the guard wants a quarter.
    skill = SimpleNamespace(**{**vars(SKILL), "time": np.arange(30) * 0.01,
                               "primitive_offsets": np.array([0.0, 0.1, 0.2]),
                               "preprocessing": SimpleNamespace(**{**vars(SKILL.preprocessing),
                                                                   "normal_force_profile": np.full(30, 12.0),
                                                                   "normal_force_index": 2})})
    guarded = switcher_model(skill, RATE, contact_force_fraction=0.25)
    assert guarded.contact_force == pytest.approx(3.0)
    rules = SwitcherRules(prefiltered=True)
    # An inertial pitch torque with the blade hardly pushed (1 N): the model alone says contact ...
    inertial = np.array([0.0, 0.0, 1.0, 0.0, -0.9, 0.0])
    plain, outputs = initial_state(MODEL), None
    guard_state = initial_state(guarded)
    for k in range(5):
        plain, outputs = step(rules, plain, 0.02 * k, wrench_T=inertial)
        guard_state, guarded_outputs = switcher_step(rules, guarded, guard_state, SwitcherInputs(
            0.02 * k, sensor_reading(inertial, R_WT), R_WT))
    assert outputs.primitive == 2 and not outputs.guarding
    # ... the guard holds it back, and says so; 12 N decides at once.
    assert guarded_outputs.primitive == 1 and guarded_outputs.guarding
    guard_state, guarded_outputs = switcher_step(rules, guarded, guard_state, SwitcherInputs(
        0.1, sensor_reading(SLIDE_T, R_WT), R_WT))
    assert guarded_outputs.primitive == 2 and not guarded_outputs.guarding


OFFSET_S = np.array([1.2, -0.8, 1.5, 0.03, -0.02, 0.05])    # an untared sensor, about S in S


def run_ticks(rules, readings, R=R_WT, start=0.0):
    """switcher_step over sensor readings F_S_S (n, 6), one tick each 1/RATE from `start`."""
    state, outputs = initial_state(MODEL), []
    for k, F_S_S in enumerate(readings):
        state, out = switcher_step(rules, MODEL, state, SwitcherInputs(start + k / RATE, F_S_S, R))
        outputs.append(out)
    return state, outputs


def test_the_start_tare_removes_the_sensors_offset_measured_at_rest():
    rules = SwitcherRules(prefiltered=True, tare_ticks=10, tare_least_force=0.2, tare_least_torque=0.01)
    rest, slide = sensor_reading(np.zeros(6), R_WT), sensor_reading(SLIDE_T, R_WT)
    readings = [rest + OFFSET_S] * 10 + [slide + OFFSET_S] * 5
    state, outputs = run_ticks(rules, readings)
    assert state.tared == 10
    np.testing.assert_allclose(state.tare_total / 10, OFFSET_S, rtol=0, atol=1e-12)
    # From the first tick on, the model sees the tool at rest, then the contact wrench alone.
    for out in outputs[:10]:
        np.testing.assert_allclose(out.wrench_T, np.zeros(6), rtol=0, atol=1e-12)
    for out in outputs[10:]:
        np.testing.assert_allclose(out.wrench_T, SLIDE_T, rtol=0, atol=1e-12)
    # The same decisions as a tared sensor's: the offset never reached the model.
    clean_state, clean = run_ticks(rules._replace(tare_ticks=0), [rest] * 10 + [slide] * 5)
    assert [o.primitive for o in outputs] == [o.primitive for o in clean]
    np.testing.assert_allclose(state.model_state, clean_state.model_state, rtol=1e-9, atol=1e-12)
    # Without the tare the offset stays, shifted to T.
    _, untared = run_ticks(rules._replace(tare_ticks=0), readings)
    assert np.abs(untared[-1].wrench_T - SLIDE_T).max() > 1.0


def test_the_start_tare_leaves_offsets_below_its_least_alone_bit_for_bit():
    rules = SwitcherRules(prefiltered=True, tare_ticks=10, tare_least_force=0.2, tare_least_torque=0.01)
    rng = np.random.default_rng(5)
    small = np.array([0.15, -0.1, 0.05, 0.008, -0.005, 0.0])   # every component under its least
    noise = np.repeat([0.01, 0.0005], 3)
    readings = [sensor_reading(np.zeros(6), R_WT) + small + rng.normal(scale=noise) for _ in range(10)]
    readings += [sensor_reading(SLIDE_T, R_WT)] * 5
    state, outputs = run_ticks(rules, readings)
    plain_state, plain = run_ticks(rules._replace(tare_ticks=0), readings)
    for a, b in zip(outputs, plain):                          # the untared controller, exactly
        np.testing.assert_array_equal(a.wrench_T, b.wrench_T)
    np.testing.assert_array_equal(state.model_state, plain_state.model_state)


def test_the_start_tare_is_read_only_over_its_window_and_after_the_settle():
    rules = SwitcherRules(prefiltered=True, settle_s=0.05, tare_ticks=4, tare_least_force=0.2,
                          tare_least_torque=0.01)
    rest = sensor_reading(np.zeros(6), R_WT)
    readings = [np.zeros(6)] * 10 + [rest + OFFSET_S] * 4 + [sensor_reading(SLIDE_T, R_WT) + OFFSET_S] * 3
    state, outputs = run_ticks(rules, readings)                # ticks 0..9 lie before the settle
    assert state.tared == 4
    np.testing.assert_allclose(state.tare_total / 4, OFFSET_S, rtol=0, atol=1e-12)   # contact not averaged
    np.testing.assert_allclose(outputs[-1].wrench_T, SLIDE_T, rtol=0, atol=1e-12)


def test_start_tare_dead_band_per_component():
    np.testing.assert_array_equal(start_tare(np.zeros(6), 0, 0.2, 0.01), np.zeros(6))
    total = 4 * np.array([0.3, -0.19, -0.2, 0.02, 0.0099, -0.01])
    np.testing.assert_allclose(start_tare(total, 4, 0.2, 0.01), [0.3, 0.0, -0.2, 0.02, 0.0, -0.01], rtol=0, atol=1e-15)
