"""Max-abs normalization to [-1, 1], with the scales kept to undo it.

As in the thesis, one scale covers every wrench component of every demo (so the ratio
between forces and torques, in N vs N*m, is kept); `separate` uses one scale for the three
forces and one for the three torques instead -- with a 0.2 m lever arm torques are ~5x
smaller than forces and otherwise use only a fifth of the range. Positions and orientation
coordinates each get their own scale. With `power_of_two`, each scale is rounded up to a
power of two, so dividing and multiplying back is bit-exact (values then span [-1, 1] but
their maximum lies in (0.5, 1]).
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Scales:
    position: float
    orientation: float
    force: float
    torque: float

    def pose_vector(self):
        return np.repeat([self.position, self.orientation], 3)

    def wrench_vector(self):
        return np.repeat([self.force, self.torque], 3)


class ScaleVectors:
    """The (6,) scale vectors of a value with position_scale, orientation_scale, force_scale and
    torque_scale (the dataset, the skill's preprocessing)."""

    @property
    def pose_scale_vector(self):
        """(6,) [position]*3 + [orientation]*3."""
        return np.repeat([self.position_scale, self.orientation_scale], 3)

    @property
    def wrench_scale_vector(self):
        """(6,) [force]*3 + [torque]*3."""
        return np.repeat([self.force_scale, self.torque_scale], 3)


def _max_abs(arrays, columns, power_of_two):
    value = max(float(np.max(np.abs(a[:, columns]))) for a in arrays)
    if value == 0.0:
        value = 1.0
    return float(2.0 ** np.ceil(np.log2(value))) if power_of_two else value


def fit_scales(poses, wrenches, separate=False, power_of_two=False):
    """Scales from lists of pose (T, 6) and wrench (T, 6) arrays."""
    first3, last3 = slice(0, 3), slice(3, 6)
    if separate:
        force = _max_abs(wrenches, first3, power_of_two)
        torque = _max_abs(wrenches, last3, power_of_two)
    else:
        force = torque = _max_abs(wrenches, slice(0, 6), power_of_two)
    return Scales(position=_max_abs(poses, first3, power_of_two),
                  orientation=_max_abs(poses, last3, power_of_two), force=force, torque=torque)


def normalize(x, scale_vector):
    return np.asarray(x, dtype=float) / scale_vector


def denormalize(x, scale_vector):
    return np.asarray(x, dtype=float) * scale_vector
