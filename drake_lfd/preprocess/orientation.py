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
