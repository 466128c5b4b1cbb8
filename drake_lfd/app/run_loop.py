"""One run loop for a learned skill against a station, with two drivers (sim and hardware).

`run_skill(driver, skill, X_WTc_nominal)` builds station + controller through the contract
(`build_run_diagram`), starts the controller from the driver's measured joints, and advances
to the driver's targets, checking every `driver.check_period` s of diagram time until one of:
  "lift complete": the executed primitive has been 3 for its learned duration + LIFT_HOLD;
  "supervisor stopped": the supervisor reached STOP (retries exhausted, force limit);
  "duration": the duration passed (the sim driver's default: the motion plus every retry);
  "stale": the driver's watchdog reported a silent stream for longer than
    `driver.stale_abort_after` (hardware only); `Run.stale` names the streams and their ages.
Then the driver judges the run (the sim driver by ground truth; hardware cannot).

A driver provides: check_period, stale_abort_after, log_periods (wrench, state) ->
  build_station(), initial_positions(), add_loggers(builder, station) -> {name: sink},
  configure(simulator), next_target(now), stale_ages(diagram, context) -> {stream: age},
  judge(diagram, context) -> LiftResult | None.
See `app/sim_driver.py` and `app/hardware_driver.py`.
"""

import dataclasses as dc
import time
from pathlib import Path
from typing import Optional

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_lfd.app.controller import (ControllerOptions, build_controller, connect, initialize_controller,
                                      with_derived_press_gain)
from drake_lfd.app.run_safety import safety_summary
from drake_lfd.execution.oracle import TOUCH_FORCE
from drake_lfd.execution.sequencer import SupervisorMode, retry_push_s
from drake_lfd.station.sim.true_phase import true_phase_labels
from drake_lfd.systems.diff_ik import status_changes

# How long the lift must have run past its learned duration before the run ends, s.
LIFT_HOLD = 0.5
LIFT_COMPLETE, SUPERVISOR_STOPPED, DURATION, STALE = "lift complete", "supervisor stopped", "duration", "stale"


@dc.dataclass
class Run:
    outcome: str                   # see the module doc
    retries: int
    events: list                   # the supervisor's (time, decision, reason)
    highest_primitive: int         # the furthest executed primitive reached
    time: float                    # diagram time at the end, s
    wall_time: float
    logs: dict                     # name -> (t (N,), data (N, d))
    stale: dict = dc.field(default_factory=dict)  # stream -> s since its last message ("stale")
    result: Optional[object] = None  # ground-truth LiftResult (sim only)
    force_limit_N: float = 40.0    # the supervisor's, and the controller's step, for the safety summary
    control_period: float = 0.01
    # (time s, status) each time the diff IK stopped finding solutions (systems/diff_ik.py)
    diff_ik_failures: list = dc.field(default_factory=list)

    @property
    def attempts(self) -> int:
        return self.retries + 1

    @property
    def stopped(self) -> bool:
        return self.outcome == SUPERVISOR_STOPPED


def time_in_primitive(t, primitive, which):
    """How long the logged executed primitive (t (N,), primitive (N,)) has been `which` at
    its last sample, s (0 if it is not `which` there)."""
    t, primitive = np.asarray(t), np.asarray(primitive)
    if len(t) == 0 or primitive[-1] != which:
        return 0.0
    other = np.flatnonzero(primitive != which)
    start = t[other[-1] + 1] if len(other) else t[0]
    return float(t[-1] - start)


def add_station_loggers(builder, station, wrench_period, period):
    """Loggers on the contract's sensors (wrench, joint state); name -> VectorLogSink."""
    return {"wrench": LogVectorOutput(station.GetOutputPort("ft_sensor.wrench"), builder, wrench_period),
            "state": LogVectorOutput(station.GetOutputPort("panda.state_estimated"), builder, period)}


def add_loggers(builder, station, controller, wrench_period, period):
    """Loggers on the contract's sensors and the controller's outputs (its commands, decisions,
    the supervisor's mode); name -> VectorLogSink."""
    loggers = add_station_loggers(builder, station, wrench_period, period)
    for name, port in (("command", "panda.position"), ("primitive", "primitive"), ("primitive_sensed", "primitive_sensed"),
                       ("gripper", "gripper.command"), ("mode", "supervisor.mode"), ("wrench_T", "wrench_T"),
                       ("contact_guard", "contact_guard"), ("belief", "belief"), ("tracking_lag", "tracking_lag")):
        loggers[name] = LogVectorOutput(controller.GetOutputPort(port), builder, period)
    return loggers


def build_run_diagram(driver, skill, X_WTc_nominal, options=ControllerOptions()):
    """Station + controller wired through the contract only, with loggers:
    (diagram, controller, loggers, q_initial)."""
    builder = DiagramBuilder()
    station = builder.AddNamedSystem("station", driver.build_station())
    if options.servo is None:
        options = dc.replace(options, servo=driver.servo)
    if options.shape_command is None:
        options = dc.replace(options, shape_command=driver.command_interface.limit_rate)
    # Before the robot's first status: the derivation would stand between it and the first step.
    options = with_derived_press_gain(skill, X_WTc_nominal, options)
    q_initial = np.asarray(driver.initial_positions(), dtype=float)
    controller = builder.AddNamedSystem("controller", build_controller(skill, X_WTc_nominal, q_initial, options))
    connect(builder, station, controller)
    loggers = add_loggers(builder, station, controller, *driver.log_periods)
    loggers.update(driver.add_loggers(builder, station))
    return builder.Build(), controller, loggers, q_initial


def default_duration(skill, options):
    """Long enough for the learned motion plus every allowed retry, s."""
    per_try = float(np.asarray(skill.primitive_durations).sum()) + 1.0
    return per_try * (1 + options.supervisor.max_retries) + retry_push_s(options.sequencer) * options.supervisor.max_retries


def run_skill(driver, skill, X_WTc_nominal, options=ControllerOptions(), duration=None, on_start=None):
    """Runs the skill against the driver's station until an outcome (module doc) -> Run.
    `on_start(q_initial)` is called once, just before the first step."""
    diagram, controller, loggers, q_initial = build_run_diagram(driver, skill, X_WTc_nominal, options)
    simulator = Simulator(diagram)
    driver.configure(simulator)
    context = simulator.get_mutable_context()
    initialize_controller(controller, context, q_initial)
    with status_changes() as diff_ik_failures:  # from here: the integrator's first step
        simulator.Initialize()
        if on_start:
            on_start(q_initial)
        controller_context = controller.GetMyContextFromRoot(context)
        lift_for = float(np.asarray(skill.primitive_durations)[2]) + LIFT_HOLD
        duration = float("inf") if duration is None else duration
        primitive_log = loggers["primitive"]
        highest, outcome, stale, stale_since = 0, DURATION, {}, None
        next_check = driver.check_period
        wall = time.perf_counter()
        while context.get_time() < duration:
            target = driver.next_target(context.get_time())
            if target > context.get_time():  # a late status (after a silence) does not go back
                simulator.AdvanceTo(min(target, duration))
            now = context.get_time()
            if now < next_check:
                continue
            next_check = now + driver.check_period
            primitive = int(controller.GetOutputPort("primitive").Eval(controller_context)[0])
            highest = max(highest, primitive)
            if controller.GetOutputPort("supervisor.mode").Eval(controller_context)[0] == SupervisorMode.STOP:
                outcome = SUPERVISOR_STOPPED
                break
            log = primitive_log.FindLog(context)
            if primitive == 3 and time_in_primitive(log.sample_times(), log.data()[0], 3) > lift_for:
                outcome = LIFT_COMPLETE
                break
            ages = driver.stale_ages(diagram, context)
            stale_since = (stale_since if stale_since is not None else now) if ages else None
            if stale_since is not None and now - stale_since > driver.stale_abort_after:
                outcome, stale = STALE, ages
                break
    wall = time.perf_counter() - wall
    supervisor = controller.GetSubsystemByName("supervisor")
    retries = int(supervisor.GetOutputPort("retries").Eval(supervisor.GetMyContextFromRoot(context))[0])
    logs = {name: (logger.FindLog(context).sample_times().copy(), logger.FindLog(context).data().T.copy())
            for name, logger in loggers.items()}
    return Run(outcome, retries, list(supervisor.events), highest, context.get_time(), wall, logs, stale,
               driver.judge(diagram, context), options.supervisor.force_limit_N, options.ik_period,
               list(diff_ik_failures))


def event_lines(run):
    """The run's supervisor events and the steps its diff IK found no solution, in time order, one
    printable line each."""
    lines = [(float(t), f"{decision:5s} {reason}") for t, decision, reason in run.events]
    lines += [(float(t), f"diff IK: {status} (the last velocity braked)" if status == "no solution" else f"diff IK: {status}")
              for t, status in run.diff_ik_failures]
    return [f"  {t:6.2f} s  {text}" for t, text in sorted(lines, key=lambda line: line[0])]


def run_summary(run):
    """The run as plain JSON values: outcome, attempts, events, times, how long the contact
    force guard held the contact decision back (s), the most the diff IK's tool trailed its target
    (m, `max_tracking_lag_m`), when the diff IK stopped finding solutions (`diff_ik_failures`), whether it kept the arm safe
    (app/run_safety.py) and, when judged, the ground truth (success, reason, lift_height)."""
    r = run.result
    t_guard, guard = run.logs.get("contact_guard", (np.zeros(1), np.zeros((1, 1))))
    period = float(np.median(np.diff(t_guard))) if len(t_guard) > 1 else 0.0
    return {"outcome": run.outcome, "success": None if r is None else bool(r.success),
            "reason": None if r is None else r.reason,
            "lift_height": None if r is None else float(r.lift_height),
            "retries": run.retries, "attempts": run.attempts, "stopped": run.stopped,
            "highest_primitive": run.highest_primitive, "stale": dict(run.stale),
            "time": run.time, "wall_time": run.wall_time,
            "contact_guard_s": float(np.count_nonzero(guard[:, 0] > 0.5) * period),
            **({"max_tracking_lag_m": float(run.logs["tracking_lag"][1].max())} if "tracking_lag" in run.logs else {}),
            "events": [[float(t), decision, reason] for t, decision, reason in run.events],
            "diff_ik_failures": [[float(t), status] for t, status in run.diff_ik_failures],
            **safety_summary(run.logs, run.time, run.force_limit_N, run.control_period),
            **true_phase_summary(run.logs, run.events)}


def true_phase_summary(logs, events=()):
    """From a sim run's logs (else {}): when the blade first touched the stack
    (`true_touch_s`), first touched the object (`true_object_touch_s`, when logged) and the object
    first rested on the blade (`true_on_blade_s`), and when the
    executed primitive first became 2 and 3 (`executed_slide_s`, `executed_lift_s`), s (None:
    never); the switcher's belief against the true phase at every logged frame
    (station.sim.true_phase.true_phase_labels): its most probable primitive, as `evaluate`'s
    "online" decoder, is right in `hmm_frame_accuracy` of them, and `true_phase_confusion`
    counts frames by [true phase - 1][decoded - 1]; the switcher's decided primitive (its learned
    thresholds on the same belief, the decoder the controller acts on) is right in
    `decision_frame_accuracy` of them (`decision_phase_confusion`)."""
    if "truth_phase" not in logs:
        return {}
    def first(t, condition):
        return float(t[np.argmax(condition)]) if np.any(condition) else None

    t, truth = logs["truth_phase"]
    t_primitive, primitive = logs["primitive"]
    summary = {"true_touch_s": first(t, truth[:, 0] >= TOUCH_FORCE), "true_on_blade_s": first(t, truth[:, 1] > 0.5),
               "executed_slide_s": first(t_primitive, primitive[:, 0] >= 2),
               **({"true_object_touch_s": first(logs["truth_object_contact"][0],
                                                logs["truth_object_contact"][1][:, 0] >= TOUCH_FORCE)}
                  if "truth_object_contact" in logs else {}),
               "executed_lift_s": first(t_primitive, primitive[:, 0] >= 3)}
    if "belief" in logs:
        t_belief, belief = logs["belief"]
        at = lambda times, values: values[np.clip(np.searchsorted(times, t_belief, side="right") - 1, 0, None)]
        retries = [time for time, decision, _ in events if decision == "RETRY"]
        truth_labels = true_phase_labels(t_belief, at(t, truth[:, 0]), at(t_primitive, primitive[:, 0]), retries)
        confusion = _confusion(truth_labels, np.argmax(belief, axis=1) + 1, belief.shape[1])
        summary["hmm_frame_accuracy"] = float(np.trace(confusion) / len(truth_labels))
        summary["true_phase_confusion"] = confusion.tolist()
        if "primitive_sensed" in logs:
            t_sensed, sensed = logs["primitive_sensed"]
            decided = np.rint(at(t_sensed, sensed[:, 0])).astype(np.int64)
            confusion = _confusion(truth_labels, decided, belief.shape[1])
            summary["decision_frame_accuracy"] = float(np.trace(confusion) / len(truth_labels))
            summary["decision_phase_confusion"] = confusion.tolist()
    return summary


def _confusion(truth_labels, decoded, n_states):
    """(K, K) frame counts by [true phase - 1][decoded - 1]."""
    confusion = np.zeros((n_states, n_states), dtype=int)
    np.add.at(confusion, (truth_labels - 1, decoded - 1), 1)
    return confusion


def run_demonstration(run, t0=0.0):
    """The run as a Demonstration (what the rig would have recorded), for bags and comparison."""
    from drake_lfd.preprocess.demonstration import Demonstration
    from drake_lfd.robot.robot_model import flange_poses

    t_state, state = run.logs["state"]
    t_wrench, wrench = run.logs["wrench"]
    first = np.searchsorted(t_wrench, 1e-4)  # the plant's pre-step zero sample (see demos/scripted.py)
    p_BF, quat_BF = flange_poses(state[:, :7])
    return Demonstration(pose_t=t0 + t_state, p_BF=p_BF, quat_BF=quat_BF,
                         wrench_t=t0 + t_wrench[first:], F_S=wrench[first:],
                         joints_t=t0 + t_state, q=state[:, :7], source={"name": "run"})


def save_run_files(run, out_dir, header):
    """Writes run.npz (every log; header = run_summary + `header`) and run.bag (+ run.bag.json:
    the demos' topics, readable by `demos info`, `compare`, `preprocess`) into out_dir."""
    from drake_lfd.io.rosbag.demo_bags import write_demo_bag
    from drake_lfd.io.run_file import save_run

    out_dir = Path(out_dir)
    full = {**header, **run_summary(run)}
    npz = save_run(out_dir / "run.npz", run.logs, full)
    bag = out_dir / "run.bag"
    write_demo_bag(bag, dc.replace(run_demonstration(run), sidecar=full))
    return [npz, bag]
