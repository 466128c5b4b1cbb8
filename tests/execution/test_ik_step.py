"""The diff IK's integration step: the QP's velocity when it has one, else the last velocity braked."""

import numpy as np

from drake_lfd.execution.ik_step import BRAKE_FRACTION, ik_step
from drake_lfd.robot import panda_params

LIMITS = (panda_params.Q_MIN, panda_params.Q_MAX)
Q = np.array([0.2, -1.3, -0.1, -2.6, -0.2, 1.7, 0.2])


def test_a_solution_is_integrated_over_the_step():
    v = np.array([0.5, -0.2, 0.0, 0.1, 0.3, -1.0, 2.0])
    q_next, v_next = ik_step(Q, np.zeros(7), v, 0.01, LIMITS)
    np.testing.assert_array_equal(q_next, Q + 0.01 * v)
    np.testing.assert_array_equal(v_next, v)


def test_without_a_solution_each_joint_brakes_by_its_acceleration_limit_and_stops_without_reversing():
    a = BRAKE_FRACTION * panda_params.A_MAX
    v_previous = np.array([1.0, -0.5, 0.05, 0.0, -2.0, 0.1, 2.5])
    q_next, v_next = ik_step(Q, v_previous, None, 0.01, LIMITS)
    expected = np.sign(v_previous) * np.maximum(np.abs(v_previous) - 0.01 * a, 0.0)
    np.testing.assert_allclose(v_next, expected, rtol=0, atol=1e-12)
    assert v_next[2] == 0.0 and v_next[3] == 0.0  # slower than one step's braking: stopped, not reversed
    np.testing.assert_allclose(q_next, Q + 0.01 * v_next, rtol=0, atol=1e-15)
    # Steps without a solution in a row: the arm stops within |v| / a, here joint 2's 0.5 rad/s in 74 ms.
    q, v = Q, v_previous
    for _ in range(40):
        q, v = ik_step(q, v, None, 0.01, LIMITS)
    assert np.all(v == 0.0)


def test_braking_keeps_the_step_within_the_position_limits():
    q = panda_params.Q_MAX - 0.001
    q_next, v_next = ik_step(q, np.full(7, 1.0), None, 0.01, LIMITS)
    np.testing.assert_array_equal(q_next, panda_params.Q_MAX)
    np.testing.assert_allclose(v_next, 0.1, rtol=1e-9)  # the velocity that step actually commands
