"""execution.pose_command alone, on a hand-made skill whose pose is linear in time: anchoring at
the measured contact, the blend from the start pose, the retry's hop, the press law, the
descent guard and the STOP retreat, each against its closed form.

Tolerances: 1e-12 where the expected value takes a different but exact route through O(1)
numbers (a few roundings of ~1e-16 each, e.g. a quaternion round trip or scipy's rotation
vector against our Rodrigues formula); 0 where the same operations are repeated.
"""

import dataclasses as dc
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_lfd.execution.pose_command import (Pose, PoseCommandInputs, PoseCommandRules, PoseCommandState,
                                              StartBlend, demo_contact_setback, desired_pose, initial_state,
                                              pose_command_step, pose_command_tables, pose_covariance,
                                              retry_setback_W, start_pose)
from drake_lfd.execution.profiles import minimum_jerk
from drake_lfd.execution.sequencer import SequencerRules, SequencerState, SupervisorMode, executed_primitive
from drake_lfd.preprocess.orientation import rotation_from_quaternion

DT = 0.02
LENGTHS = np.array([50, 40, 30])                 # samples: approach 1.0 s, slide 0.8 s, lift 0.6 s
TIME = np.arange(LENGTHS.sum()) * DT
OFFSETS = TIME[[0, 50, 90]]
SCALES = np.repeat([0.25, 0.8], 3)
SLIDE_FORCE = 6.0                                # N, the demonstrated normal force while sliding
PROFILE = np.where((TIME >= OFFSETS[1]) & (TIME < OFFSETS[2]), SLIDE_FORCE, 0.5)
NORMAL = 2
X_NOMINAL = Pose(np.array([0.55, 0.0, 0.20]), Rotation.from_euler("y", 0.15).as_matrix())
X_MEASURED = Pose(np.array([0.56, 0.01, 0.19]), Rotation.from_euler("xyz", [0.02, 0.12, -0.03]).as_matrix())


def mean(t):
    """The normalized pose at merged time t: moves along +x and -z, pitches about y."""
    t = float(np.ravel(t)[0])
    return np.array([0.4 * t, 0.02, -0.2 * t, 0.0, 0.1 * t, 0.05])


def covariance(t):
    return np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]) * (1.0 + float(np.ravel(t)[0]))


def merged_time(k, elapsed):
    first, last = OFFSETS[k], OFFSETS[k] + (LENGTHS[k] - 1) * DT
    return float(min(max(first + elapsed, first), last))


SKILL = SimpleNamespace(time=TIME, primitive_offsets=OFFSETS, primitive_durations=LENGTHS * DT,
                        merged_time=merged_time,
                        pose_regressor=SimpleNamespace(predict=lambda t: (mean(t), covariance(t)), predict_mean=mean))
TABLES = pose_command_tables(SKILL, X_NOMINAL, SCALES, "rotvec", PROFILE, NORMAL, cutoff_hz=None)
# Contact at the first decided step; a retry backs 0.4 s off the approach's end, blends
# within 0.3 s (both shorter than the hand-made approach) and aims at the nominal contact.
SEQUENCER = SequencerRules(retry_backoff_s=0.4, retry_blend_s=0.3, retry_keeps_height=False, blocked_raise=0.0, guard_speed=0.02,
                           retry_push=None)   # the retry itself (the push back: test_push_back.py)
RULES = PoseCommandRules(SEQUENCER, DT)


def expected(t, anchor):
    """Anchor ∘ the skill's relative pose at merged time t: p = p_WTc + dp, R = R_WTc R_TcT."""
    pose = mean(t) * SCALES
    return Pose(anchor.p + pose[:3], anchor.R @ Rotation.from_rotvec(pose[3:]).as_matrix())


def wrench(normal_force):
    w = np.zeros(6)
    w[NORMAL] = normal_force
    return w


def step(state, sensed, mode=SupervisorMode.RUN, force=SLIDE_FORCE, X=None, rules=RULES, tables=TABLES):
    return pose_command_step(rules, tables, state, PoseCommandInputs(state.updated_at + DT, sensed, mode,
                                                                     wrench(force), X))


def at(state, primitive, elapsed, **fields):
    """The state moved to `elapsed` s into `primitive`, at its last step's time."""
    return state._replace(sequence=state.sequence._replace(primitive=primitive, elapsed=elapsed), **fields)


def assert_pose(X, Y, atol=1e-12):
    np.testing.assert_allclose(X.p, Y.p, rtol=0, atol=atol)
    np.testing.assert_allclose(X.R, Y.R, rtol=0, atol=atol)


def test_tables_from_the_skill():
    assert TABLES.phase_span[1] == (OFFSETS[1], OFFSETS[1] + 39 * DT)
    np.testing.assert_array_equal(TABLES.durations, [1.0, 0.8, 0.6])
    np.testing.assert_allclose(rotation_from_quaternion(TABLES.quat_WTc_nominal), X_NOMINAL.R, atol=1e-15)


def test_state_vector_round_trip():
    state = PoseCommandState(SequencerState(2, 0.3, SupervisorMode.RETRY, 0.07, True), True, False, 1.25, 2,
                             StartBlend(True, 0.4, np.array([0.1, -0.2, 0.3]), np.array([0.01, 0.02, -0.03]), 0.6),
                             0.004, np.array([0.5, 0.1, 0.2]), np.array([0.9, 0.1, -0.3, 0.2]))
    back = PoseCommandState.from_vector(state.as_vector())
    np.testing.assert_array_equal(back.as_vector(), state.as_vector())
    assert back.sequence == state.sequence and back.attempt == 2 and back.anchored and not back.stopped
    assert back.blend.started and back.blend.span == 0.6


def test_the_approach_follows_the_skill_at_the_nominal_contact():
    state = initial_state(TABLES)
    for _ in range(10):
        state = step(state, 1, force=0.0)
    assert state.sequence.primitive == 1 and state.sequence.elapsed == pytest.approx(10 * DT, abs=1e-15)
    assert_pose(desired_pose(RULES, TABLES, state, state.updated_at), expected(state.sequence.elapsed, X_NOMINAL))
    # Between the steps the phase runs on with the time, at most one period ahead.
    assert_pose(desired_pose(RULES, TABLES, state, state.updated_at + 0.4 * DT),
                expected(state.sequence.elapsed + 0.4 * DT, X_NOMINAL))
    assert_pose(desired_pose(RULES, TABLES, state, state.updated_at + 5 * DT),
                expected(state.sequence.elapsed + DT, X_NOMINAL))
    np.testing.assert_allclose(pose_covariance(TABLES, state), covariance(10 * DT) * np.outer(SCALES, SCALES),
                               rtol=1e-15)


def test_contact_anchors_at_the_measured_pose_once():
    state = step(initial_state(TABLES), 1, X=X_MEASURED)
    assert state.sequence.primitive == 1 and not state.anchored
    state = step(state, 2, X=X_MEASURED)
    assert state.sequence.primitive == 2 and state.anchored and state.attempt == 0
    np.testing.assert_array_equal(state.p_WTc, X_MEASURED.p)
    np.testing.assert_allclose(rotation_from_quaternion(state.quat_WTc), X_MEASURED.R, atol=1e-15)
    # The slide starts at its first sample, anchored at the contact (the force matches: no press).
    assert state.press == 0.0
    assert_pose(desired_pose(RULES, TABLES, state, state.updated_at), expected(OFFSETS[1], X_MEASURED))
    # A later measured pose does not move the anchor.
    moved = step(state, 2, X=Pose(np.array([9.0, 9.0, 9.0]), np.eye(3)))
    np.testing.assert_array_equal(moved.p_WTc, state.p_WTc)
    np.testing.assert_array_equal(moved.quat_WTc, state.quat_WTc)


def test_the_anchor_at_command_variant_starts_the_slide_where_the_command_is():
    # The measured pose at contact lies 1-2 cm and a few degrees off the command (the arm trails
    # it, the stack holds the blade): anchored there, the desired pose steps; anchored at the
    # command, the slide starts where the command is and runs on relative to there.
    rules = RULES._replace(sequencer=dc.replace(SEQUENCER, anchor_at_command=True))
    state = initial_state(TABLES)
    for _ in range(5):
        state = step(state, 1, X=X_MEASURED, rules=rules, force=0.0)
    command = desired_pose(rules, TABLES, state, state.updated_at + DT)   # the command at the next step
    slid = step(state, 2, X=X_MEASURED, rules=rules)
    assert slid.sequence.primitive == 2 and slid.anchored and slid.press == 0.0
    start = desired_pose(rules, TABLES, slid, slid.updated_at)
    assert_pose(start, command)
    later = desired_pose(rules, TABLES, slid, slid.updated_at + DT)
    np.testing.assert_allclose(later.p - start.p, (mean(OFFSETS[1] + DT) - mean(OFFSETS[1]))[:3] * SCALES[:3],
                               rtol=0, atol=1e-12)
    # As shipped, the same step anchors at the measured pose: the command jumps there.
    shipped = step(state, 2, X=X_MEASURED)
    assert_pose(desired_pose(RULES, TABLES, shipped, shipped.updated_at), expected(OFFSETS[1], X_MEASURED))
    assert np.linalg.norm(expected(OFFSETS[1], X_MEASURED).p - command.p) > 0.01


def convex_blend(w, X_start, X_skill):
    """The closed form of the start blend: p = p_skill + w (p_start - p_skill),
    R = Rot(w log(R_start R_skill^T)) R_skill."""
    rotvec = Rotation.from_matrix(X_start.R @ X_skill.R.T).as_rotvec()
    return Pose(X_skill.p + w * (X_start.p - X_skill.p), Rotation.from_rotvec(w * rotvec).as_matrix() @ X_skill.R)


def test_the_approach_starts_where_the_robot_is_and_blends_into_the_skill():
    X_start = Pose(np.array([0.40, 0.05, 0.45]), Rotation.from_euler("xyz", [0.0, 0.3, 0.1]).as_matrix())
    state = start_pose(RULES, TABLES, initial_state(TABLES), X_start)
    assert_pose(desired_pose(RULES, TABLES, state, 0.0), X_start)
    # Halfway through the approach the minimum-jerk weight is exactly 1/2 (s(1/2) = 1/2).
    half = at(state, 1, 0.5)
    assert_pose(desired_pose(RULES, TABLES, half, half.updated_at), convex_blend(0.5, X_start, expected(0.5, X_NOMINAL)))
    # ... and at the approach's learned end the robot is on the skill's pose.
    end = at(state, 1, 1.0)
    assert_pose(desired_pose(RULES, TABLES, end, end.updated_at), expected(OFFSETS[0] + 49 * DT, X_NOMINAL))


def test_the_approach_leaves_the_start_pose_at_rest():
    # The skill moves from its first sample on (0.1 m/s along x here); the command must not:
    # a velocity step at the start is a jerk for the arm (and a velocity discontinuity a
    # Panda's controller refuses). Minimum jerk: the offset from the start grows as t^3.
    X_start = Pose(np.array([0.40, 0.05, 0.45]), Rotation.from_euler("xyz", [0.0, 0.3, 0.1]).as_matrix())
    state = start_pose(RULES, TABLES, initial_state(TABLES), X_start)
    def moved(h):
        X = desired_pose(RULES, TABLES, state._replace(sequence=state.sequence._replace(elapsed=h)), 0.0)
        return np.linalg.norm(X.p - X_start.p), np.linalg.norm(Rotation.from_matrix(X.R @ X_start.R.T).as_rotvec())

    h = 1e-3
    skill_speed = np.linalg.norm(expected(h, X_NOMINAL).p - expected(0.0, X_NOMINAL).p) / h
    assert skill_speed > 0.1                          # an offset blend would start at this speed
    (d1, a1), (d2, a2) = moved(h), moved(2 * h)
    assert d1 / h < 1e-3 * skill_speed and a1 / h < 1e-3
    # Minimum jerk: the command leaves the start pose as s(t / T) ~ 10 (t / T)^3, T the approach.
    assert d2 / d1 == pytest.approx(8.0, rel=0.01) and a2 / a1 == pytest.approx(8.0, rel=0.01)


def test_a_retry_aims_at_the_nominal_contact_again_and_hops_over():
    state = step(initial_state(TABLES), 2, X=X_MEASURED)            # anchored at the measured contact
    state = at(state, 3, 0.2)                                       # lifting
    X_back = Pose(np.array([0.60, 0.02, 0.30]), X_MEASURED.R)
    state = step(state, 3, SupervisorMode.RETRY, X=X_back)
    start = 1.0 - SEQUENCER.retry_backoff_s                         # 0.6 s into the approach
    assert state.sequence.primitive == 1 and state.sequence.elapsed == start
    assert state.attempt == 1 and not state.anchored
    np.testing.assert_array_equal(state.p_WTc, X_NOMINAL.p)
    assert state.blend.span == SEQUENCER.retry_blend_s and state.blend.elapsed_at_start == start
    assert_pose(desired_pose(RULES, TABLES, state, state.updated_at), X_back)   # it starts where it is
    # Halfway through the retry's blend: w = 1/2, so the hop 4 w (1 - w) is at its full height.
    mid = at(state, 1, start + 0.5 * SEQUENCER.retry_blend_s)
    t = mid.sequence.elapsed
    X = convex_blend(0.5, X_back, expected(t, X_NOMINAL))
    np.testing.assert_allclose(desired_pose(RULES, TABLES, mid, mid.updated_at).p,
                               X.p + [0.0, 0.0, SEQUENCER.retry_hop], rtol=0, atol=1e-12)
    # At a quarter: w = 1 - s(1/4), hop = 4 w (1 - w) retry_hop.
    quarter = at(state, 1, start + 0.25 * SEQUENCER.retry_blend_s)
    w = 1.0 - minimum_jerk(0.25)
    X = convex_blend(w, X_back, expected(quarter.sequence.elapsed, X_NOMINAL))
    np.testing.assert_allclose(desired_pose(RULES, TABLES, quarter, quarter.updated_at).p,
                               X.p + [0.0, 0.0, 4.0 * w * (1.0 - w) * SEQUENCER.retry_hop],
                               rtol=0, atol=1e-12)
    # The next contact anchors again, at its own measured pose.
    state = state._replace(sequence=SequencerState(1, 0.95, 0.0, SupervisorMode.RUN))
    state = step(state, 2, X=X_MEASURED)
    assert state.anchored and state.attempt == 1
    np.testing.assert_array_equal(state.p_WTc, X_MEASURED.p)


def test_a_retry_keeps_the_height_the_failed_attempt_touched_at():
    rules = RULES._replace(sequencer=SequencerRules(retry_backoff_s=0.4, retry_blend_s=0.3, guard_speed=0.02, blocked_raise=0.0, retry_push=None))
    state = at(step(initial_state(TABLES), 2, X=X_MEASURED, rules=rules), 3, 0.2)   # touched at z 0.19
    state = step(state, 3, SupervisorMode.RETRY, X=X_MEASURED, rules=rules)
    np.testing.assert_array_equal(state.p_WTc, [X_NOMINAL.p[0], X_NOMINAL.p[1], X_MEASURED.p[2]])
    # A retry of an attempt that never touched (blocked on the approach, no raise) aims at the nominal.
    blocked = step(at(step(initial_state(TABLES), 1, X=X_NOMINAL, rules=rules), 1, 0.98), 1, SupervisorMode.RETRY,
                   X=X_NOMINAL, rules=rules)
    np.testing.assert_array_equal(blocked.p_WTc, X_NOMINAL.p)


def test_a_retry_from_the_approach_aims_higher_from_then_on():
    # (aiming at the nominal height: a touched height would replace the raise after a lift)
    rules = RULES._replace(sequencer=SequencerRules(retry_backoff_s=0.4, retry_blend_s=0.3, guard_speed=0.02, blocked_raise=0.03,
                                                    retry_keeps_height=False, retry_push=None))
    up = np.array([0.0, 0.0, 0.03])
    state = step(initial_state(TABLES), 1, X=X_NOMINAL, rules=rules)
    state = at(state, 1, 0.98)                                        # blocked near the approach's end
    X_blocked = Pose(np.array([0.57, 0.0, 0.21]), X_NOMINAL.R)
    state = step(state, 1, SupervisorMode.RETRY, X=X_blocked, rules=rules)
    assert state.attempt == 1 and state.sequence.elapsed == 1.0 - 0.4
    np.testing.assert_array_equal(state.aim_shift_W, up)
    np.testing.assert_allclose(state.p_WTc, X_NOMINAL.p + up, rtol=0, atol=1e-15)
    assert_pose(desired_pose(rules, TABLES, state, state.updated_at), X_blocked)   # it starts where it is
    # After the blend, the approach is the skill's, 3 cm higher.
    joined = at(state, 1, 0.95)
    np.testing.assert_allclose(desired_pose(rules, TABLES, joined, joined.updated_at).p,
                               expected(0.95, X_NOMINAL).p + up, rtol=0, atol=1e-12)
    # A retry after an empty lift keeps the raise (a state vector round trip too); one more
    # blocked approach adds to it.
    state = at(step(state, 2, X=X_MEASURED, rules=rules), 3, 0.2)
    state = step(state, 3, SupervisorMode.RETRY, X=X_blocked, rules=rules)
    np.testing.assert_array_equal(state.aim_shift_W, up)
    np.testing.assert_allclose(state.p_WTc, X_NOMINAL.p + up, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(PoseCommandState.from_vector(state.as_vector()).aim_shift_W, up)
    state = step(at(step(state, 1, rules=rules), 1, 0.9), 1, SupervisorMode.RETRY, X=X_blocked, rules=rules)
    np.testing.assert_allclose(state.aim_shift_W, 2 * up, rtol=0, atol=1e-15)
    # Without the contact search such a retry aims at the nominal contact.
    plain = step(at(step(initial_state(TABLES), 1, X=X_NOMINAL), 1, 0.98), 1, SupervisorMode.RETRY, X=X_blocked)
    assert plain.attempt == 1 and not plain.aim_shift_W.any()
    np.testing.assert_array_equal(plain.p_WTc, X_NOMINAL.p)
    # A retry from an approach that ran out (the learned 1 s and the guard descent's 0.06 / 0.02 s
    # over) keeps its aim: the blade rested low, on an edge, not against a higher stack.
    ran_out = at(step(initial_state(TABLES), 1, X=X_NOMINAL, rules=rules), 1, 1.0 + 3.0)
    ran_out = step(ran_out, 1, SupervisorMode.RETRY, X=X_blocked, rules=rules)
    assert ran_out.attempt == 1 and not ran_out.aim_shift_W.any()
    still_descending = at(step(initial_state(TABLES), 1, X=X_NOMINAL, rules=rules), 1, 1.0 + 2.9)
    np.testing.assert_array_equal(step(still_descending, 1, SupervisorMode.RETRY, X=X_blocked, rules=rules).aim_shift_W, up)


def test_a_retry_after_a_slide_aims_nearer_the_stack_edge_from_then_on():
    # The demos' stack K turned 30 deg, their contact 9 mm behind its near edge (along x_K) and
    # 2 mm to the side: with a 5 mm margin, a retry after an empty lift aims 4 mm back along the
    # slide, Tc's horizontal x (here W's x: X_NOMINAL only pitches).
    yaw = np.radians(30.0)
    p_BK, x_K, y_K = np.array([0.5, 0.1, 0.4]), np.array([np.cos(yaw), np.sin(yaw), 0.0]), np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    contact_B = p_BK + 0.009 * x_K + 0.002 * y_K + [0.0, 0.0, 0.001]
    skill = SimpleNamespace(**vars(SKILL), preprocessing=SimpleNamespace(
        demo_stack_pose=[*p_BK, 30.0], contact_pose_B=np.r_[contact_B, 1.0, 0.0, 0.0, 0.0]))
    assert demo_contact_setback(skill) == pytest.approx(0.009, abs=1e-15)
    back = np.array([-0.004, 0.0, 0.0])
    tables = pose_command_tables(skill, X_NOMINAL, SCALES, "rotvec", PROFILE, NORMAL, cutoff_hz=None,
                                 retry_edge_margin=0.005)
    np.testing.assert_allclose(tables.retry_setback_W, back, rtol=0, atol=1e-15)
    rules = RULES._replace(sequencer=SequencerRules(retry_backoff_s=0.4, retry_blend_s=0.3, guard_speed=0.02, retry_keeps_height=False,
                                                    retry_push=None))
    state = at(step(initial_state(tables), 2, X=X_MEASURED, rules=rules, tables=tables), 3, 0.2)
    state = step(state, 3, SupervisorMode.RETRY, X=X_MEASURED, rules=rules, tables=tables)
    np.testing.assert_array_equal(state.aim_shift_W, tables.retry_setback_W)
    np.testing.assert_allclose(state.p_WTc, X_NOMINAL.p + back, rtol=0, atol=1e-15)
    # The next retry after a slide keeps it (it does not move on by another 4 mm).
    state = at(step(at(state, 1, 0.95), 2, X=X_MEASURED, rules=rules, tables=tables), 3, 0.2)
    state = step(state, 3, SupervisorMode.RETRY, X=X_MEASURED, rules=rules, tables=tables)
    np.testing.assert_allclose(state.p_WTc, X_NOMINAL.p + back, rtol=0, atol=1e-15)
    # A retry from the approach (blocked: the stack, not the object, was met) is not set back
    # (it is raised: the contact search).
    blocked = step(at(step(initial_state(tables), 1, X=X_NOMINAL, rules=rules, tables=tables), 1, 0.98), 1,
                   SupervisorMode.RETRY, X=X_NOMINAL, rules=rules, tables=tables)
    np.testing.assert_allclose(blocked.p_WTc, X_NOMINAL.p + [0.0, 0.0, rules.sequencer.blocked_raise], rtol=0,
                               atol=1e-15)
    # No set-back when off, or when the demos touched nearer the edge than the margin.
    assert not retry_setback_W(skill, X_NOMINAL.R, None).any()
    assert not retry_setback_W(skill, X_NOMINAL.R, 0.012).any()


def test_a_retry_after_an_approach_that_ran_out_aims_further_onto_the_stack():
    # The demos' contact 9 mm behind the believed edge, a 5 mm margin: after a slide the retry aims
    # 4 mm back (W's x here). Its approach runs out (the blade came down in front of the stack):
    # the next retry aims 5 mm further onto the stack, along the slide, and so does each run-out after.
    skill = SimpleNamespace(**vars(SKILL), preprocessing=SimpleNamespace(
        demo_stack_pose=[0.5, 0.1, 0.4, 0.0], contact_pose_B=np.r_[0.509, 0.1, 0.401, 1.0, 0.0, 0.0, 0.0]))
    tables = pose_command_tables(skill, X_NOMINAL, SCALES, "rotvec", PROFILE, NORMAL, cutoff_hz=None,
                                 retry_edge_margin=0.005, run_out_advance=0.005)
    np.testing.assert_allclose(tables.run_out_shift_W, [0.005, 0.0, 0.0], rtol=0, atol=1e-15)
    rules = RULES._replace(sequencer=SequencerRules(retry_backoff_s=0.4, retry_blend_s=0.3, guard_speed=0.02,
                                                    retry_keeps_height=False, retry_push=None))
    state = at(step(initial_state(tables), 2, X=X_MEASURED, rules=rules, tables=tables), 3, 0.2)
    state = step(state, 3, SupervisorMode.RETRY, X=X_MEASURED, rules=rules, tables=tables)    # after the slide
    np.testing.assert_allclose(state.aim_shift_W, [-0.004, 0.0, 0.0], rtol=0, atol=1e-15)
    for moved in (0.001, 0.006):   # each approach past its learned 1 s and the retry's 3 s guard descent
        state = at(step(state, 1, rules=rules, tables=tables), 1, 1.0 + 3.0)
        state = step(state, 1, SupervisorMode.RETRY, X=X_MEASURED, rules=rules, tables=tables)
        np.testing.assert_allclose(state.aim_shift_W, [moved, 0.0, 0.0], rtol=0, atol=1e-15)
        np.testing.assert_allclose(state.p_WTc, X_NOMINAL.p + [moved, 0.0, 0.0], rtol=0, atol=1e-15)
    # A retry still descending (blocked: a higher stack) is raised, not moved.
    blocked = step(at(step(state, 1, rules=rules, tables=tables), 1, 1.0 + 2.9), 1, SupervisorMode.RETRY, X=X_MEASURED,
                   rules=rules, tables=tables)
    np.testing.assert_allclose(blocked.aim_shift_W, [0.006, 0.0, rules.sequencer.blocked_raise], rtol=0, atol=1e-15)


def test_the_edge_aim_variant_sets_the_first_attempt_back_and_every_later_one_keeps_it():
    # The variant edge-aim: the first attempt aims 5 mm behind the believed edge, as a retry after a
    # slide does (the demos' contact 9 mm behind it: 4 mm back along the slide, W's x here).
    skill = SimpleNamespace(**vars(SKILL), preprocessing=SimpleNamespace(
        demo_stack_pose=[0.5, 0.1, 0.4, 0.0], contact_pose_B=np.r_[0.509, 0.1, 0.401, 1.0, 0.0, 0.0, 0.0]))
    back = np.array([-0.004, 0.0, 0.0])
    tables = pose_command_tables(skill, X_NOMINAL, SCALES, "rotvec", PROFILE, NORMAL, cutoff_hz=None,
                                 retry_edge_margin=0.005, first_edge_margin=0.005)
    np.testing.assert_allclose(tables.first_setback_W, back, rtol=0, atol=1e-15)
    start = initial_state(tables)
    np.testing.assert_allclose(start.p_WTc, X_NOMINAL.p + back, rtol=0, atol=1e-15)
    rules = RULES._replace(sequencer=SequencerRules(retry_backoff_s=0.4, retry_blend_s=0.3, guard_speed=0.02,
                                                    retry_keeps_height=False, retry_push=None))
    # The approach's pose is the skill's anchored there.
    assert_pose(desired_pose(rules, tables, start, 0.0), expected(OFFSETS[0], Pose(X_NOMINAL.p + back, X_NOMINAL.R)))
    # A blocked approach's retry is raised and keeps the set-back; a retry after a slide keeps it.
    blocked = step(at(step(start, 1, X=X_NOMINAL, rules=rules, tables=tables), 1, 0.98), 1,
                   SupervisorMode.RETRY, X=X_NOMINAL, rules=rules, tables=tables)
    np.testing.assert_allclose(blocked.p_WTc, X_NOMINAL.p + back + [0.0, 0.0, rules.sequencer.blocked_raise],
                               rtol=0, atol=1e-15)
    slid = step(at(step(start, 2, X=X_MEASURED, rules=rules, tables=tables), 3, 0.2), 3, SupervisorMode.RETRY,
                X=X_MEASURED, rules=rules, tables=tables)
    np.testing.assert_allclose(slid.p_WTc, X_NOMINAL.p + back, rtol=0, atol=1e-15)
    # As shipped (no first margin) the first attempt aims at the demos' contact, bit for bit.
    shipped = initial_state(pose_command_tables(skill, X_NOMINAL, SCALES, "rotvec", PROFILE, NORMAL, cutoff_hz=None,
                                                retry_edge_margin=0.005))
    np.testing.assert_array_equal(shipped.as_vector(), initial_state(TABLES).as_vector())


def test_the_press_integrates_the_normal_force_error():
    state = step(initial_state(TABLES), 2, X=X_MEASURED)
    assert state.sequence.primitive == 2 and state.press == 0.0
    gain = SEQUENCER.press_gain
    # Pushed too little (2 N of the demonstrated 6 N): one step presses gain (f_d - f) dt deeper.
    pressed = step(state, 2, force=2.0)
    assert pressed.press == pytest.approx(gain * (SLIDE_FORCE - 2.0) * DT, rel=1e-15)
    X = expected(OFFSETS[1] + pressed.sequence.elapsed, X_MEASURED)
    assert_pose(desired_pose(RULES, TABLES, pressed, pressed.updated_at),
                Pose(X.p - pressed.press * X.R[:, 2], X.R))
    # Pushed too hard: it backs off, never above the surface it touched (the offset stays >= 0).
    assert step(pressed, 2, force=SLIDE_FORCE + 100.0).press == 0.0
    # Held on HOLD, capped at press_max, and zero on the approach.
    assert step(pressed, 2, SupervisorMode.HOLD, force=0.0).press == pressed.press
    deep = state._replace(press=SEQUENCER.press_max - 1e-6)
    assert step(deep, 2, force=-1000.0).press == SEQUENCER.press_max
    assert step(pressed._replace(sequence=pressed.sequence._replace(primitive=1)), 1).press == 0.0


def test_without_contact_the_approach_keeps_descending_slowly():
    state = at(initial_state(TABLES), 1, 1.0 + 0.5)             # 0.5 s past the learned approach
    end = expected(OFFSETS[0] + 49 * DT, X_NOMINAL)            # held at the approach's last sample
    X = desired_pose(RULES, TABLES, state, state.updated_at)
    np.testing.assert_allclose(X.p, end.p - [0.0, 0.0, 0.5 * SEQUENCER.guard_speed], rtol=0, atol=1e-12)
    far = at(state, 1, 1.0 + 100.0)
    np.testing.assert_allclose(desired_pose(RULES, TABLES, far, far.updated_at).p,
                               end.p - [0.0, 0.0, SEQUENCER.guard_depth], rtol=0, atol=1e-12)


def test_stop_retreats_and_is_final():
    state = initial_state(TABLES)
    for _ in range(8):
        state = step(state, 1, force=0.0)
    held = desired_pose(RULES, TABLES, state, state.updated_at)
    stopped = step(state, 1, SupervisorMode.STOP)
    assert stopped.stopped and stopped.sequence.elapsed == state.sequence.elapsed
    for later in (stopped, step(stopped, 2, SupervisorMode.RUN)):  # STOP is final
        assert later.stopped and later.sequence == stopped.sequence and later.stopped_at == stopped.updated_at
        # The phase stays frozen; the retreat comes in by minimum jerk over retreat_s: 0, half, all.
        for after, fraction in ((0.0, 0.0), (0.5 * RULES.retreat_s, 0.5), (RULES.retreat_s, 1.0), (5.0, 1.0)):
            X = desired_pose(RULES, TABLES, later, stopped.stopped_at + after)
            np.testing.assert_allclose(X.p, held.p + fraction * RULES.retreat_W, rtol=0, atol=1e-15)
            np.testing.assert_array_equal(X.R, held.R)
    # Its fastest: 15/8 of the retreat per retreat_s (0.094 m/s for 5 cm over 1 s).
    t = stopped.stopped_at + np.linspace(0.0, RULES.retreat_s, 2001)
    z = np.array([desired_pose(RULES, TABLES, stopped, ti).p[2] for ti in t])
    assert np.max(np.diff(z) / np.diff(t)) == pytest.approx(1.875 * RULES.retreat_W[2] / RULES.retreat_s, rel=1e-4)


def test_the_injected_miss_shifts_the_first_attempt_until_contact():
    rules = RULES._replace(first_attempt_offset_W=np.array([0.0, 0.07, 0.0]))
    state = initial_state(TABLES)
    X = desired_pose(rules, TABLES, state, 0.0)
    np.testing.assert_allclose(X.p, expected(0.0, X_NOMINAL).p + [0.0, 0.07, 0.0], rtol=0, atol=1e-15)
    state = step(state, 2, X=X_MEASURED, rules=rules)
    assert_pose(desired_pose(rules, TABLES, state, state.updated_at), expected(OFFSETS[1], X_MEASURED))


def test_an_early_lift_continues_from_the_slide_without_a_jump():
    # The switcher decides the lift 0.3 s before the slide's learned end: the lift's phase
    # starts where the slide's is (merged time runs on), so the command moves by one step's
    # motion, not by the slide's remaining 0.3 s.
    state = step(initial_state(TABLES), 2, X=X_MEASURED)
    sliding = at(state, 2, 0.8 - 0.3 - DT)
    before = desired_pose(RULES, TABLES, sliding, sliding.updated_at)
    lifted = step(sliding, 3, X=X_MEASURED)
    assert lifted.sequence.primitive == 3 and lifted.sequence.lead == pytest.approx(0.3, abs=1e-12)
    after = desired_pose(RULES, TABLES, lifted, lifted.updated_at)
    assert_pose(after, expected(OFFSETS[1] + 0.5, X_MEASURED))
    assert np.linalg.norm(after.p - before.p) == pytest.approx(np.linalg.norm(mean(DT)[:3] - mean(0)[:3]) * SCALES[0],
                                                                rel=1e-9)


def test_the_lift_at_decision_variant_lifts_at_once_from_where_the_slide_is():
    # The same early decision, with lift_at_decision: the lift's own motion starts now (no lead,
    # the executed primitive is 3 at once), from the slide's pose at that phase, and runs on as
    # the skill's lift does, relative to there.
    rules = RULES._replace(sequencer=dc.replace(SEQUENCER, lift_at_decision=True))
    state = step(initial_state(TABLES), 2, X=X_MEASURED, rules=rules)
    sliding = at(state, 2, 0.8 - 0.3 - DT)
    lifted = step(sliding, 3, X=X_MEASURED, rules=rules)
    assert lifted.sequence.primitive == 3 and lifted.sequence.lead == 0.0
    assert executed_primitive(lifted.sequence) == 3
    start = desired_pose(rules, TABLES, lifted, lifted.updated_at)
    assert_pose(start, expected(OFFSETS[1] + 0.5, X_MEASURED))   # the slide's pose: no jump
    later = desired_pose(rules, TABLES, lifted, lifted.updated_at + DT)
    np.testing.assert_allclose(later.p - start.p, (mean(OFFSETS[2] + DT) - mean(OFFSETS[2]))[:3] * SCALES[:3],
                               rtol=0, atol=1e-12)
    # Without the variant the same decision plays the slide's remaining 0.3 s first.
    assert executed_primitive(step(sliding, 3, X=X_MEASURED).sequence) == 2
