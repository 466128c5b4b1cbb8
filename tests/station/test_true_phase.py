"""The true phase: the object's centre over the blade, behind the tip; each frame's phase."""

import numpy as np

from drake_lfd.robot.rig import BLADE_HALF_WIDTH, BLADE_LENGTH
from drake_lfd.station.sim.true_phase import MAX_REST_HEIGHT, SUPPORT_MARGIN, object_on_blade, true_phase_labels


def test_the_object_rests_on_the_blade_with_its_centre_over_it():
    assert object_on_blade(np.array([-0.03, 0.0, 0.02]))
    # A book wider than the blade and overhanging the tip rests on it (its centre is over it).
    assert object_on_blade(np.array([-0.0244, 0.0015, 0.018]))
    edge = SUPPORT_MARGIN
    assert not object_on_blade(np.array([-edge / 2, 0.0, 0.02]))                      # at the tip
    assert not object_on_blade(np.array([-BLADE_LENGTH + edge / 2, 0.0, 0.02]))       # at the back
    assert not object_on_blade(np.array([-0.05, BLADE_HALF_WIDTH - edge / 2, 0.02]))  # beside it
    assert not object_on_blade(np.array([-0.05, 0.0, -0.01]))                          # below it
    assert not object_on_blade(np.array([-0.05, 0.0, MAX_REST_HEIGHT + 0.01]))         # thrown up


def test_each_frame_has_the_phase_of_its_attempt():
    # Two attempts: the first touches at 0.2 s, lifts at 0.5 s and is retried at 0.7 s (its lift
    # still executed at that frame); the second touches at 0.9 s and lifts at 1.1 s. A light
    # graze (0.3 N, under the touch force) at 0.1 s is no touch.
    t = np.round(np.arange(0.0, 1.3, 0.1), 2)
    force = np.array([0, 0.3, 2, 5, 5, 3, 0, 0, 0, 4, 6, 5, 0])
    executed = np.array([1, 1, 1, 2, 2, 3, 3, 3, 1, 1, 2, 3, 3])
    np.testing.assert_array_equal(true_phase_labels(t, force, executed, retry_times=[0.7]),
                                  [1, 1, 2, 2, 2, 3, 3, 1, 1, 2, 2, 3, 3])
    # Without the retry it is one attempt: touched once, lifted once.
    np.testing.assert_array_equal(true_phase_labels(t, force, executed),
                                  [1, 1, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3])


def test_an_attempt_that_never_touched_the_stack_is_approach_until_its_lift():
    # The blade landed on the object's top: no stack contact, then the executed lift.
    t = np.arange(5) * 0.1
    np.testing.assert_array_equal(true_phase_labels(t, np.zeros(5), [1, 2, 2, 3, 3]), [1, 1, 1, 3, 3])
