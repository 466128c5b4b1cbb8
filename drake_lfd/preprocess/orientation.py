"""Orientation representations for modelling: roll-pitch-yaw ("euler") or rotation vector."""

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
