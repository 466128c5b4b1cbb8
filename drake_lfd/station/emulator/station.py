"""The robot emulator: the simulated station behind the hardware station's LCM protocol.

`build_emulator(scenario, config, lcm)` plays drake-franka-driver and the sensors:
PANDA_COMMAND (lcmt_panda_command, position mode) -> PandaCommandGate (drops commands the
driver would not execute: stale utime, not position mode; `dropped_commands`) -> PandaCommandReceiver -> the sim
station's panda.position (before the first command it holds the measured position), which the
station's driver command path processes as drake-franka-driver and libfranka do (the config's
driver_low_pass_hz and driver_limit_rate in the scenario's command_interface);
the station's state and external torques -> PandaStatusSender -> PANDA_STATUS every
status_publish_period (commanded
velocity/acceleration/torque and measured torque as zeros: the sim does not model them); ft_sensor.wrench -> lcmt_force_torque every wrench_publish_period;
the gripper channel (lcmt_robot_state) -> gripper.command (scenario.gripper_initial until
the first message). Run it in real time to stand in for the robot in another process.
PANDA_STATUS is stamped with the simulation time (as the driver stamps its robot's clock),
so a run paced on status (`run_on_hardware(pace_on_status=True)`) shares the emulator's
clock even when it cannot keep real time. `CommandLockstep` makes it wait for the
controller instead: every received command, in order, drives one control period (the
emulator is then built with `lockstep=True`: the commands enter through its input port
panda.command, not a subscriber that would keep only the latest), which with a paced run
gives the in-process episode's timing (the command of tick k drives the step k -> k+1) at
any speed, and logs every command it applied with the emulator time it drove (`command_log`).
With `silent_after`, the status and wrench stop at that emulator time (`silence.py`: the lost
link) while the commands are still received and executed. `lift_result` judges the pick by
ground truth (the emulator knows it; the controller never does).
"""

import collections
import dataclasses as dc
import math
import time

import numpy as np
from drake import lcmt_force_torque, lcmt_panda_command, lcmt_panda_status, lcmt_robot_state
from pydrake.manipulation import PandaCommandReceiver, PandaControlMode, PandaStatusSender
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import ConstantVectorSource, Demultiplexer

from drake_lfd.station.sim.ground_truth import judge_lift
from drake_lfd.station.hardware.station import NUM_JOINTS
from drake_lfd.station.hardware.command_gate import PandaCommandGate
from drake_lfd.station.emulator.silence import SilencedPublisher
from drake_lfd.station.hardware.lcm_codecs import ForceTorqueEncoder, GripperCommandDecoder, cpp_serializer
from drake_lfd.robot.robot_model import TOOL_FRAME
from drake_lfd.station.sim.station import build_sim_station


def _add_publisher(builder, name, lcm, channel, lcm_type, period, silent_after, cpp):
    """LcmPublisherSystem of `channel`, or a SilencedPublisher when the link falls silent."""
    publisher = (LcmPublisherSystem.Make(channel=channel, lcm_type=lcm_type, lcm=lcm, publish_period=period,
                                         use_cpp_serializer=cpp)
                 if silent_after is None else SilencedPublisher(lcm, channel, lcm_type, period, silent_after, cpp))
    return builder.AddNamedSystem(name, publisher)


def _add_arm(builder, station, config, lcm, lockstep, silent_after):
    state = builder.AddNamedSystem("panda.state_demux", Demultiplexer([NUM_JOINTS, NUM_JOINTS]))
    builder.Connect(station.GetOutputPort("panda.state_estimated"), state.get_input_port())
    gate = builder.AddNamedSystem("panda.command_gate", PandaCommandGate(
        config.status_publish_period, config.command_expire_sec))
    if lockstep:
        builder.ExportInput(gate.get_input_port(), "panda.command")
    else:
        subscriber = builder.AddNamedSystem("panda.command_subscriber", LcmSubscriberSystem.Make(
            channel=config.panda_command_channel, lcm_type=lcmt_panda_command, lcm=lcm,
            use_cpp_serializer=True))
        builder.Connect(subscriber.get_output_port(), gate.get_input_port())
    receiver = builder.AddNamedSystem("panda.command_receiver",
                                      PandaCommandReceiver(NUM_JOINTS, PandaControlMode.kPosition))
    builder.Connect(gate.get_output_port(), receiver.get_message_input_port())
    builder.Connect(state.get_output_port(0), receiver.get_position_measured_input_port())
    builder.Connect(receiver.get_commanded_position_output_port(),
                    station.GetInputPort("panda.position"))

    sender = builder.AddNamedSystem("panda.status_sender", PandaStatusSender(NUM_JOINTS))
    builder.Connect(state.get_output_port(0), sender.get_position_measured_input_port())
    builder.Connect(state.get_output_port(1), sender.get_velocity_measured_input_port())
    builder.Connect(receiver.get_commanded_position_output_port(),
                    sender.get_position_commanded_input_port())
    builder.Connect(station.GetOutputPort("panda.torque_external"),
                    sender.get_torque_external_input_port())
    # Signals the sim station does not have are reported as zeros.
    zeros = builder.AddNamedSystem("panda.unmodelled_status",
                                   ConstantVectorSource(np.zeros(NUM_JOINTS)))
    for port in (sender.get_velocity_commanded_input_port(),
                 sender.get_acceleration_commanded_input_port(),
                 sender.get_torque_commanded_input_port(),
                 sender.get_torque_measured_input_port()):
        builder.Connect(zeros.get_output_port(), port)
    publisher = _add_publisher(builder, "panda.status_publisher", lcm, config.panda_status_channel,
                               lcmt_panda_status, config.status_publish_period, silent_after, cpp=True)
    builder.Connect(sender.get_output_port(), publisher.get_input_port())


def _add_sensor_and_gripper(builder, station, scenario, config, lcm, silent_after):
    encoder = builder.AddNamedSystem("ft_sensor.encoder", ForceTorqueEncoder())
    builder.Connect(station.GetOutputPort("ft_sensor.wrench"), encoder.get_input_port())
    publisher = _add_publisher(builder, "ft_sensor.publisher", lcm, config.ft_channel, lcmt_force_torque,
                               config.wrench_publish_period, silent_after, cpp=False)
    builder.Connect(encoder.get_output_port(), publisher.get_input_port())

    subscriber = builder.AddNamedSystem("gripper.command_subscriber", LcmSubscriberSystem.Make(
        channel=config.gripper_command_channel, lcm_type=lcmt_robot_state, lcm=lcm))
    decoder = builder.AddNamedSystem("gripper.decoder",
                                     GripperCommandDecoder(scenario.gripper_initial))
    builder.Connect(subscriber.get_output_port(), decoder.get_input_port())
    builder.Connect(decoder.get_output_port(), station.GetInputPort("gripper.command"))


def build_emulator(scenario, config, lcm, meshcat=None, lockstep=False, silent_after=None):
    """Builds the emulator Diagram (the sim station's state, wrench and, with an object,
    truth.object_state are exported for tests); it pumps `lcm` itself. No input ports, or
    with `lockstep` the input panda.command (C++ lcmt_panda_command) fed by CommandLockstep.
    `silent_after` (s, emulator time): no status and no wrench from then on."""
    builder = DiagramBuilder()
    builder.AddNamedSystem("lcm", LcmInterfaceSystem(lcm))
    scenario = dc.replace(scenario, command_interface=config.driver_interface()).validate()
    station = builder.AddNamedSystem("sim_station", build_sim_station(scenario, meshcat=meshcat))
    # The wrench is published before the status of the same tick, so a run paced on status
    # has both when it computes that tick.
    _add_sensor_and_gripper(builder, station, scenario, config, lcm, silent_after)
    _add_arm(builder, station, config, lcm, lockstep, silent_after)
    names = ["panda.state_estimated", "ft_sensor.wrench"] + (["truth.object_state"] if scenario.object else [])
    for name in names:
        builder.ExportOutput(station.GetOutputPort(name), f"station.{name}")
    diagram = builder.Build()
    diagram.set_name("robot_emulator")
    return diagram


def dropped_commands(emulator, root_context):
    """{reason: count} of the commands the emulator's gate dropped so far."""
    gate = emulator.GetSubsystemByName("panda.command_gate")
    return gate.dropped(gate.GetMyContextFromRoot(root_context))


def silence_link_at(emulator, root_context, t):
    """Status and wrench fall silent from emulator time t (an emulator built with silent_after)."""
    for name in ("panda.status_publisher", "ft_sensor.publisher"):
        publisher = emulator.GetSubsystemByName(name)
        publisher.silence_at(publisher.GetMyMutableContextFromRoot(root_context), t)


def lift_result(emulator, root_context, scenario):
    """Ground truth now: the object's judge_lift LiftResult (None without an object)."""
    if not scenario.object:
        return None
    station = emulator.GetSubsystemByName("sim_station")
    plant = station.GetSubsystemByName("plant")
    X_WT = plant.CalcRelativeTransform(plant.GetMyContextFromRoot(root_context), plant.world_frame(),
                                       plant.GetFrameByName(TOOL_FRAME))
    object_state = emulator.GetOutputPort("station.truth.object_state").Eval(root_context)
    return judge_lift(scenario, object_state, X_WT)

# Lockstep: wall time without a command before the emulator runs alone, s. Longer than a
# scheduler stall of a loaded machine, which must not let the emulator run ahead of the run.
ALONE_AFTER = 1.0


class CommandLockstep:
    """Advances an emulator built with `lockstep=True` by one control period per PANDA_COMMAND.

    `advance(simulator, until)` is one tick. The commands received are queued in order; each
    is fed to the emulator's panda.command input for one control period (the simulation time
    is then the controller's command count: its own clock, and no command is skipped or
    applied twice: each tick ends half a period past a step, so it runs exactly one step
    whatever the rounding of the times). Before the first command the clock waits for it: every
    status period of wall time the status and wrench of time 0 are published again (a run that
    subscribes late, or takes long to build, finds the arm at rest at time 0, and its first
    command drives the first step: had the clock run on alone meanwhile, a paced run's second
    target would jump by the time it took, into its approach). Once no command came for
    ALONE_AFTER s of wall time (the run ended or died), it runs on alone one control period a
    tick, no faster than real time, with the last command held (the driver's gate then drops it
    as stale), so status keeps flowing. A real driver is never paced this way: it is for a
    controller run with `pace_on_status` on a machine too slow for real time.

    `command_log`: every command applied, as (emulator time it drove the step from, s, the
    commanded joint positions (7)), in order: the emulator's own record of what reached the arm.
    (Drake's LCM subscriptions keep only the newest message between two pumps: of commands sent
    faster than the emulator steps, e.g. by a paced run whose robot went silent, only some
    arrive, and its clock then counts those.)
    `silent_after` (an emulator built with silent_after): that many s after the first command
    the link falls silent (`silence_link_at`); from then on it never runs alone (there is no
    status left to keep flowing), so its clock stays the command count.
    """

    def __init__(self, lcm, config, emulator, clock=time.monotonic, silent_after=None):
        self._lcm, self._clock, self._emulator = lcm, clock, emulator
        self._silent_after, self._silent_at = silent_after, None
        self._period, self._silence = config.control_period, ALONE_AFTER
        self._status_period = config.status_publish_period
        self._serializer = cpp_serializer(lcmt_panda_command)
        self._input = emulator.GetInputPort("panda.command")
        self._queue = collections.deque()
        self._commanded = False   # a command has driven a step
        self._alone_since = None  # (wall, sim time) when it started running alone
        self.command_log = []
        lcm.Subscribe(config.panda_command_channel, self._queue.append)

    def hold_empty(self, context):
        """Before the first command: the empty message (the receiver holds the arm)."""
        self._input.FixValue(context, self._serializer.CreateDefaultValue())

    def _wait_for_command(self, timeout):
        deadline = self._clock() + timeout
        while not self._queue and self._clock() < deadline:
            self._lcm.HandleSubscriptions(1)
        return bool(self._queue)

    def _step(self, simulator, until):
        raw, value = self._queue.popleft(), self._serializer.CreateDefaultValue()
        self._serializer.Deserialize(raw, value)
        context = simulator.get_mutable_context()
        self._input.FixValue(context, value)
        self._commanded = True
        self.command_log.append((context.get_time(), list(lcmt_panda_command.decode(raw).joint_position)))
        if self._silent_after is not None and self._silent_at is None:
            self._silent_at = context.get_time() + self._silent_after
            silence_link_at(self._emulator, context, self._silent_at)
        simulator.AdvanceTo(min(self._next_tick(context.get_time()), until))

    def _next_tick(self, now):
        """Half a period past the next step time after `now`."""
        return (math.floor(now / self._period + 1e-6) + 1.5) * self._period

    def advance(self, simulator, until):
        if not self._commanded:  # the clock waits for the first command; the arm at rest says so
            if self._wait_for_command(self._status_period):
                self._step(simulator, until)
            else:
                self._emulator.ForcedPublish(simulator.get_context())
            return
        now = simulator.get_context().get_time()
        if self._silent_at is not None and now >= self._silent_at:
            timeout = float("inf")
        else:
            timeout = self._silence if self._alone_since is None else 0.0
        waited = self._wait_for_command(timeout)
        if waited:
            self._alone_since = None
            self._step(simulator, until)
            return
        if self._alone_since is None:
            self._alone_since = (self._clock(), now)
        wall, sim = self._alone_since
        time.sleep(max(0.0, (now - sim) - (self._clock() - wall)))  # not faster than real time
        simulator.AdvanceTo(min(self._next_tick(now), until))
