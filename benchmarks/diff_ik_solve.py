"""What the diff IK's solve costs on an episode's own poses: Drake's DoDifferentialInverseKinematics
(the QP the diff IK integrator builds and solves every 10 ms, millisecond 0 of the
controller's cycle) timed alone from Python at each solve of a closed-loop book episode, on the
joints and the desired pose the controller's diff IK had there, against a baseline in the same
process: the same call for a 1 mm step from the ready pose.

    python benchmarks/diff_ik_solve.py [--skill skill.npz] [--repeats 3]
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import DoDifferentialInverseKinematics
from pydrake.systems.analysis import Simulator

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_loop import SIM_OPTIONS, TICK, train_skill  # noqa: E402

from drake_lfd.app.controller import build_controller, initialize_controller, nominal_contact_pose  # noqa: E402
from drake_lfd.app.sim_driver import run_episode  # noqa: E402
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME  # noqa: E402
from drake_lfd.station.scenario import default_scenario_path, load_scenario  # noqa: E402
from drake_lfd.station.sim.station import X_WK_of  # noqa: E402


def solve_inputs(skill, scenario, logs):
    """[(q (7,), X_WT_desired)] at each diff IK solve of the controller run alone on the episode's
    sensor logs (as closed_loop.py's tick passes): its integrated joints and the pose it solves for."""
    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    controller = build_controller(skill, nominal_contact_pose(skill, X_WK_of(scenario)), q0, SIM_OPTIONS)
    simulator = Simulator(controller)
    context = simulator.get_mutable_context()
    state_in, wrench_in = (controller.GetInputPort(n) for n in ("panda.state_estimated", "ft_sensor.wrench"))
    (t_state, state), (t_wrench, wrench) = logs["state"], logs["wrench"]
    state_in.FixValue(context, state[0])
    wrench_in.FixValue(context, wrench[0])
    initialize_controller(controller, context, q0)
    simulator.Initialize()
    diff_ik, pose_sample = (controller.GetSubsystemByName(n) for n in ("diff_ik", "pose_sample"))
    inputs = []
    for i in range(int(round(t_state[-1] / TICK))):
        t = (i + 0.5) * TICK
        state_in.FixValue(context, state[max(np.searchsorted(t_state, t, side="right") - 1, 0)])
        wrench_in.FixValue(context, wrench[max(np.searchsorted(t_wrench, t, side="right") - 1, 0)])
        if i % 10 == 0:   # the solve's millisecond: its inputs before it runs
            q = diff_ik.GetMyContextFromRoot(context).get_discrete_state(0).value()[:7].copy()
            inputs.append((q, pose_sample.get_output_port().Eval(pose_sample.GetMyContextFromRoot(context))))
        simulator.AdvanceTo(t)
    return controller, inputs


def solve_times_us(plant, frame, params, inputs):
    """Wall time of DoDifferentialInverseKinematics per (q, X_desired), us."""
    plant_context = plant.CreateDefaultContext()
    times = []
    for q, X in inputs:
        plant.SetPositions(plant_context, q)
        start = time.perf_counter_ns()
        DoDifferentialInverseKinematics(plant, plant_context, X, frame, params)
        times.append(time.perf_counter_ns() - start)
    return np.array(times) / 1e3


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skill", type=Path, help="skill file (default: train one from data/demos)")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved passes (default 3)")
    args = parser.parse_args()
    from drake_lfd.io.skill_file import load_skill

    skill = load_skill(args.skill) if args.skill else train_skill(Path("/tmp"))
    scenario = load_scenario(default_scenario_path("book"))
    episode = run_episode(scenario, skill)
    controller, inputs = solve_inputs(skill, scenario, episode.logs)
    diff_ik = controller.GetSubsystemByName("diff_ik")
    plant = controller.GetSubsystemByName("tool_pose").robot_model
    frame, params = plant.GetFrameByName(TOOL_FRAME), diff_ik.get_parameters()
    ready = plant.CreateDefaultContext()
    plant.SetPositions(ready, Q_SCOOP_READY)
    X_ready = plant.CalcRelativeTransform(ready, plant.world_frame(), frame)
    step = [(np.array(Q_SCOOP_READY), RigidTransform(X_ready.rotation(), X_ready.translation() + [0.001, 0, 0]))]
    episode_us, baseline_us = [], []
    for _ in range(args.repeats):   # interleaved: the machine's load drifts
        episode_us.append(solve_times_us(plant, frame, params, inputs))
        baseline_us.append(solve_times_us(plant, frame, params, step * len(inputs)))
    e, b = np.concatenate(episode_us), np.concatenate(baseline_us)
    print(f"episode: book, {len(inputs)} solves; {args.repeats} interleaved passes\n")
    print("| solve | median / p99 (us) |\n|---|---|")
    print(f"| the episode's (q, X_WT_desired) | {np.median(e):.0f} / {np.percentile(e, 99):.0f} |")
    print(f"| baseline: a 1 mm step from the ready pose | {np.median(b):.0f} / {np.percentile(b, 99):.0f} |")
    print(f"| ratio of the medians | {np.median(e) / np.median(b):.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
