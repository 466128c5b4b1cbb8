"""The C++ wrench low-pass equals scipy's sosfilt; the prefiltered switcher equals the per-tick one."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from scipy import signal

from drake_lfd.systems.primitive_switcher import PrimitiveSwitcher
from drake_lfd.systems.wrench_filter import make_wrench_filter

from .test_primitive_switcher import SCALE, TICKS, sensor_reading, tool_pose


def test_the_drake_filter_is_scipys_sosfilt(skill):
    rate = 200.0
    system = make_wrench_filter(skill, rate)
    context = system.CreateDefaultContext()
    u = np.random.default_rng(0).normal(size=(300, 6))
    y = []
    for k, uk in enumerate(u):
        system.get_input_port().FixValue(context, uk)
        y.append(system.get_output_port().Eval(context).copy())
        context.SetDiscreteState(system.EvalUniquePeriodicDiscreteUpdate(context).value())
    sos = signal.butter(skill.preprocessing.order, skill.preprocessing.cutoff_hz, fs=rate,
                        output="sos")
    np.testing.assert_allclose(y, signal.sosfilt(sos, u, axis=0), atol=1e-9)


def test_prefiltered_switcher_matches_the_per_tick_one(skill, synthetic_dataset, forced_step):
    d = synthetic_dataset
    n = int(np.flatnonzero(d.split == "test")[0])
    stream = np.repeat(d.wrench[n] * SCALE, TICKS, axis=0)
    per_tick = PrimitiveSwitcher(skill, settle_s=0.0)
    fast = PrimitiveSwitcher(skill, settle_s=0.0, prefiltered=True)
    c1, c2 = per_tick.CreateDefaultContext(), fast.CreateDefaultContext()
    readings = np.array([sensor_reading(w, tool_pose(k)) for k, w in enumerate(stream)])
    sos = signal.butter(4, 5.0, fs=200.0, output="sos")
    filtered_readings = signal.sosfilt(sos, readings, axis=0)
    agree = []
    settle = 80  # 0.4 s: this 5 Hz filter ramps up from rest on the tool's weight (tared after it)
    for k in range(len(stream)):
        for system, context, reading in ((per_tick, c1, readings[k]), (fast, c2, filtered_readings[k])):
            system.GetInputPort("ft_sensor.wrench").FixValue(context, reading)
            system.GetInputPort("X_WT_measured").FixValue(context, tool_pose(k))
        forced_step(per_tick, c1)
        if k % TICKS == 0:
            forced_step(fast, c2)
            if k < settle:
                continue
            agree.append(per_tick.GetOutputPort("primitive").Eval(c1)[0] == fast.GetOutputPort("primitive").Eval(c2)[0])
            # Tare before or after the filter: the same up to the weight's change over the
            # filter's delay: this 5 Hz filter lags ~10 ticks while the orientation turns
            # 0.003 rad a tick, 0.03 rad x 4.9 N = 0.15 N. (The real 50 Hz filter lags ~5 ms.)
            np.testing.assert_allclose(fast.GetOutputPort("wrench_T").Eval(c2),
                                       per_tick.GetOutputPort("wrench_T").Eval(c1), atol=0.25)
    assert np.mean(agree) > 0.98
