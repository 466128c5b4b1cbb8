"""The learned controller as a Drake diagram, and its wiring to a station (sim or hardware).

`build_controller(skill, X_WTc_nominal, q_initial, options)` returns a Diagram (`options.servo`:
the robot's joint servo gains, from which the press law's gain is derived; `run_loop` fills in
the driver's):

Input ports:
  panda.state_estimated (14): the station's arm state [q, v].
  ft_sensor.wrench (6): the station's F/T reading in the sensor frame S.
  truth.phase (2, only with the oracle ablation's `oracle_switcher`): the sim station's true
    phase, which then switches the primitives (execution/oracle.py).
Output ports:
  panda.position (7): joint position command (diff IK, within the Panda's limits; held by the
    force stop once it latches; with `shape_command`, shaped within the velocity, acceleration
    and jerk limits a real Panda's driver enforces).
  gripper.command (1): finger closure, 0 open ... 1 closed.
  primitive (1): the executed primitive 1 approach, 2 contact + sliding, 3 lifting.
  primitive_sensed (1): the switcher's decided primitive (the executed one follows it, unless
    an ablation's hand rule holds it back).
  belief (K): the switcher's belief.
  contact_guard (1): 1 while the contact force guard holds the switcher's contact decision back.
  wrench_T (6): the low-passed wrench about the tool frame T, in T (N, N*m), free of the tool's
    own load and of the sensor offset the start tare measured.
  X_WT_desired (abstract RigidTransform): the desired scoop tool pose.
  supervisor.mode (1): RUN 0, RETRY 1, HOLD 2, STOP 3.
  tracking_lag (1): how far the diff IK's tool trails the pose it solved for, m.
Inside: ToolPoseFromState (FK on the controller's own robot model) and the wrench low-pass
(C++ LinearSystem) -> PrimitiveSwitcher ->
GmrPoseSource (sequencer, anchoring, finger closure) -> pose sample (ZeroOrderHold) ->
DiffIkIntegrator (Drake's diff IK QP) -> command interpolator -> joint limit clamp -> the force
stop's switch (the force limit at the command rate: the joints held once the raw force stays over
it for 5 ms; ForceStop counts, a C++ PortSwitch passes the command) -> with `shape_command`, the
CommandShaper (Ruckig, every 1 ms; it brakes to rest once the force stop latches);
the Supervisor watches the wrench, the executed primitive, the force stop, the diff IK's
tracking (TrackingLag: FK of its joint positions against its target, while the arm is not at
speed; a lost tracking has the force stop hold the joints) and, with `shape_command`, how far the
shaped command trails the controller's (a slide beyond the robot's limits holds them too). The
controller reads only the contract's sensor ports: it never sees the simulator's ground truth
(but for the oracle ablation, which is its point).

Rates: at the command rate (1 kHz) run the wrench low-pass, the interpolator and the force stop's
switch (C++) and the force stop's count (Python: a norm and a compare that change no state under
the limit).
The diff IK solves every `ik_period` (10 ms) for the pose one step ahead, and the interpolator
ramps the joint command to that solution by the time it is due, so the command is as smooth
as a 1 kHz diff IK's. The other Python systems run every 10 ms, spread over the cycle's
milliseconds (`UPDATE_OFFSETS`): the switcher senses the wrench in one and decides in the next,
and no millisecond carries more than one Python step but the two forward kinematics (the measured
tool pose, sampled once per cycle for the switcher and the pose source, and the diff IK's
tracking lag, sampled for the supervisor), which share one. The desired pose
is sampled 2 ms before the diff IK solves (so the solve's millisecond runs no other Python step) and looks ahead by
the time until the solution is due.
"""

import dataclasses as dc
from typing import Optional

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import DiscreteDerivative, SharedPointerSystem, ZeroOrderHold

from drake_lfd.app.press_loop import controller_press_gain
from drake_lfd.errors import ConfigError
from drake_lfd.execution.force_stop import FORCE_STOP_TICKS, ForceStopRules
from drake_lfd.execution.oracle import OracleRules
from drake_lfd.execution.press_gain import ServoGains
from drake_lfd.execution.sequencer import SequencerRules, approach_run_out_s, retry_push_s
from drake_lfd.execution.switcher import hmm_step_period, slide_forces
from drake_lfd.learning.lift_check import LiftLoadModel, slide_press_model
from drake_lfd.learning.trajectory import DEFAULT_CUTOFF_HZ
from drake_lfd.robot.robot_model import Q_SCOOP_READY, TOOL_FRAME, make_controller_plant
from drake_lfd.systems.command_shaper import CommandShaper
from drake_lfd.systems.force_stop import add_force_stop
from drake_lfd.systems.gmr_pose_source import GmrPoseSource
from drake_lfd.systems.joint_command import add_joint_command, start_joint_command
from drake_lfd.systems.oracle_switcher import OracleSwitcher
from drake_lfd.systems.primitive_switcher import PrimitiveSwitcher
from drake_lfd.execution.supervision import SupervisorRules
from drake_lfd.systems.supervisor import Supervisor
from drake_lfd.systems.tool_pose import ToolPoseFromState
from drake_lfd.systems.tracking_lag import TrackingLag
from drake_lfd.systems.wrench_filter import make_wrench_filter

CONTROLLER_INPUTS = ("panda.state_estimated", "ft_sensor.wrench")
CONTROLLER_COMMANDS = ("panda.position", "gripper.command")
# Where in the 10 ms cycle each Python step runs, s (the diff IK solves at 0): the measured tool
# pose is sampled (and the diff IK's tracking lag, for the supervisor), the switcher senses the
# wrench and then decides, the supervisor judges, the pose source sequences, and its pose is
# sampled for the diff IK.
UPDATE_OFFSETS = {"tool_pose_sample": 0.001, "tracking_lag": 0.001, "switcher": 0.002, "switcher_decision": 0.003,
                  "supervisor": 0.004, "pose_source": 0.006, "pose_sample": 0.008}


@dc.dataclass(frozen=True)
class ControllerOptions:
    # Joint command rate, s (the Panda's 1 kHz interface).
    time_step: float = 0.001
    # Diff IK solve period, s (a whole number of command steps).
    ik_period: float = 0.01
    # The supervisor's rules; the empty-slide check (rule 5a) 0.2 s into the slide, on the
    # skill's failure model (off with a skill that has none, as the learned lift check).
    supervisor: SupervisorRules = SupervisorRules(slide_check_s=0.2)
    sequencer: SequencerRules = SequencerRules()
    # Shift of the first attempt's approach, m in W: an injected miss that exercises the retry.
    first_attempt_offset_W: tuple = (0.0, 0.0, 0.0)
    # The pose trajectory's low-pass, Hz (learning/trajectory.py; None = the exact GMR) ...
    trajectory_cutoff_hz: Optional[float] = DEFAULT_CUTOFF_HZ
    # ... and whether its slide and lift only advance (the monotone slide).
    monotone_slide: bool = True
    # The oracle ablation: the primitives and the fingers' closing switched on the sim
    # station's true phase (input port truth.phase) instead of the switcher's decisions (which
    # still run and are logged as belief): the upper bound of any switcher. Sim only.
    oracle_switcher: bool = False
    # The supervisor judges an empty lift with the skill's failure model when it has one
    # (learned from recorded failed attempts); False: the hand threshold (an ablation).
    learned_lift_check: bool = True
    # The start tare: the sensor's own offset (an untared or drifted zero), averaged over this
    # long after the switcher's settle while the tool is still at rest in free space, s (the
    # skill starts from rest: the joints move < 0.002 rad/s before 0.15 s); 0 = none ...
    start_tare_s: float = 0.1
    # ... leaving alone offsets below these, N and N*m: 8 counts of the Gamma SI-130-10's
    # resolution (1/40 N, 1/800 N*m), 5x the filtered noise's std even at 4x the sensor's
    # noise, and under the lift check's 0.3 N.
    tare_least_force: float = 0.2
    tare_least_torque: float = 0.01
    # The approach ends (the supervisor's rule 4c: a retry, or a stop after the retries) once it
    # has rested this long at the guard descent's full depth without contact, s: contact is
    # decided within 20 ms of a touch on the stack's top at 5 cm/s (80 ms at 2 cm/s: the campaigns' decision timing).
    approach_dwell_s: float = 1.0
    # The press law's gain derived from the loop it closes (app/press_loop.py: the arm's servo
    # and the demos' contact stiffness linearized at the contact pose, the loop's dead time, a
    # gain margin of 2 and a phase margin of 60 deg); False: the sequencer's press_gain as it
    # is (the hand 0.005 m/(N*s), the ablation hand-press-gain)
    derive_press_gain: bool = True
    # ... on the robot's position servo (execution.press_gain.ServoGains): None = the driver's
    # (run_loop.build_run_diagram fills it in: the sim station's PD gains, the hardware
    # config's joint impedance; build_controller alone needs it set).
    servo: Optional[ServoGains] = None
    # The force stop: the raw force over the supervisor's limit for this many command steps in a
    # row holds the joints where they are (execution/force_stop.py; 5 ms at 1 kHz).
    force_stop_ticks: int = FORCE_STOP_TICKS
    # The joint command shaped within a real Panda's velocity, acceleration and jerk limits as it
    # leaves (execution/command_shaping.py), so that the driver's rate limiter has nothing to do;
    # None: the driver's say (run_loop: on when the driver rate-limits the command, as a real
    # Panda's does; off on the plain sim station, whose servo takes any command).
    shape_command: Optional[bool] = None


def nominal_contact_pose(skill, X_WK_believed):
    """Where the skill expects contact, for a stack believed at X_WK_believed: the demos'
    mean contact pose, relative to the stack they were recorded with, moved with the stack."""
    pre = skill.preprocessing
    p = pre.contact_pose_B
    X_BTc = RigidTransform(RotationMatrix(Quaternion(p[3:] / np.linalg.norm(p[3:]))), p[:3])
    x, y, z, yaw_deg = pre.demo_stack_pose
    X_WK_demos = RigidTransform(RotationMatrix.MakeZRotation(np.radians(yaw_deg)), [x, y, z])
    return X_WK_believed @ X_WK_demos.inverse() @ X_BTc


def press_command_delay(options):
    """From the switcher's wrench sample to the diff IK's solution for the press it moved being
    due, s: the pose source's output waits for the pose sample, then `_pose_lookahead`."""
    return UPDATE_OFFSETS["pose_sample"] - UPDATE_OFFSETS["switcher"] + _pose_lookahead(options)


def _pose_lookahead(options):
    """From the pose sample to when the diff IK's solution is due: the sample waits for the
    next solve, whose ramp reaches it one command step before the solve after."""
    return (options.ik_period - UPDATE_OFFSETS["pose_sample"]) + (options.ik_period - options.time_step)


def with_derived_press_gain(skill, X_WTc_nominal, options, robot_model=None):
    """`options` with the press law's gain derived for options.servo (app/press_loop.py) in
    options.sequencer.press_gain and derive_press_gain then off (done); `options` as they are
    when it is off. The contact pose's IK starts from the ready pose Q_SCOOP_READY, not the
    measured joints: the derivation (~0.3 s) needs no robot, so a driver runs it before the
    robot's first status (`run_loop.build_run_diagram`), and the run's first step follows that
    status at once (over LCM in lockstep, a start 0.3 s after it jerked the arm)."""
    if not options.derive_press_gain:
        return options
    gain = controller_press_gain(skill, robot_model or make_controller_plant(), X_WTc_nominal,
                                 np.array(Q_SCOOP_READY), options.servo, press_command_delay(options),
                                 hmm_step_period(skill.sample_period, options.time_step))
    return dc.replace(options, derive_press_gain=False,
                      sequencer=dc.replace(options.sequencer, press_gain=gain.gain))


def build_controller(skill, X_WTc_nominal, q_initial, options=ControllerOptions()):
    """The controller Diagram (see the module doc). Before the first step, set its diff IK
    to the robot's measured q with `initialize_controller`."""
    builder = DiagramBuilder()
    robot_model = make_controller_plant()
    options = with_derived_press_gain(skill, X_WTc_nominal, options, robot_model)
    SharedPointerSystem.AddToBuilder(builder, robot_model)
    tool_pose = builder.AddNamedSystem("tool_pose", ToolPoseFromState(robot_model))
    # The low-pass runs in C++ at the sensor's rate; the Python switcher only every HMM step.
    wrench_filter = builder.AddNamedSystem("wrench_filter", make_wrench_filter(skill))
    switcher = builder.AddNamedSystem("switcher", PrimitiveSwitcher(
        skill, period=hmm_step_period(skill.sample_period, options.time_step), prefiltered=True, settle_s=0.05, offset=UPDATE_OFFSETS["switcher"],
        decide_delay=UPDATE_OFFSETS["switcher_decision"] - UPDATE_OFFSETS["switcher"], rules=options.sequencer,
        start_tare=(options.start_tare_s, options.tare_least_force, options.tare_least_torque)))
    pose_source = builder.AddNamedSystem("pose_source", GmrPoseSource(
        skill, X_WTc_nominal, period=switcher.period, rules=options.sequencer,
        first_attempt_offset_W=options.first_attempt_offset_W, offset=UPDATE_OFFSETS["pose_source"],
        lookahead_s=_pose_lookahead(options), trajectory_cutoff_hz=options.trajectory_cutoff_hz,
        monotone_slide=options.monotone_slide))
    pose_sample = builder.AddNamedSystem("pose_sample", ZeroOrderHold(
        options.ik_period, AbstractValue.Make(RigidTransform()), UPDATE_OFFSETS["pose_sample"]))
    supervisor = builder.AddNamedSystem("supervisor", Supervisor(
        supervisor_rules(skill, options), period=switcher.period, offset=UPDATE_OFFSETS["supervisor"]))
    diff_ik, joint_command = add_joint_command(builder, robot_model, q_initial, options.ik_period,
                                               options.time_step)
    force_stop, joint_command = add_force_stop(
        builder, joint_command, ForceStopRules(options.supervisor.force_limit_N, options.force_stop_ticks),
        options.time_step)
    builder.Connect(force_stop.GetOutputPort("tripped"), supervisor.GetInputPort("force_stop"))
    builder.Connect(supervisor.GetOutputPort("hold_joints"), force_stop.GetInputPort("hold"))
    tracking_lag = builder.AddNamedSystem("tracking_lag", TrackingLag(robot_model, options.ik_period, UPDATE_OFFSETS["tracking_lag"]))
    builder.Connect(diff_ik.GetOutputPort("joint_positions"), tracking_lag.GetInputPort("joint_positions"))
    builder.Connect(tracking_lag.GetOutputPort("stalled_lag"), supervisor.GetInputPort("tracking_lag"))

    tool_pose_sample = builder.AddNamedSystem("tool_pose_sample", ZeroOrderHold(
        options.ik_period, AbstractValue.Make(RigidTransform()), UPDATE_OFFSETS["tool_pose_sample"]))
    builder.Connect(tool_pose.GetOutputPort("X_WT_measured"), tool_pose_sample.get_input_port())
    builder.ExportInput(tool_pose.get_input_port(), "panda.state_estimated")
    builder.ConnectInput("panda.state_estimated", force_stop.GetInputPort("panda.state_estimated"))
    builder.ConnectInput("panda.state_estimated", tracking_lag.GetInputPort("panda.state_estimated"))
    builder.ExportInput(wrench_filter.get_input_port(), "ft_sensor.wrench")
    builder.Connect(wrench_filter.get_output_port(), switcher.GetInputPort("ft_sensor.wrench"))
    builder.ConnectInput("ft_sensor.wrench", supervisor.GetInputPort("ft_sensor.wrench"))
    builder.ConnectInput("ft_sensor.wrench", force_stop.GetInputPort("ft_sensor.wrench"))

    X_WT = tool_pose_sample.get_output_port()
    builder.Connect(X_WT, switcher.GetInputPort("X_WT_measured"))
    connect_tool_acceleration(builder, tool_pose, switcher)
    builder.Connect(X_WT, pose_source.GetInputPort("X_WT_measured"))
    decider = _add_oracle(builder, switcher.period, options) if options.oracle_switcher else switcher
    builder.Connect(decider.GetOutputPort("primitive"), pose_source.GetInputPort("primitive"))
    builder.Connect(switcher.GetOutputPort("wrench_T"), supervisor.GetInputPort("wrench_T"))
    builder.Connect(switcher.GetOutputPort("wrench_T"), pose_source.GetInputPort("wrench_T"))
    builder.Connect(decider.GetOutputPort("closing"), pose_source.GetInputPort("closing"))
    builder.Connect(pose_source.GetOutputPort("primitive_executed"), supervisor.GetInputPort("primitive"))
    mode = supervisor.GetOutputPort("mode")
    builder.Connect(mode, switcher.GetInputPort("supervisor_mode"))
    if options.oracle_switcher:
        builder.Connect(mode, decider.GetInputPort("supervisor_mode"))
    builder.Connect(mode, pose_source.GetInputPort("supervisor_mode"))
    builder.Connect(pose_source.GetOutputPort("X_WT_desired"), pose_sample.get_input_port())
    builder.Connect(pose_sample.get_output_port(), diff_ik.GetInputPort("X_AE_desired"))
    builder.Connect(pose_sample.get_output_port(), tracking_lag.GetInputPort("X_WT_target"))

    if options.shape_command:
        shaper = builder.AddNamedSystem("command_shaper", CommandShaper())
        builder.Connect(joint_command, shaper.GetInputPort("command"))
        builder.Connect(force_stop.GetOutputPort("tripped"), shaper.GetInputPort("brake"))
        builder.Connect(shaper.GetOutputPort("lag"), supervisor.GetInputPort("command_lag"))
        joint_command = shaper.GetOutputPort("shaped")
    builder.ExportOutput(joint_command, "panda.position")
    builder.ExportOutput(pose_source.GetOutputPort("gripper.command"), "gripper.command")
    builder.ExportOutput(pose_source.GetOutputPort("primitive_executed"), "primitive")
    builder.ExportOutput(decider.GetOutputPort("primitive"), "primitive_sensed")
    builder.ExportOutput(switcher.GetOutputPort("belief"), "belief")
    builder.ExportOutput(switcher.GetOutputPort("contact_guard"), "contact_guard")
    builder.ExportOutput(switcher.GetOutputPort("wrench_T"), "wrench_T")
    builder.ExportOutput(pose_source.GetOutputPort("X_WT_desired"), "X_WT_desired")
    builder.ExportOutput(mode, "supervisor.mode")
    builder.ExportOutput(tracking_lag.GetOutputPort("lag"), "tracking_lag")
    diagram = builder.Build()
    diagram.set_name("lfd_controller")
    return diagram


def supervisor_rules(skill, options):
    """The supervisor's rules: the options', with the approach's time limit from the skill (unless
    the options set one), a retry settled after the sequencer's lockout, and the skill's failure
    model of the lift when it has one and the options want it, and the empty-slide check on that
    model (off without one)."""
    rules = options.supervisor
    if rules.approach_timeout_s is None:
        rules = dc.replace(rules, approach_timeout_s=approach_time_limit(skill.primitive_durations[0], options))
    if rules.retry_settle_s is None:
        rules = dc.replace(rules, retry_settle_s=options.sequencer.retry_lockout_s)
    rules = dc.replace(rules, retry_push_s=retry_push_s(options.sequencer))
    if rules.slide_check_s is not None and rules.slide_force_model is None:
        if skill.lift_load_model is None:
            return dc.replace(rules, slide_check_s=None)
        rules = dc.replace(rules, slide_force_model=tuple(slide_press_model(
            slide_forces(skill), LiftLoadModel.from_array(skill.lift_load_model))))
    if skill.lift_load_model is None or not options.learned_lift_check:
        return rules
    return dc.replace(rules, lift_load_model=tuple(skill.lift_load_model))


def approach_time_limit(approach_s, options):
    """How long an approach may run without contact, s: the learned approach (approach_s), its
    guard descent to full depth at the slower of the first attempt's and a retry's speeds, and
    `approach_dwell_s` resting there."""
    return max(approach_run_out_s(options.sequencer, float(approach_s), attempt)
               for attempt in (0, 1)) + options.approach_dwell_s


def _add_oracle(builder, period, options):
    """The OracleSwitcher at the switcher's rate and offset, its truth.phase exported."""
    rules = OracleRules(close_lead_s=options.sequencer.close_lead_s, lockout_s=options.sequencer.retry_lockout_s)
    oracle = builder.AddNamedSystem("oracle_switcher", OracleSwitcher(period, UPDATE_OFFSETS["switcher"], rules))
    builder.ExportInput(oracle.GetInputPort("truth.phase"), "truth.phase")
    return oracle


def initialize_controller(controller, root_context, q_measured):
    """Starts the controller from the measured joint positions (call before simulating): the
    diff IK integrates from them and the skill's motion starts at the tool pose they give."""
    start_joint_command(controller, root_context, q_measured)
    robot_model = controller.GetSubsystemByName("tool_pose").robot_model
    plant_context = robot_model.CreateDefaultContext()
    robot_model.SetPositions(plant_context, np.asarray(q_measured))
    X_WT = robot_model.CalcRelativeTransform(plant_context, robot_model.world_frame(),
                                             robot_model.GetFrameByName(TOOL_FRAME))
    pose_source = controller.GetSubsystemByName("pose_source")
    pose_source.set_start_pose(pose_source.GetMyMutableContextFromRoot(root_context), X_WT)
    for name in ("tool_pose_sample", "pose_sample"):  # both hold the start pose until they sample
        sample = controller.GetSubsystemByName(name)
        sample.GetMyMutableContextFromRoot(root_context).get_mutable_abstract_state(0).set_value(X_WT)


def connect(builder, station, controller):
    """Wires a station with the contract (sim or hardware) to the controller, both already
    added to `builder`."""
    for name in CONTROLLER_INPUTS:
        builder.Connect(station.GetOutputPort(name), controller.GetInputPort(name))
    if controller.HasInputPort("truth.phase"):
        if not station.HasOutputPort("truth.phase"):
            raise ConfigError(f"the oracle switcher needs the sim station's truth.phase; {station.get_name()} has none")
        builder.Connect(station.GetOutputPort("truth.phase"), controller.GetInputPort("truth.phase"))
    for name in CONTROLLER_COMMANDS:
        builder.Connect(controller.GetOutputPort(name), station.GetInputPort(name))


def connect_tool_acceleration(builder, tool_pose, switcher):
    """When the switcher's skill has the wrench free of the tool's inertial load: the tool's
    spatial acceleration A_WGcm, differentiated from tool_pose's V_WGcm_measured over the
    switcher's step in C++ (a DiscreteDerivative named "tool_acceleration"), into the switcher."""
    if switcher.model.wrench.compensates_inertia:
        acceleration = builder.AddNamedSystem("tool_acceleration", DiscreteDerivative(6, switcher.period))
        builder.Connect(tool_pose.GetOutputPort("V_WGcm_measured"), acceleration.get_input_port())
        builder.Connect(acceleration.get_output_port(), switcher.GetInputPort("A_WGcm_measured"))
