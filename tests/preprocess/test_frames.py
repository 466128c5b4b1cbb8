"""Wrench shifting and tare: closed forms, and Drake's SpatialForce as an independent check."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_lfd.robot import rig
from drake_lfd.preprocess.frames import inverse_transform, shift_wrench, tool_pose_from_flange, \
    tool_load_wrench_S, wxyz_from_rotation


def test_force_at_known_point_gives_expected_torque_in_T():
    # A force f_T applied at point P (p_TP_T) of the tool: torque about T's origin = p_TP x f.
    f_T = np.array([1.0, -2.0, 5.0])
    p_TP_T = np.array([-0.04, 0.01, 0.0])
    expected_T = np.concatenate([f_T, np.cross(p_TP_T, f_T)])
    # What the sensor sees: same force, expressed in S, about S's origin.
    R_ST, p_ST = rig.X_ST[:3, :3], rig.X_ST[:3, 3]
    f_S = R_ST @ f_T
    p_SP_S = p_ST + R_ST @ p_TP_T
    W_S = np.concatenate([f_S, np.cross(p_SP_S, f_S)])
    assert np.allclose(shift_wrench(W_S, rig.X_ST), expected_T, atol=1e-12)


def test_shift_matches_drake_spatial_force_and_inverts():
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.math import SpatialForce
    rng = np.random.default_rng(0)
    W_A = rng.normal(size=(5, 6))
    X_AB = np.eye(4)
    X_AB[:3, :3] = Rotation.random(random_state=1).as_matrix()
    X_AB[:3, 3] = [0.1, -0.3, 0.25]
    W_B = shift_wrench(W_A, X_AB)
    R_BA = RotationMatrix(X_AB[:3, :3]).inverse()
    for w_a, w_b in zip(W_A, W_B):
        F = SpatialForce(tau=w_a[3:], f=w_a[:3]).Shift(X_AB[:3, 3])   # about Bo, in A
        F_B = R_BA.multiply(F.rotational()), R_BA.multiply(F.translational())
        assert np.allclose(w_b, np.concatenate([F_B[1], F_B[0]]), atol=1e-12)
    assert np.allclose(shift_wrench(W_B, inverse_transform(X_AB)), W_A, atol=1e-12)
    assert np.allclose(inverse_transform(X_AB), RigidTransform(X_AB).inverse().GetAsMatrix4())


def test_tool_pose_from_flange_composes_X_FT():
    R_BF = Rotation.random(3, random_state=2)
    p_BF = np.arange(9.0).reshape(3, 3) / 10
    p_BT, quat_BT = tool_pose_from_flange(p_BF, wxyz_from_rotation(R_BF), rig.X_FT)
    for k in range(3):
        X_BF = np.eye(4)
        X_BF[:3, :3], X_BF[:3, 3] = R_BF[k].as_matrix(), p_BF[k]
        X_BT = X_BF @ rig.X_FT
        assert np.allclose(p_BT[k], X_BT[:3, 3])
        R = Rotation.from_quat(quat_BT[k], scalar_first=True).as_matrix()
        assert np.allclose(R, X_BT[:3, :3])


@pytest.mark.parametrize("euler", [(0, 0, 0), (np.pi, 0, 0), (0.3, -1.1, 2.0), (0, np.pi / 2, 0)])
def test_tare_removes_tool_weight_at_any_orientation(euler):
    R_BS = Rotation.from_euler("xyz", [euler])
    reading = tool_load_wrench_S(R_BS, rig.TOOL_MASS, rig.p_SGcm_S)
    # Closed form: weight in B at the COM, moved to S's origin and expressed in S.
    p_BGcm = R_BS.apply(rig.p_SGcm_S)[0]
    f_B = np.array([0, 0, -9.81 * rig.TOOL_MASS])
    tau_B = np.cross(p_BGcm, f_B)
    R_SB = R_BS.inv()
    expected = np.concatenate([R_SB.apply(f_B)[0], R_SB.apply(tau_B)[0]])
    assert np.allclose(reading[0], expected, atol=1e-12)
    assert np.linalg.norm(reading[0, :3]) == pytest.approx(9.81 * rig.TOOL_MASS)


@pytest.mark.parametrize("tare", [True, False])
def test_conditioned_free_air_wrench_is_zero_only_with_tare(tare):
    from drake_lfd.preprocess.config import PreprocessConfig
    from drake_lfd.preprocess.pipeline import condition
    from drake_lfd.preprocess.synthetic import synthetic_demonstration
    # Free air (approach: the tool tilts as it moves), no noise: only the tool weight is sensed
    # (the synthetic sensor carries no inertial load, so the weight tare alone is tested).
    config = PreprocessConfig(tare_tool_weight=tare, compensate_tool_inertia=False)
    demo = condition(synthetic_demonstration(noise_std=0.0), config)
    free_air = demo.wrench[(demo.t - demo.t[0]) < 1.5]
    weight = 9.81 * rig.TOOL_MASS
    if tare:
        assert np.max(np.abs(free_air[:, :3])) < 1e-3 * weight
    else:
        assert np.allclose(np.linalg.norm(free_air[:, :3], axis=1), weight, rtol=1e-3)
