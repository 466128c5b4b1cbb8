"""What the demonstrations say about contact, beyond the pose: where it happened and how
hard the blade pressed (pure numpy).

A kinesthetic recording holds the measured pose, and while the blade presses on the stiff
stack the pose barely moves: the press is in the force, not in the position. The skill
therefore keeps the demonstrated normal force, which the controller tracks while sliding.
"""

import numpy as np


def mean_contact_pose(contact_poses):
    """Mean of [p (3), quat wxyz (4)] rows: position mean, quaternion average (the principal
    eigenvector of sum q q^T, sign-invariant), as a (7,) row."""
    contact_poses = np.asarray(contact_poses, dtype=float)
    q = contact_poses[:, 3:]
    eigenvalues, eigenvectors = np.linalg.eigh(q.T @ q)
    mean_q = eigenvectors[:, np.argmax(eigenvalues)]
    mean_q = mean_q if mean_q[0] >= 0 else -mean_q
    return np.concatenate([contact_poses[:, :3].mean(axis=0), mean_q])


def normal_force_profile(wrench, force_scale, normal_force_index):
    """(S,) mean over demos of the aligned normal force, N (wrench: (N, S, 6) normalized)."""
    return np.asarray(wrench, dtype=float)[:, :, normal_force_index].mean(axis=0) * float(force_scale)
