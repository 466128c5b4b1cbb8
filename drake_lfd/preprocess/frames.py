"""Frame changes: flange pose -> tool pose, and wrenches shifted between frames.

Wrench rows are [Fx Fy Fz Tx Ty Tz] (force first, as the sensor reports), the torque taken
about the frame's origin, both expressed in that frame.

Shifting a wrench from frame A to frame B (X_AB = pose of B in A):
    f_B = R_BA f_A
    tau_B = R_BA (tau_A - p_AB_A x f_A)
i.e. the torque about B's origin is the torque about A's origin minus the moment p_AB x f of
the force over the lever arm from A to B -- Drake's SpatialForce::Shift, then re-expressed. The thesis rotated only (tau_B = R_BA tau_A), which is
wrong by the lever arm whenever the origins differ (here by ~0.2 m).
"""

import numpy as np
from scipy.spatial.transform import Rotation


def rotation_from_wxyz(quat_wxyz):
    """scipy Rotation from (w, x, y, z) quaternions."""
    return Rotation.from_quat(np.asarray(quat_wxyz, dtype=float), scalar_first=True)


def wxyz_from_rotation(rotation):
    """(w, x, y, z) unit quaternions of a scipy Rotation."""
    return rotation.as_quat(canonical=False, scalar_first=True)


def continuous_quaternions(quat_wxyz):
    """Flips signs so consecutive quaternions have positive dot product (no q / -q jumps)."""
    q = np.array(quat_wxyz, dtype=float)
    flips = np.sign(np.einsum("ij,ij->i", q[1:], q[:-1]))
    flips[flips == 0] = 1.0
    q[1:] *= np.cumprod(flips)[:, None]
    return q


def tool_pose_from_flange(p_BF, quat_BF, X_FT):
    """Tool pose X_BT = X_BF X_FT for a stream: returns p_BT (T, 3), quat_BT (T, 4) wxyz."""
    R_BF = rotation_from_wxyz(quat_BF)
    X_FT = np.asarray(X_FT, dtype=float)
    p_BT = np.asarray(p_BF, dtype=float) + R_BF.apply(X_FT[:3, 3])
    R_BT = R_BF * Rotation.from_matrix(X_FT[:3, :3])
    return p_BT, continuous_quaternions(wxyz_from_rotation(R_BT))


def shift_wrench(W_A, X_AB):
    """Wrench(es) about A's origin in A -> about B's origin in B. W_A (..., 6) [F, T]."""
    W_A = np.asarray(W_A, dtype=float)
    X_AB = np.asarray(X_AB, dtype=float)
    R_BA = X_AB[:3, :3].T
    p_AB_A = X_AB[:3, 3]
    f_A, tau_A = W_A[..., :3], W_A[..., 3:]
    tau_about_B_A = tau_A - np.cross(p_AB_A, f_A)
    return np.concatenate([f_A @ R_BA.T, tau_about_B_A @ R_BA.T], axis=-1)


def inverse_transform(X_AB):
    """X_BA from X_AB (4x4 rigid)."""
    X_AB = np.asarray(X_AB, dtype=float)
    X_BA = np.eye(4)
    X_BA[:3, :3] = X_AB[:3, :3].T
    X_BA[:3, 3] = -X_AB[:3, :3].T @ X_AB[:3, 3]
    return X_BA


def tool_load_wrench_S(R_BS, tool_mass, p_SGcm_S, gravity=9.81, a_BGcm_B=None, alpha_BS_B=None, I_SGcm_S=None):
    """What the sensor reads from the tool's own weight and inertia at orientations R_BS
    (Rotation, T), with the tool's centre of mass Gcm accelerating at a_BGcm_B (T, 3) m/s^2 and
    the tool turning with angular acceleration alpha_BS_B (T, 3) rad/s^2, both in B (None: at
    rest); I_SGcm_S (3, 3) the tool's rotational inertia about Gcm in S, kg m^2.

    The sensor reports the load applied to its tool side. The tool (mass m) obeys
    m a = F_sensor_on_tool + m g + F_contact and, about Gcm, I alpha (+ w x I w) = the moments,
    so the load is f_S = R_SB m (g_B - a_B), g = -gravity z_B, and
    tau_S = p_SGcm_S x f_S - I_SGcm_S R_SB alpha_B. The gyroscopic w x I w is left out: the
    scoop's principal moments differ by 5e-4 kg m^2, under 5e-4 N*m at 1 rad/s.
    """
    load_B = tool_mass * np.array([0.0, 0.0, -gravity])
    if a_BGcm_B is not None:
        load_B = load_B - tool_mass * np.asarray(a_BGcm_B, dtype=float)
    R_SB = R_BS.inv()
    f_S = np.atleast_2d(R_SB.apply(load_B))
    tau_S = np.cross(np.asarray(p_SGcm_S, dtype=float), f_S)
    if alpha_BS_B is not None:
        tau_S = tau_S - np.atleast_2d(R_SB.apply(np.asarray(alpha_BS_B, dtype=float))) @ np.asarray(I_SGcm_S).T
    return np.concatenate([f_S, tau_S], axis=-1)
