"""The desired scoop pose: the LeafSystem of `execution.pose_command` (anchor, blend, press)."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.execution.pose_command import (Pose, PoseCommandInputs, PoseCommandRules,
                                              PoseCommandState, desired_pose, initial_state, pose_command_step,
                                              pose_command_tables, pose_covariance, start_pose)
from drake_lfd.execution.sequencer import SequencerRules, SupervisorMode, executed_primitive, finger_closure
from drake_lfd.learning.trajectory import DEFAULT_CUTOFF_HZ


def _pose(X):
    """The Pose (p, R) of a RigidTransform."""
    return Pose(X.translation(), X.rotation().matrix())


class GmrPoseSource(LeafSystem):
    """X_WT_desired from Skill.pose_regressor at the executed primitive's phase: ports and state
    around `execution.pose_command` (its module doc has the rules).

    Every `period` (first at `offset`) `pose_command_step` runs the sequencer (1 -> 2 on sensed
    contact, 2 -> 3 after the slide's learned duration, back to the end of the approach on a
    supervisor RETRY), anchors at the measured contact, sets the start blend and integrates the
    press; the outputs are `desired_pose` and `pose_covariance` of that state. Constructor:
    X_WTc_nominal (RigidTransform) the nominal contact pose; first_attempt_offset_W shifts the
    first attempt's approach (m, in W; an injected miss, to exercise the retry); `retreat_W` (m,
    in W) is added once the supervisor said STOP; the output is the pose `lookahead_s` ahead of
    the context's time (for a diff IK that solves one step ahead, see controller.py);
    trajectory_cutoff_hz: the trajectory's low-pass (None = the exact GMR per query).

    Input ports:
      primitive (1): the switcher's decided primitive 1, 2, 3.
      X_WT_measured (abstract RigidTransform, optional): the measured tool pose; unconnected
        = keep the nominal anchor.
      supervisor_mode (1, optional): SupervisorMode; unconnected = RUN.
      wrench_T (6, optional): the switcher's filtered tool wrench; while sliding, the pose
        presses along -z_T until the normal force follows the demonstrated one (the skill's
        normal_force_profile). Unconnected = the pose alone.
      closing (1, optional): the switcher's; the fingers close (latched). Unconnected = 0.
    Output ports:
      X_WT_desired (abstract RigidTransform): desired tool pose in W.
      pose_covariance (36): row-major 6x6 GMR covariance of [position (m), orientation
        coordinates of R_TcT in the skill's representation (rad)], de-normalized.
      primitive_executed (1): the primitive whose trajectory is running, 1, 2, 3 (a lift decided
        early runs the slide's end first: 2 until then, `execution.sequencer.executed_primitive`).
      gripper.command (1): finger closure, 0 open ... 1 closed (closes before the lift).
    Discrete state: PoseCommandState.as_vector() (STATE_SIZE). Forced discrete updates run one
    step.
    """

    def __init__(self, skill, X_WTc_nominal, period=None, retreat_W=(0.0, 0.0, 0.05),
                 rules=SequencerRules(), trajectory_cutoff_hz=DEFAULT_CUTOFF_HZ,
                 first_attempt_offset_W=(0.0, 0.0, 0.0), offset=0.0, lookahead_s=0.0, monotone_slide=True):
        super().__init__()
        self.rules = rules
        self.period = float(skill.sample_period if period is None else period)
        self.lookahead_s = float(lookahead_s)
        self._pose_rules = PoseCommandRules(rules, self.period, self.lookahead_s, np.asarray(retreat_W, dtype=float),
                                       np.asarray(first_attempt_offset_W, dtype=float))
        pre = skill.preprocessing
        scales = np.repeat([pre.position_scale, pre.orientation_scale], 3)
        representation = pre.orientation_representation
        profile = pre.normal_force_profile
        normal = pre.normal_force_index
        self.tables = pose_command_tables(skill, _pose(X_WTc_nominal), scales, representation, profile, normal,
                                          trajectory_cutoff_hz, monotone_slide, rules.retry_edge_margin,
                                          push_back=rules.retry_push is not None,
                                          first_edge_margin=rules.first_attempt_edge_margin,
                                          run_out_advance=rules.run_out_advance)
        self._primitive = self.DeclareVectorInputPort("primitive", 1)
        self._X_WT = self.DeclareAbstractInputPort("X_WT_measured", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("supervisor_mode", 1)
        self._wrench_T = self.DeclareVectorInputPort("wrench_T", 6)
        self._closing = self.DeclareVectorInputPort("closing", 1)
        self._state = self.DeclareDiscreteState(initial_state(self.tables).as_vector())
        self._read_key, self._read_state = None, None
        self.DeclarePeriodicDiscreteUpdateEvent(self.period, float(offset), self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)
        state = {self.discrete_state_ticket(self._state)}
        self.DeclareAbstractOutputPort("X_WT_desired", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_pose, prerequisites_of_calc=state | {self.time_ticket()})
        self.DeclareVectorOutputPort("pose_covariance", 36, self._calc_covariance,
                                     prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("primitive_executed", 1,
                                     lambda c, o: o.SetAtIndex(0, executed_primitive(self._read(c).sequence)),
                                     prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("gripper.command", 1, self._calc_closure,
                                     prerequisites_of_calc=state)

    def _read(self, context):
        """The context's PoseCommandState, parsed once per value: the step and the output ports
        read the same state up to four times a period (memoized by the vector's bytes, so it holds
        for any context; the state's arrays are read-only)."""
        vector = context.get_discrete_state(self._state).value()
        key = vector.tobytes()
        if key != self._read_key:
            self._read_key, self._read_state = key, PoseCommandState.from_vector(vector)
        return self._read_state

    def _update(self, context, discrete_state):
        inputs = PoseCommandInputs(
            time=context.get_time(),
            sensed=int(round(self._primitive.Eval(context)[0])),
            mode=int(self._mode.Eval(context)[0]) if self._mode.HasValue(context) else SupervisorMode.RUN,
            wrench_T=self._wrench_T.Eval(context) if self._wrench_T.HasValue(context) else None,
            X_WT_measured=_pose(self._X_WT.Eval(context)) if self._X_WT.HasValue(context) else None,
            closing=bool(self._closing.Eval(context)[0]) if self._closing.HasValue(context) else False)
        state = pose_command_step(self._pose_rules, self.tables, self._read(context), inputs)
        discrete_state.set_value(self._state, state.as_vector())

    def set_start_pose(self, context, X_WT):
        """Starts the approach from the robot's pose X_WT (call before the first step, like
        the diff IK's SetPositions): the motion begins where the robot is."""
        state = start_pose(self._pose_rules, self.tables, self._read(context), _pose(X_WT))
        context.SetDiscreteState(self._state, state.as_vector())

    def _calc_pose(self, context, output):
        p, R = desired_pose(self._pose_rules, self.tables, self._read(context), context.get_time())
        output.set_value(RigidTransform(RotationMatrix(R), p))

    def _calc_covariance(self, context, output: BasicVector):
        output.SetFromVector(pose_covariance(self.tables, self._read(context)).reshape(-1))

    def _calc_closure(self, context, output: BasicVector):
        output.SetAtIndex(0, finger_closure(self.rules, self.tables.durations, self._read(context).sequence))
