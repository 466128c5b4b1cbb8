"""The press gain's derivation (execution/press_gain.py) and the demos' contact stiffness
(learning/contact_profile.py), against closed forms."""

import numpy as np
import pytest
from scipy import signal

from drake_lfd.execution.press_gain import (ContactLoop, ServoGains, contact_response, low_pass_delay, press_gain,
                                            series_stiffness, task_stiffness)
from drake_lfd.learning.contact_profile import contact_stiffness


def test_the_contact_stiffness_is_the_slope_of_force_on_depth_over_each_slide():
    rng = np.random.default_rng(0)
    n, s = 6, 200
    depth = rng.uniform(0.0, 4e-4, (n, s))                        # the blade sinks 0..0.4 mm
    force = 7.0 + 25e3 * depth + rng.normal(0.0, 0.3, (n, s))     # 25 N/mm, 0.3 N of noise
    sliding = np.zeros((n, s), bool)
    sliding[:, 50:150] = True
    force[~sliding] = 0.0                                          # outside the slide: no contact
    # 100 samples over 0.4 mm at 0.3 N: the slope's standard error is ~0.9 N/mm per demo.
    assert contact_stiffness(depth, force, sliding) == pytest.approx(25e3, rel=0.05)


def test_demos_that_show_no_stiffness_give_none_and_are_left_out():
    rng = np.random.default_rng(1)
    depth = rng.uniform(0.0, 4e-4, (3, 100))
    noise_only = 7.0 + rng.normal(0.0, 1.0, (3, 100))
    sliding = np.ones((3, 100), bool)
    assert contact_stiffness(depth, noise_only, sliding) is None
    assert contact_stiffness(np.zeros((3, 100)), noise_only, sliding) is None     # nobody sank
    pulled = 7.0 - 25e3 * depth                                                   # a wrong sign
    real = 7.0 + 30e3 * depth
    mixed = np.stack([pulled[0], real[1], noise_only[2]])
    assert contact_stiffness(depth, mixed, sliding) == pytest.approx(30e3)


def test_task_stiffness_of_a_planar_two_link_arm_is_its_closed_form():
    # Two links of 0.5 m, the second folded 90 deg: J_v's closed form; a force along x sees
    # 1 / (J_x1^2 / k1 + J_x2^2 / k2).
    l1 = l2 = 0.5
    q1, q2 = 0.3, np.pi / 2
    J = np.array([[-l1 * np.sin(q1) - l2 * np.sin(q1 + q2), -l2 * np.sin(q1 + q2)],
                  [l1 * np.cos(q1) + l2 * np.cos(q1 + q2), l2 * np.cos(q1 + q2)],
                  [0.0, 0.0]])
    k = np.array([2000.0, 800.0])
    expected = 1.0 / (J[0, 0] ** 2 / k[0] + J[0, 1] ** 2 / k[1])
    assert task_stiffness(J, k, [2.0, 0.0, 0.0]) == pytest.approx(expected, rel=1e-12)


def test_springs_in_series_and_a_rigid_contact():
    assert series_stiffness(1500.0, 30000.0) == pytest.approx(1500.0 * 30000.0 / 31500.0)
    assert series_stiffness(1500.0, None) == 1500.0


def _slider(m=2.0, k=1500.0, d=40.0, k_c=30000.0):
    """One prismatic joint along z: the tool moves with it, J6 = [0 0 0 0 0 1]^T."""
    return ContactLoop(np.array([[m]]), np.array([[0.0], [0.0], [0.0], [0.0], [0.0], [1.0]]), [0.0, 0.0, 1.0],
                       ServoGains((k,), (d,)), k_c)


def test_the_contact_response_of_one_slider_is_its_closed_form():
    # m x'' + d x' + k x + k_c x = k u + d u' (the servo's desired velocity is u'), F = k_c x.
    m, k, d, k_c = 2.0, 1500.0, 40.0, 30000.0
    w = np.array([0.0, 3.0, 60.0, 200.0])
    s = 1j * w
    expected = k_c * (k + d * s) / (m * s ** 2 + d * s + k + k_c)
    assert contact_response(_slider(m, k, d, k_c), w) == pytest.approx(expected, rel=1e-12)
    assert contact_response(_slider(m, k, d, k_c), [0.0])[0].real == pytest.approx(series_stiffness(k, k_c))


def test_the_derived_gain_keeps_both_margins():
    loop = _slider()
    gain = press_gain(loop, 0.008, 0.022)
    # Checked on a grid of its own: L(jw) = g G(jw) e^(-jwT) / (jw).
    w = np.linspace(0.5, 2000.0, 100000)
    L = gain.gain * contact_response(loop, w) * np.exp(-1j * w * gain.dead_time) / (1j * w)
    phase = np.unwrap(np.angle(L))
    at_180 = np.flatnonzero(phase <= -np.pi)[0]
    at_unity = np.flatnonzero(abs(L) <= 1.0)[0]
    gain_margin = 1.0 / abs(L[at_180])
    phase_margin = 180.0 + np.degrees(phase[at_unity])
    assert gain_margin >= 2.0 * (1 - 1e-3) and phase_margin >= 60.0 - 0.1
    assert min(gain_margin - 2.0, phase_margin - 60.0) == pytest.approx(0.0, abs=0.01)   # one of them binds
    assert gain.dead_time == pytest.approx(0.030)
    # A stiffer servo gets a smaller gain.
    stiffer = press_gain(_slider(k=3000.0, d=80.0), 0.008, 0.022)
    assert stiffer.loop_stiffness > gain.loop_stiffness and stiffer.gain < gain.gain


def test_a_command_low_pass_keeps_both_margins_of_the_lagged_loop():
    """A driver's first-order low-pass (30 Hz: tau 5.3 ms) before the servo: the gain keeps the
    margins of L(jw) = g G(jw) e^(-jwT) / ((1 + jw tau) jw), whose phase crosses -180 deg lower
    than the unlagged loop's (the lag adds phase at every frequency). The gain itself is not
    lower here: the low-pass also damps the servo's resonance the crossover sits below."""
    tau = 1.0 / (2 * np.pi * 30.0)
    loop = _slider()._replace(servo=ServoGains((1500.0,), (40.0,), tau))
    gain = press_gain(loop, 0.008, 0.022)
    w = np.linspace(0.5, 2000.0, 100000)
    L = gain.gain * contact_response(loop, w) * np.exp(-1j * w * 0.030) / ((1 + 1j * w * tau) * 1j * w)
    phase = np.unwrap(np.angle(L))
    gain_margin = 1.0 / abs(L[np.flatnonzero(phase <= -np.pi)[0]])
    phase_margin = 180.0 + np.degrees(phase[np.flatnonzero(abs(L) <= 1.0)[0]])
    assert gain_margin >= 2.0 * (1 - 1e-3) and phase_margin >= 60.0 - 0.1
    assert gain.phase_crossover < press_gain(_slider(), 0.008, 0.022).phase_crossover


def test_a_rigid_contact_is_a_very_stiff_one():
    rigid = contact_response(_slider(k_c=None), [0.0, 30.0])
    assert rigid == pytest.approx(contact_response(_slider(k_c=1.5e6), [0.0, 30.0]), rel=1e-6)
    assert rigid[0].real == pytest.approx(1500.0, rel=1e-3)


def test_the_low_pass_delay_is_the_lag_of_a_slow_ramp_through_the_filter():
    rate, cutoff, order = 1000.0, 50.0, 4
    delay = low_pass_delay(cutoff, order, rate)
    t = np.arange(3000) / rate
    ramp = signal.sosfilt(signal.butter(order, cutoff, fs=rate, output="sos"), t)
    assert t[-1] - ramp[-1] == pytest.approx(delay, rel=1e-6)     # settled: y(t) = t - delay
    assert delay == pytest.approx(2.6131 / (2 * np.pi * cutoff), rel=0.05)   # the analog design's
