"""The CommandShaper LeafSystem: its lag output is how far the shaped command trails the input,
and its brake input brings the shaped command to rest within the limits, whatever the command."""

import numpy as np
from pydrake.systems.analysis import Simulator

from drake_lfd.execution.command_shaping import MARGIN, PERIOD
from drake_lfd.robot import libfranka
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.systems.command_shaper import CommandShaper

Q0 = np.array(Q_SCOOP_READY)


def run(commands, brake_from=None):
    """(shaped (n, 7), lag (n,)) with `commands` (n, 7) fed one per period (brake from that step on)."""
    shaper = CommandShaper()
    simulator = Simulator(shaper)
    context = simulator.get_mutable_context()
    shaper.GetInputPort("command").FixValue(context, commands[0])
    shaper.GetInputPort("brake").FixValue(context, [0.0])
    simulator.Initialize()
    shaped, lag = [], []
    for k, u in enumerate(commands):
        shaper.GetInputPort("command").FixValue(context, u)
        shaper.GetInputPort("brake").FixValue(context, [1.0 if brake_from is not None and k >= brake_from else 0.0])
        shaped.append(shaper.GetOutputPort("shaped").Eval(context).copy())
        lag.append(shaper.GetOutputPort("lag").Eval(context)[0])
        simulator.AdvanceTo((k + 1) * PERIOD)
    return np.array(shaped), np.array(lag)


def ramp(n, speed=1.0):
    """Joint 2 moving at `speed` rad/s from rest at once: a velocity step beyond the limits."""
    commands = np.repeat([Q0], n, axis=0)
    commands[:, 1] += speed * PERIOD * np.arange(n)
    return commands


def test_the_lag_is_how_far_the_shaped_command_trails_the_command():
    commands = ramp(600)
    shaped, lag = run(commands)
    np.testing.assert_allclose(lag, np.abs(shaped - commands).max(axis=1), rtol=0, atol=1e-15)
    # The velocity step takes 1 / (0.9 x 7.5) s and more to follow: joint 2 trails meanwhile, and
    # comes onto the line once caught up.
    assert lag[100] > 5e-3 and lag[-1] < 1e-9


def test_brake_comes_to_rest_within_the_limits_and_stays_whatever_the_command():
    commands = ramp(900)
    shaped, _ = run(commands, brake_from=300)
    v = np.diff(shaped, axis=0) / PERIOD
    a = np.diff(v, axis=0) / PERIOD
    assert np.all(np.abs(a) <= MARGIN * libfranka.A_LIMIT * (1 + 1e-6))
    assert np.abs(v[600:]).max() < 1e-12             # at rest, though the command moves on
    assert shaped[-1, 1] < commands[-1, 1] - 0.3     # left behind by it
