"""What the demonstrations say about contact, beyond the pose: where it happened and how
hard the blade pressed (pure numpy).

A kinesthetic recording holds the measured pose, and while the blade presses on the stiff
stack the pose barely moves: the press is in the force, not in the position. The skill
therefore keeps the demonstrated normal force, which the controller tracks while sliding,
and how far the blade sank into the stack for it: the contact's stiffness, from which the
press law's gain is derived (execution/press_gain.py).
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


# A demo's slope counts when its least-squares t statistic reaches this (the force explains its
# depth beyond the noise of both; a demo that barely sank gives no estimate, not a wrong one).
STIFFNESS_MIN_T = 3.0


def contact_stiffness(depth, normal_force, sliding):
    """The contact's stiffness the demos show, N/m, or None when no demo shows one.

    depth (N, S): how far the blade is below its height at contact, m (down positive);
    normal_force (N, S), N; sliding (N, S) bool: the samples of each demo's slide. Per demo,
    the least-squares slope of the force on the depth over its slide (while the teacher's
    press wanders, the stack gives way in proportion); the median over the demos whose slope
    is positive with a t statistic of at least STIFFNESS_MIN_T."""
    slopes = []
    for d, f, m in zip(np.asarray(depth, dtype=float), np.asarray(normal_force, dtype=float),
                       np.asarray(sliding, dtype=bool)):
        d, f = d[m], f[m]
        if len(d) < 3 or np.ptp(d) == 0.0:
            continue
        d_c, f_c = d - d.mean(), f - f.mean()
        slope = (d_c @ f_c) / (d_c @ d_c)
        residual = f_c - slope * d_c
        stderr = np.sqrt((residual @ residual) / (len(d) - 2) / (d_c @ d_c))
        if slope > 0 and slope >= STIFFNESS_MIN_T * stderr:
            slopes.append(slope)
    return float(np.median(slopes)) if slopes else None


def demo_contact_stiffness(pose, wrench, labels, position_scale, force_scale, normal_force_index, sliding_label=2):
    """`contact_stiffness` of aligned demos: pose (N, S, 6) relative to contact, normalized
    (its z the base's, up), wrench (N, S, 6) normalized, labels (N, S) primitives."""
    depth = -np.asarray(pose, dtype=float)[:, :, 2] * float(position_scale)
    force = np.asarray(wrench, dtype=float)[:, :, normal_force_index] * float(force_scale)
    return contact_stiffness(depth, force, np.asarray(labels) == sliding_label)
