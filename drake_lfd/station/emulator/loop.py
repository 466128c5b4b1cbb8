"""The emulator's run: the sim station behind the LCM protocol until a duration or a stop
signal (Ctrl-C, SIGTERM), in real time or in lockstep with the controller's commands."""

import dataclasses as dc
import json
import signal

import numpy as np

from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import Simulator

from drake_lfd.errors import ConfigError
from drake_lfd.io.atomic import atomic_path
from drake_lfd.station.emulator.station import CommandLockstep, build_emulator, dropped_commands, lift_result
from drake_lfd.station.sim.station import seed_sensor_noise


@dc.dataclass
class EmulatorResult:
    time: float                    # simulated time at the stop, s
    real_time_factor: float
    dropped_commands: dict         # reason -> count
    lift: object                   # ground-truth LiftResult of the pick, None without an object
    commands: list = dc.field(default_factory=list)  # lockstep: [(emulator time, q (7))] applied

    def as_json(self):
        return {"time": self.time, "real_time_factor": self.real_time_factor,
                "dropped_commands": self.dropped_commands,
                "lift": None if self.lift is None else dc.asdict(self.lift)}


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def run_emulator(scenario, config, duration=float("inf"), lockstep=False, on_ready=None, silent_after=None):
    """Emulates the robot until `duration` s of simulated time or SIGINT/SIGTERM ->
    EmulatorResult. `lockstep`: every received command drives exactly one control period
    (`CommandLockstep`, which logs them); otherwise the simulator keeps real time. `on_ready()`
    is called once the emulator is up, just before it runs. `silent_after` (lockstep only): that
    many s of emulator time after the first command, status and wrench stop; the commands are
    still executed (the lost link)."""
    if silent_after is not None and not lockstep:
        raise ConfigError("--silent-after: only with --lockstep (it counts from the first command)")
    lcm = DrakeLcm(config.lcm_url)
    emulator = build_emulator(scenario, config, lcm, lockstep=lockstep,
                              silent_after=None if silent_after is None else float("inf"))
    simulator = Simulator(emulator)
    simulator.set_target_realtime_rate(0.0 if lockstep else 1.0)
    station = emulator.GetSubsystemByName("sim_station")
    seed_sensor_noise(station, station.GetMyMutableContextFromRoot(simulator.get_mutable_context()),
                      scenario.sensor.seed)
    stepper = CommandLockstep(lcm, config, emulator, silent_after=silent_after) if lockstep else None
    if stepper:
        stepper.hold_empty(simulator.get_mutable_context())
    simulator.Initialize()
    if on_ready:
        on_ready()
    # `kill` stops it like Ctrl-C; SIGINT too is handled here, for a process that inherited it
    # ignored (a child of a background job: Python then installs no KeyboardInterrupt of its own).
    previous = {sig: signal.signal(sig, _interrupt) for sig in (signal.SIGTERM, signal.SIGINT)}
    try:
        if stepper is None:
            simulator.AdvanceTo(duration)
        while stepper is not None and simulator.get_context().get_time() < duration:
            stepper.advance(simulator, duration)
    except KeyboardInterrupt:
        pass
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    context = simulator.get_context()
    return EmulatorResult(context.get_time(), simulator.get_actual_realtime_rate(),
                          dropped_commands(emulator, context), lift_result(emulator, context, scenario),
                          stepper.command_log if stepper else [])


def write_command_log(result, path):
    """The commands the emulator applied, as .npz: t (N,) emulator time, s; q (N, 7) rad."""
    t = np.array([time for time, _ in result.commands], dtype=float)
    q = np.array([q for _, q in result.commands], dtype=float).reshape(len(t), -1)
    with atomic_path(path) as tmp:
        np.savez(tmp, t=t, q=q)
    return path


def write_emulator_result(result, path):
    """The result as JSON (atomic write)."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(result.as_json(), indent=1))
    return path
