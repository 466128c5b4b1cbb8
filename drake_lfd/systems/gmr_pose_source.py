"""The desired scoop pose: the skill's merged-GMM regression at the active primitive's phase."""

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from scipy.spatial.transform import Rotation
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_lfd.learning.trajectory import DEFAULT_CUTOFF_HZ, smoothed_trajectory
from drake_lfd.preprocess.normalize import denormalize
from drake_lfd.preprocess.orientation import rotation_matrix
from drake_lfd.execution.sequencer import (SequencerRules, SequencerState, SupervisorMode, finger_closure,
                                       guard_descent, press_step, sequence_step, start_blend_weight)


def _pose_vector(X):
    """[p (3), quat wxyz (4)] of a RigidTransform."""
    return np.concatenate([X.translation(), X.rotation().ToQuaternion().wxyz()])


class GmrPoseSource(LeafSystem):
    """X_WT_desired from Skill.pose_regressor at the executed primitive's phase.

    The executed primitive and its elapsed time come from the sequencer
    (drake_lfd.execution.sequencer.sequence_step, every `period`, first at `offset`): 1 -> 2 when the
    switcher senses contact, 2 -> 3 when the slide has run its learned duration, back to the
    end of the approach on a supervisor RETRY. The phase is held at the primitive's last
    reference sample once it has run its duration; past the approach without contact the
    pose keeps descending slowly (guard). Anchor: the skill's poses are relative to the
    contact tool frame Tc (position offsets along W's axes, orientation of R_TcT, with W =
    the base frame B the demos were recorded in). The approach starts where the robot is:
    the offset between the measured pose and the skill's at the (re)start of the approach
    fades out (minimum jerk) by the approach's learned end. Until contact the anchor is
    X_WTc_nominal, and when primitive 2 starts it becomes X_WT_measured, once per attempt (a
    retry aims at the nominal contact again and re-anchors at its own contact).
    first_attempt_offset_W shifts the first attempt's approach (m, in W): an injected miss, to
    exercise the retry. supervisor_mode HOLD or STOP freezes the phase; STOP adds `retreat_W`
    (m, in W). The output is the pose `lookahead_s` ahead of the context's time (for a diff IK
    that solves one step ahead, see controller.py).

    Input ports:
      primitive (1): the switcher's sensed primitive 1, 2, 3.
      X_WT_measured (abstract RigidTransform, optional): the measured tool pose; unconnected
        = keep the nominal anchor.
      supervisor_mode (1, optional): SupervisorMode; unconnected = RUN.
      wrench_T (6, optional): the switcher's filtered tool wrench; while sliding, the pose
        presses along -z_T until the normal force follows the demonstrated one (the skill's
        normal_force_profile). Unconnected = the pose alone.
    Output ports:
      X_WT_desired (abstract RigidTransform): desired tool pose in W.
      pose_covariance (36): row-major 6x6 GMR covariance of [position (m), orientation
        coordinates of R_TcT in the skill's representation (rad)], de-normalized.
      primitive_executed (1): the primitive whose trajectory is running, 1, 2, 3.
      gripper.command (1): finger closure, 0 open ... 1 closed (closes before the lift).
    Discrete state: the sequencer's [primitive, elapsed, lockout, last mode], [anchored,
    stopped], and the anchor [p_WTc, quat_WTc wxyz]. Forced discrete updates run one step.
    """

    def __init__(self, skill, X_WTc_nominal, period=None, retreat_W=(0.0, 0.0, 0.05),
                 rules=SequencerRules(), trajectory_cutoff_hz=DEFAULT_CUTOFF_HZ,
                 first_attempt_offset_W=(0.0, 0.0, 0.0), offset=0.0, lookahead_s=0.0):
        super().__init__()
        self._skill = skill
        # The GMR mean, low-passed (learning/trajectory.py); None = the exact GMR per query.
        # The slide only advances, through the lift (which must not pull the blade back out).
        slide = (skill.primitive_offsets[1], skill.primitive_offsets[2], skill.time[-1])
        if trajectory_cutoff_hz is None:
            self._trajectory = skill.pose_regressor.predict
            self._mean = skill.pose_regressor.predict_mean
        else:
            self._trajectory = smoothed_trajectory(skill.pose_regressor, skill.time[0], skill.time[-1],
                                                   trajectory_cutoff_hz, monotone_segments=[slide])
            self._mean = self._trajectory.mean
        self.rules = rules
        self.period = float(skill.sample_period if period is None else period)
        self.lookahead_s = float(lookahead_s)
        self._durations = np.asarray(skill.primitive_durations, dtype=float)
        # Skill.merged_time's clamp per primitive, as plain floats (it runs every millisecond).
        self._phase_span = [(float(skill.merged_time(k, 0.0)), float(skill.merged_time(k, np.inf)))
                            for k in range(len(self._durations))]
        pre = skill.preprocessing
        self._scales = np.repeat([pre.position_scale, pre.orientation_scale], 3)
        self._representation = pre.orientation_representation
        self._retreat_W = np.asarray(retreat_W, dtype=float)
        self._anchor_key, self._R_WTc = None, None
        self._primitive = self.DeclareVectorInputPort("primitive", 1)
        self._X_WT = self.DeclareAbstractInputPort("X_WT_measured", AbstractValue.Make(RigidTransform()))
        self._mode = self.DeclareVectorInputPort("supervisor_mode", 1)
        self._wrench_T = self.DeclareVectorInputPort("wrench_T", 6)
        profile = pre.normal_force_profile
        self._force_profile = None if profile is None else np.asarray(profile, dtype=float)
        self._normal = pre.normal_force_index
        if self._force_profile is None:
            self._contact_force = 0.0
        else:
            sliding = (skill.time >= skill.primitive_offsets[1]) & (skill.time < skill.primitive_offsets[2])
            self._contact_force = rules.contact_force_fraction * float(np.median(self._force_profile[sliding]))
        self._sequence = self.DeclareDiscreteState(SequencerState().as_vector())
        # [anchored, stopped, time of the last update, attempt (0 = first)].
        self._flags = self.DeclareDiscreteState(4)
        self._X_WTc_nominal = _pose_vector(X_WTc_nominal)
        self._first_attempt_offset_W = np.asarray(first_attempt_offset_W, dtype=float)
        # Start blend: [started, elapsed at the (re)start, p offset (3), rotation vector (3),
        # span (s; 0 = until the approach's end)].
        self._blend = self.DeclareDiscreteState(9)
        # Press: offset along -z_T while sliding, m (tracks the demonstrated normal force).
        self._press = self.DeclareDiscreteState(1)
        self._anchor = self.DeclareDiscreteState(_pose_vector(X_WTc_nominal))
        self.DeclarePeriodicDiscreteUpdateEvent(self.period, float(offset), self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)
        state = {self.discrete_state_ticket(i) for i in (self._sequence, self._flags, self._anchor,
                                                         self._blend, self._press)}
        moving = state | {self.time_ticket()}
        self.DeclareAbstractOutputPort("X_WT_desired", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_pose, prerequisites_of_calc=moving)
        self.DeclareVectorOutputPort("pose_covariance", 36, self._calc_covariance,
                                     prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("primitive_executed", 1,
                                     lambda c, o: o.SetAtIndex(0, self._state(c).primitive),
                                     prerequisites_of_calc=state)
        self.DeclareVectorOutputPort("gripper.command", 1, self._calc_closure,
                                     prerequisites_of_calc=state)

    def _state(self, context):
        return SequencerState.from_vector(context.get_discrete_state(self._sequence).value())

    def _update(self, context, discrete_state):
        before = self._state(context)
        anchored, stopped, _, attempt = context.get_discrete_state(self._flags).value()
        mode = int(self._mode.Eval(context)[0]) if self._mode.HasValue(context) else SupervisorMode.RUN
        sensed = int(round(self._primitive.Eval(context)[0]))
        if sensed >= 2 and not self._feels_contact(context):
            sensed = 1  # the HMM says contact, but the blade is not pushed up: not yet
        if stopped:  # STOP is final, whatever the mode says afterwards
            mode = SupervisorMode.STOP
        after = sequence_step(self.rules, self._durations, before, sensed, mode, self.period)
        anchor = context.get_discrete_state(self._anchor).value()
        retrying = after.primitive == 1 and before.primitive != 1
        if retrying:  # a new attempt: aim at the nominal contact again and re-anchor at contact
            anchor, anchored, attempt = self._X_WTc_nominal, 0.0, attempt + 1
        if after.primitive == 2 and before.primitive == 1 and not anchored and self._X_WT.HasValue(context):
            anchor, anchored = _pose_vector(self._X_WT.Eval(context)), 1.0
        discrete_state.set_value(self._anchor, anchor)
        stopped = stopped or mode == SupervisorMode.STOP
        started = context.get_discrete_state(self._blend).GetAtIndex(0)
        if self._X_WT.HasValue(context) and (not started or retrying):
            span = self.rules.retry_blend_s if retrying else 0.0
            discrete_state.set_value(self._blend, self._start_offset(context, after, anchor=anchor, span=span))
        discrete_state.set_value(self._sequence, after.as_vector())
        discrete_state.set_value(self._flags, [anchored, float(stopped), context.get_time(), attempt])
        discrete_state.set_value(self._press, [self._next_press(context, after)])

    def _feels_contact(self, context):
        if not self._wrench_T.HasValue(context):
            return True
        return float(self._wrench_T.Eval(context)[self._normal]) >= self._contact_force

    def _next_press(self, context, state):
        offset = context.get_discrete_state(self._press).GetAtIndex(0)
        if self._force_profile is None or not self._wrench_T.HasValue(context) or \
                state.last_mode in (SupervisorMode.HOLD, SupervisorMode.STOP):
            return offset
        t = self._skill.merged_time(state.primitive - 1, state.elapsed)
        desired = float(np.interp(t, self._skill.time, self._force_profile))
        measured = float(self._wrench_T.Eval(context)[self._normal])
        return press_step(self.rules, offset, state.primitive, desired, measured, self.period)

    def set_start_pose(self, context, X_WT):
        """Starts the approach from the robot's pose X_WT (call before the first step, like
        the diff IK's SetPositions): the motion begins where the robot is."""
        context.SetDiscreteState(self._blend, self._start_offset(context, self._state(context), X_WT))

    def _start_offset(self, context, state, X_WT=None, anchor=None, span=0.0):
        """The measured pose minus the skill's pose at the (re)start of the approach."""
        p_skill, R_skill = self._skill_pose(context, state, anchor)
        p_skill = p_skill + self._attempt_offset(context)
        X_WT = self._X_WT.Eval(context) if X_WT is None else X_WT
        dp = X_WT.translation() - p_skill
        rotvec = Rotation.from_matrix(X_WT.rotation().matrix() @ R_skill.T).as_rotvec()
        return np.concatenate([[1.0, state.elapsed], dp, rotvec, [span]])

    def _attempt_offset(self, context):
        """first_attempt_offset_W during the first attempt (an injected miss), else zero."""
        anchored, _, _, attempt = context.get_discrete_state(self._flags).value()
        return self._first_attempt_offset_W if attempt == 0 and not anchored else 0.0

    def _skill_pose(self, context, state, anchor=None):
        """(p_WT, R_WT) of the skill at the state's phase, anchored: p = p_WTc + dp (W axes),
        R = R_WTc R_TcT (as absolute_pose, one sample, without scipy objects)."""
        offset, last = self._phase_span[state.primitive - 1]
        pose = np.ravel(self._mean(min(max(offset + state.elapsed, offset), last))) * self._scales
        anchor = context.get_discrete_state(self._anchor).value() if anchor is None else anchor
        return anchor[:3] + pose[:3], self._anchor_rotation(anchor) @ rotation_matrix(pose[3:], self._representation)

    def _anchor_rotation(self, anchor):
        """R_WTc of the anchor's quaternion (memoized: the anchor changes once per episode)."""
        key = anchor[3:].tobytes()
        if key != self._anchor_key:
            self._anchor_key = key
            self._R_WTc = RotationMatrix(Quaternion(anchor[3:] / np.linalg.norm(anchor[3:]))).matrix()
        return self._R_WTc

    def _regression(self, context):
        state = self._state(context)
        t = self._skill.merged_time(state.primitive - 1, state.elapsed)
        mean, cov = self._trajectory(t)
        return denormalize(mean, self._scales), cov * np.outer(self._scales, self._scales), state

    def _running_state(self, context, flags=None):
        """The sequencer's state, its phase advanced to the context's time plus the lookahead
        (the desired pose moves continuously between the updates, not in steps of `period`)."""
        primitive, elapsed, lockout, last_mode, contact_for = context.get_discrete_state(self._sequence).value()
        _, stopped, updated_at, _ = context.get_discrete_state(self._flags).value() if flags is None else flags
        last_mode = int(last_mode)
        if not (stopped or last_mode in (SupervisorMode.HOLD, SupervisorMode.STOP)):
            elapsed += min(max(context.get_time() - updated_at, 0.0), self.period) + self.lookahead_s
        return SequencerState(int(primitive), elapsed, lockout, last_mode, contact_for)

    def _calc_pose(self, context, output):
        # Runs at every diff IK step: each state group is read once.
        xd = context.get_discrete_state()
        flags = xd.get_vector(self._flags).value()
        blend = xd.get_vector(self._blend).value()
        state = self._running_state(context, flags)
        p_WT, R_WT = self._skill_pose(context, state, xd.get_vector(self._anchor).value())
        w = start_blend_weight(state, blend[1], self._durations, blend[8] or None) if blend[0] else 0.0
        R = rotation_matrix(w * blend[5:8], "rotvec") @ R_WT if w else R_WT
        press = xd.get_vector(self._press).GetAtIndex(0)
        hop = 4.0 * w * (1.0 - w) * self.rules.retry_hop if blend[8] else 0.0  # retries hop over
        descent = guard_descent(self.rules, self._durations, state)
        p = p_WT + w * blend[2:5] - press * R[:, 2]
        p[2] += hop - descent
        if flags[3] == 0 and not flags[0]:
            p = p + self._first_attempt_offset_W  # the injected miss, first attempt only
        if flags[1]:
            p = p + self._retreat_W
        output.set_value(RigidTransform(RotationMatrix(R), p))

    def _calc_covariance(self, context, output: BasicVector):
        output.SetFromVector(self._regression(context)[1].reshape(-1))

    def _calc_closure(self, context, output: BasicVector):
        output.SetAtIndex(0, finger_closure(self.rules, self._durations, self._state(context)))
