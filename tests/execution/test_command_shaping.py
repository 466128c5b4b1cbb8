"""The command shaper keeps any command within a real Panda's limits, so that libfranka's rate
limiter (the emulator's driver path, itself tested against libfranka's code) changes nothing."""

import dataclasses as dc

import numpy as np
import pytest

from drake_lfd.execution.command_shaping import (MARGIN, PERIOD, ShapedCommand, at_rest, brake_step,
                                                 shape_sequence, shape_step)
from drake_lfd.robot import libfranka
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.scenario import ROBOT_DRIVER
from drake_lfd.station.sim.driver_command_path import driver_path

LOW_PASS_ONLY = dc.replace(ROBOT_DRIVER, limit_rate=False)   # the driver's path without libfranka's limiter

Q0 = np.array(Q_SCOOP_READY)


def derivatives(q):
    v = np.diff(q, axis=0) / PERIOD
    a = np.diff(v, axis=0) / PERIOD
    return v, a, np.diff(a, axis=0) / PERIOD


def jumpy_commands():
    """Jumps of up to 0.3 rad every 50 ms, held 1 s at the end: what no servo should be sent."""
    rng = np.random.default_rng(1)
    targets = Q0 + rng.uniform(-0.3, 0.3, (10, 7))
    return np.vstack([Q0, np.repeat(targets, 50, axis=0), np.repeat(targets[-1:], 1000, axis=0)])


def test_any_command_comes_out_within_the_margin_of_the_limits_and_gets_there():
    q = shape_sequence(jumpy_commands())
    v, a, j = derivatives(q)
    tolerance = 1 + 1e-6
    assert np.all(np.abs(v) <= MARGIN * libfranka.V_LIMIT * tolerance)
    assert np.all(np.abs(a) <= MARGIN * libfranka.A_LIMIT * tolerance)
    assert np.all(np.abs(j) <= MARGIN * libfranka.J_LIMIT * tolerance)
    np.testing.assert_allclose(q[-1], jumpy_commands()[-1], atol=1e-9)


def test_a_step_is_approached_without_overshoot():
    commands = np.vstack([Q0, np.repeat([Q0 + 0.05], 800, axis=0)])
    error = (Q0 + 0.05) - shape_sequence(commands)
    assert np.all(error >= -1e-9) and np.abs(error[-1]).max() < 1e-9


def test_a_command_within_the_limits_comes_out_as_it_went_in():
    """A smooth motion from rest well inside every limit comes out within a step's sag of the
    command: the shaper follows the line the last two commands make, which a curve of
    acceleration a leaves by a dt^2 / 2 over a step (2 urad at this motion's 3.9 rad/s^2)."""
    t = np.arange(1500) * PERIOD
    amplitude = 0.1 * np.arange(1, 8) / 7
    commands = Q0 + amplitude * (1 - np.cos(2 * np.pi * 1.0 * t))[:, None]
    sag = (2 * np.pi) ** 2 * amplitude.max() * PERIOD ** 2 / 2
    assert np.abs(shape_sequence(commands) - commands).max() < sag


def test_the_drivers_limiter_changes_nothing_of_a_shaped_command():
    """Through the robot driver's path (the 30 Hz low-pass, then libfranka's limiter), the
    shaped jumps come out as the low-pass alone makes them: the limiter is idle."""
    q = shape_sequence(jumpy_commands())
    np.testing.assert_allclose(driver_path(q).q, driver_path(q, LOW_PASS_ONLY).q, rtol=0, atol=1e-12)


def test_a_non_finite_command_is_one_clear_error():
    with pytest.raises(ValueError, match="not finite"):
        shape_step(at_rest(Q0), np.full(7, np.nan))


def test_braking_comes_to_rest_within_the_limits_and_stays():
    """From 1 rad/s on every joint: at rest within the limits after the time-optimal stop
    (joint 2's: 1 / (0.9 x 7.5) s plus the jerk's ramp), and it stays where it stopped."""
    state, q = ShapedCommand(Q0, np.full(7, 1.0), np.zeros(7), Q0), [Q0]
    for _ in range(400):
        state = brake_step(state, Q0)
        q.append(state.q)
    v, a, j = derivatives(np.array(q))
    assert np.all(np.abs(a) <= MARGIN * libfranka.A_LIMIT * (1 + 1e-6))
    assert np.all(np.abs(j) <= MARGIN * libfranka.J_LIMIT * (1 + 1e-6))
    stop = 1.0 / (MARGIN * libfranka.A_LIMIT[1]) + MARGIN * libfranka.A_LIMIT[1] / (MARGIN * libfranka.J_LIMIT[1])
    assert np.abs(v[int(stop / PERIOD) + 2:]).max() < 1e-12 and np.all(state.v == 0.0)
