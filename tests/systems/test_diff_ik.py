"""The controller's joint command stage (diff IK every 10 ms, 1 kHz interpolation, clamp) stays
within the Panda's joint position and velocity limits, even chasing a pose beyond a joint limit;
its integrator is Drake's, bit for bit, where the QP has solutions; a QP slower than OSQP's default
iteration cap is solved, not held; a step without a solution brakes within the acceleration limits."""

from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (DifferentialInverseKinematicsIntegrator, DifferentialInverseKinematicsStatus,
                                                  DoDifferentialInverseKinematics)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.solvers import OsqpSolver
from pydrake.systems.primitives import ConstantValueSource, LogVectorOutput

from drake_lfd.execution.ik_step import BRAKE_FRACTION
from drake_lfd.robot import panda_params
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME, make_controller_plant
from drake_lfd.systems.diff_ik import (JOINT_LIMIT_MARGIN, VELOCITY_FRACTION, DiffIkIntegrator, commanded_joint_limits,
                                       diff_ik_parameters, make_diff_ik, status_changes)
from drake_lfd.systems.joint_command import add_joint_command, start_joint_command

ELBOW = 3  # joint 4: upper limit -0.0698 rad (the arm cannot straighten)


def tool_pose_at(robot, q):
    """X_WT of the controller's robot model at joint positions q."""
    plant_context = robot.CreateDefaultContext()
    robot.SetPositions(plant_context, q)
    return robot.CalcRelativeTransform(plant_context, robot.world_frame(), robot.GetFrameByName(TOOL_FRAME))


def commanded_positions(robot, q_start, target, seconds):
    """(n, 7) the joint command stage's 1 kHz commands over `seconds`, started at q_start and
    chasing the constant tool pose `target`."""
    builder = DiagramBuilder()
    pose = builder.AddSystem(ConstantValueSource(AbstractValue.Make(target)))
    ik, command = add_joint_command(builder, robot, q_start, 0.01, 0.001)
    builder.Connect(pose.get_output_port(), ik.GetInputPort("X_AE_desired"))
    log = LogVectorOutput(command, builder, 0.001)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    start_joint_command(diagram, simulator.get_mutable_context(), q_start)
    simulator.AdvanceTo(seconds)
    return log.FindLog(simulator.get_context()).data().T


def test_commands_chasing_a_pose_beyond_the_elbow_limit_stay_within_the_limits():
    robot = make_controller_plant()
    q_start, q_beyond = np.array(Q_SCOOP_READY), np.array(Q_SCOOP_READY)
    q_start[ELBOW], q_beyond[ELBOW] = -0.25, 0.3
    q = commanded_positions(robot, q_start, tool_pose_at(robot, q_beyond), 2.0)

    q_min, q_max = commanded_joint_limits()
    assert np.all(q >= q_min) and np.all(q <= q_max)  # exactly: the margin inside the Panda's limits
    # it ran onto the limit and stayed (short of it by the QP's tolerance, where it reports "stuck")
    assert abs(q[-1, ELBOW] - (panda_params.Q_MAX[ELBOW] - JOINT_LIMIT_MARGIN)) < 1e-5
    speed = np.abs(np.diff(q, axis=0)) / 0.001
    assert np.all(speed <= panda_params.V_MAX)  # the Panda's limit, with the 10 % margin...
    # ...which the diff IK's QP keeps to its solver's tolerance (~1e-3 relative).
    assert np.all(speed <= VELOCITY_FRACTION * panda_params.V_MAX * (1 + 2e-3))
    assert speed[:, ELBOW].max() > 0.99 * VELOCITY_FRACTION * panda_params.V_MAX[ELBOW]  # at full speed


def test_an_arm_started_within_the_margin_of_a_limit_is_commanded_back_inside_and_followed():
    robot = make_controller_plant()
    q_start = np.array(Q_SCOOP_READY)
    q_start[ELBOW] = panda_params.Q_MAX[ELBOW] - JOINT_LIMIT_MARGIN / 3  # inside the Panda's, not ours
    X_WT = tool_pose_at(robot, q_start)
    target = RigidTransform(X_WT.rotation(), X_WT.translation() + [0.0, 0.0, 0.05])  # 5 cm up
    q = commanded_positions(robot, q_start, target, 1.0)

    q_min, q_max = commanded_joint_limits()
    assert np.all(q >= q_min) and np.all(q <= q_max)
    np.testing.assert_allclose(q[0] - q_start, np.eye(7)[ELBOW] * -2 * JOINT_LIMIT_MARGIN / 3, atol=1e-12)
    X_WT_end = tool_pose_at(robot, q[-1])  # the diff IK is not stuck at its start: it reached the pose
    assert np.linalg.norm(X_WT_end.translation() - target.translation()) < 1e-3


SLOW_STEP = Path(__file__).parents[1] / "data" / "diff_ik" / "osqp_slow_step.npz"


def test_a_qp_step_beyond_osqps_default_iteration_cap_moves_the_arm_instead_of_holding_it():
    """The recorded step of a retry's blend (tests/data/diff_ik/README.md). Under OSQP's default
    cap its QP has no solution, and the integrator would hold the arm for 10 ms at 0.73 of
    joint 6's speed limit. The controller's diff IK solves it and moves on at that speed."""
    step = np.load(SLOW_STEP)
    robot = make_controller_plant()
    plant_context = robot.CreateDefaultContext()
    robot.SetPositions(plant_context, step["q"])
    X_WT_desired, frame_T = RigidTransform(step["X_WT_desired"]), robot.GetFrameByName(TOOL_FRAME)

    capped = diff_ik_parameters(0.01, Q_SCOOP_READY)
    capped.get_mutable_solver_options().SetOption(OsqpSolver.id(), "max_iter", 4000)  # OSQP's default
    held = DoDifferentialInverseKinematics(robot, plant_context, X_WT_desired, frame_T, capped)
    assert held.status == DifferentialInverseKinematicsStatus.kNoSolutionFound
    solved = DoDifferentialInverseKinematics(robot, plant_context, X_WT_desired, frame_T,
                                             diff_ik_parameters(0.01, Q_SCOOP_READY))
    assert solved.status == DifferentialInverseKinematicsStatus.kSolutionFound

    ik = make_diff_ik(robot, 0.01, Q_SCOOP_READY)
    context = ik.CreateDefaultContext()
    ik.SetPositions(context, step["q"])
    ik.GetInputPort("X_AE_desired").FixValue(context, X_WT_desired)
    context.SetDiscreteState(ik.EvalUniquePeriodicDiscreteUpdate(context))  # one 10 ms step
    speed = (ik.GetOutputPort("joint_positions").Eval(context) - step["q"]) / 0.01
    np.testing.assert_allclose(speed, solved.joint_velocities, rtol=0, atol=1e-12)
    assert abs(speed[5]) > 0.7 * panda_params.V_MAX[5]  # joint 6 keeps its speed
    assert np.all(np.abs(speed) <= VELOCITY_FRACTION * panda_params.V_MAX * (1 + 2e-3))


def capped_at_osqps_default(time_step=0.01):
    """The controller's diff IK parameters with OSQP's default iteration cap (4000)."""
    params = diff_ik_parameters(time_step, Q_SCOOP_READY)
    params.get_mutable_solver_options().SetOption(OsqpSolver.id(), "max_iter", 4000)
    return params


def test_a_step_without_a_solution_brakes_the_arm_within_its_acceleration_limits_and_is_recorded():
    """The recorded step under OSQP's default cap has no solution. The arm was moving at its
    measured velocity (joint 6 at 0.73 of its speed limit): the integrator goes on at that
    velocity, braked by at most BRAKE_FRACTION of each joint's acceleration limit over the step,
    where Drake's integrator held its positions (a velocity step to zero)."""
    step = np.load(SLOW_STEP)
    robot = make_controller_plant()
    frame_T, X_WT_desired = robot.GetFrameByName(TOOL_FRAME), RigidTransform(step["X_WT_desired"])
    v_previous = step["robot_state"][7:]
    ik = DiffIkIntegrator(robot, frame_T, 0.01, capped_at_osqps_default())
    context = ik.CreateDefaultContext()
    context.SetTime(16.31)
    ik.SetPositions(context, step["q"])
    context.SetDiscreteState(1, np.concatenate([v_previous, [0.0]]))  # moving, its last step solved
    ik.GetInputPort("X_AE_desired").FixValue(context, X_WT_desired)
    with status_changes() as changes:
        after = ik.EvalUniquePeriodicDiscreteUpdate(context)
    assert changes == [(16.31, "no solution")]
    q_next, v_next = after.get_vector(0).CopyToVector(), after.get_vector(1).CopyToVector()[:7]
    np.testing.assert_allclose(q_next, step["q"] + 0.01 * v_next, rtol=0, atol=1e-15)
    braking = np.abs(v_next - v_previous) / 0.01
    assert np.all(braking <= BRAKE_FRACTION * panda_params.A_MAX * (1 + 1e-9))
    assert np.all(v_next * v_previous >= 0) and np.all(np.abs(v_next) <= np.abs(v_previous))
    assert abs(v_next[5]) > 0.65 * panda_params.V_MAX[5]  # joint 6 still moving: 1.93 rad/s braked to 1.75

    drakes = DifferentialInverseKinematicsIntegrator(robot, frame_T, 0.01, capped_at_osqps_default())
    drakes_context = drakes.CreateDefaultContext()
    drakes.SetPositions(drakes_context, step["q"])
    drakes.GetInputPort("X_AE_desired").FixValue(drakes_context, X_WT_desired)
    held = drakes.EvalUniquePeriodicDiscreteUpdate(drakes_context).get_vector(0).CopyToVector()
    np.testing.assert_array_equal(held, step["q"])  # Drake's: held, joint 6 from 1.9 rad/s to 0 in 10 ms


def test_the_integrator_is_drakes_bit_for_bit_where_the_qp_has_solutions():
    """Chasing a pose beyond the elbow's limit for 2 s (onto the limit, where the QP reports
    "stuck"): the same joint positions at every step as Drake's DifferentialInverseKinematicsIntegrator."""
    robot = make_controller_plant()
    q_start, q_beyond = np.array(Q_SCOOP_READY), np.array(Q_SCOOP_READY)
    q_start[ELBOW], q_beyond[ELBOW] = -0.25, 0.3
    target = tool_pose_at(robot, q_beyond)
    frame_T = robot.GetFrameByName(TOOL_FRAME)
    trajectories = []
    for integrator in (DiffIkIntegrator(robot, frame_T, 0.01, diff_ik_parameters(0.01, Q_SCOOP_READY)),
                       DifferentialInverseKinematicsIntegrator(robot, frame_T, 0.01, diff_ik_parameters(0.01, Q_SCOOP_READY))):
        builder = DiagramBuilder()
        ik = builder.AddSystem(integrator)
        pose = builder.AddSystem(ConstantValueSource(AbstractValue.Make(target)))
        builder.Connect(pose.get_output_port(), ik.GetInputPort("X_AE_desired"))
        log = LogVectorOutput(ik.GetOutputPort("joint_positions"), builder, 0.01)
        diagram = builder.Build()
        simulator = Simulator(diagram)
        ik.SetPositions(ik.GetMyMutableContextFromRoot(simulator.get_mutable_context()), q_start)
        with status_changes():
            simulator.AdvanceTo(2.0)
        trajectories.append(log.FindLog(simulator.get_context()).data())
    ours, drakes = trajectories
    assert ours.shape == drakes.shape and abs(ours[ELBOW, -1] - (panda_params.Q_MAX[ELBOW] - JOINT_LIMIT_MARGIN)) < 1e-5
    np.testing.assert_array_equal(ours, drakes)
