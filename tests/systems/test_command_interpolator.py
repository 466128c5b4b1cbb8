"""The 100 Hz -> 1 kHz joint command interpolator, and the controller's rate groups."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource, ZeroOrderHold
from pydrake.trajectories import PiecewisePolynomial

from drake_lfd.app.controller import UPDATE_OFFSETS, ControllerOptions, build_controller
from drake_lfd.app.sim_driver import SimDriver
from drake_lfd.errors import ConfigError
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.systems.command_interpolator import hold_at, make_command_interpolator


def test_a_held_staircase_becomes_the_straight_line_between_its_values():
    # A 10 ms zero-order hold of a random walk, as the diff IK's solutions are held.
    rng = np.random.default_rng(0)
    knots = np.cumsum(rng.normal(size=(2, 12)), axis=1)
    times = 0.01 * np.arange(12)
    builder = DiagramBuilder()
    source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(times, knots)))
    hold = builder.AddSystem(ZeroOrderHold(0.01, 2))
    interpolator = builder.AddSystem(make_command_interpolator(2, 0.01, 0.001))
    builder.Connect(source.get_output_port(), hold.get_input_port())
    builder.Connect(hold.get_output_port(), interpolator.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    hold.SetVectorState(hold.GetMyMutableContextFromRoot(context), knots[:, 0])
    hold_at(interpolator.GetMyMutableContextFromRoot(context), knots[:, 0])
    for k in range(1, 11):
        for j in range(10):  # the ms ticks after the hold took knots[:, k] at 10k ms
            simulator.AdvanceTo(0.01 * k + 0.001 * j + 0.0005)
            y = interpolator.get_output_port().Eval(interpolator.GetMyContextFromRoot(context))
            expected = knots[:, k - 1] + (j + 1) / 10 * (knots[:, k] - knots[:, k - 1])
            np.testing.assert_allclose(y, expected, atol=1e-12)


def test_the_input_period_must_be_whole_output_periods():
    with pytest.raises(ConfigError, match="whole number"):
        make_command_interpolator(7, 0.0105, 0.001)


def test_each_python_step_has_its_own_millisecond_of_the_cycle(skill):
    controller = build_controller(skill, RigidTransform([0.5, 0.0, 0.4]), Q_SCOOP_READY,
                                  ControllerOptions(servo=SimDriver.servo))
    schedule = {}
    for name in ("switcher", "supervisor", "pose_source", "diff_ik"):
        event = controller.GetSubsystemByName(name).GetUniquePeriodicDiscreteUpdateAttribute()
        schedule[name] = (round(event.period_sec(), 6), round(event.offset_sec(), 6))
    for name in ("tool_pose_sample", "pose_sample"):  # ZeroOrderHold of abstract values
        hold = controller.GetSubsystemByName(name)
        schedule[name] = (round(hold.period(), 6), round(hold.offset(), 6))
    assert schedule.pop("diff_ik") == (0.01, 0.0)
    # The HMM's steps at the skill's sample period, the two samples at the diff IK's.
    period = {name: 0.01 for name in ("tool_pose_sample", "pose_sample")}
    period.update({name: round(skill.sample_period, 6) for name in ("switcher", "supervisor", "pose_source")})
    assert schedule == {name: (period[name], offset) for name, offset in UPDATE_OFFSETS.items()}
    assert len(set(UPDATE_OFFSETS.values()) | {0.0}) == len(UPDATE_OFFSETS) + 1
