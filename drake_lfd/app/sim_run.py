"""One closed-loop episode: the learned controller picks the scenario's object in the sim station."""

import dataclasses as dc
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_lfd.app.controller import ControllerOptions, build_controller, connect, initialize_controller, nominal_contact_pose
from drake_lfd.station.sim.ground_truth import judge_lift
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME
from drake_lfd.station.sim.station import X_WK_of, build_sim_station

LOG_PERIOD_WRENCH = 0.001
LOG_PERIOD_STATE = 0.01


@dc.dataclass
class Episode:
    result: object                 # ground-truth LiftResult
    retries: int
    stopped: bool
    events: list                   # the supervisor's (time, decision, reason)
    sim_time: float
    wall_time: float
    logs: dict                     # name -> (t (N,), data (N, d))


def build_episode_diagram(scenario, skill, X_WK_believed=None, options=ControllerOptions(), meshcat=None):
    """Station + controller, wired through the contract only, with loggers."""
    builder = DiagramBuilder()
    station = builder.AddNamedSystem("station", build_sim_station(scenario, meshcat=meshcat))
    X_WK = X_WK_believed if X_WK_believed is not None else X_WK_of(scenario)
    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    controller = builder.AddNamedSystem("controller", build_controller(
        skill, nominal_contact_pose(skill, X_WK), q0, options))
    connect(builder, station, controller)
    loggers = add_loggers(builder, station, controller)
    if scenario.object:
        loggers["object"] = LogVectorOutput(station.GetOutputPort("truth.object_state"), builder, LOG_PERIOD_STATE)
    return builder.Build(), controller, loggers, q0


def add_loggers(builder, station, controller, wrench_period=LOG_PERIOD_WRENCH, period=LOG_PERIOD_STATE):
    """Loggers on the contract's sensors (wrench at the sensor's rate) and the controller's
    outputs; name -> VectorLogSink. Sim and hardware episodes log the same signals."""
    ports = {"wrench": (station.GetOutputPort("ft_sensor.wrench"), wrench_period),
             "state": (station.GetOutputPort("panda.state_estimated"), period)}
    for name, port in (("primitive", "primitive"), ("primitive_sensed", "primitive_sensed"),
                       ("gripper", "gripper.command"), ("mode", "supervisor.mode"), ("wrench_T", "wrench_T")):
        ports[name] = (controller.GetOutputPort(port), period)
    return {name: LogVectorOutput(port, builder, publish_period) for name, (port, publish_period) in ports.items()}


def episode_duration(skill, options):
    """Long enough for the learned motion plus every allowed retry."""
    durations = np.asarray(skill.primitive_durations)
    per_try = durations.sum() + 1.0
    return float(per_try * (1 + options.supervisor.max_retries))


def run_episode(scenario, skill, X_WK_believed=None, options=ControllerOptions(), meshcat=None,
                max_time=None):
    """Simulates until the lift has run its course (held 0.5 s) or the supervisor stops."""
    diagram, controller, loggers, q0 = build_episode_diagram(scenario, skill, X_WK_believed, options, meshcat)
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    initialize_controller(controller, context, q0)
    simulator.Initialize()
    max_time = max_time or episode_duration(skill, options)
    lift_duration = float(np.asarray(skill.primitive_durations)[2])
    wall = time.perf_counter()
    step = 0.1
    while context.get_time() < max_time:
        simulator.AdvanceTo(context.get_time() + step)
        primitive = controller.GetOutputPort("primitive").Eval(controller.GetMyContextFromRoot(context))[0]
        mode = controller.GetOutputPort("supervisor.mode").Eval(controller.GetMyContextFromRoot(context))[0]
        if mode == 3:
            break
        if primitive == 3 and _time_in_primitive(loggers["primitive"].FindLog(context), 3) > lift_duration + 0.5:
            break
    wall = time.perf_counter() - wall
    logs = {name: (logger.FindLog(context).sample_times().copy(), logger.FindLog(context).data().T.copy())
            for name, logger in loggers.items()}
    station = diagram.GetSubsystemByName("station")
    plant = station.GetSubsystemByName("plant")
    plant_context = plant.GetMyContextFromRoot(context)
    X_WT = plant.CalcRelativeTransform(plant_context, plant.world_frame(), plant.GetFrameByName(TOOL_FRAME))
    result = judge_lift(scenario, station.GetOutputPort("truth.object_state").Eval(
        station.GetMyContextFromRoot(context)), X_WT) if scenario.object else None
    supervisor = controller.GetSubsystemByName("supervisor")
    sup_context = supervisor.GetMyContextFromRoot(context)
    retries = int(supervisor.GetOutputPort("retries").Eval(sup_context)[0])
    stopped = int(supervisor.GetOutputPort("mode").Eval(sup_context)[0]) == 3
    return Episode(result, retries, stopped, list(supervisor.events), context.get_time(), wall, logs)


def _time_in_primitive(log, primitive):
    data = log.data()[0]
    t = log.sample_times()
    idx = np.flatnonzero(data != primitive)
    start = t[idx[-1] + 1] if len(idx) and idx[-1] + 1 < len(t) else t[0]
    return float(t[-1] - start) if data[-1] == primitive else 0.0


def episode_demonstration(episode, t0=0.0):
    """The run as a Demonstration (what the rig would have recorded), for bags and comparison."""
    from drake_lfd.demos.recording import flange_poses
    from drake_lfd.preprocess.demonstration import Demonstration

    t_state, state = episode.logs["state"]
    t_wrench, wrench = episode.logs["wrench"]
    first = np.searchsorted(t_wrench, 1e-4)  # the plant's pre-step zero sample (see scripted.py)
    p_BF, quat_BF = flange_poses(state[:, :7])
    return Demonstration(pose_t=t0 + t_state, p_BF=p_BF, quat_BF=quat_BF,
                         wrench_t=t0 + t_wrench[first:], F_S=wrench[first:],
                         joints_t=t0 + t_state, q=state[:, :7], source={"name": "run"})


def episode_header(episode, scenario, skill_path=None):
    r = episode.result
    return {
        "scenario": dc.asdict(scenario), "skill": None if skill_path is None else str(skill_path),
        "success": bool(r.success) if r else None, "reason": r.reason if r else None,
        "lift_height": float(r.lift_height) if r else None, "retries": episode.retries,
        "attempts": episode.retries + 1, "stopped": episode.stopped, "sim_time": episode.sim_time,
        "wall_time": episode.wall_time,
        "events": [[float(t), d, why] for t, d, why in episode.events],
    }


def save_episode(episode, scenario, out_dir, skill_path=None):
    """Writes run.npz and run.bag (+ run.bag.json) into out_dir; returns their paths."""
    from pathlib import Path

    from drake_lfd.io.rosbag.demo_bags import write_demo_bag
    from drake_lfd.io.run_file import save_run

    out_dir = Path(out_dir)
    header = episode_header(episode, scenario, skill_path)
    npz = save_run(out_dir / "run.npz", episode.logs, header)
    demo = episode_demonstration(episode)
    bag = out_dir / "run.bag"
    write_demo_bag(bag, dc.replace(demo, sidecar=header))
    return [npz, bag]
