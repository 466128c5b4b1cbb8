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


def test_the_python_steps_are_spread_over_the_cycle(skill):
    """Each Python step at its UPDATE_OFFSETS millisecond, one per millisecond but the two
    forward kinematics (tool pose and tracking lag), and none in the diff IK's."""
    controller = build_controller(skill, RigidTransform([0.5, 0.0, 0.4]), Q_SCOOP_READY,
                                  ControllerOptions(servo=SimDriver.servo))
    schedule = {}
    for name in ("supervisor", "pose_source", "tracking_lag", "diff_ik"):
        event = controller.GetSubsystemByName(name).GetUniquePeriodicDiscreteUpdateAttribute()
        schedule[name] = (round(event.period_sec(), 6), round(event.offset_sec(), 6))
    for name in ("tool_pose_sample", "pose_sample"):  # ZeroOrderHold of abstract values
        hold = controller.GetSubsystemByName(name)
        schedule[name] = (round(hold.period(), 6), round(hold.offset(), 6))
    switcher = controller.GetSubsystemByName("switcher")
    assert switcher.GetUniquePeriodicDiscreteUpdateAttribute() is None   # two events: sense, then decide
    schedule["switcher"] = (round(switcher.period, 6), round(switcher.offset, 6))
    schedule["switcher_decision"] = (round(switcher.period, 6), round(switcher.offset + switcher.decide_delay, 6))
    assert schedule.pop("diff_ik") == (0.01, 0.0)
    # The HMM's steps at the skill's sample period, the samples at the diff IK's.
    period = {name: 0.01 for name in ("tool_pose_sample", "pose_sample", "tracking_lag")}
    period.update({name: round(skill.sample_period, 6)
                   for name in ("switcher", "switcher_decision", "supervisor", "pose_source")})
    assert schedule == {name: (period[name], offset) for name, offset in UPDATE_OFFSETS.items()}
    shared = {UPDATE_OFFSETS["tool_pose_sample"]: 2}
    for offset in set(UPDATE_OFFSETS.values()):
        assert list(UPDATE_OFFSETS.values()).count(offset) == shared.get(offset, 1)
    assert 0.0 not in UPDATE_OFFSETS.values()
