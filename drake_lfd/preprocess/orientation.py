"""Orientation representations for modelling: roll-pitch-yaw ("euler") or rotation vector."""

import math

import numpy as np
from scipy.spatial.transform import Rotation


def represent(rotations, representation):
    """(T, 3) coordinates of a Rotation stream.

    "rotvec": axis * angle (rad), continuous while the rotation stays below pi -- relative
    orientations near identity are far from that, so no wrap-around.
    "euler": extrinsic x-y-z angles [roll, pitch, yaw] (Drake's RollPitchYaw), unwrapped
    along time so no 2 pi jumps appear (the gimbal singularity at pitch = +-pi/2 remains).
    """
    if representation == "rotvec":
        return rotations.as_rotvec()
    if representation == "euler":
        return np.unwrap(rotations.as_euler("xyz"), axis=0)
    raise ValueError(f"unknown orientation representation {representation!r}")


def rotations_from(coordinates, representation):
    """Inverse of `represent`."""
    coordinates = np.asarray(coordinates, dtype=float)
    if representation == "rotvec":
        return Rotation.from_rotvec(coordinates)
    if representation == "euler":
        return Rotation.from_euler("xyz", coordinates)
    raise ValueError(f"unknown orientation representation {representation!r}")


def rotation_matrix(coordinates, representation):
    """The 3x3 matrix of ONE orientation's coordinates (the fast single-sample inverse of
    `represent`, for the online controller: no scipy Rotation object per call)."""
    x, y, z = (float(c) for c in coordinates)
    if representation == "rotvec":
        angle = math.sqrt(x * x + y * y + z * z)
        if angle < 1e-12:
            return np.array([[1.0, -z, y], [z, 1.0, -x], [-y, x, 1.0]])
        kx, ky, kz = x / angle, y / angle, z / angle
        c, s = math.cos(angle), math.sin(angle)
        v = 1.0 - c
        return np.array([[c + kx * kx * v, kx * ky * v - kz * s, kx * kz * v + ky * s],
                         [ky * kx * v + kz * s, c + ky * ky * v, ky * kz * v - kx * s],
                         [kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v]])
    if representation == "euler":
        cr, sr, cp, sp, cy, sy = math.cos(x), math.sin(x), math.cos(y), math.sin(y), math.cos(z), math.sin(z)
        return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                         [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                         [-sp, cp * sr, cp * cr]])
    raise ValueError(f"unknown orientation representation {representation!r}")


def quaternion_from_rotation(R):
    """(4,) unit quaternion wxyz, w >= 0, of the rotation matrix R (3, 3): Drake's
    RotationMatrix::ToQuaternion (Shepperd's method), in the same floating-point order."""
    m = [[float(R[i][j]) for j in range(3)] for i in range(3)]
    trace = m[0][0] + (m[1][1] + m[2][2])
    if trace >= m[0][0] and trace >= m[1][1] and trace >= m[2][2]:
        w, x, y, z = 1.0 + trace, m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]
    elif m[0][0] >= m[1][1] and m[0][0] >= m[2][2]:
        w, x, y, z = m[2][1] - m[1][2], 1.0 - (trace - 2 * m[0][0]), m[0][1] + m[1][0], m[0][2] + m[2][0]
    elif m[1][1] >= m[2][2]:
        w, x, y, z = m[0][2] - m[2][0], m[0][1] + m[1][0], 1.0 - (trace - 2 * m[1][1]), m[1][2] + m[2][1]
    else:
        w, x, y, z = m[1][0] - m[0][1], m[0][2] + m[2][0], m[1][2] + m[2][1], 1.0 - (trace - 2 * m[2][2])
    scale = (-1.0 if w < 0 else 1.0) / math.sqrt((x * x + z * z) + (y * y + w * w))
    return np.array([w * scale, x * scale, y * scale, z * scale])


def rotation_from_quaternion(q):
    """(3, 3) rotation matrix of the quaternion q (4,) wxyz (normalized on the way): Drake's
    RotationMatrix(Quaternion), in the same floating-point order."""
    w, x, y, z = (float(c) for c in q)
    s = 2.0 / ((x * x + z * z) + (y * y + w * w))
    sx, sy, sz = s * x, s * y, s * z
    swx, swy, swz = sx * w, sy * w, sz * w
    sxx, sxy, sxz = sx * x, sy * x, sz * x
    syy, syz, szz = sy * y, sz * y, sz * z
    return np.array([[1.0 - syy - szz, sxy - swz, sxz + swy],
                     [sxy + swz, 1.0 - sxx - szz, syz - swx],
                     [sxz - swy, syz + swx, 1.0 - sxx - syy]])


def rotvec_from_matrix(R):
    """(3,) rotation vector (axis * angle, the angle in [0, pi]) of ONE rotation matrix R (3, 3):
    the fast single-sample inverse of rotation_matrix(., "rotvec") (scipy's as_rotvec builds a
    Rotation object per call, ~70 us), through `quaternion_from_rotation` (w >= 0)."""
    w, x, y, z = quaternion_from_rotation(R)
    s = math.sqrt(x * x + y * y + z * z)
    # sin(angle / 2) = s, cos(angle / 2) = w; near the identity angle / s -> 2 / w.
    factor = 2.0 * math.atan2(s, w) / s if s > 1e-12 else 2.0 / w
    return np.array([x * factor, y * factor, z * factor])
