import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_lfd.preprocess.frames import wxyz_from_rotation
from drake_lfd.preprocess.normalize import denormalize, fit_scales, normalize
from drake_lfd.preprocess.orientation import represent, rotations_from
from drake_lfd.preprocess.relativize import absolute_pose, relativize_pose


def _data(seed=0):
    rng = np.random.default_rng(seed)
    poses = [rng.normal(size=(50, 6)) * [0.1, 0.1, 0.1, 0.3, 0.3, 0.3] for _ in range(3)]
    wrenches = [rng.normal(size=(50, 6)) * [5, 5, 10, 0.2, 0.4, 0.1] for _ in range(3)]
    return poses, wrenches


@pytest.mark.parametrize("separate", [False, True])
def test_max_abs_scales_map_onto_unit_range(separate):
    poses, wrenches = _data()
    s = fit_scales(poses, wrenches, separate=separate)
    all_w = np.vstack([normalize(w, s.wrench_vector()) for w in wrenches])
    assert np.max(np.abs(all_w)) == pytest.approx(1.0)
    if separate:
        assert np.max(np.abs(all_w[:, 3:])) == pytest.approx(1.0)
    else:
        assert s.force == s.torque
    all_p = np.vstack([normalize(p, s.pose_vector()) for p in poses])
    assert np.max(np.abs(all_p[:, :3])) == pytest.approx(1.0)
    assert np.max(np.abs(all_p[:, 3:])) == pytest.approx(1.0)


def test_normalization_round_trips():
    poses, wrenches = _data(1)
    s = fit_scales(poses, wrenches)
    back = denormalize(normalize(wrenches[0], s.wrench_vector()), s.wrench_vector())
    np.testing.assert_array_max_ulp(back, wrenches[0], maxulp=1)   # x / s * s: one rounding
    s2 = fit_scales(poses, wrenches, power_of_two=True)
    assert np.array_equal(denormalize(normalize(wrenches[0], s2.wrench_vector()), s2.wrench_vector()),
                          wrenches[0])                               # bit-exact


@pytest.mark.parametrize("representation", ["rotvec", "euler"])
def test_relativization_makes_contact_identity_and_inverts(representation):
    R = Rotation.from_euler("xyz", np.column_stack([np.linspace(0, 0.4, 40), np.linspace(0.2, -0.3, 40),
                                                    np.linspace(3.0, 3.3, 40)]))   # yaw crosses pi
    p = np.column_stack([np.linspace(0.4, 0.6, 40), np.zeros(40), np.linspace(0.5, 0.4, 40)])
    pose, contact_pose = relativize_pose(p, wxyz_from_rotation(R), 17, representation)
    assert np.allclose(pose[17], 0.0, atol=1e-12)
    assert np.allclose(contact_pose[:3], p[17])
    p_back, quat_back = absolute_pose(pose, contact_pose, representation)
    assert np.allclose(p_back, p)
    assert np.allclose((Rotation.from_quat(quat_back, scalar_first=True) * R.inv()).magnitude(), 0, atol=1e-9)
    assert np.max(np.abs(np.diff(pose[:, 3:], axis=0))) < 0.1    # continuous, no 2 pi jumps


def test_euler_unwraps_across_pi():
    yaw = np.linspace(3.0, 3.4, 30)
    R = Rotation.from_euler("z", yaw[:, None])
    coords = represent(R, "euler")
    assert np.allclose(coords[:, 2], yaw)
    assert np.allclose((rotations_from(coords, "euler") * R.inv()).magnitude(), 0, atol=1e-12)
