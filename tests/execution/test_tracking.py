"""The diff IK's tracking rule's inputs: the gap, and whether the arm is at speed (a gap then is no stall)."""

import numpy as np

from drake_lfd.execution.tracking import AT_SPEED_FRACTION, arm_at_speed, tracking_lag
from drake_lfd.robot.panda_params import V_MAX


def test_the_lag_is_the_distance_between_the_positions():
    np.testing.assert_allclose(tracking_lag([0.3, 0.1, 0.4], [0.3, 0.1 + 0.012, 0.4 - 0.005]), 0.013, rtol=1e-12)


def test_the_arm_is_at_speed_from_half_of_any_joint_s_limit():
    v = np.zeros(7)
    v[6] = -AT_SPEED_FRACTION * V_MAX[6]
    assert arm_at_speed(v)
    v[6] *= 0.99
    assert not arm_at_speed(v)
