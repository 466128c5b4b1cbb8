"""GmrPoseSource alone: the pose is the GMR (checked with the gmr package) at the phase of
the executed primitive, de-normalized and anchored; the switcher's decisions start the slide
and the lift; it re-anchors at contact, clamps at a primitive's end, closes the fingers when
the switcher says, holds, and retreats on STOP."""

import numpy as np
import pytest
from gmr import GMM
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_lfd.systems.gmr_pose_source import GmrPoseSource
from drake_lfd.execution.sequencer import SequencerRules, SupervisorMode

SCALES = np.repeat([0.25, 0.8], 3)        # the synthetic skill's position, orientation scales
X_WTc_NOMINAL = RigidTransform(RollPitchYaw(0.0, 0.15, 0.0), [0.55, 0.0, 0.20])
X_WTc_MEASURED = RigidTransform(RollPitchYaw(0.02, 0.12, -0.03), [0.56, 0.01, 0.19])


def reference(skill, t):
    """Moment-matched conditional of the gmr package's GMM at time t: (mean, cov), normalized."""
    g = skill.pose_gmm
    conditional = GMM(g.n_components, g.weights, g.means, g.covariances).condition([0], [t])
    w, mu, sigma = conditional.priors, conditional.means, conditional.covariances
    mean = w @ mu
    return mean, np.einsum("k,kij->ij", w, sigma + np.einsum("ki,kj->kij", mu, mu)) - np.outer(mean, mean)


def expected_pose(skill, t, X_WTc):
    """Anchor ∘ relative pose: p = p_WTc + Δp (W axes), R = R_WTc R_TcT(roll, pitch, yaw)."""
    pose = reference(skill, t)[0] * SCALES
    return RigidTransform(X_WTc.rotation().multiply(RotationMatrix(RollPitchYaw(pose[3:]))),
                          X_WTc.translation() + pose[:3])


def assert_same_pose(X, Y):
    np.testing.assert_allclose(X.GetAsMatrix4(), Y.GetAsMatrix4(), atol=1e-9)


@pytest.fixture
def source(skill):
    # The exact GMR; the switcher's decisions alone (no force gate, no slide timer).
    system = GmrPoseSource(skill, X_WTc_NOMINAL, trajectory_cutoff_hz=None)
    context = system.CreateDefaultContext()
    return system, context


def run(system, context, forced_step, primitive, steps, mode=SupervisorMode.RUN, closing=0.0):
    system.GetInputPort("primitive").FixValue(context, [primitive])
    system.GetInputPort("closing").FixValue(context, [closing])
    system.GetInputPort("supervisor_mode").FixValue(context, [mode])
    for _ in range(steps):
        forced_step(system, context)


def desired(system, context):
    return system.GetOutputPort("X_WT_desired").Eval(context)


def executed(system, context):
    return int(system.GetOutputPort("primitive_executed").Eval(context)[0])


def test_pose_follows_gmr_and_reanchors_at_contact(skill, source, forced_step):
    system, context = source
    dt = skill.sample_period
    run(system, context, forced_step, 1, 10)                 # 10 steps into the approach
    assert_same_pose(desired(system, context), expected_pose(skill, 10 * dt, X_WTc_NOMINAL))
    mean, cov = reference(skill, 10 * dt)
    np.testing.assert_allclose(system.GetOutputPort("pose_covariance").Eval(context).reshape(6, 6),
                               cov * np.outer(SCALES, SCALES), rtol=1e-7, atol=1e-12)

    system.GetInputPort("X_WT_measured").FixValue(context, X_WTc_MEASURED)
    run(system, context, forced_step, 2, 6)                  # contact sensed: entry + 5 steps
    assert executed(system, context) == 2
    t2 = skill.time[skill.primitive_lengths[0]] + 5 * dt
    assert_same_pose(desired(system, context), expected_pose(skill, t2, X_WTc_MEASURED))
    # The anchor is taken once: a later measured pose does not move it; the decided lift
    # starts where the slide's phase is (its remaining time is the lift's lead).
    system.GetInputPort("X_WT_measured").FixValue(context, RigidTransform([9.0, 9.0, 9.0]))
    run(system, context, forced_step, 3, 1)
    assert executed(system, context) == 2      # the slide's remaining lead runs first
    assert_same_pose(desired(system, context), expected_pose(skill, t2 + dt, X_WTc_MEASURED))
    remaining = int(np.ceil((skill.time[skill.primitive_lengths[:2].sum()] - (t2 + dt)) / dt)) + 1
    run(system, context, forced_step, 3, remaining)
    assert executed(system, context) == 3


def test_the_slide_waits_for_the_decided_lift_and_the_lift_clamps(skill, source, forced_step):
    system, context = source
    lengths = skill.primitive_lengths
    run(system, context, forced_step, 2, 1 + lengths[1] + 30)         # past the slide's learned end
    assert executed(system, context) == 2
    last_slide = skill.time[lengths[0] + lengths[1] - 1]
    assert_same_pose(desired(system, context), expected_pose(skill, last_slide, X_WTc_NOMINAL))
    run(system, context, forced_step, 3, 1)
    assert executed(system, context) == 3
    assert system.GetOutputPort("gripper.command").Eval(context)[0] == 1.0
    run(system, context, forced_step, 3, lengths[2] + 40)
    last = skill.time[np.sum(lengths) - 1]
    assert_same_pose(desired(system, context), expected_pose(skill, last, X_WTc_NOMINAL))


def test_fingers_close_when_the_switcher_says(skill, source, forced_step):
    system, context = source
    run(system, context, forced_step, 2, 20)
    assert system.GetOutputPort("gripper.command").Eval(context)[0] == 0.0
    run(system, context, forced_step, 2, 1, closing=1.0)
    run(system, context, forced_step, 2, 5)                              # latched
    assert system.GetOutputPort("gripper.command").Eval(context)[0] == 1.0
    assert executed(system, context) == 2


def test_the_slide_timer_ablation_closes_and_lifts_on_time(skill, forced_step):
    system = GmrPoseSource(skill, X_WTc_NOMINAL, trajectory_cutoff_hz=None, rules=SequencerRules(slide_timer=True))
    context = system.CreateDefaultContext()
    dt = skill.sample_period
    run(system, context, forced_step, 2, 1)
    open_steps = int(np.ceil((skill.primitive_durations[1] - system.rules.close_lead_s) / dt)) - 1
    run(system, context, forced_step, 3, open_steps)                     # a decided lift is ignored
    assert system.GetOutputPort("gripper.command").Eval(context)[0] == 0.0 and executed(system, context) == 2
    run(system, context, forced_step, 3, 2)
    assert system.GetOutputPort("gripper.command").Eval(context)[0] == 1.0
    run(system, context, forced_step, 3, skill.primitive_lengths[1])
    assert executed(system, context) == 3


def test_without_contact_the_approach_keeps_descending_slowly(skill, source, forced_step):
    system, context = source
    dt = skill.sample_period
    steps = skill.primitive_lengths[0] + 50
    run(system, context, forced_step, 1, steps)
    end_of_approach = expected_pose(skill, skill.time[skill.primitive_lengths[0] - 1], X_WTc_NOMINAL)
    extra = (steps * dt - skill.primitive_durations[0]) * system.rules.guard_speed
    np.testing.assert_allclose(desired(system, context).translation(),
                               end_of_approach.translation() - [0, 0, extra], atol=1e-9)


def test_hold_freezes_and_stop_retreats(skill, source, forced_step):
    system, context = source
    run(system, context, forced_step, 1, 8)
    held = RigidTransform(desired(system, context))            # a copy, not the cache entry
    run(system, context, forced_step, 1, 5, SupervisorMode.HOLD)
    assert_same_pose(desired(system, context), held)
    run(system, context, forced_step, 1, 1, SupervisorMode.STOP)
    run(system, context, forced_step, 2, 5, SupervisorMode.RUN)   # STOP is final
    assert_same_pose(desired(system, context), held)                # the retreat ramps in from the stop ...
    context.SetTime(context.get_time() + 1.0)                       # ... and is all in 1 s later
    X = desired(system, context)
    np.testing.assert_allclose(X.translation(), held.translation() + [0.0, 0.0, 0.05], atol=1e-12)
    np.testing.assert_allclose(X.rotation().matrix(), held.rotation().matrix(), atol=1e-12)


def test_the_approach_starts_where_the_robot_is_and_meets_the_skill(skill, forced_step):
    system = GmrPoseSource(skill, X_WTc_NOMINAL, trajectory_cutoff_hz=None)
    context = system.CreateDefaultContext()
    X_start = RigidTransform(RollPitchYaw(0.0, 0.3, 0.1), [0.40, 0.05, 0.45])
    system.set_start_pose(context, X_start)
    assert_same_pose(desired(system, context), X_start)
    run(system, context, forced_step, 1, skill.primitive_lengths[0])
    end = expected_pose(skill, skill.time[skill.primitive_lengths[0] - 1], X_WTc_NOMINAL)
    assert_same_pose(desired(system, context), end)


def test_smoothed_trajectory_stays_close_to_the_gmr(skill):
    smooth = GmrPoseSource(skill, X_WTc_NOMINAL)
    exact = GmrPoseSource(skill, X_WTc_NOMINAL, trajectory_cutoff_hz=None)
    for t in np.linspace(skill.time[0], skill.time[-1], 25):
        a = smooth.tables.trajectory(t)[0] * SCALES
        b = np.atleast_2d(exact.tables.trajectory(t)[0])[0] * SCALES
        np.testing.assert_allclose(a[:3], b[:3], atol=0.01)       # within 1 cm of the GMR mean


def test_two_contexts_of_one_source_read_their_own_state(skill, source, forced_step):
    """The parsed state is memoized by the vector's value: interleaved reads of two contexts (a
    campaign's, a test's) each give that context's pose, and the state's arrays are read-only."""
    system, first = source
    second = system.CreateDefaultContext()
    dt = skill.sample_period
    run(system, first, forced_step, 1, 10)
    run(system, second, forced_step, 1, 25)
    for _ in range(2):
        assert_same_pose(desired(system, first), expected_pose(skill, 10 * dt, X_WTc_NOMINAL))
        assert_same_pose(desired(system, second), expected_pose(skill, 25 * dt, X_WTc_NOMINAL))
    state = system._read(second)
    with pytest.raises(ValueError):
        state.p_WTc[0] = 1.0
