"""demos.human_hand: the human teacher's hand on the scripted keyframes: holds that move the true
phases with them, warped strokes that keep their ends, tremor in its band, press wander only
while sliding, and a teacher whose steady demos do not change.

Tolerances: 1e-12 m where the same keyframe pose is reached by another exact route (a few
roundings of O(1) numbers); the tremor's rms within 25 % of the model's (12 sinusoids of random
frequency: the rms of one draw over 20 s scatters by ~10 %).
"""

import dataclasses as dc

import numpy as np
import pytest

from drake_lfd.demos.human_hand import HandModel, unwarped_time, warped
from drake_lfd.demos.scoop_motion import ScoopMotion, scoop_keyframes
from drake_lfd.robot.robot_model import Q_SCOOP_READY, make_controller_plant
from drake_lfd.demos.scripted import tool_pose
from drake_lfd.station.scenario import default_scenario_path, load_scenario
from drake_lfd.station.sim.station import X_WK_of

SCENARIO = load_scenario(default_scenario_path("book"))
MOTION = ScoopMotion()
PLAN = scoop_keyframes(SCENARIO, tool_pose(make_controller_plant(), np.array(Q_SCOOP_READY)), MOTION)


def hand(**fields):
    return dc.replace(HandModel(), **fields).draw(np.random.default_rng(4))


def test_a_warped_stroke_keeps_its_ends_and_only_moves_forward():
    tau = np.linspace(0.0, 1.0, 1001)
    for a in (-0.25, 0.0, 0.25, 0.9):
        u = warped(tau, a)
        assert u[0] == 0.0 and u[-1] == pytest.approx(1.0, abs=1e-15) and np.all(np.diff(u) > 0)
        assert unwarped_time(float(warped(0.3, a)), a) == pytest.approx(0.3, abs=1e-12)


def test_holds_stop_the_motion_and_move_the_true_phases_with_them():
    motion = hand(hesitation_probability=1.0, regrasp_probability=1.0, tremor_rms=0.0, tremor_rms_deg=0.0,
                  press_variation=0.0, warp=0.0)
    fraction, regrasp_hold, _ = motion.regrasp
    plan = PLAN.with_hand(motion, MOTION.press_depth)
    held = regrasp_hold + motion.hesitation
    assert len(plan.times) == len(PLAN.times) + 3
    for name in ("sliding_end", "end"):
        assert plan.phases[name] == pytest.approx(PLAN.phases[name] + held, abs=1e-12)
    assert plan.phases["approach_end"] == pytest.approx(PLAN.phases["approach_end"] + held, abs=1e-12)
    assert plan.close_start == pytest.approx(PLAN.close_start + held, abs=1e-12)
    trajectory, original = plan.trajectory(), PLAN.trajectory()
    # Every original keyframe is reached, later by the holds before it; the path is the same.
    shifted = [PLAN.times[0]] + [t + regrasp_hold for t in PLAN.times[1:2]] + [t + held for t in PLAN.times[2:]]
    for t_new, X in zip(shifted, PLAN.X_WT):
        np.testing.assert_allclose(trajectory.GetPose(t_new).translation(), X.translation(), rtol=0, atol=1e-12)
    # The re-grasp: standing still where the first stroke was split, for its hold.
    t_split = PLAN.times[0] + fraction * (PLAN.times[1] - PLAN.times[0])
    for t in np.linspace(t_split, t_split + regrasp_hold, 5):
        np.testing.assert_allclose(trajectory.GetPose(t).translation(), original.GetPose(t_split).translation(),
                                   rtol=0, atol=1e-12)


def test_the_true_touch_is_where_a_warped_descent_meets_the_stack_top():
    motion = hand(warp=0.25, tremor_rms=0.0, tremor_rms_deg=0.0, press_variation=0.0, regrasp_probability=0.0,
                  hesitation_probability=0.0)
    assert abs(motion.warps[1]) > 0.01                              # the descent is warped
    plan = PLAN.with_hand(motion, MOTION.press_depth)
    tip = plan.trajectory().GetPose(plan.phases["approach_end"])
    X_KT = X_WK_of(SCENARIO).inverse() @ tip
    assert X_KT.translation()[2] == pytest.approx(0.0, abs=1e-9)     # on the stack's top face


def test_tremor_lies_in_its_band_and_the_press_wanders_only_while_sliding():
    motion = hand(press_variation=0.0, regrasp_probability=0.0)
    plan = PLAN.with_hand(motion, MOTION.press_depth)
    t = np.arange(0.0, 20.0, 0.001)
    dp = np.array([plan.offsets(ti)[0] for ti in t])
    rms = np.sqrt(np.mean(dp ** 2, axis=0))
    np.testing.assert_allclose(rms, HandModel().tremor_rms, rtol=0.25)
    spectrum = np.abs(np.fft.rfft(dp, axis=0)) ** 2
    freqs = np.fft.rfftfreq(len(t), 0.001)
    in_band = (freqs >= 7.9) & (freqs <= 12.1)
    assert np.all(spectrum[in_band].sum(axis=0) / spectrum.sum(axis=0) > 0.98)
    # Press wander (no tremor): along z only, zero before the blade is down and after the slide.
    wander = PLAN.with_hand(hand(tremor_rms=0.0, tremor_rms_deg=0.0, regrasp_probability=0.0,
                                 hesitation_probability=0.0), MOTION.press_depth)
    z = np.array([wander.offsets(ti)[0] for ti in t])
    assert not z[:, :2].any()
    down, slid = PLAN.times[2], PLAN.times[4]
    outside = (t <= down) | (t >= slid)
    assert not z[outside, 2].any() and np.abs(z[~outside, 2]).max() > 0.2 * MOTION.press_depth
    assert np.abs(z[:, 2]).max() < 3.0 * HandModel().press_variation * MOTION.press_depth * np.sqrt(2)


def test_the_hand_is_off_for_the_steady_teacher():
    assert PLAN.warps is None and PLAN.offsets is None and PLAN.hand is None
    trajectory = PLAN.trajectory()
    assert trajectory.warps is None and trajectory.offsets is None
