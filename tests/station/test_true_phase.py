"""The true phase's object test: the object's centre over the blade, behind the tip."""

import numpy as np

from drake_lfd.robot.rig import BLADE_HALF_WIDTH, BLADE_LENGTH
from drake_lfd.station.sim.true_phase import MAX_REST_HEIGHT, SUPPORT_MARGIN, object_on_blade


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
