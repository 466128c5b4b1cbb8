"""One run of a learned skill on the robot: the hardware station + the controller, in real time.

`run_on_hardware(config, skill, X_WK_believed)` builds the hardware station on the config's
LCM URL, waits for the first PANDA_STATUS (HardwareLinkError on timeout), builds the
controller from that status's joint positions (never from a constant), and runs the diagram
at `realtime_rate` (or, with `pace_on_status`, on the robot's clock: see `StatusPacer`) until
one of:
  "lift complete": the executed primitive has been 3 for its learned duration + 0.5 s;
  "supervisor stopped": the supervisor reached STOP (retries exhausted, force limit);
  "duration": `duration` s of diagram time passed;
  "stale": watchdog.stale held for longer than config.stale_abort_after (the limiter held
    the arm all the while); `HardwareRun.stale` names the streams and their ages.
"""

import dataclasses as dc
import time

import numpy as np
from drake import lcmt_panda_status
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_lfd.app.controller import ControllerOptions, build_controller, connect, initialize_controller
from drake_lfd.app.sim_run import add_loggers
from drake_lfd.execution.sequencer import SupervisorMode
from drake_lfd.station.hardware.station import build_hardware_station, make_lcm, wait_for_first_status

LOG_PERIOD = 0.01
# Diagram time between two checks of the stop conditions, s.
CHECK_PERIOD = 0.05
LIFT_HOLD = 0.5
# Paced run: wall time without a status before the diagram time runs on by the wall clock, s.
# Longer than a scheduler stall of a loaded machine (tens of ms), which must not make the
# run outpace the robot; short enough that a dead robot still ends the run as "stale".
PACED_SILENCE = 0.5


@dc.dataclass
class HardwareRun:
    outcome: str                   # see the module doc
    attempts: int
    events: list                   # the supervisor's (time, decision, reason)
    stale: dict                    # stream -> s since its last message, when outcome == "stale"
    highest_primitive: int         # the furthest executed primitive reached
    time: float                    # diagram time at the end, s
    wall_time: float
    logs: dict                     # name -> (t (N,), data (N, d))


class StatusPacer:
    """Paces the run on PANDA_STATUS, as a Franka control loop is driven by the robot's state.

    The diagram time follows the status stamps: `next_target(now)` pumps `lcm` until a status
    newer than the last one arrives and returns the diagram time it stands for plus half a
    control period `tick` (the first call anchors the current status at `now`; the run
    advances to each target, so every tick is computed from the state of its own time, and
    exactly once: a target between two ticks does not depend on how the stamps round). For a robot (or emulator) slower than real
    time: both ends then share the robot's clock. When no status arrives for `silence_after`
    s of wall time, the diagram time runs on with the wall clock instead, so the watchdog
    still sees a silent robot (and the run aborts as "stale").
    """

    def __init__(self, lcm, channel, first_utime, silence_after, tick, clock=time.monotonic):
        self._lcm, self._clock, self._silence_after, self._half_tick = lcm, clock, silence_after, tick / 2
        self._latest = self._consumed = first_utime
        self._offset = None  # diagram time - status time, s
        lcm.Subscribe(channel, self._on_status)

    def _on_status(self, data):
        self._latest = lcmt_panda_status.decode(data).utime

    def next_target(self, now):
        if self._offset is None:
            self._consumed, self._offset = self._latest, now - self._latest * 1e-6
            return now
        deadline = self._clock() + self._silence_after
        while self._latest == self._consumed and self._clock() < deadline:
            self._lcm.HandleSubscriptions(1)
        if self._latest == self._consumed:
            return now + self._silence_after
        self._consumed = self._latest
        return self._latest * 1e-6 + self._offset + self._half_tick


def build_hardware_run(config, skill, X_WTc_nominal, lcm, options=ControllerOptions()):
    """Station, first status, controller: (diagram, controller, loggers, first status)."""
    builder = DiagramBuilder()
    station = builder.AddNamedSystem("station", build_hardware_station(config, lcm))
    first_status = wait_for_first_status(lcm, config)
    q_initial = np.array(first_status.joint_position)
    controller = builder.AddNamedSystem("controller", build_controller(
        skill, X_WTc_nominal, q_initial, options))
    connect(builder, station, controller)
    loggers = add_loggers(builder, station, controller, wrench_period=LOG_PERIOD, period=LOG_PERIOD)
    loggers["stale"] = LogVectorOutput(station.GetOutputPort("watchdog.stale"), builder, LOG_PERIOD)
    return builder.Build(), controller, loggers, first_status


def run_on_hardware(config, skill, X_WTc_nominal, duration=None, realtime_rate=1.0, lcm=None,
                    options=ControllerOptions(), on_start=None, pace_on_status=False):
    """Runs the skill on the robot behind `config` (see the module doc) -> HardwareRun.
    `on_start(q_initial)` is called once the first status arrived, just before moving.
    `pace_on_status`: advance on the status stamps (StatusPacer) instead of `realtime_rate`."""
    lcm = lcm if lcm is not None else make_lcm(config)
    diagram, controller, loggers, first_status = build_hardware_run(config, skill, X_WTc_nominal, lcm, options)
    q_initial = np.array(first_status.joint_position)
    pacer = (StatusPacer(lcm, config.panda_status_channel, first_status.utime, PACED_SILENCE,
                         config.control_period)
             if pace_on_status else None)
    simulator = Simulator(diagram)
    simulator.set_target_realtime_rate(0.0 if pace_on_status else realtime_rate)
    context = simulator.get_mutable_context()
    initialize_controller(controller, context, q_initial)
    simulator.Initialize()
    if on_start:
        on_start(q_initial)
    station = diagram.GetSubsystemByName("station")
    watchdog = station.GetSubsystemByName("watchdog")
    controller_context = controller.GetMyContextFromRoot(context)
    lift_for = float(np.asarray(skill.primitive_durations)[2]) + LIFT_HOLD
    duration = float("inf") if duration is None else duration
    lift_since = stale_since = None
    highest, outcome, stale = 0, "duration", {}
    next_check = CHECK_PERIOD
    wall = time.perf_counter()
    while context.get_time() < duration:
        target = pacer.next_target(context.get_time()) if pacer else context.get_time() + CHECK_PERIOD
        if target > context.get_time():  # a late status (after a silence) does not go back
            simulator.AdvanceTo(min(target, duration))
        now = context.get_time()
        if now < next_check:
            continue
        next_check = now + CHECK_PERIOD
        primitive = int(controller.GetOutputPort("primitive").Eval(controller_context)[0])
        highest = max(highest, primitive)
        if controller.GetOutputPort("supervisor.mode").Eval(controller_context)[0] == SupervisorMode.STOP:
            outcome = "supervisor stopped"
            break
        lift_since = (lift_since if lift_since is not None else now) if primitive == 3 else None
        if lift_since is not None and now - lift_since >= lift_for:
            outcome = "lift complete"
            break
        ages = watchdog.stale_ages(watchdog.GetMyContextFromRoot(context))
        stale_since = (stale_since if stale_since is not None else now) if ages else None
        if stale_since is not None and now - stale_since > config.stale_abort_after:
            outcome, stale = "stale", ages
            break
    wall = time.perf_counter() - wall
    supervisor = controller.GetSubsystemByName("supervisor")
    retries = int(supervisor.GetOutputPort("retries").Eval(supervisor.GetMyContextFromRoot(context))[0])
    logs = {name: (logger.FindLog(context).sample_times().copy(), logger.FindLog(context).data().T.copy())
            for name, logger in loggers.items()}
    return HardwareRun(outcome, retries + 1, list(supervisor.events), stale, highest,
                       context.get_time(), wall, logs)


def hardware_run_header(run, config, skill_path, X_WK_pose):
    """The JSON header of a hardware run's log file."""
    return {"hardware_config": dc.asdict(config), "skill": str(skill_path), "stack_pose": list(X_WK_pose),
            "outcome": run.outcome, "attempts": run.attempts, "stale": run.stale,
            "highest_primitive": run.highest_primitive, "time": run.time, "wall_time": run.wall_time,
            "events": [[float(t), d, why] for t, d, why in run.events]}
