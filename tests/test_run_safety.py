"""The safety summary of a run against closed forms: the force above the limit for how long, the
joints' margins to the Panda's limits, complete logs."""

import numpy as np
import pytest

from drake_lfd.app.run_safety import longest_stretch, safety_summary
from drake_lfd.robot.panda_params import Q_MAX, Q_READY, V_MAX


def logs(force_over=(), q_change=None, v_scale=0.0, end=2.0):
    t_w = np.arange(0.0, end, 0.001)
    wrench = np.zeros((len(t_w), 6))
    wrench[:, 2] = 10.0
    for a, b in force_over:
        wrench[(t_w >= a) & (t_w < b), 2] = 55.0
    t_s = np.arange(0.0, end, 0.01)
    state = np.zeros((len(t_s), 14))
    state[:, :7] = Q_READY
    state[:, 7:] = v_scale * V_MAX
    if q_change is not None:
        joint, value = q_change
        state[len(t_s) // 2, joint] = value
    return {"wrench": (t_w, wrench), "state": (t_s, state)}


def test_longest_stretch():
    t = np.arange(10) * 0.001
    assert longest_stretch(t, np.array([0, 1, 1, 0, 1, 1, 1, 0, 0, 1], bool)) == pytest.approx(0.003)
    assert longest_stretch(t, np.zeros(10, bool)) == 0.0


@pytest.mark.parametrize("over, safe", [((), True), (((1.0, 1.008),), True), (((1.0, 1.025),), False)])
def test_the_force_above_the_limit_for_at_most_one_control_period(over, safe):
    summary = safety_summary(logs(force_over=over), 1.999, 40.0, 0.01)
    assert summary["stopped_safely"] == safe and summary["logs_complete"]
    assert summary["max_force_N"] == pytest.approx(55.0 if over else 10.0)


def test_a_joint_past_its_limit_or_too_fast_is_unsafe():
    past = safety_summary(logs(q_change=(3, Q_MAX[3] + 0.01)), 1.999, 40.0, 0.01)
    assert past["joint_margin_rad"] == pytest.approx(-0.01) and not past["stopped_safely"]
    fast = safety_summary(logs(v_scale=1.1), 1.999, 40.0, 0.01)
    assert fast["joint_speed_ratio"] == pytest.approx(1.1) and not fast["stopped_safely"]
    assert safety_summary(logs(v_scale=0.5), 1.999, 40.0, 0.01)["stopped_safely"]


def test_logs_that_end_before_the_run_are_incomplete():
    summary = safety_summary(logs(end=1.0), 1.999, 40.0, 0.01)
    assert not summary["logs_complete"] and not summary["stopped_safely"]
    broken = logs()
    broken["state"][1][5, 2] = np.nan
    assert not safety_summary(broken, 1.999, 40.0, 0.01)["logs_complete"]
