"""Single-sample rotation conversions for the online controller, against scipy's."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_lfd.preprocess.orientation import (quaternion_from_rotation, rotation_from_quaternion, rotation_matrix,
                                              rotvec_from_matrix)


def test_quaternions_round_trip_with_w_nonnegative():
    for R in Rotation.random(200, random_state=0).as_matrix():
        q = quaternion_from_rotation(R)
        assert q[0] >= 0 and np.linalg.norm(q) == pytest.approx(1.0, abs=1e-15)
        np.testing.assert_allclose(rotation_from_quaternion(q), R, atol=1e-15)
        np.testing.assert_allclose(np.abs(q), np.abs(np.roll(Rotation.from_matrix(R).as_quat(), 1)), atol=1e-15)
    # A half turn about z: q = [cos(pi/2), 0, 0, sin(pi/2)].
    np.testing.assert_allclose(quaternion_from_rotation(np.diag([-1.0, -1.0, 1.0])), [0, 0, 0, 1], atol=1e-16)


def test_the_rotation_vector_of_a_matrix_is_scipys():
    rotations = Rotation.random(500, random_state=1)
    near_identity = Rotation.from_rotvec(np.outer([1e-15, 1e-9, 1e-5, 1e-3], [0.6, -0.8, 0.0]))
    near_half_turn = Rotation.from_rotvec(np.outer(np.pi - np.array([0.0, 1e-9, 1e-5, 1e-2]), [0.0, 0.6, 0.8]))
    for R in np.concatenate([r.as_matrix() for r in (rotations, near_identity, near_half_turn)]):
        expected = Rotation.from_matrix(R).as_rotvec()
        found = rotvec_from_matrix(R)
        if np.linalg.norm(expected) > np.pi - 1e-6:  # a half turn: +-axis are the same rotation
            np.testing.assert_allclose(rotation_matrix(found, "rotvec"), R, atol=1e-12)
        else:
            np.testing.assert_allclose(found, expected, rtol=1e-12, atol=1e-15)
        assert np.linalg.norm(found) <= np.pi + 1e-12
