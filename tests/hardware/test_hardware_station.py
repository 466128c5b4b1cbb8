"""Hardware station and robot emulator: contract, LCM round trip, stamping, safety pieces."""

import dataclasses as dc
import time

import numpy as np
import pytest
from drake import lcmt_force_torque, lcmt_panda_command, lcmt_panda_status
from pydrake.lcm import DrakeLcm
from pydrake.manipulation import PandaCommandSender, PandaControlMode
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_lfd.errors import ConfigError
from drake_lfd.robot import panda_params
from drake_lfd.execution.command_shaping import at_rest
from drake_lfd.robot import libfranka
from drake_lfd.station.hardware.command_limits import JointCommandLimiter, guarded_step
from drake_lfd.station.scenario import ROBOT_DRIVER
from drake_lfd.station.sim.driver_command_path import driver_path
from drake_lfd.station.emulator.station import build_emulator
from drake_lfd.station.hardware.station import build_hardware_station, wait_for_first_status
from drake_lfd.station.hardware.config import HardwareConfig, load_hardware_config
from drake_lfd.station.hardware.lcm_codecs import (
    NO_MESSAGE,
    ForceTorqueDecoder,
    ForceTorqueEncoder,
    GripperCommandDecoder,
    GripperCommandEncoder,
    MessageStamp,
    PandaCommandWallClock,
    cpp_serializer,
)
from drake_lfd.robot.robot_model import Q_SCOOP_READY
from drake_lfd.station.scenario import SensorModel, load_scenario
from drake_lfd.station.sim.station import build_sim_station
from drake_lfd.station.hardware.watchdog import HardwareLinkError, MessageWatchdog


def empty_quiet_scenario():
    """The default scenario without the object, with a noise-free sensor."""
    scenario = load_scenario()
    scenario.object = ""
    scenario.sensor = SensorModel(force_noise_std=0.0, torque_noise_std=0.0)
    return scenario


CONTRACT = {"panda.position": 7, "gripper.command": 1, "panda.state_estimated": 14,
            "panda.torque_external": 7, "ft_sensor.wrench": 6}


def vector_ports(diagram):
    ports = [diagram.get_input_port(i) for i in range(diagram.num_input_ports())]
    ports += [diagram.get_output_port(i) for i in range(diagram.num_output_ports())]
    return {port.get_name(): port.size() for port in ports}


def test_both_stations_export_the_contract():
    hardware = vector_ports(build_hardware_station(HardwareConfig(), DrakeLcm("memq://")))
    sim = vector_ports(build_sim_station(empty_quiet_scenario()))
    assert {name: sim[name] for name in CONTRACT} == CONTRACT
    assert {name: hardware[name] for name in CONTRACT} == CONTRACT
    # Beyond the contract: sim-only truth.*, hardware-only watchdog.stale.
    assert set(hardware) - set(CONTRACT) == {"watchdog.stale"}
    assert all(name.startswith("truth.") for name in set(sim) - set(CONTRACT))


def test_default_config_file_loads_and_bad_values_raise(tmp_path):
    assert load_hardware_config() == HardwareConfig()
    bad = tmp_path / "bad.yaml"
    bad.write_text("status_timeout: 0.0001\n")
    with pytest.raises(ConfigError, match="status_timeout"):
        load_hardware_config(bad)
    bad.write_text("no_such_field: 1\n")
    with pytest.raises(ConfigError, match="bad.yaml"):
        load_hardware_config(bad)
    for servo in ("joint_stiffness: [3000.0, 3000.0]\n", "joint_damping: [80, 120, 90, 100, 22, 24, 0]\n"):
        bad.write_text(servo)
        with pytest.raises(ConfigError, match="7 positive numbers"):
            load_hardware_config(bad)


def _limits_ok(q, period=0.001):
    """The commands q (n, 7) within 0.9 x libfranka's velocity, acceleration and jerk limits."""
    v = np.diff(q, axis=0) / period
    a = np.diff(v, axis=0) / period
    j = np.diff(a, axis=0) / period
    return all(np.all(np.abs(x) <= 0.9 * limit * (1 + 1e-6))
               for x, limit in ((v, libfranka.V_LIMIT), (a, libfranka.A_LIMIT), (j, libfranka.J_LIMIT)))


def test_guarded_step_clamps_to_the_joint_limits_within_libfrankas():
    dt = 0.001
    far = panda_params.Q_MAX + 1.0
    state, q = at_rest(Q_SCOOP_READY), []
    for _ in range(5000):  # 5 s: far longer than any joint needs
        state = guarded_step(state, far, False, dt)
        q.append(state.q)
    q = np.array(q)
    assert np.all(q <= panda_params.Q_MAX + 1e-12) and _limits_ok(q)  # never beyond a limit
    np.testing.assert_allclose(q[-1], panda_params.Q_MAX, atol=1e-9)


def test_limiter_starts_from_measured_brakes_when_stale_and_rejoins():
    """A start-up jump, then the desired moving at 0.3 rad/s: the command leaves the measured
    position within the limits; stale for 0.1 s, it brakes to rest within them and stays there;
    fresh again, it is shaped back onto the desired. Through a real driver's path
    (driver_command_path) libfranka's limiter changes none of it: it does not ring."""
    period = 0.001
    limiter = JointCommandLimiter(period)
    simulator = Simulator(limiter)
    context = simulator.get_mutable_context()
    q_measured = np.array(Q_SCOOP_READY)
    for name, value in (("measured", q_measured), ("desired", q_measured + 0.3), ("stale", [0.0])):
        limiter.GetInputPort(name).FixValue(context, value)
    simulator.Initialize()
    np.testing.assert_allclose(limiter.get_output_port().Eval(context), q_measured)
    command, stale = [], lambda t: 1.0 <= t < 1.1
    for k in range(1, 2500):
        t = k * period
        limiter.GetInputPort("desired").FixValue(context, q_measured + 0.3 + 0.3 * max(0.0, t - 0.6))
        limiter.GetInputPort("stale").FixValue(context, [1.0 if stale(t) else 0.0])
        simulator.AdvanceTo(t + 0.5 * period)
        command.append(limiter.get_output_port().Eval(context).copy())
    q = np.array(command)
    assert _limits_ok(q)
    at_rest_while_stale = q[1060:1099]   # braking from 0.3 rad/s takes < 0.05 s at 0.9 x 7.5 rad/s^2
    assert np.abs(np.diff(at_rest_while_stale, axis=0)).max() < 1e-12
    np.testing.assert_allclose(q[-1], q_measured + 0.3 + 0.3 * (2.499 - 0.6), atol=1e-6)   # back on the desired
    np.testing.assert_allclose(driver_path(q).q, driver_path(q, dc.replace(ROBOT_DRIVER, limit_rate=False)).q,
                               rtol=0, atol=1e-12)


def test_watchdog_goes_stale_after_timeout_and_recovers():
    watchdog = MessageWatchdog(["STATUS", "WRENCH"], [0.05, 0.02], period=0.001,
                               required_at_start=["STATUS"])
    simulator = Simulator(watchdog)
    context = simulator.get_mutable_context()
    watchdog.get_input_port(0).FixValue(context, [10.0])
    watchdog.get_input_port(1).FixValue(context, [10.0])
    simulator.Initialize()
    simulator.AdvanceTo(0.0195)
    assert watchdog.get_output_port().Eval(context)[0] == 0.0
    simulator.AdvanceTo(0.0215)  # the wrench stamp has not changed for > 20 ms
    assert watchdog.get_output_port().Eval(context)[0] == 1.0
    assert watchdog.stale_streams(context) == ["WRENCH"]
    watchdog.get_input_port(1).FixValue(context, [10.02])  # a new wrench message
    simulator.AdvanceTo(0.0225)
    assert watchdog.get_output_port().Eval(context)[0] == 0.0
    simulator.AdvanceTo(0.0415)
    assert watchdog.stale_streams(context) == []
    simulator.AdvanceTo(0.0515)  # both unchanged since: status > 50 ms, wrench > 20 ms
    assert watchdog.stale_streams(context) == ["STATUS", "WRENCH"]


def test_watchdog_refuses_to_start_without_a_required_stream():
    watchdog = MessageWatchdog(["PANDA_STATUS"], [0.05], period=0.001,
                               required_at_start=["PANDA_STATUS"])
    simulator = Simulator(watchdog)
    watchdog.get_input_port(0).FixValue(simulator.get_mutable_context(), [NO_MESSAGE])
    with pytest.raises(HardwareLinkError, match="PANDA_STATUS"):
        simulator.Initialize()


def test_wait_for_first_status_raises_without_a_robot():
    config = HardwareConfig(first_status_timeout=0.05)
    with pytest.raises(HardwareLinkError, match="PANDA_STATUS.*memq://"):
        wait_for_first_status(DrakeLcm("memq://"), config)


def test_commands_are_stamped_with_the_wall_clock():
    builder = DiagramBuilder()
    sender = builder.AddSystem(PandaCommandSender(7, PandaControlMode.kPosition))
    stamper = builder.AddSystem(PandaCommandWallClock(clock=lambda: 1765584000.123456))
    builder.Connect(sender.get_output_port(), stamper.get_input_port())
    builder.ExportInput(sender.get_position_input_port(), "q")
    builder.ExportOutput(stamper.get_output_port(), "command")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    context.SetTime(3.5)  # the sender stamps this
    q = np.array(Q_SCOOP_READY)
    diagram.get_input_port().FixValue(context, q)
    value = diagram.get_output_port().EvalAbstract(context)
    message = lcmt_panda_command.decode(cpp_serializer(lcmt_panda_command).Serialize(value))
    assert message.utime == 1765584000123456
    np.testing.assert_array_equal(message.joint_position, q)
    assert message.control_mode_expected == int(PandaControlMode.kPosition)
    assert message.num_joint_velocity == 0 and message.num_joint_torque == 0


def test_wrench_and_gripper_codecs_round_trip():
    encoder, decoder = ForceTorqueEncoder(clock=lambda: 2.5), ForceTorqueDecoder()
    context = encoder.CreateDefaultContext()
    F_S_S = np.array([1.0, -2.0, 3.5, 0.1, -0.2, 0.3])
    encoder.get_input_port().FixValue(context, F_S_S)
    message = encoder.get_output_port().Eval(context)
    assert message.timestamp == 2500
    decoded_message = lcmt_force_torque.decode(message.encode())  # through the wire format
    dcontext = decoder.CreateDefaultContext()
    decoder.get_input_port().FixValue(dcontext, decoded_message)
    np.testing.assert_array_equal(decoder.get_output_port().Eval(dcontext), F_S_S)
    stamp = MessageStamp(lcmt_force_torque, field="timestamp", scale=1e-3, cpp=False)
    scontext = stamp.CreateDefaultContext()
    stamp.get_input_port().FixValue(scontext, lcmt_force_torque())
    assert stamp.get_output_port().Eval(scontext)[0] == NO_MESSAGE
    stamp.get_input_port().FixValue(scontext, decoded_message)
    assert stamp.get_output_port().Eval(scontext)[0] == pytest.approx(2.5)

    gripper_out, gripper_in = GripperCommandEncoder(), GripperCommandDecoder(initial_closure=0.3)
    gcontext, icontext = gripper_out.CreateDefaultContext(), gripper_in.CreateDefaultContext()
    gripper_in.get_input_port().FixValue(icontext, gripper_in.get_input_port().Allocate().get_value())
    assert gripper_in.get_output_port().Eval(icontext)[0] == 0.3  # nothing received yet
    for closure, expected in ((0.7, 0.7), (1.4, 1.0)):
        gripper_out.get_input_port().FixValue(gcontext, [closure])
        gripper_in.get_input_port().FixValue(icontext, gripper_out.get_output_port().Eval(gcontext))
        assert gripper_in.get_output_port().Eval(icontext)[0] == expected


def test_round_trip_over_lcm_moves_the_emulated_arm():
    """Hardware station and emulator in one diagram on one memq LCM: a command goes out on
    PANDA_COMMAND, the simulated arm follows it, its status comes back on PANDA_STATUS."""
    config = HardwareConfig(first_status_timeout=1.0)
    lcm = DrakeLcm("memq://")
    builder = DiagramBuilder()
    emulator = builder.AddSystem(build_emulator(empty_quiet_scenario(), config, lcm))
    station = builder.AddSystem(build_hardware_station(config, lcm))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    context = station.GetMyContextFromRoot(root)
    q_ready = np.array(Q_SCOOP_READY)
    q_goal = q_ready + 0.02
    station.GetInputPort("panda.position").FixValue(context, q_goal)
    station.GetInputPort("gripper.command").FixValue(context, [0.5])
    emulator.ForcedPublish(emulator.GetMyContextFromRoot(root))  # the emulator's first status
    wait_for_first_status(lcm, config)
    simulator.Initialize()
    state = station.GetOutputPort("panda.state_estimated")
    np.testing.assert_allclose(state.Eval(context)[:7], q_ready, atol=1e-6)
    # The hardware station ramps the 20 mrad step at the velocity limit; the emulated driver's
    # low-pass and libfranka's rate limiter then settle it within 0.6 s (test_driver_command_path).
    simulator.AdvanceTo(0.8)
    q_station = state.Eval(context)[:7]
    q_emulated = emulator.GetOutputPort("station.panda.state_estimated").Eval(
        emulator.GetMyContextFromRoot(root))[:7]
    # The status lags the simulated arm by at most one 1 ms publish period.
    np.testing.assert_allclose(q_station, q_emulated, atol=2e-3 * panda_params.V_MAX.max())
    # Moved the whole 20 mrad step but for the joint PD's steady error under the tool (< 2.5 mrad).
    np.testing.assert_allclose(q_station, q_goal, atol=2.5e-3)
    assert station.GetOutputPort("watchdog.stale").Eval(context)[0] == 0.0
    wrench = station.GetOutputPort("ft_sensor.wrench").Eval(context)
    wrench_emulated = emulator.GetOutputPort("station.ft_sensor.wrench").Eval(
        emulator.GetMyContextFromRoot(root))
    assert np.linalg.norm(wrench[:3]) > 1.0  # the tool's weight, not the receiver's zeros
    np.testing.assert_allclose(wrench, wrench_emulated, atol=0.5)


def test_lockstep_applies_every_command_for_exactly_one_step(position_command):
    """Commands queued faster than the emulator steps: each drives one 1 ms step, in order
    (none skipped, none repeated), and the simulation time is the command count."""
    from drake_lfd.station.emulator.station import CommandLockstep

    config = HardwareConfig()
    lcm = DrakeLcm("memq://")
    emulator = build_emulator(empty_quiet_scenario(), config, lcm, lockstep=True)
    simulator = Simulator(emulator)
    lockstep = CommandLockstep(lcm, config, emulator)
    lockstep.hold_empty(simulator.get_mutable_context())
    simulator.Initialize()
    receiver = emulator.GetSubsystemByName("panda.command_receiver")
    commanded = receiver.get_commanded_position_output_port()
    targets = [np.array(Q_SCOOP_READY) + 1e-4 * k for k in range(1, 6)]
    for q in targets:  # all published before the emulator takes one
        lcm.Publish(config.panda_command_channel, position_command(q).encode())
    seen = []
    for _ in targets:
        lockstep.advance(simulator, until=1.0)
        seen.append(commanded.Eval(receiver.GetMyContextFromRoot(simulator.get_context())).copy())
    for q, applied in zip(targets, seen):
        np.testing.assert_allclose(applied, q, atol=1e-12)
    # Each tick ends half a period past a step: 1.5 ms for the first (steps 0 and 1), then 1 ms each.
    assert simulator.get_context().get_time() == pytest.approx(1.5e-3 + 4e-3, abs=1e-9)
    # The emulator's log: each command with the emulator time it drove from, in order.
    np.testing.assert_allclose([t for t, _ in lockstep.command_log], [0.0, 1.5e-3, 2.5e-3, 3.5e-3, 4.5e-3], atol=1e-12)
    np.testing.assert_array_equal([q for _, q in lockstep.command_log], targets)


def test_lockstep_holds_its_clock_at_zero_until_the_first_command(position_command):
    """A run that subscribes late or takes long to build finds the arm at rest at time 0: before
    the first command the emulator re-publishes the status and wrench of time 0 (the silenced
    publishers too), and that command drives the first step, from time 0."""
    from drake_lfd.station.emulator.station import CommandLockstep

    config = HardwareConfig()
    for silent_after in (None, 10.0):
        lcm = DrakeLcm("memq://")
        emulator = build_emulator(empty_quiet_scenario(), config, lcm, lockstep=True,
                                  silent_after=None if silent_after is None else float("inf"))
        simulator = Simulator(emulator)
        lockstep = CommandLockstep(lcm, config, emulator, silent_after=silent_after)
        lockstep.hold_empty(simulator.get_mutable_context())
        simulator.Initialize()
        stamps, wrenches = [], []
        lcm.Subscribe(config.panda_status_channel, lambda data: stamps.append(lcmt_panda_status.decode(data).utime))
        lcm.Subscribe(config.ft_channel, wrenches.append)
        for _ in range(20):   # 20 status periods of wall time without a command: the clock waits
            lockstep.advance(simulator, until=1.0)
        assert simulator.get_context().get_time() == 0.0, silent_after
        assert len(stamps) >= 10 and set(stamps) == {0}, (silent_after, stamps)
        assert len(wrenches) >= 10
        lcm.Publish(config.panda_command_channel, position_command(Q_SCOOP_READY).encode())
        lockstep.advance(simulator, until=1.0)
        assert [t for t, _ in lockstep.command_log] == [0.0]
        assert simulator.get_context().get_time() == pytest.approx(1.5e-3, abs=1e-9)


def test_a_silent_emulator_stops_status_and_wrench_but_still_executes_commands():
    """The lost link (--silent-after): no PANDA_STATUS and no wrench after the time; commands still
    reach the arm."""
    from drake_lfd.station.emulator.silence import publishes

    config = HardwareConfig()
    lcm = DrakeLcm("memq://")
    emulator = build_emulator(empty_quiet_scenario(), config, lcm, silent_after=0.0105)
    stamps = {config.panda_status_channel: [], config.ft_channel: []}
    lcm.Subscribe(config.panda_status_channel,
                  lambda data: stamps[config.panda_status_channel].append(lcmt_panda_status.decode(data).utime))
    lcm.Subscribe(config.ft_channel, lambda data: stamps[config.ft_channel].append(lcmt_force_torque.decode(data)))
    simulator = Simulator(emulator)
    simulator.Initialize()
    q_target = np.array(Q_SCOOP_READY) + 0.002
    message = lcmt_panda_command()
    message.control_mode_expected = lcmt_panda_status.CONTROL_MODE_POSITION
    message.num_joint_position = 7
    message.joint_position = list(q_target)
    for k in range(1, 41):
        message.utime = int(time.time() * 1e6)
        lcm.Publish(config.panda_command_channel, message.encode())
        simulator.AdvanceTo((k + 0.5) * 1e-3)
        lcm.HandleSubscriptions(0)
    # Status at 0, 1, ..., 10 ms (stamped with the emulator's time), then none; the wrench alike.
    assert stamps[config.panda_status_channel] == [1000 * k for k in range(11)]
    assert len(stamps[config.ft_channel]) == 11
    # The commands still reached the arm after the link fell silent, and it moved (joint PD:
    # more than half of the 2 mrad step in 40 ms).
    receiver = emulator.GetSubsystemByName("panda.command_receiver")
    commanded = receiver.get_commanded_position_output_port().Eval(receiver.GetMyContextFromRoot(simulator.get_context()))
    np.testing.assert_array_equal(commanded, q_target)
    q = emulator.GetOutputPort("station.panda.state_estimated").Eval(simulator.get_context())[:7]
    assert np.all(q - np.array(Q_SCOOP_READY) > 0.001), q - np.array(Q_SCOOP_READY)
    assert publishes(0.0104, 0.0105) and not publishes(0.0105, 0.0105)
