"""Force features for the primitive switcher: which wrench components, about which point,
standardized.

Tool frame T: x along the blade (sliding), y lateral, z normal to the blade. The thesis's
Fy (normal force) is our Fz, its Tx (pitch torque) our Ty, its Fz ≈ our drag Fx.

The wrench is about T's origin (the blade tip, where contact is: the pitch torque there is
nearly zero, the switcher then in effect one-dimensional), or about the sensor's origin S,
expressed in T: the thesis's (it rotated the sensor wrench into the scoop frame without
shifting it), whose pitch torque carries the contact force's lever arm.
"""

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np

WRENCH_COMPONENT_NAMES = ("drag_force", "lateral_force", "normal_force",
                          "roll_torque", "pitch_torque", "yaw_torque")
DRAG_FORCE_INDEX = 0
WRENCH_POINTS = ("tool", "sensor")


def wrench_point_shift(point, X_ST, force_scale, torque_scale):
    """(6, 6) map of a normalized wrench about T in T ([f / force_scale; tau / torque_scale]) to
    the same about `point` ("tool": the identity; "sensor": S's origin, tau_S = tau_T - p_TS x f
    in T's axes, p_TS = -R_ST^T p_ST)."""
    if point not in WRENCH_POINTS:
        raise ValueError(f"wrench point must be one of {WRENCH_POINTS}, got {point!r}")
    shift = np.eye(6)
    if point == "sensor":
        X_ST = np.asarray(X_ST, dtype=float)
        px, py, pz = -X_ST[:3, :3].T @ X_ST[:3, 3]
        cross = np.array([[0.0, -pz, py], [pz, 0.0, -px], [-py, px, 0.0]])
        shift[3:, :3] = -cross * (float(force_scale) / float(torque_scale))
    return shift


def feature_indices(n_features, normal_force_index=2, pitch_torque_index=4):
    """Wrench indices of the thesis's feature sets: 2 {normal, pitch}, 3 {drag, normal, pitch}, 6 all."""
    if n_features == 2:
        return np.array([normal_force_index, pitch_torque_index])
    if n_features == 3:
        return np.array([DRAG_FORCE_INDEX, normal_force_index, pitch_torque_index])
    if n_features == 6:
        return np.arange(6)
    raise ValueError(f"feature count must be 2, 3 or 6, got {n_features}")


@dataclass(frozen=True)
class ForceFeatures:
    """Selected wrench components (of the wrench mapped by `shift` (6, 6), see
    wrench_point_shift), standardized with the training data's mean and std."""

    indices: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    shift: np.ndarray = dataclasses.field(default_factory=lambda: np.eye(6))

    @property
    def names(self):
        return [WRENCH_COMPONENT_NAMES[i] for i in self.indices]

    @classmethod
    def fit(cls, wrenches, indices, shift=None):
        """wrenches: (N, S, 6) or (S, 6) training wrenches (normalized, about T in T)."""
        shift = np.eye(6) if shift is None else np.asarray(shift, dtype=float)
        selected = (np.asarray(wrenches) @ shift.T)[..., indices].reshape(-1, len(indices))
        std = selected.std(axis=0)
        return cls(np.asarray(indices), selected.mean(axis=0), np.where(std > 0, std, 1.0), shift)

    @functools.cached_property
    def _selection_T(self):
        """(6, D): the shift's selected rows, transposed (the online switcher asks every step)."""
        return self.shift[self.indices].T

    def __call__(self, wrench):
        """Features of wrench (..., 6) → (..., D)."""
        return ((np.asarray(wrench) @ self._selection_T) - self.mean) / self.std
