"""The switcher's features about the tool or the sensor origin, against Drake's SpatialForce."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce

from drake_lfd.learning.features import ForceFeatures, wrench_point_shift
from drake_lfd.robot import rig

FORCE_SCALE, TORQUE_SCALE = 20.0, 4.0


def test_features_about_the_sensor_are_the_wrench_shifted_to_its_origin():
    rng = np.random.default_rng(2)
    wrench_T = rng.normal(size=6) * [5, 5, 10, 0.3, 0.3, 0.3]       # N, N*m, about T in T
    normalized = wrench_T / np.repeat([FORCE_SCALE, TORQUE_SCALE], 3)
    shift = wrench_point_shift("sensor", rig.X_ST, FORCE_SCALE, TORQUE_SCALE)
    # Drake: the same spatial force, about S's origin (p_TS from X_TS = X_ST^-1), axes of T.
    p_TS = RigidTransform(rig.X_ST).inverse().translation()
    about_S = SpatialForce(wrench_T[3:], wrench_T[:3]).Shift(p_TS)
    expected = np.concatenate([about_S.translational() / FORCE_SCALE, about_S.rotational() / TORQUE_SCALE])
    np.testing.assert_allclose(shift @ normalized, expected, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(wrench_point_shift("tool", rig.X_ST, FORCE_SCALE, TORQUE_SCALE), np.eye(6))
    # The pitch torque about S carries the lever arm: a pure normal force at the tip makes one.
    assert abs((shift @ np.array([0, 0, 1.0, 0, 0, 0]))[4]) > 0.01
    with pytest.raises(ValueError, match="wrench point"):
        wrench_point_shift("flange", rig.X_ST, FORCE_SCALE, TORQUE_SCALE)


def test_fitted_features_standardize_the_shifted_wrench():
    rng = np.random.default_rng(3)
    wrenches = rng.normal(size=(4, 50, 6))
    shift = wrench_point_shift("sensor", rig.X_ST, FORCE_SCALE, TORQUE_SCALE)
    features = ForceFeatures.fit(wrenches, np.array([2, 4]), shift)
    X = features(wrenches).reshape(-1, 2)
    np.testing.assert_allclose(X.mean(axis=0), 0.0, atol=1e-12)
    np.testing.assert_allclose(X.std(axis=0), 1.0, rtol=1e-12)
    np.testing.assert_allclose(features(wrenches[0, 0]), ((shift @ wrenches[0, 0])[[2, 4]] - features.mean) / features.std,
                               rtol=1e-12)
