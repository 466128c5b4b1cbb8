"""Closed-loop cost of the learned controller, in one process: (a) the station alone (as
benchmarks/sim_rtf.py), (b) one closed-loop episode (book, default scenario) with its RTF
against (a) (target ratio >= 0.8) and against (a') the same episode's joint and gripper
commands replayed open loop through the same station from C++ TrajectorySources (the commands of
every 1 ms step, recorded by an untimed run of the episode with 1 kHz logs, held for their step:
the replay's arm state and wrench are checked equal to the episode's, bit for bit, so it is the
same physics without the controller: target ratio >= 0.9), both ratios the median of
interleaved rounds (station, episode, its replay), (c) the controller's own 1 ms tick, run alone on the
episode's sensor logs of every step (target p99 <= 250 us), both one AdvanceTo per tick from Python
and inside one AdvanceTo as on the robot (each `--repeats` passes, interleaved: the medians of the passes'), with the median and p99 of each millisecond of
the 10 ms cycle (where the Python steps run: controller.UPDATE_OFFSETS) and a
per-system cProfile breakdown.

    python benchmarks/closed_loop.py [--skill skill.npz] [--seconds 10] [--repeats 3] [--ticks N]
"""

import argparse
import cProfile
import glob
import pstats
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sim_rtf import station_rtf  # noqa: E402

from drake_lfd.app.controller import (ControllerOptions, build_controller, initialize_controller,  # noqa: E402
                                      nominal_contact_pose)
from drake_lfd.app.run_loop import default_duration, run_skill  # noqa: E402
from drake_lfd.app.sim_driver import SimDriver, run_episode  # noqa: E402
from drake_lfd.paths import DATA_DIR  # noqa: E402
from drake_lfd.robot.robot_model import Q_SCOOP_READY  # noqa: E402
from drake_lfd.station.scenario import default_scenario_path, load_scenario  # noqa: E402
from drake_lfd.station.sim.station import X_WK_of  # noqa: E402

TICK = 0.001
# The controller as the sim driver runs it (its press gain derived for the station's servo).
SIM_OPTIONS = ControllerOptions(servo=SimDriver.servo)
SYSTEM_FILES = ("drake_lfd/systems/",)  # the LeafSystems, whose callbacks Drake calls


def train_skill(out_dir):
    """A skill from the shipped demos (15 pose components per primitive), saved and reloaded."""
    from drake_lfd.learning.skill import build_skill
    from drake_lfd.io.rosbag.demo_bags import load_demonstration
    from drake_lfd.io.skill_file import load_skill, save_skill
    from drake_lfd.learning.training import TrainingConfig
    from drake_lfd.preprocess.pipeline import preprocess_demonstrations

    bags = sorted(glob.glob(str(DATA_DIR / "demos" / "*.bag")))
    dataset = preprocess_demonstrations([load_demonstration(b) for b in bags])
    path = save_skill(build_skill(dataset, TrainingConfig(components=15)), Path(out_dir) / "skill.npz")
    return load_skill(path)


class _CommandRecordingDriver(SimDriver):
    """The sim driver with every log at the command rate (1 kHz): the commands of every step."""

    log_periods = (TICK, TICK)


def record_commands(scenario, skill):
    """The closed-loop episode (as `run_episode` runs it) with its logs at 1 kHz: the Run whose
    command and gripper logs hold the joint and finger command of every step (its physics is the
    episode's: loggers only read)."""
    options = ControllerOptions()
    return run_skill(_CommandRecordingDriver(scenario), skill, nominal_contact_pose(skill, X_WK_of(scenario)), options,
                     duration=default_duration(skill, options))


def replay_rtf(scenario, episode, recorded):
    """(RTF, dq, dF) of the station alone replaying the recorded commands of every step
    (panda.position and gripper.command from C++ TrajectorySources, each held for its step) open
    loop, with the episode's station loggers, from the same initial state and noise seed, for the
    episode's simulated time. dq, dF: the largest difference of the replay's logged arm state and
    wrench from the episode's (0: the same physics; inf if the replay logged fewer samples)."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    from drake_lfd.app.run_loop import add_station_loggers

    driver = SimDriver(scenario)
    builder = DiagramBuilder()
    station = builder.AddNamedSystem("station", driver.build_station())
    for port, name in (("panda.position", "command"), ("gripper.command", "gripper")):
        t, data = recorded.logs[name]
        source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
            np.append(t, t[-1] + 1.0), np.vstack([data, data[-1]]).T)))
        builder.Connect(source.get_output_port(), station.GetInputPort(port))
    loggers = add_station_loggers(builder, station, *driver.log_periods)
    driver.add_loggers(builder, station)
    simulator = Simulator(builder.Build())
    driver.configure(simulator)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(episode.time)
    rtf = episode.time / (time.perf_counter() - start)
    differences = []
    for name in ("state", "wrench"):
        replayed = loggers[name].FindLog(simulator.get_context()).data().T
        logged = episode.logs[name][1]
        n = min(len(replayed), len(logged))
        differences.append(float(np.abs(replayed[:n] - logged[:n]).max()) if n == len(logged) else float("inf"))
    return rtf, *differences


def controller_ticks(skill, scenario, logs, n_ticks, profiler=None, options=SIM_OPTIONS):
    """Wall time (ns) of each 1 ms tick of the controller diagram alone: AdvanceTo by one tick
    (its discrete updates) + Eval of panda.position, inputs fixed from the episode's logs."""
    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    controller = build_controller(skill, nominal_contact_pose(skill, X_WK_of(scenario)), q0, options)
    simulator = Simulator(controller)
    context = simulator.get_mutable_context()
    state_in, wrench_in = (controller.GetInputPort(n) for n in ("panda.state_estimated", "ft_sensor.wrench"))
    position = controller.GetOutputPort("panda.position")
    t_state, state = logs["state"]
    t_wrench, wrench = logs["wrench"]
    state_in.FixValue(context, state[0])
    wrench_in.FixValue(context, wrench[0])
    initialize_controller(controller, context, q0)
    simulator.Initialize()
    ticks = np.empty(n_ticks, dtype=np.int64)
    for i in range(n_ticks):
        # Tick i runs the events of millisecond i: it ends half a tick later, so an event whose
        # time rounds a hair below i ms (0.002 + n * 0.01 in floating point) is still its own.
        t = (i + 0.5) * TICK
        # Zero-order hold of each log at the tick.
        state_in.FixValue(context, state[max(np.searchsorted(t_state, t, side="right") - 1, 0)])
        wrench_in.FixValue(context, wrench[max(np.searchsorted(t_wrench, t, side="right") - 1, 0)])
        if profiler:
            profiler.enable()
        start = time.perf_counter_ns()
        simulator.AdvanceTo(t)
        position.Eval(context)
        ticks[i] = time.perf_counter_ns() - start
        if profiler:
            profiler.disable()
    return ticks


def controller_ticks_in_simulation(skill, scenario, logs, n_ticks, options=SIM_OPTIONS, read_command=False,
                                   station_limiter=False):
    """Wall time (ns) of each 1 ms tick with the controller running as it does on the robot:
    one AdvanceTo for the whole run, the episode's logs played into its inputs by C++
    TrajectorySources (zero-order hold), a Simulator monitor stamping the end of every step.
    Tick k = the steps that start within half a millisecond of k ms (its events), monitor
    call included. read_command: a C++ ZeroOrderHold samples panda.position every tick, as a
    station's servo or command sender does (otherwise nothing evaluates it). station_limiter: the
    command passes the hardware station's JointCommandLimiter first (its inputs fresh, measured
    from the logged state), as in `drake-lfd run --hardware`, where it runs in the controller's
    process."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource, MatrixGain, TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    from drake_lfd.station.hardware.command_limits import JointCommandLimiter

    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    builder = DiagramBuilder()
    controller = builder.AddSystem(build_controller(skill, nominal_contact_pose(skill, X_WK_of(scenario)), q0, options))
    sources = {}
    for port, name in (("panda.state_estimated", "state"), ("ft_sensor.wrench", "wrench")):
        t, data = logs[name]
        sources[name] = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
            np.append(t, t[-1] + 1.0), np.vstack([data, data[-1]]).T)))
        builder.Connect(sources[name].get_output_port(), controller.GetInputPort(port))
    command = controller.GetOutputPort("panda.position")
    if station_limiter:
        limiter = builder.AddSystem(JointCommandLimiter(TICK))
        positions = builder.AddSystem(MatrixGain(np.hstack([np.eye(7), np.zeros((7, 7))])))
        builder.Connect(sources["state"].get_output_port(), positions.get_input_port())
        builder.Connect(positions.get_output_port(), limiter.GetInputPort("measured"))
        builder.Connect(command, limiter.GetInputPort("desired"))
        builder.Connect(builder.AddSystem(ConstantVectorSource([0.0])).get_output_port(), limiter.GetInputPort("stale"))
        command = limiter.get_output_port()
    if read_command:
        from pydrake.systems.primitives import ZeroOrderHold

        reader = builder.AddSystem(ZeroOrderHold(TICK, 7))
        builder.Connect(command, reader.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    initialize_controller(controller, simulator.get_mutable_context(), q0)
    stamps = []
    simulator.set_monitor(lambda context: stamps.append((context.get_time(), time.perf_counter_ns())))
    simulator.Initialize()
    simulator.AdvanceTo(n_ticks * TICK)
    times, walls = (np.array(x) for x in zip(*stamps))
    steps = np.diff(walls)  # step i runs from times[i]: the events at times[i]
    ticks = np.zeros(n_ticks, dtype=np.int64)
    tick_of = np.round(times[:-1] / TICK).astype(int)
    inside = tick_of < n_ticks
    np.add.at(ticks, tick_of[inside], steps[inside])
    return ticks


def _drake_call(key):
    """A pstats key of a pydrake C++ entry point that may run Python callbacks."""
    return key[0] == "~" and "pydrake" in key[2]


def system_breakdown(skill, scenario, logs, n_ticks):
    """us per tick (under cProfile) of each system callback Drake calls, exclusive of the
    callbacks it triggers in turn through Eval/HasValue of its inputs (those count as theirs)."""
    profiler = cProfile.Profile()
    total = controller_ticks(skill, scenario, logs, n_ticks, profiler).sum() / n_ticks / 1e3
    stats = pstats.Stats(profiler).stats
    rows = []
    for key, (_, calls, _, cumulative, callers) in stats.items():
        path, _, name = key
        if all(_drake_call(c) for c in callers) and any(f in Path(path).as_posix() for f in SYSTEM_FILES):
            nested = sum(stats[d][4][key][3] for d in stats if _drake_call(d) and key in stats[d][4])
            rows.append((f"{Path(path).stem}.{name}", (cumulative - nested) * 1e6 / n_ticks, calls / n_ticks))
    rows.sort(key=lambda r: -r[1])
    rows.append(("(the rest: Drake framework, diff IK, timing; C++)", total - sum(r[1] for r in rows),
                 float("nan")))
    return total, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", type=Path, help="skill file (default: train one from data/demos)")
    parser.add_argument("--seconds", type=float, default=10.0, help="station-alone simulated time (default 10)")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved rounds of (a), (b) and (a') (default 3)")
    parser.add_argument("--ticks", type=int, help="controller ticks timed (default: the whole episode)")
    args = parser.parse_args()
    from drake_lfd.io.skill_file import load_skill

    with tempfile.TemporaryDirectory() as tmp:
        skill = load_skill(args.skill) if args.skill else train_skill(tmp)
    scenario = load_scenario(default_scenario_path("book"))
    # Interleaved rounds (station, episode, its replay), each ratio from one round's runs back to
    # back: a shared machine's load drifts over minutes, and medians of three separate blocks
    # paired an idle block with a loaded one (0.89 and 0.62 in two runs of the same code).
    recorded = record_commands(scenario, skill)
    station, episodes, replay, replay_differences = [], [], [], []
    for _ in range(args.repeats):
        station.append(station_rtf(args.seconds)[0])
        episodes.append(run_episode(scenario, skill))
        rtf, *differences = replay_rtf(scenario, episodes[-1], recorded)
        replay.append(rtf)
        replay_differences.append(differences)
    dq, dF = np.max(replay_differences, axis=0)
    closed = [e.time / e.wall_time for e in episodes]
    a, b, c = statistics.median(station), statistics.median(closed), statistics.median(replay)
    over_station = statistics.median(x / y for x, y in zip(closed, station))
    over_replay = statistics.median(x / y for x, y in zip(closed, replay))
    n_ticks = args.ticks or int(round(episodes[-1].time / TICK))
    # The ticks, `repeats` passes each way, interleaved: each figure the median of the passes'
    # (a shared machine's load moves one pass's p99 by 100 us), the passes' p99 listed.
    passes, running = [], []
    for _ in range(args.repeats):
        passes.append(controller_ticks(skill, scenario, recorded.logs, n_ticks) / 1e3)
        running.append(controller_ticks_in_simulation(skill, scenario, recorded.logs, n_ticks)[1:] / 1e3)
    p50, p99, top = (statistics.median(np.percentile(t, q) for t in passes) for q in (50, 99, 100))
    r50, r99, r_top = (statistics.median(np.percentile(t, q) for t in running) for q in (50, 99, 100))
    def median_pass(of):  # the pass with the median p99
        return of[int(np.argsort([np.percentile(t, 99) for t in of])[len(of) // 2])]
    ticks_us, running_us = median_pass(passes), median_pass(running)
    profiled_total, rows = system_breakdown(skill, scenario, recorded.logs, n_ticks)
    r = episodes[-1].result

    print(f"episode: {scenario.object} {'SUCCESS' if r.success else 'FAILURE'} ({r.reason}), "
          f"{episodes[-1].time:.2f} s simulated; {args.repeats} interleaved rounds, medians\n")
    print("| measure | value | target |")
    print("|---|---|---|")
    print(f"| (a) station alone RTF ({args.seconds:g} s) | {a:.3f} ({', '.join(f'{x:.3f}' for x in station)}) | |")
    print(f"| (b) closed loop RTF | {b:.3f} ({', '.join(f'{x:.3f}' for x in closed)}) | |")
    print(f"| (b)/(a), the median of the rounds' | {over_station:.3f} | >= 0.8 {'ok' if over_station >= 0.8 else 'MISSED'} |")
    print(f"| (a') the episode's commands replayed open loop, RTF (every step's command; the replay's arm state "
          f"and wrench vs the episode's: max |dq| {dq:.3g} rad, max |dF| {dF:.3g}) | {c:.3f} "
          f"({', '.join(f'{x:.3f}' for x in replay)}) | |")
    print(f"| (b)/(a'), the median of the rounds' | {over_replay:.3f} | >= 0.9 {'ok' if over_replay >= 0.9 else 'MISSED'} |")
    print(f"| controller tick p50 / p99 / max ({n_ticks} ticks; p99 of each pass: "
          f"{', '.join(f'{np.percentile(t, 99):.0f}' for t in passes)}) | {p50:.0f} / {p99:.0f} / "
          f"{top:.0f} us | p99 <= 250 us {'ok' if p99 <= 250 else 'MISSED'} |")
    print(f"| the same, in one AdvanceTo (inputs from C++ sources, as on the robot; "
          f"{', '.join(f'{np.percentile(t, 99):.0f}' for t in running)}) | {r50:.0f} / {r99:.0f} / "
          f"{r_top:.0f} us | p99 <= 250 us {'ok' if r99 <= 250 else 'MISSED'} |")
    # (the ticks inside one AdvanceTo start at tick 1: tick 0 holds the initialization's step)
    for label, ticks, first in (("stepped from Python", ticks_us, 0), ("inside one AdvanceTo", running_us, 1)):
        of_ms = [ticks[(np.arange(len(ticks)) + first) % 10 == k] for k in range(10)]
        print(f"\n{label}, the median pass's median tick of each millisecond of the 10 ms cycle, us: "
              f"{' / '.join(f'{np.median(x):.0f}' for x in of_ms)}")
        print(f"p99 of each millisecond, us: {' / '.join(f'{np.percentile(x, 99):.0f}' for x in of_ms)} "
              f"(ms 0: the diff IK's solve, Drake's QP)")
    print(f"\nper-system breakdown under cProfile ({profiled_total:.0f} us/tick profiled; each callback exclusive of the ones it triggers):\n")
    print("| callback | us / tick | calls / tick |")
    print("|---|---|---|")
    for name, us, calls in rows:
        print(f"| {name} | {us:.1f} | {'' if np.isnan(calls) else f'{calls:.2f}'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
