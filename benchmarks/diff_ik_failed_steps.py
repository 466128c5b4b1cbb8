"""The diff IK steps without a solution, re-solved: Drake's QP (DoDifferentialInverseKinematics with
the controller's parameters) under OSQP iteration caps from its default 4000 up, and the same QP
built by hand with an orthonormal basis of the Jacobian's null space (scipy), solved by OSQP.

Two steps: the closed loop's (tests/data/diff_ik/osqp_slow_step.npz, plate 13 of teacher session 7's
injected misses, 10 ms) and a recording's: the 7th miss of `drake-lfd demos record --teacher human
--seed 9 --misses-per-object 2` (the plate's first), re-run to 2.793 s, where its 1 ms diff IK step
had no solution on 513939d.

    python benchmarks/diff_ik_failed_steps.py [-o benchmarks/results/diff_ik_steps/failed_steps.txt]
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import scipy.linalg
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import DoDifferentialInverseKinematics
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.solvers import MathematicalProgram, OsqpSolver, SolverOptions
from pydrake.systems.analysis import Simulator

import drake_lfd.demos.scripted as scripted
from drake_lfd.demos.recording import MISS_STREAM
from drake_lfd.demos.teacher import teach_miss
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME, make_controller_plant
from drake_lfd.station.scenario import OBJECTS, default_scenario_path, load_scenario
from drake_lfd.systems.diff_ik import OSQP_MAX_ITERATIONS, diff_ik_parameters

sys.path.insert(0, str(Path(__file__).resolve().parent))
from report_file import write_report  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CAPS = (4000, OSQP_MAX_ITERATIONS, 1_000_000)


class _Stop(Exception):
    pass


def recorded_miss_step(seed=9, miss=7, at=2.793):
    """(q, X_WT_desired, time step, q_nominal) of the recorder's diff IK at `at` s of miss number
    `miss` (from 1) of `record_misses(seed=seed, per_object=2)`, before its update there."""
    plan = [(name, k) for name in OBJECTS for k in range(2)]
    name, k = plan[miss - 1]
    captured = {}

    def run_to(scenario, keyframes, motion, q0):
        diagram, ik, _ = scripted.build_scripted_diagram(scenario, keyframes, q0, motion)
        simulator = Simulator(diagram)
        context = simulator.get_mutable_context()
        station = diagram.GetSubsystemByName("station")
        scripted.seed_sensor_noise(station, station.GetMyMutableContextFromRoot(context), scenario.sensor.seed)
        ik.SetPositions(ik.GetMyMutableContextFromRoot(context), q0)
        simulator.Initialize()
        simulator.AdvanceTo(at)
        ik_context = ik.GetMyContextFromRoot(context)
        captured.update(q=ik_context.get_discrete_state(0).value().copy(),
                        X=ik.GetInputPort("X_AE_desired").Eval(ik_context), dt=scenario.time_step, q0=q0)
        raise _Stop

    original, scripted.run_scripted_plan = scripted.run_scripted_plan, run_to
    try:
        teach_miss(load_scenario(default_scenario_path(name)), np.random.default_rng([seed, OBJECTS.index(name),
                                                                                        MISS_STREAM, k]))
    except _Stop:
        pass
    finally:
        scripted.run_scripted_plan = original
    return captured["q"], captured["X"], captured["dt"], captured["q0"]


def by_hand(robot, context, X_WT_desired, params):
    """Drake's QP with an orthonormal null-space basis: (OSQP iterations, alpha)."""
    q = robot.GetPositions(context)
    frame = robot.GetFrameByName(TOOL_FRAME)
    X_WT = robot.CalcRelativeTransform(context, robot.world_frame(), frame)
    turn = (X_WT_desired.rotation() @ X_WT.rotation().inverse()).ToAngleAxis()
    V_W = np.concatenate([turn.axis() * turn.angle(), X_WT_desired.translation() - X_WT.translation()])
    V_W /= params.get_time_step()
    J_W = robot.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, frame, np.zeros(3),
                                            robot.world_frame(), robot.world_frame())
    R_TW = X_WT.rotation().inverse().matrix()
    J, V = np.vstack([R_TW @ J_W[:3], R_TW @ J_W[3:]]), np.concatenate([R_TW @ V_W[:3], R_TW @ V_W[3:]])
    P = scipy.linalg.null_space(J).T
    prog = MathematicalProgram()
    v, alpha = prog.NewContinuousVariables(7), prog.NewContinuousVariables(1)
    prog.AddLinearCost([-100.0], 0.0, alpha)
    prog.Add2NormSquaredCost(P, P @ params.get_joint_centering_gain() @ (params.get_nominal_joint_position() - q), v)
    prog.AddLinearEqualityConstraint(np.hstack([J, -V[:, None]]), np.zeros(6), np.concatenate([v, alpha]))
    prog.AddBoundingBoxConstraint(0.0, 1.0, alpha)
    q_min, q_max = params.get_joint_position_limits()
    prog.AddBoundingBoxConstraint((q_min - q) / params.get_time_step(), (q_max - q) / params.get_time_step(), v)
    prog.AddBoundingBoxConstraint(*params.get_joint_velocity_limits(), v)
    options = SolverOptions()
    options.SetOption(OsqpSolver.id(), "max_iter", OSQP_MAX_ITERATIONS)
    result = OsqpSolver().Solve(prog, None, options)
    return (result.get_solver_details().iter, float(result.GetSolution(alpha)[0])) if result.is_success() else (None, None)


def report(name, q, X_WT_desired, dt, q_nominal):
    robot = make_controller_plant()
    context = robot.CreateDefaultContext()
    robot.SetPositions(context, q)
    lines = [f"{name} (time step {dt * 1e3:g} ms):"]
    for cap in CAPS:
        params = diff_ik_parameters(dt, q_nominal)
        params.get_mutable_solver_options().SetOption(OsqpSolver.id(), "max_iter", cap)
        result = DoDifferentialInverseKinematics(robot, context, X_WT_desired, robot.GetFrameByName(TOOL_FRAME), params)
        lines.append(f"  Drake's QP, OSQP cap {cap}: {result.status.name}")
    iterations, alpha = by_hand(robot, context, X_WT_desired, diff_ik_parameters(dt, q_nominal))
    lines.append(f"  by hand (orthonormal null space), OSQP: " +
                 (f"solved in {iterations} iterations, alpha {alpha:.4f}" if iterations else "no solution"))
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--out", type=Path)
    args = parser.parse_args()
    step = np.load(ROOT / "tests" / "data" / "diff_ik" / "osqp_slow_step.npz")
    lines = report("closed loop, plate 13 at 16.31 s", step["q"], RigidTransform(step["X_WT_desired"]), 0.01,
                   Q_SCOOP_READY)
    lines += report("recording, teacher session 9's 7th miss at 2.793 s", *recorded_miss_step())
    print(*lines, sep="\n")
    write_report(args.out, "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
