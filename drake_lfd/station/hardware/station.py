"""The hardware station: the station contract (DESIGN.md) over LCM to the real Panda.

`build_hardware_station(config, lcm=None)` returns a Diagram with the same ports as the
simulated station (`build_sim_station`):

Input ports:
  panda.position (7): joint position command, rad.
  gripper.command (1): finger closure, 0 open ... 1 closed.
Output ports:
  panda.state_estimated (14): [q, v] measured, from lcmt_panda_status.
  panda.torque_external (7): joint_torque_external of lcmt_panda_status, N*m.
  ft_sensor.wrench (6): [Fx Fy Fz Tx Ty Tz] in the sensor frame S, from lcmt_force_torque.
  watchdog.stale (1, hardware only): 1 while PANDA_STATUS or the wrench is older than its
    timeout; the arm command then brakes to rest (within libfranka's limits) and stays there.

Arm path: panda.position -> JointCommandLimiter (joint limits, then shaped within 0.9 x
libfranka's velocity, acceleration and jerk limits; starts at rest at the measured position,
brakes to rest when stale) -> PandaCommandSender (position mode) ->
PandaCommandWallClock (utime = wall clock, which drake-franka-driver requires) ->
LcmPublisherSystem(PANDA_COMMAND) every control_period. Call `wait_for_first_status`
before Simulator.Initialize: until a status arrives the measured position is zeros, so
initializing without one raises HardwareLinkError (the limiter starts from it).
Run it in real time (simulator.set_target_realtime_rate(1)): the watchdog measures in
diagram time.
"""

import time

from drake import lcmt_force_torque, lcmt_panda_command, lcmt_panda_status, lcmt_robot_state
from pydrake.lcm import DrakeLcm
from pydrake.manipulation import PandaCommandSender, PandaControlMode, PandaStatusReceiver
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import Multiplexer

from drake_lfd.station.hardware.command_limits import JointCommandLimiter
from drake_lfd.station.hardware.lcm_codecs import (ForceTorqueDecoder, GripperCommandEncoder,
                                          MessageStamp, PandaCommandWallClock)
from drake_lfd.station.hardware.watchdog import HardwareLinkError, MessageWatchdog

NUM_JOINTS = 7


def _add_status(builder, config, lcm):
    subscriber = builder.AddNamedSystem("panda.status_subscriber", LcmSubscriberSystem.Make(
        channel=config.panda_status_channel, lcm_type=lcmt_panda_status, lcm=lcm,
        use_cpp_serializer=True))
    receiver = builder.AddNamedSystem("panda.status_receiver", PandaStatusReceiver(NUM_JOINTS))
    builder.Connect(subscriber.get_output_port(), receiver.get_input_port())
    stamp = builder.AddNamedSystem("panda.status_stamp", MessageStamp(lcmt_panda_status))
    builder.Connect(subscriber.get_output_port(), stamp.get_input_port())
    state = builder.AddNamedSystem("panda.state_mux", Multiplexer([NUM_JOINTS, NUM_JOINTS]))
    builder.Connect(receiver.get_position_measured_output_port(), state.get_input_port(0))
    builder.Connect(receiver.get_velocity_measured_output_port(), state.get_input_port(1))
    builder.ExportOutput(state.get_output_port(), "panda.state_estimated")
    builder.ExportOutput(receiver.get_torque_external_output_port(), "panda.torque_external")
    return receiver, stamp


def _add_wrench(builder, config, lcm):
    subscriber = builder.AddNamedSystem("ft_sensor.subscriber", LcmSubscriberSystem.Make(
        channel=config.ft_channel, lcm_type=lcmt_force_torque, lcm=lcm))
    decoder = builder.AddNamedSystem("ft_sensor.decoder", ForceTorqueDecoder())
    builder.Connect(subscriber.get_output_port(), decoder.get_input_port())
    stamp = builder.AddNamedSystem("ft_sensor.stamp", MessageStamp(
        lcmt_force_torque, field="timestamp", scale=1e-3, cpp=False))
    builder.Connect(subscriber.get_output_port(), stamp.get_input_port())
    builder.ExportOutput(decoder.get_output_port(), "ft_sensor.wrench")
    return stamp


def _add_command(builder, config, lcm, receiver, stale_port):
    limiter = builder.AddNamedSystem("panda.command_limiter",
                                     JointCommandLimiter(config.control_period))
    builder.Connect(receiver.get_position_measured_output_port(), limiter.GetInputPort("measured"))
    builder.Connect(stale_port, limiter.GetInputPort("stale"))
    sender = builder.AddNamedSystem("panda.command_sender",
                                    PandaCommandSender(NUM_JOINTS, PandaControlMode.kPosition))
    builder.Connect(limiter.get_output_port(), sender.get_position_input_port())
    wall_clock = builder.AddNamedSystem("panda.command_wall_clock", PandaCommandWallClock())
    builder.Connect(sender.get_output_port(), wall_clock.get_input_port())
    publisher = builder.AddNamedSystem("panda.command_publisher", LcmPublisherSystem.Make(
        channel=config.panda_command_channel, lcm_type=lcmt_panda_command, lcm=lcm,
        publish_period=config.control_period, use_cpp_serializer=True))
    builder.Connect(wall_clock.get_output_port(), publisher.get_input_port())
    builder.ExportInput(limiter.GetInputPort("desired"), "panda.position")


def _add_gripper(builder, config, lcm):
    encoder = builder.AddNamedSystem("gripper.encoder", GripperCommandEncoder())
    publisher = builder.AddNamedSystem("gripper.command_publisher", LcmPublisherSystem.Make(
        channel=config.gripper_command_channel, lcm_type=lcmt_robot_state, lcm=lcm,
        publish_period=config.gripper_command_period))
    builder.Connect(encoder.get_output_port(), publisher.get_input_port())
    builder.ExportInput(encoder.get_input_port(), "gripper.command")


def make_lcm(config):
    """The DrakeLcm on the config's URL."""
    return DrakeLcm(config.lcm_url)


def wait_for_first_status(lcm, config):
    """Pumps `lcm` until a message arrives on the status channel (the station's subscriber,
    built on the same lcm, keeps it for initialization); HardwareLinkError after
    config.first_status_timeout s of wall time. Returns that first lcmt_panda_status."""
    received = {}  # keeps only the latest message: the subscription stays for the whole run
    lcm.Subscribe(config.panda_status_channel, lambda data: received.update(latest=data))
    deadline = time.monotonic() + config.first_status_timeout
    while not received:
        if time.monotonic() > deadline:
            raise HardwareLinkError(
                f"no {config.panda_status_channel} message on {lcm.get_lcm_url()} within "
                f"{config.first_status_timeout} s: is drake-franka-driver (or drake-lfd "
                "emulate-robot) running with the same channels and URL?")
        lcm.HandleSubscriptions(10)
    return lcmt_panda_status.decode(received["latest"])


def build_hardware_station(config, lcm=None):
    """Builds the hardware station Diagram for a (validated) HardwareConfig; see the module
    doc. `lcm` defaults to a DrakeLcm on config.lcm_url; the diagram pumps it itself."""
    lcm = lcm if lcm is not None else make_lcm(config)
    builder = DiagramBuilder()
    builder.AddNamedSystem("lcm", LcmInterfaceSystem(lcm))
    receiver, status_stamp = _add_status(builder, config, lcm)
    wrench_stamp = _add_wrench(builder, config, lcm)
    watchdog = builder.AddNamedSystem("watchdog", MessageWatchdog(
        names=[config.panda_status_channel, config.ft_channel],
        timeouts=[config.status_timeout, config.wrench_timeout],
        period=config.control_period, required_at_start=[config.panda_status_channel]))
    builder.Connect(status_stamp.get_output_port(), watchdog.get_input_port(0))
    builder.Connect(wrench_stamp.get_output_port(), watchdog.get_input_port(1))
    _add_command(builder, config, lcm, receiver, watchdog.get_output_port())
    _add_gripper(builder, config, lcm)
    builder.ExportOutput(watchdog.get_output_port(), "watchdog.stale")
    diagram = builder.Build()
    diagram.set_name("hardware_station")
    return diagram

