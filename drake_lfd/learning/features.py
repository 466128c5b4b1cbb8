"""Force features for the primitive switcher: which wrench components, standardized.

Tool frame T: x along the blade (sliding), y lateral, z normal to the blade. The thesis's
Fy (normal force) is our Fz, its Tx (pitch torque) our Ty, its Fz ≈ our drag Fx.
"""

from dataclasses import dataclass

import numpy as np

WRENCH_COMPONENT_NAMES = ("drag_force", "lateral_force", "normal_force",
                          "roll_torque", "pitch_torque", "yaw_torque")
DRAG_FORCE_INDEX = 0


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
    """Selected wrench components, standardized with the training data's mean and std."""

    indices: np.ndarray
    mean: np.ndarray
    std: np.ndarray

    @property
    def names(self):
        return [WRENCH_COMPONENT_NAMES[i] for i in self.indices]

    @classmethod
    def fit(cls, wrenches, indices):
        """wrenches: (N, S, 6) or (S, 6) training wrenches."""
        selected = np.asarray(wrenches)[..., indices].reshape(-1, len(indices))
        std = selected.std(axis=0)
        return cls(np.asarray(indices), selected.mean(axis=0), np.where(std > 0, std, 1.0))

    def __call__(self, wrench):
        """Features of wrench (..., 6) → (..., D)."""
        return (np.asarray(wrench)[..., self.indices] - self.mean) / self.std
