"""Runs a scripted (not learned) scoop in the simulated station and judges it by ground truth.

The diagram: KeyframeTrajectory (with a human hand's holds, warps and tremor, if any) ->
PoseTrajectorySource -> diff IK -> station panda.position;
a finger schedule -> station gripper.command; loggers on the contract's outputs.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, SharedPointerSystem, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from drake_lfd.demos.scoop_motion import ScoopMotion, scoop_keyframes
from drake_lfd.station.sim.ground_truth import judge_lift
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME, make_controller_plant
from drake_lfd.station.sim.station import build_sim_station, seed_sensor_noise
from drake_lfd.systems.diff_ik import make_diff_ik
from drake_lfd.systems.pose_trajectory import PoseTrajectorySource

LOG_PERIOD_WRENCH = 0.001   # the sensor's 1 kHz
LOG_PERIOD_STATE = 0.01     # franka_ros publishes at 100 Hz (and so do we)


@dc.dataclass
class ScoopRun:
    plan: object
    result: object            # ground_truth.LiftResult
    wrench_t: np.ndarray
    wrench: np.ndarray        # (N, 6) sensor frame
    state_t: np.ndarray
    state: np.ndarray         # (N, 14) arm q, v
    object_t: np.ndarray
    object_state: np.ndarray  # (N, 13)


def tool_pose(robot_model, q):
    context = robot_model.CreateDefaultContext()
    robot_model.SetPositions(context, q)
    return robot_model.CalcRelativeTransform(context, robot_model.world_frame(),
                                             robot_model.GetFrameByName(TOOL_FRAME))


def build_scripted_diagram(scenario, plan, q0, motion):
    """Station + scripted pose source + diff IK + finger schedule, with loggers."""
    builder = DiagramBuilder()
    station = builder.AddNamedSystem("station", build_sim_station(scenario))
    robot_model = make_controller_plant()
    SharedPointerSystem.AddToBuilder(builder, robot_model)
    source = builder.AddNamedSystem("scripted_pose", PoseTrajectorySource(plan.trajectory()))
    ik = builder.AddNamedSystem("diff_ik", make_diff_ik(robot_model, scenario.time_step, q0))
    builder.Connect(source.get_output_port(), ik.GetInputPort("X_AE_desired"))
    builder.Connect(ik.GetOutputPort("joint_positions"), station.GetInputPort("panda.position"))
    fingers = builder.AddNamedSystem("finger_schedule", TrajectorySource(
        PiecewisePolynomial.FirstOrderHold([plan.close_start, plan.close_end], [[0.0, motion.finger_closure]])))
    builder.Connect(fingers.get_output_port(), station.GetInputPort("gripper.command"))
    loggers = {
        "wrench": LogVectorOutput(station.GetOutputPort("ft_sensor.wrench"), builder, LOG_PERIOD_WRENCH),
        "state": LogVectorOutput(station.GetOutputPort("panda.state_estimated"), builder, LOG_PERIOD_STATE),
        "object": LogVectorOutput(station.GetOutputPort("truth.object_state"), builder, LOG_PERIOD_STATE),
    }
    diagram = builder.Build()
    return diagram, ik, loggers


def run_scripted_scoop(scenario, motion=ScoopMotion(), X_WK_believed=None, hand=None):
    """Simulates one scripted scoop of the scenario's object; returns logs and the verdict.
    hand: a human hand's HandMotion (demos/human_hand.py) on the keyframes, or None."""
    q0 = np.array(scenario.q_initial or Q_SCOOP_READY)
    plan = scoop_keyframes(scenario, tool_pose(make_controller_plant(), q0), motion, X_WK_believed)
    if hand is not None:
        plan = plan.with_hand(hand, motion.press_depth)
    return run_scripted_plan(scenario, plan, motion, q0)


def run_scripted_plan(scenario, plan, motion, q0):
    """Simulates a ScoopPlan (its keyframes, the fingers closing to motion.finger_closure) from the
    joint positions q0; returns logs and the verdict."""
    diagram, ik, loggers = build_scripted_diagram(scenario, plan, q0, motion)
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    station = diagram.GetSubsystemByName("station")
    seed_sensor_noise(station, station.GetMyMutableContextFromRoot(context), scenario.sensor.seed)
    ik.SetPositions(ik.GetMyMutableContextFromRoot(context), q0)
    simulator.Initialize()
    simulator.AdvanceTo(plan.phases["end"])
    logs = {name: logger.FindLog(context) for name, logger in loggers.items()}
    object_log = logs["object"]
    # The plant's reaction forces are sampled: zero until its first step. A real sensor has
    # no such sample; drop what was logged before the first step.
    first = np.searchsorted(logs["wrench"].sample_times(), scenario.time_step - 1e-9)
    result = judge_lift(scenario, object_log.data()[:, -1], tool_pose_now(diagram, context))
    return ScoopRun(plan, result,
                    logs["wrench"].sample_times()[first:].copy(), logs["wrench"].data().T[first:].copy(),
                    logs["state"].sample_times().copy(), logs["state"].data().T.copy(),
                    object_log.sample_times().copy(), object_log.data().T.copy())


def tool_pose_now(diagram, context):
    station = diagram.GetSubsystemByName("station")
    plant = station.GetSubsystemByName("plant")
    plant_context = plant.GetMyContextFromRoot(context)
    return plant.CalcRelativeTransform(plant_context, plant.world_frame(),
                                       plant.GetFrameByName(TOOL_FRAME))
