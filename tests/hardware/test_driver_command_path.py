"""The emulator's driver command path against libfranka's own code and closed forms."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import Simulator

from drake_lfd.errors import ConfigError
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.sim.driver_command_path import (
    A_LIMIT,
    FRANKA_PERIOD,
    J_LIMIT,
    V_LIMIT,
    at_rest,
    driver_command_step,
    driver_path,
    low_pass,
)
from drake_lfd.station.emulator.station import CommandLockstep, build_emulator
from drake_lfd.station.hardware.config import HardwareConfig
from drake_lfd.errors import ScenarioError
from drake_lfd.station.scenario import NO_LOW_PASS_HZ, CommandInterface, SensorModel, load_scenario
REFERENCE = Path(__file__).parents[1] / "data" / "libfranka" / "libfranka_0.9.0_command_path.npz"


def run_path(commands, settings):
    """(T, 21) desired states, starting at rest at the first command (as the harness does)."""
    return np.hstack(driver_path(commands, settings))


def reference_cases():
    with np.load(REFERENCE) as archive:
        names = sorted({key.split("/")[0] for key in archive.files if "/" in key})
        return [(name, float(cutoff)) for name in names for cutoff in archive["cutoffs_hz"]]


@pytest.mark.parametrize("name,cutoff_hz", reference_cases())
def test_matches_libfranka_on_its_reference_commands(name, cutoff_hz):
    """libfranka 0.9.0's lowpassFilter + limitRate, compiled from its sources
    (benchmarks/libfranka_reference.py), on the same commands: equal to rounding."""
    with np.load(REFERENCE) as archive:
        commands, expected = archive[f"{name}/command"], archive[f"{name}/desired_{cutoff_hz:g}hz"]
    got = run_path(commands, CommandInterface(low_pass_hz=cutoff_hz, limit_rate=True))
    np.testing.assert_allclose(got[:, :7], expected[:, :7], rtol=0, atol=1e-12)
    np.testing.assert_allclose(got[:, 7:14], expected[:, 7:14], rtol=0, atol=1e-8)
    np.testing.assert_allclose(got[:, 14:], expected[:, 14:], rtol=0, atol=1e-4)


def test_the_reference_commands_exercise_every_limit():
    """The reference is not a pass-through: without the low-pass, libfranka moved the jump,
    the fast motion and the ramp off their commands, each onto a limit it enforces."""
    with np.load(REFERENCE) as archive:
        for name, limit, rows in (("jump", J_LIMIT, slice(14, 21)), ("fast", A_LIMIT, slice(14, 21)),
                                  ("ramp", V_LIMIT, slice(7, 14))):
            commands, desired = archive[f"{name}/command"], archive[f"{name}/desired_1000hz"]
            assert np.abs(desired[:, :7] - commands).max() > 1e-3, name
            if name == "jump":  # the jerk: the acceleration's change per cycle
                reached = np.abs(np.diff(desired[:, rows], axis=0)).max(axis=0) / FRANKA_PERIOD
            else:
                reached = np.abs(desired[:, rows]).max(axis=0)
            np.testing.assert_allclose(reached, limit, rtol=1e-6, err_msg=name)


def test_low_pass_step_response_is_first_order():
    """A unit step through libfranka's low-pass: 1 - (1 - g)^n with g = dt / (dt + 1/(2 pi f))."""
    y, f = 0.0, 30.0
    g = FRANKA_PERIOD / (FRANKA_PERIOD + 1 / (2 * np.pi * f))
    for n in range(1, 200):
        y = low_pass(1.0, y, f)
        assert y == pytest.approx(1 - (1 - g) ** n, abs=1e-12)


def test_a_command_within_the_limits_passes_unchanged():
    """No low-pass, a motion from rest well inside every limit: the rate limiter returns the
    command."""
    t = np.arange(300) * FRANKA_PERIOD
    commands = np.array(Q_SCOOP_READY) + 0.01 * (1 - np.cos(2 * np.pi * 1.0 * t))[:, None] * np.arange(1, 8) / 7
    got = run_path(commands, CommandInterface(low_pass_hz=NO_LOW_PASS_HZ, limit_rate=True))
    np.testing.assert_allclose(got[:, :7], commands, rtol=0, atol=1e-12)


@pytest.mark.parametrize("low_pass_hz", [30.0, NO_LOW_PASS_HZ])
def test_any_command_leaves_within_the_velocity_acceleration_and_jerk_limits(low_pass_hz):
    """Jumps of up to 0.3 rad back and forth every 50 ms: what reaches the servo is within
    every limit libfranka checks."""
    rng = np.random.default_rng(0)
    targets = np.array(Q_SCOOP_READY) + rng.uniform(-0.3, 0.3, (12, 7))
    commands = np.vstack([np.array(Q_SCOOP_READY), np.repeat(targets, 50, axis=0)])
    desired = run_path(commands, CommandInterface(low_pass_hz=low_pass_hz, limit_rate=True))
    v, a = desired[:, 7:14], desired[:, 14:]
    assert np.all(np.abs(v) <= V_LIMIT * (1 + 1e-9))
    assert np.all(np.abs(a) <= A_LIMIT * (1 + 1e-9))
    assert np.all(np.abs(np.diff(a, axis=0)) / FRANKA_PERIOD <= J_LIMIT * (1 + 1e-6))


def test_a_step_settles_with_the_driver_low_pass_and_rings_without_it():
    """libfranka's rate limiter tracks a position by its velocity, so on a 10 mrad step alone it
    overshoots into a limit cycle that never settles; the driver's 30 Hz low-pass first makes
    it a first-order approach, within 1e-6 rad after 0.5 s."""
    q0 = np.array(Q_SCOOP_READY)
    commands = np.vstack([q0, np.repeat([q0 + 0.01], 3000, axis=0)])
    filtered = run_path(commands, CommandInterface(low_pass_hz=30.0, limit_rate=True))
    assert np.abs(filtered[500:, :7] - (q0 + 0.01)).max() < 1e-6
    alone = run_path(commands, CommandInterface(low_pass_hz=NO_LOW_PASS_HZ, limit_rate=True))
    assert np.abs(alone[-500:, :7] - (q0 + 0.01)).max() > 1e-3
    assert np.abs(alone[-500:, 7:14]).max() > 0.1


def test_a_non_finite_command_is_one_clear_error():
    with pytest.raises(ValueError, match="not finite"):
        driver_command_step(at_rest(np.zeros(7)), np.full(7, np.nan))


def test_bad_command_interfaces_raise():
    with pytest.raises(ConfigError, match="driver_low_pass_hz"):
        HardwareConfig(driver_low_pass_hz=0.0).validate()
    scenario = load_scenario()
    scenario.command_interface = CommandInterface(low_pass_hz=-1.0)
    with pytest.raises(ScenarioError, match="low_pass_hz"):
        scenario.validate()
    scenario.command_interface, scenario.time_step = CommandInterface(30.0, True), 0.002
    with pytest.raises(ScenarioError, match="1 kHz"):
        scenario.validate()


def test_the_emulated_arm_is_servoed_to_libfranka_desired_state(position_command):
    """Over LCM in lockstep, a 10 mrad jump command: the emulator's station runs the hardware
    config's driver path, its servo is sent the path's q_d of the same cycle (no extra step of
    delay), ramped within the limits, and the arm gets there (settled by 0.5 s: the pure path's
    test above)."""
    scenario = load_scenario()
    scenario.object = ""
    scenario.sensor = SensorModel(force_noise_std=0.0, torque_noise_std=0.0)
    config = HardwareConfig()
    lcm = DrakeLcm("memq://")
    emulator = build_emulator(scenario, config, lcm, lockstep=True)
    simulator = Simulator(emulator)
    lockstep = CommandLockstep(lcm, config, emulator)
    lockstep.hold_empty(simulator.get_mutable_context())
    simulator.Initialize()
    sim_station = emulator.GetSubsystemByName("sim_station")
    path = sim_station.GetSubsystemByName("panda.driver_command_path")
    limits = sim_station.GetSubsystemByName("panda.position_limits")
    q_goal = np.array(Q_SCOOP_READY) + 0.01
    desired, applied = [], []
    for _ in range(700):
        lcm.Publish(config.panda_command_channel, position_command(q_goal).encode())
        lockstep.advance(simulator, until=1.0)
        context = simulator.get_context()
        desired.append(path.GetOutputPort("desired_state").Eval(path.GetMyContextFromRoot(context)).copy())
        applied.append(limits.get_input_port().Eval(limits.GetMyContextFromRoot(context)).copy())
    desired, applied = np.array(desired), np.array(applied)
    np.testing.assert_array_equal(applied, desired[:, :7])
    assert np.abs(desired[1, :7] - np.array(Q_SCOOP_READY)).max() < 1e-3   # no jump to the goal
    assert np.all(np.abs(desired[:, 14:]) <= A_LIMIT * (1 + 1e-9))
    q_arm = emulator.GetOutputPort("station.panda.state_estimated").Eval(simulator.get_context())[:7]
    np.testing.assert_allclose(q_arm, q_goal, atol=2.5e-3)
