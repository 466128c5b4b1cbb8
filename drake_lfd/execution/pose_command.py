"""The pose command: where the scoop should be, from the skill's trajectory, the primitive
sequencer, the measured contact and the sensed normal force. Pure numpy (scipy for one rotation
vector), no Drake; `systems.gmr_pose_source.GmrPoseSource` is its LeafSystem.

The skill's poses are relative to the contact tool frame Tc: position offsets along W's axes
(W = the base frame B the demos were recorded in), orientation R_TcT. The anchor X_WTc is
the nominal contact pose until contact, then the measured tool pose at contact.

Every `period` seconds, `pose_command_step`:
1. STOP is final, whatever the mode says afterwards.
2. The sequencer steps on the switcher's decisions (execution.sequencer.sequence_step).
3. Anchor: a retry (the supervisor's RETRY begins) aims at the nominal contact again and
   starts a new attempt; a retry from the approach itself before it ran out (a blocked
   approach: the stack is higher than believed) shifts that aim up by `blocked_raise`
   (`aim_shift_W`), for this and every later attempt; a retry from an approach that ran out (the
   blade came down in front of the stack) moves the aim onto the stack by `run_out_shift_W`, for this
   and every later attempt; a retry after a slide (it lifted nothing: the blade came down on
   the object, or slid beside it) moves the aim back along the slide, toward the stack's near
   edge, by `retry_setback_W`, for this and every later attempt (the variant `edge-aim` sets the
   first attempt back so too: `first_setback_W`). The step that enters
   primitive 2 anchors at the measured tool pose, once per attempt (with the variant
   anchor-at-command at the pose the command had there: `command_anchor`); with the variant
   lift-at-decision the step that enters the lift re-anchors so that the lift's trajectory starts
   at the slide's pose (`lift_anchor`).
4. Start blend: at the first step with a measured pose (unless `start_pose` set one), and at
   each retry, the measured pose is kept; the command blends from it to the skill's pose
   (minimum jerk) by the approach's learned end, or within `retry_blend_s` for a retry. The
   blend is convex (the start pose, not an offset): the command leaves it at rest, with zero
   velocity and acceleration, whatever the skill's velocity there.
5. Press: while sliding, an offset along -z_T integrates the normal-force error against the
   demonstrated profile (execution.sequencer.press_step); held on HOLD and STOP.

Between the steps, `desired_pose` at time t: the sequencer's phase advanced by
min(max(t - updated_at, 0), period) + lookahead_s (frozen on HOLD, STOP), and

    R = Rot(w log(R_start R_skill^T)) R_skill       w: the start blend's weight, 1 -> 0
    p = p_skill + w (p_start - p_skill) - press z_T + (hop - descent) z_W [+ retreat]
    (p_skill with the first-attempt offset)
    hop = 4 w (1 - w) retry_hop (a retry's blend only), descent = guard_descent (approach
    run out without contact); the first-attempt offset (an injected miss) until the first
    anchoring; the retreat once stopped, ramped in by a minimum-jerk profile over `retreat_s`
    from the step that stopped (a retreat applied at once reversed joint 6 at full speed: the
    measured joint speed reached 1.25x the Panda's limit within 20 ms of a STOP).

Poses are `Pose(p (3,), R (3, 3))` in W. The anchor is kept as [p_WTc (3), quat_WTc (4) wxyz];
preprocess/orientation.py's `quaternion_from_rotation` and `rotation_from_quaternion` do
Drake's RotationMatrix conversions operation for operation (same bits as pydrake's
ToQuaternion and RotationMatrix(Quaternion)).
"""

from typing import Callable, NamedTuple, Optional

import numpy as np

from drake_lfd.execution.push_back import push_end_pose, push_plan, push_pose, pushing
from drake_lfd.execution.sequencer import (SequencerRules, SequencerState, SupervisorMode, approach_run_out_s,
                                           guard_descent, press_step, sequence_step, start_blend_weight)
from drake_lfd.learning.trajectory import DEFAULT_CUTOFF_HZ, smoothed_trajectory
from drake_lfd.preprocess.orientation import (quaternion_from_rotation, rotation_from_quaternion, rotation_matrix,
                                             rotvec_from_matrix)


def _frozen(values):
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


_ZERO3 = _frozen([0.0, 0.0, 0.0])
_IDENTITY_QUATERNION = _frozen([1.0, 0.0, 0.0, 0.0])


class Pose(NamedTuple):
    """A pose in W: p (3,) m, R (3, 3) rotation matrix."""
    p: np.ndarray
    R: np.ndarray


class PoseCommandRules(NamedTuple):
    """The rules of one run: the sequencer's, the step period (s), the lookahead (s) the output
    leads the context's time by, the retreat on STOP (3,) m in W, and the first attempt's
    offset (3,) m in W (an injected miss)."""
    sequencer: SequencerRules
    period: float
    lookahead_s: float = 0.0
    retreat_W: np.ndarray = _frozen([0.0, 0.0, 0.05])
    first_attempt_offset_W: np.ndarray = _ZERO3
    # The retreat is ramped in over this long after the STOP, s.
    retreat_s: float = 1.0


class PoseCommandTables(NamedTuple):
    """What the rules read from the skill (`pose_command_tables` makes them).

    mean(t) -> (6,), trajectory(t) -> ((6,), (6, 6)): the normalized pose's mean and
    covariance at merged time t; scales (6,): de-normalization [position]*3 (m) +
    [orientation]*3 (rad); representation: the orientation coordinates'; durations (K,) s:
    each primitive's learned duration; phase_span: K (first, last) merged times of each
    primitive's reference samples (floats); time (S,) s and force_profile (S,) N (or None): the demonstrated normal
    force; normal_index: the wrench component of the normal force; p_WTc_nominal (3,), quat_WTc_nominal (4,) wxyz: the
    nominal contact pose; retry_setback_W (3,) m: a retry after a slide moves the aim by this
    (`retry_setback_W`); edge_W (3,) m, slide_W (3,): where a push back goes (execution/push_back.py);
    first_setback_W (3,) m: the first attempt's aim shift, kept by the later ones (zero as shipped);
    run_out_shift_W (3,) m: a retry from an approach that ran out moves the aim by this, along the slide.
    """
    mean: Callable
    trajectory: Callable
    scales: np.ndarray
    representation: str
    durations: np.ndarray
    phase_span: tuple
    time: np.ndarray
    force_profile: Optional[np.ndarray]
    normal_index: int
    p_WTc_nominal: np.ndarray
    quat_WTc_nominal: np.ndarray
    retry_setback_W: np.ndarray = _ZERO3
    edge_W: np.ndarray = _ZERO3    # the believed stack's near edge on the nominal slide line, m
    slide_W: np.ndarray = _ZERO3   # the unit horizontal slide direction
    first_setback_W: np.ndarray = _ZERO3   # the first attempt's aim shift toward the edge, m
    run_out_shift_W: np.ndarray = _ZERO3   # a retry's aim shift after a run-out approach, m


def demo_contact_setback(skill):
    """How far behind the stack's near edge the demos' mean contact was, m: along the x axis
    of the stack frame K (K at the centre of the top face's near edge, x into the stack)."""
    pre = skill.preprocessing
    x, y, z, yaw_deg = (float(v) for v in pre.demo_stack_pose)
    yaw = np.radians(yaw_deg)
    p_KTc = np.asarray(pre.contact_pose_B[:3], dtype=float) - [x, y, z]
    return float(np.cos(yaw) * p_KTc[0] + np.sin(yaw) * p_KTc[1])


def retry_setback_W(skill, R_WTc, edge_margin):
    """(3,) m in W: the aim shift that brings a retry's contact `edge_margin` behind the
    believed stack's near edge, back along the slide (the horizontal x axis of the nominal
    contact frame Tc, R_WTc (3, 3)); zero when edge_margin is None or the demos' contact was
    nearer the edge than that."""
    if edge_margin is None:
        return _ZERO3
    back = max(demo_contact_setback(skill) - float(edge_margin), 0.0)
    slide = np.array([R_WTc[0, 0], R_WTc[1, 0], 0.0])
    return _frozen(-back * slide / np.linalg.norm(slide))


def slide_direction(R_WTc):
    """(3,) the unit horizontal slide direction: the x axis of the nominal contact frame Tc
    (R_WTc (3, 3)) in the horizontal plane."""
    slide = np.array([R_WTc[0, 0], R_WTc[1, 0], 0.0])
    return _frozen(slide / np.linalg.norm(slide))


class StartBlend(NamedTuple):
    """The pose the approach starts from: started (set at all), elapsed_at_start (s, the
    approach's elapsed time at the (re)start), p_W (3,) m the measured position, rotvec_W (3,)
    rad the rotation vector of the measured R_WT, span (s; 0 = until the approach's learned
    end, > 0 a retry's, which also hops)."""
    started: bool = False
    elapsed_at_start: float = 0.0
    p_W: np.ndarray = _ZERO3
    rotvec_W: np.ndarray = _ZERO3
    span: float = 0.0


STATE_SIZE = 32


class PoseCommandState(NamedTuple):
    """sequence: the sequencer's; anchored: at a measured contact, in this attempt; stopped:
    STOP came (final); updated_at (s): the last step's time; attempt: 0 = the first; blend:
    the start blend; press (m along -z_T); p_WTc (3,) m, quat_WTc (4,) wxyz: the anchor;
    stopped_at (s): the time of the step that stopped (-1 before); aim_shift_W (3,) m: the
    attempts' aim relative to the nominal contact (raised by blocked approaches, set back after
    a slide); push_z (m): the height the failed attempt touched, for this retry's push back (nan:
    none); push_aborted_at (s into the push, inf: not).

    As a vector (STATE_SIZE,): [sequence (5), anchored, stopped, updated_at, attempt,
    started, elapsed_at_start, p_W (3), rotvec_W (3), span, press, p_WTc (3), quat_WTc (4),
    stopped_at, aim_shift_W (3), push_z, push_aborted_at].
    """
    sequence: SequencerState = SequencerState()
    anchored: bool = False
    stopped: bool = False
    updated_at: float = 0.0
    attempt: int = 0
    blend: StartBlend = StartBlend()
    press: float = 0.0
    p_WTc: np.ndarray = _ZERO3
    quat_WTc: np.ndarray = _IDENTITY_QUATERNION
    stopped_at: float = -1.0
    aim_shift_W: np.ndarray = _ZERO3
    push_z: float = float("nan")
    push_aborted_at: float = float("inf")

    def as_vector(self):
        b = self.blend
        return np.concatenate([self.sequence.as_vector(),
                               [float(self.anchored), float(self.stopped), self.updated_at, float(self.attempt),
                                float(b.started), b.elapsed_at_start], b.p_W, b.rotvec_W, [b.span, self.press],
                               self.p_WTc, self.quat_WTc, [self.stopped_at], self.aim_shift_W,
                               [self.push_z, self.push_aborted_at]])

    @classmethod
    def from_vector(cls, v):
        v = np.array(v, dtype=float)  # a copy: the arrays below are views of it, read-only
        v.setflags(write=False)
        x = v.tolist()  # the scalars as Python floats, the same values (one call, not one per field)
        return cls(SequencerState.from_vector(x[0:5]), bool(x[5]), bool(x[6]), x[7], int(round(x[8])),
                   StartBlend(bool(x[9]), x[10], v[11:14], v[14:17], x[17]), x[18],
                   v[19:22], v[22:26], x[26], v[27:30], x[30], x[31])


class PoseCommandInputs(NamedTuple):
    """One step's inputs: time (s); sensed: the switcher's decided primitive 1, 2, 3; mode:
    SupervisorMode; closing: the switcher's (the fingers close); wrench_T (6,) the filtered tool wrench, N and N*m (None: not sensed, the
    pose alone); X_WT_measured: the measured tool Pose (None: keep the nominal anchor)."""
    time: float
    sensed: int
    mode: int = SupervisorMode.RUN
    wrench_T: Optional[np.ndarray] = None
    X_WT_measured: Optional[Pose] = None
    closing: bool = False


def pose_command_tables(skill, X_WTc_nominal, scales, representation, force_profile, normal_index,
                        cutoff_hz=DEFAULT_CUTOFF_HZ, monotone_slide=True, retry_edge_margin=None, push_back=False,
                        first_edge_margin=None, run_out_advance=0.0):
    """PoseCommandTables of a learned Skill for a nominal contact Pose X_WTc_nominal.

    scales (6,), representation, force_profile (S,) N or None, normal_index: from the skill's
    preprocessing. cutoff_hz: the pose trajectory's low-pass (learning/trajectory.py; the slide
    through the lift only advances, so the lift never pulls the blade back out); None = the
    exact GMR at every query; monotone_slide: the smoothed slide and lift only advance along
    their main direction (learning/trajectory.py); retry_edge_margin (m or None): where a retry
    after a slide aims (`retry_setback_W`); push_back: where a push back goes (edge_W, slide_W;
    zero without); first_edge_margin (m or None): where the first attempt aims, the same way
    (`first_setback_W`; None: at the demos' contact); run_out_advance (m): how far onto the stack a
    retry from an approach that ran out moves its aim (`run_out_shift_W`)."""
    trajectory, mean = _skill_trajectory(skill, cutoff_hz, monotone_slide)
    durations = np.asarray(skill.primitive_durations, dtype=float)
    phase_span = _phase_span(skill)
    profile = None if force_profile is None else np.asarray(force_profile, dtype=float)
    p_WTc = np.array(X_WTc_nominal.p, dtype=float)
    slide = slide_direction(np.asarray(X_WTc_nominal.R)) if push_back else _ZERO3
    edge = _frozen(p_WTc - demo_contact_setback(skill) * slide) if push_back else _ZERO3
    return PoseCommandTables(mean, trajectory, np.asarray(scales, dtype=float), representation, durations,
                             phase_span, skill.time, profile, int(normal_index),
                             p_WTc, quaternion_from_rotation(X_WTc_nominal.R),
                             retry_setback_W(skill, np.asarray(X_WTc_nominal.R), retry_edge_margin),
                             edge, slide, retry_setback_W(skill, np.asarray(X_WTc_nominal.R), first_edge_margin),
                             _frozen(float(run_out_advance) * slide_direction(np.asarray(X_WTc_nominal.R))))


def _skill_trajectory(skill, cutoff_hz, monotone_slide):
    """(trajectory, mean) of the skill's pose as pose_command_tables' arguments say."""
    if cutoff_hz is None:
        return skill.pose_regressor.predict, skill.pose_regressor.predict_mean
    slide = (skill.primitive_offsets[1], skill.primitive_offsets[2], skill.time[-1])
    trajectory = smoothed_trajectory(skill.pose_regressor, skill.time[0], skill.time[-1], cutoff_hz,
                                     monotone_segments=[slide] if monotone_slide else [])
    return trajectory, trajectory.mean


def _phase_span(skill):
    """Skill.merged_time's clamp per primitive, as plain floats (the pose runs every IK step)."""
    return tuple((float(skill.merged_time(k, 0.0)), float(skill.merged_time(k, np.inf)))
                 for k in range(len(skill.primitive_durations)))


def initial_state(tables):
    """The state before the first step: the approach's start, anchored at the nominal contact
    (moved by `first_setback_W`, which every later attempt's aim keeps)."""
    if not tables.first_setback_W.any():
        return PoseCommandState(p_WTc=tables.p_WTc_nominal, quat_WTc=tables.quat_WTc_nominal)
    return PoseCommandState(p_WTc=tables.p_WTc_nominal + tables.first_setback_W, quat_WTc=tables.quat_WTc_nominal,
                            aim_shift_W=tables.first_setback_W)


def phase_time(tables, sequence):
    """The merged time of the sequencer's phase: its primitive's first sample (the lift's
    `lead` earlier) plus the elapsed time, clamped to the primitive's samples."""
    first, last = tables.phase_span[sequence.primitive - 1]
    first -= sequence.lead
    return min(max(first + sequence.elapsed, first), last)


def skill_pose(tables, sequence, p_WTc, quat_WTc):
    """The skill's Pose at the sequencer's phase (`phase_time`), anchored at [p_WTc (3,),
    quat_WTc (4,)]: p = p_WTc + dp (W axes), R = R_WTc R_TcT."""
    pose = np.ravel(tables.mean(phase_time(tables, sequence))) * tables.scales
    R_WTc = rotation_from_quaternion(quat_WTc / np.linalg.norm(quat_WTc))
    return Pose(p_WTc + pose[:3], R_WTc @ rotation_matrix(pose[3:], tables.representation))


def lift_anchor(tables, slide, lift, p_WTc, quat_WTc):
    """The anchor [p_WTc (3,), quat_WTc (4,)] under which the skill's pose at `lift`'s phase is
    its pose at `slide`'s phase under the given anchor: a lift at the decision starts where the
    slide is, and its trajectory runs relative to there."""
    X_slide = skill_pose(tables, slide, p_WTc, quat_WTc)
    X_lift = skill_pose(tables, lift, p_WTc, quat_WTc)
    R_WTc = X_slide.R @ X_lift.R.T @ rotation_from_quaternion(quat_WTc / np.linalg.norm(quat_WTc))
    return p_WTc + (X_slide.p - X_lift.p), quaternion_from_rotation(R_WTc)


def command_anchor(tables, sequence, X_command):
    """The anchor [p_WTc (3,), quat_WTc (4,)] under which the skill's pose at `sequence`'s phase is
    the Pose X_command: the slide starts where the command is."""
    pose = np.ravel(tables.mean(phase_time(tables, sequence))) * tables.scales
    R_TcT = rotation_matrix(pose[3:], tables.representation)
    return np.asarray(X_command.p, dtype=float) - pose[:3], quaternion_from_rotation(X_command.R @ R_TcT.T)


def _attempt_offset(rules, state):
    """first_attempt_offset_W during the first attempt until anchored, else 0."""
    return rules.first_attempt_offset_W if state.attempt == 0 and not state.anchored else 0.0


def _start_blend(sequence, X_WT, span):
    """The StartBlend from the measured Pose X_WT at `sequence`'s phase (a retry waiting for its
    push back blends from the approach's start, elapsed 0)."""
    return StartBlend(True, max(sequence.elapsed, 0.0), np.array(X_WT.p, dtype=float),
                      rotvec_from_matrix(X_WT.R), span)


def start_pose(rules, tables, state, X_WT):
    """The state with the approach starting from the robot's Pose X_WT (before the first step):
    the motion begins where the robot is."""
    return state._replace(blend=_start_blend(state.sequence, X_WT, 0.0))


def _next_press(rules, tables, press, sequence, wrench_T):
    if tables.force_profile is None or wrench_T is None or \
            sequence.last_mode in (SupervisorMode.HOLD, SupervisorMode.STOP):
        return press
    desired = float(np.interp(phase_time(tables, sequence), tables.time, tables.force_profile))
    measured = float(wrench_T[tables.normal_index])
    return press_step(rules.sequencer, press, sequence.primitive, desired, measured, rules.period)


def pose_command_step(rules, tables, state, inputs):
    """One step of `rules.period` at inputs.time: the next PoseCommandState (module doc, 1-5)."""
    before = state.sequence
    sensed, mode = inputs.sensed, inputs.mode
    if state.stopped:
        mode = SupervisorMode.STOP
    after = sequence_step(rules.sequencer, tables.durations, before, sensed, mode, rules.period, inputs.closing)
    anchored, attempt, p_WTc, quat_WTc = state.anchored, state.attempt, state.p_WTc, state.quat_WTc
    measured, aim_shift_W = inputs.X_WT_measured, state.aim_shift_W
    push_z, push_aborted_at = state.push_z, state.push_aborted_at
    retrying = mode == SupervisorMode.RETRY and before.last_mode != SupervisorMode.RETRY   # as the sequencer's
    if retrying:  # a new attempt: aim at the nominal contact again and re-anchor at contact
        if before.primitive == 1 and before.elapsed < approach_run_out_s(rules.sequencer, tables.durations[0],
                                                                          state.attempt):
            # blocked on the approach (an approach that ran out keeps its aim): aim higher from now on
            aim_shift_W = aim_shift_W + np.array([0.0, 0.0, rules.sequencer.blocked_raise])
        elif before.primitive == 1 and tables.run_out_shift_W.any():  # ran out in front of the stack: aim onto it
            aim_shift_W = aim_shift_W + tables.run_out_shift_W
        elif tables.retry_setback_W.any():  # the slide lifted nothing: aim nearer the edge from now on
            aim_shift_W = np.array([tables.retry_setback_W[0], tables.retry_setback_W[1], aim_shift_W[2]])
        touched_z = float(p_WTc[2]) if anchored else None   # the failed attempt's touch: the stack's top
        p_WTc, quat_WTc, anchored, attempt = tables.p_WTc_nominal, tables.quat_WTc_nominal, False, attempt + 1
        if aim_shift_W.any():
            p_WTc = p_WTc + aim_shift_W
        if rules.sequencer.retry_keeps_height and touched_z is not None:
            p_WTc = np.array([p_WTc[0], p_WTc[1], touched_z])
        # A push back after a slide that lifted nothing, from the height it touched.
        slid = rules.sequencer.retry_push is not None and before.primitive >= 2 and touched_z is not None
        push_z, push_aborted_at = (touched_z if slid else float("nan")), float("inf")
    push_aborted_at = _push_abort(rules.sequencer.retry_push, after, push_z, push_aborted_at, inputs.wrench_T)
    if after.primitive == 2 and before.primitive == 1 and not anchored and measured is not None:
        if rules.sequencer.anchor_at_command:  # the command at this step, where the slide's next pose looks ahead from
            p_WTc, quat_WTc = command_anchor(tables, after._replace(elapsed=after.elapsed + rules.lookahead_s),
                                             desired_pose(rules, tables, state, inputs.time))
        else:
            p_WTc, quat_WTc = np.array(measured.p, dtype=float), quaternion_from_rotation(measured.R)
        anchored = True
    if rules.sequencer.lift_at_decision and after.primitive == 3 and before.primitive == 2:
        p_WTc, quat_WTc = lift_anchor(tables, before._replace(elapsed=before.elapsed + rules.period), after,
                                      p_WTc, quat_WTc)
    blend = state.blend
    if measured is not None and (not blend.started or retrying):
        span = rules.sequencer.retry_blend_s if retrying else 0.0
        blend = _start_blend(after, measured, span)
    stopped = state.stopped or mode == SupervisorMode.STOP
    stopped_at = state.stopped_at if state.stopped else (float(inputs.time) if stopped else -1.0)
    return PoseCommandState(after, anchored, stopped, float(inputs.time),
                            attempt, blend, _next_press(rules, tables, state.press, after, inputs.wrench_T),
                            p_WTc, quat_WTc, stopped_at, aim_shift_W, push_z, push_aborted_at)


def _push_abort(push, sequence, push_z, aborted_at, wrench_T):
    """The push's abort time (s into it): set once the tool force reaches the push's limit while
    it pushes (execution/push_back.py)."""
    if push is None or np.isnan(push_z) or aborted_at != np.inf or wrench_T is None or \
            sequence.primitive != 1 or sequence.elapsed >= 0.0:
        return aborted_at
    tau = sequence.elapsed + push.total_s
    if pushing(push, tau) and float(np.linalg.norm(np.asarray(wrench_T)[:3])) >= push.abort_force_N:
        return tau
    return aborted_at


def _push_plan(push, tables, state):
    blend = state.blend
    R_push = rotation_from_quaternion(tables.quat_WTc_nominal)
    return push_plan(push, blend.p_W, rotation_matrix(blend.rotvec_W, "rotvec"), state.push_z, tables.edge_W,
                     tables.slide_W, R_push)


def _blend_start(rules, tables, state):
    """(p_W, R) where the start blend starts: the measured pose at the (re)start, or where this
    attempt's push back ended."""
    push, blend = rules.sequencer.retry_push, state.blend
    if push is not None and blend.span and not np.isnan(state.push_z):
        return push_end_pose(push, _push_plan(push, tables, state), state.push_aborted_at)
    return blend.p_W, rotation_matrix(blend.rotvec_W, "rotvec")


def _waiting_pose(rules, tables, state, elapsed):
    """The pose while a retry waits for its approach (elapsed < 0): the push back's, or the
    pose it started from (no push: a retry that did not follow a slide)."""
    push = rules.sequencer.retry_push
    if np.isnan(state.push_z):
        return state.blend.p_W, rotation_matrix(state.blend.rotvec_W, "rotvec")
    return push_pose(push, _push_plan(push, tables, state), elapsed + push.total_s, state.push_aborted_at)


def running_sequence(rules, state, time):
    """The sequencer's state with its phase advanced to `time` plus the lookahead (the pose
    moves continuously between the steps, not in steps of `period`); frozen once stopped or
    on HOLD and STOP."""
    sequence = state.sequence
    if state.stopped or sequence.last_mode in (SupervisorMode.HOLD, SupervisorMode.STOP):
        return sequence
    return sequence._replace(elapsed=sequence.elapsed + (min(max(time - state.updated_at, 0.0), rules.period)
                                                          + rules.lookahead_s))


def desired_pose(rules, tables, state, time):
    """The desired tool Pose in W at `time` (module doc)."""
    sequencer, blend = rules.sequencer, state.blend
    sequence = running_sequence(rules, state, time)
    if sequence.primitive == 1 and sequence.elapsed < 0.0 and blend.started:   # a retry waiting for the push
        p, R = _waiting_pose(rules, tables, state, sequence.elapsed)
        if state.stopped:
            p = p + retreat_fraction(rules, state, time) * rules.retreat_W
        return Pose(p, R)
    p_WT, R_WT = skill_pose(tables, sequence, state.p_WTc, state.quat_WTc)
    w = start_blend_weight(sequence, blend.elapsed_at_start, tables.durations, blend.span or None) \
        if blend.started else 0.0
    p_WT = p_WT + _attempt_offset(rules, state)  # the injected miss, first attempt only
    R, p = R_WT, p_WT
    if w:
        p_start, R_start = _blend_start(rules, tables, state)
        R = rotation_matrix(w * rotvec_from_matrix(R_start @ R_WT.T), "rotvec") @ R_WT
        p = p_WT + w * (p_start - p_WT)
    hop = 4.0 * w * (1.0 - w) * sequencer.retry_hop if blend.span else 0.0  # retries hop over
    descent = guard_descent(sequencer, tables.durations, sequence, state.attempt)
    p = p - state.press * R[:, 2]
    p[2] += hop - descent
    if state.stopped:
        p = p + retreat_fraction(rules, state, time) * rules.retreat_W
    return Pose(p, R)


def retreat_fraction(rules, state, time):
    """How much of the retreat is in at `time`: 0 -> 1, minimum jerk over rules.retreat_s from the
    step that stopped."""
    u = min(max((time - state.stopped_at) / rules.retreat_s, 0.0), 1.0)
    return u ** 3 * (10.0 - 15.0 * u + 6.0 * u * u)


def pose_covariance(tables, state):
    """(6, 6) GMR covariance at the state's phase, de-normalized: [position (m), orientation
    coordinates of R_TcT in the skill's representation (rad)]."""
    sequence = state.sequence
    _, covariance = tables.trajectory(phase_time(tables, sequence))
    return covariance * np.outer(tables.scales, tables.scales)
