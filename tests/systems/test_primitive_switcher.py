"""PrimitiveSwitcher alone: the online pipeline equals the batch one (tare, shift, causal
filter, features, the skill's decision rule), its state is the pure step's bit for bit, the
periodic timing, the retry's restart and bad periods."""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialForce
from pydrake.systems.analysis import Simulator
from scipy import signal

from drake_lfd.robot import rig
from drake_lfd.errors import ConfigError
from drake_lfd.learning.header_fields import SkillHeaderError
from drake_lfd.systems.primitive_switcher import PrimitiveSwitcher
from drake_lfd.execution.sequencer import SequencerRules, SupervisorMode
from drake_lfd.execution.switcher import SwitcherInputs, initial_state, switcher_step
from drake_lfd.learning.switch_thresholds import DecisionState, decision_step

SCALE = 20.0          # the synthetic skill's wrench scale
TICKS = 4             # 200 Hz filter, 50 Hz HMM


def sensor_reading(wrench_T, X_WT):
    """What the sensor reads (F_S_S) for a contact wrench about T in T, plus the tool's weight:
    Drake's SpatialForce shift T -> S and the closed-form weight m g at the centre of mass."""
    X_ST = RigidTransform(rig.X_ST)
    F_T = SpatialForce(wrench_T[3:], wrench_T[:3])
    F_S_about_T = F_T.Rotate(X_ST.rotation())                       # expressed in S, about T
    F_S = F_S_about_T.Shift(-X_ST.translation())                    # about S's origin
    R_WS = X_WT.rotation().multiply(X_ST.rotation().inverse())
    f_weight = R_WS.inverse().multiply(np.array([0.0, 0.0, -rig.TOOL_MASS * 9.81]))
    return np.concatenate([F_S.translational() + f_weight,
                           F_S.rotational() + np.cross(rig.p_SGcm_S, f_weight)])


def tool_pose(k):
    return RigidTransform(RollPitchYaw(0.3 * np.sin(0.01 * k), -0.2 + 0.001 * k, 0.1), [0.4, 0.0, 0.3])


def offline(skill, features):
    """The decision rule run offline (learning.switch_thresholds): decided primitives, beliefs."""
    state, decided, beliefs = DecisionState(), [], []
    for x in features:
        state = decision_step(skill.hmm, skill.switch_thresholds, state, x)
        decided.append(state.decided)
        beliefs.append(skill.hmm.state_belief(state.filter_state))
    return np.array(decided), np.array(beliefs)


def make(skill, **kwargs):
    switcher = PrimitiveSwitcher(skill, **{"settle_s": 0.0, **kwargs})
    return switcher, switcher.CreateDefaultContext()


def test_belief_equals_batch_forward_filter(skill, synthetic_dataset, forced_step):
    d = synthetic_dataset
    n = int(np.flatnonzero(d.split == "test")[0])
    wrench_T = np.repeat(d.wrench[n] * SCALE, TICKS, axis=0)          # zero-order hold to 200 Hz
    switcher, context = make(skill)
    assert switcher.ticks_per_step == TICKS and switcher.period == pytest.approx(0.02)
    filtered, beliefs, primitives = [], [], []
    for k, w in enumerate(wrench_T):
        X_WT = tool_pose(k)
        switcher.GetInputPort("ft_sensor.wrench").FixValue(context, sensor_reading(w, X_WT))
        switcher.GetInputPort("X_WT_measured").FixValue(context, X_WT)
        forced_step(switcher, context)
        filtered.append(switcher.GetOutputPort("wrench_T").Eval(context))
        if k % TICKS == 0:
            beliefs.append(switcher.GetOutputPort("belief").Eval(context))
            primitives.append(switcher.GetOutputPort("primitive").Eval(context)[0])
    sos = signal.butter(4, 5.0, fs=200.0, output="sos")
    expected_filtered = signal.sosfilt(sos, wrench_T, axis=0)
    np.testing.assert_allclose(filtered, expected_filtered, atol=1e-9)
    decided, expected = offline(skill, skill.features(expected_filtered[::TICKS] / SCALE))
    np.testing.assert_allclose(beliefs, expected, atol=1e-9)
    np.testing.assert_array_equal(primitives, decided)
    # The causal filter lags a few samples; the phases are still found.
    assert np.mean(np.array(primitives) == d.labels[n]) > 0.9


def test_periodic_updates_in_a_simulator(skill):
    switcher, _ = make(skill)
    simulator = Simulator(switcher)
    context = simulator.get_mutable_context()
    wrench_T = np.array([1.0, 0.2, 12.0, 0.05, -0.9, 0.0])
    X_WT = tool_pose(0)
    switcher.GetInputPort("ft_sensor.wrench").FixValue(context, sensor_reading(wrench_T, X_WT))
    switcher.GetInputPort("X_WT_measured").FixValue(context, X_WT)
    simulator.AdvanceTo(3.5 * switcher.period + 0.5 * switcher.filter_period)   # ticks 0..14
    sos = signal.butter(4, 5.0, fs=200.0, output="sos")
    filtered = signal.sosfilt(sos, np.tile(wrench_T, (15, 1)), axis=0)
    np.testing.assert_allclose(switcher.GetOutputPort("wrench_T").Eval(context), filtered[-1], atol=1e-9)
    _, expected = offline(skill, skill.features(filtered[::TICKS] / SCALE))
    np.testing.assert_allclose(switcher.GetOutputPort("belief").Eval(context), expected[-1], atol=1e-9)


def test_a_retry_restarts_the_model_in_the_approach(skill, forced_step):
    rules = SequencerRules(retry_backoff_s=0.5, retry_lockout_s=0.06, retry_push=None)
    switcher, context = make(skill, filter_rate_hz=50.0, rules=rules)   # one filter tick per step
    restart = int(round((skill.primitive_durations[0] - 0.5) / switcher.period))
    assert switcher.rules.restart_elapsed_steps == restart and switcher.rules.lockout_steps == 3
    lift = np.array([-0.10, 0.0, 0.25, -0.02, 0.35, 0.0]) * SCALE
    X_WT = tool_pose(0)
    switcher.GetInputPort("X_WT_measured").FixValue(context, X_WT)
    switcher.GetInputPort("ft_sensor.wrench").FixValue(context, sensor_reading(lift, X_WT))
    switcher.GetInputPort("supervisor_mode").FixValue(context, [SupervisorMode.RUN])
    for _ in range(3):
        forced_step(switcher, context)
    context.SetDiscreteState(4, [3, 1, 5, SupervisorMode.RUN, -1, 0, 0])    # decided the lift, closing
    forced_step(switcher, context)
    assert switcher.GetOutputPort("primitive").Eval(context)[0] == 3
    assert switcher.GetOutputPort("closing").Eval(context)[0] == 1.0
    filter_state = context.get_discrete_state(0).value().copy()
    switcher.GetInputPort("supervisor_mode").FixValue(context, [SupervisorMode.RETRY])
    for k in range(4):                                                  # the RETRY step + 3 locked out
        forced_step(switcher, context)
        assert switcher.GetOutputPort("primitive").Eval(context)[0] == 1
        assert switcher.GetOutputPort("closing").Eval(context)[0] == 0.0
        np.testing.assert_array_equal(context.get_discrete_state(2).value(),
                                      skill.hmm.starting_at(0, restart + k).reshape(-1))
    np.testing.assert_array_equal(switcher.GetOutputPort("belief").Eval(context), [1.0, 0.0, 0.0])
    assert not np.allclose(filter_state, context.get_discrete_state(0).value())   # the low-pass kept running
    restarted = context.get_discrete_state(2).value().reshape(skill.hmm.filter_state_shape).copy()
    forced_step(switcher, context)                                      # decisions again, from there
    x = switcher._core(switcher.GetOutputPort("wrench_T").Eval(context))
    np.testing.assert_allclose(context.get_discrete_state(2).value(),
                               skill.hmm.filter_step(restarted, x).reshape(-1), atol=1e-12)


def test_bad_rates_raise_config_error(skill):
    with pytest.raises(ConfigError, match="whole number of filter ticks"):
        PrimitiveSwitcher(skill, period=0.013)
    with pytest.raises(ConfigError, match="cutoff_hz"):
        PrimitiveSwitcher(skill, filter_rate_hz=8.0, period=0.25)


def test_separate_force_and_torque_scales_are_used(skill):
    preprocessing = dataclasses.replace(skill.preprocessing, force_scale=20.0, torque_scale=4.0)
    separate = dataclasses.replace(skill, preprocessing=preprocessing)
    np.testing.assert_allclose(PrimitiveSwitcher(separate)._core.scales, [20, 20, 20, 4, 4, 4])
    with pytest.raises(SkillHeaderError, match="field 'torque_scale': expected a positive number"):
        dataclasses.replace(skill.preprocessing, torque_scale=0.0)


def test_nothing_is_read_while_the_sensor_settles(skill, forced_step):
    switcher = PrimitiveSwitcher(skill, settle_s=0.05)
    context = switcher.CreateDefaultContext()
    X_WT = tool_pose(0)
    switcher.GetInputPort("X_WT_measured").FixValue(context, X_WT)
    switcher.GetInputPort("ft_sensor.wrench").FixValue(context, np.zeros(6))   # a driver's zeros
    before = [context.get_discrete_state(i).value().copy() for i in range(context.num_discrete_state_groups())]
    forced_step(switcher, context)
    after = [context.get_discrete_state(i).value() for i in range(context.num_discrete_state_groups())]
    for b, a in zip(before, after):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("prefiltered", [False, True])
def test_the_leaf_system_keeps_exactly_the_pure_steps_state(skill, synthetic_dataset, forced_step, prefiltered):
    # Bit for bit: the LeafSystem reads its state as the context's views and writes back only
    # the groups that changed; an untared sensor offset (above the least offsets) runs the
    # start tare's memoized offset, and a retry the model's restart.
    rules = SequencerRules(retry_backoff_s=0.5, retry_lockout_s=0.06, retry_push=None)
    switcher = PrimitiveSwitcher(skill, settle_s=0.0, prefiltered=prefiltered, rules=rules,
                                 start_tare=(0.05, 0.2, 0.01))
    context = switcher.CreateDefaultContext()
    tick_period = switcher.period if prefiltered else switcher.filter_period
    assert switcher.rules.tare_ticks > 1
    A_WGcm_W = np.zeros(6) if switcher.model.wrench.compensates_inertia else None
    if A_WGcm_W is not None:
        switcher.GetInputPort("A_WGcm_measured").FixValue(context, A_WGcm_W)
    bias = np.array([0.6, -0.4, 0.3, 0.02, -0.015, 0.0])
    d = synthetic_dataset
    wrench_T = np.repeat(d.wrench[0] * SCALE, TICKS, axis=0)
    state = initial_state(switcher.model)
    for k, w in enumerate(wrench_T):
        X_WT = tool_pose(k)
        mode = SupervisorMode.RETRY if len(wrench_T) // 2 <= k < len(wrench_T) // 2 + 8 else SupervisorMode.RUN
        reading = sensor_reading(np.zeros(6) if k < switcher.rules.tare_ticks else w, X_WT) + bias
        context.SetTime(k * tick_period)
        switcher.GetInputPort("ft_sensor.wrench").FixValue(context, reading)
        switcher.GetInputPort("X_WT_measured").FixValue(context, X_WT)
        switcher.GetInputPort("supervisor_mode").FixValue(context, [float(mode)])
        forced_step(switcher, context)
        state, _ = switcher_step(switcher.rules, switcher.model, state, SwitcherInputs(
            k * tick_period, reading, X_WT.rotation().matrix(), mode, A_WGcm_W))
        for group, expected in enumerate(state.as_groups()):
            np.testing.assert_array_equal(context.get_discrete_state(group).value(), expected)
    assert state.tared == switcher.rules.tare_ticks and state.since_retry == -1 and state.decided > 1


def test_a_decision_delayed_after_its_sense_keeps_the_one_event_state(skill, synthetic_dataset):
    # The controller's split: the wrench sensed at the step's event, the decision 1 ms later in
    # an event of its own (the inputs change every ms in between). Bit for bit the one-event
    # switcher's state after each step, across the settle and a retry.
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantValueSource, TrajectorySource
    from pydrake.common.value import AbstractValue
    from pydrake.trajectories import PiecewisePolynomial

    rules = SequencerRules(retry_backoff_s=0.5, retry_lockout_s=0.06, retry_push=None)
    kwargs = dict(settle_s=0.05, prefiltered=True, offset=0.002, rules=rules, start_tare=(0.05, 0.2, 0.01))
    X_WT = tool_pose(0)
    wrench_T = np.repeat(synthetic_dataset.wrench[0] * SCALE, 20, axis=0)     # 1 kHz from 50 Hz
    t = np.arange(len(wrench_T)) * 0.001
    readings = np.array([sensor_reading(w, X_WT) for w in wrench_T]) + np.linspace(0.0, 0.2, len(t))[:, None]
    mode = np.where((t > 0.4 * t[-1]) & (t < 0.4 * t[-1] + 0.1), float(SupervisorMode.RETRY), float(SupervisorMode.RUN))
    builder = DiagramBuilder()
    wrench = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(t, readings.T)))
    modes = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(t, mode[None, :])))
    pose = builder.AddSystem(ConstantValueSource(AbstractValue.Make(X_WT)))
    switchers = [builder.AddSystem(PrimitiveSwitcher(skill, decide_delay=delay, **kwargs)) for delay in (0.0, 0.001)]
    for switcher in switchers:
        builder.Connect(wrench.get_output_port(), switcher.GetInputPort("ft_sensor.wrench"))
        builder.Connect(modes.get_output_port(), switcher.GetInputPort("supervisor_mode"))
        builder.Connect(pose.get_output_port(), switcher.GetInputPort("X_WT_measured"))
        if switcher.model.wrench.compensates_inertia:
            builder.Connect(builder.AddSystem(ConstantValueSource(AbstractValue.Make(np.zeros(6)))).get_output_port(),
                            switcher.GetInputPort("A_WGcm_measured"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    decided = set()
    for k in range(int(t[-1] / switchers[0].period) - 1):
        simulator.AdvanceTo(0.002 + k * switchers[0].period + 0.0015)     # after both events of step k
        one, split = (s.GetMyContextFromRoot(context) for s in switchers)
        for group in range(one.num_discrete_state_groups()):
            np.testing.assert_array_equal(split.get_discrete_state(group).value(), one.get_discrete_state(group).value())
        decided.add(int(switchers[1].GetOutputPort("primitive").Eval(split)[0]))
    assert switchers[0].GetOutputPort("belief").Eval(one)[0] < 1.0 and len(decided) > 1   # it stepped and decided
    with pytest.raises(ConfigError, match="decide_delay"):
        PrimitiveSwitcher(skill, decide_delay=0.001)        # not prefiltered
