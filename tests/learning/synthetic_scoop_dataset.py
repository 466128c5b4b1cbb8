"""A synthetic AlignedDataset for the learning tests: three phases with distinct wrench
statistics (approach ≈ 0; sliding: high normal force, negative pitch torque; lifting:
load and positive pitch torque) and a smooth pose trajectory, with per-demo boundaries."""

import numpy as np

from drake_lfd.preprocess.aligned_dataset import AlignedDataset


# Per phase: mean of the 6 wrench components [drag, lateral, normal, roll, pitch, yaw].
PHASE_WRENCH = np.array([
    [0.00, 0.00, 0.00, 0.00, 0.00, 0.00],
    [0.30, 0.05, 0.60, 0.02, -0.45, 0.01],
    [-0.10, 0.00, 0.25, -0.02, 0.35, 0.00],
])
PHASE_NOISE = np.array([0.03, 0.08, 0.06])


def _pose_at(progress, variation):
    """Smooth pose [x, y, z, o1, o2, o3] at global progress in [0, 1]."""
    s = progress[:, None]
    base = np.hstack([
        0.8 * s - 0.4, 0.1 * np.sin(np.pi * s), 0.5 * np.cos(np.pi * s) - 0.2 * s,
        0.3 * np.sin(2 * np.pi * s), -0.4 + 0.6 * s ** 2, 0.1 * s])
    return base + variation * np.sin(np.pi * s)


def make_dataset(n_demos=8, n_samples=440, lengths=(89, 172, 179), n_test=2, seed=0,
                 boundary_jitter=12, objects=None):
    """An AlignedDataset of n_demos synthetic demos of n_samples each; the last n_test are the
    test split; objects: each demo's object name (default unknown, "")."""
    rng = np.random.default_rng(seed)
    rate = 50.0
    time = np.arange(n_samples) / rate
    ends = np.cumsum(lengths)[:2]
    pose = np.empty((n_demos, n_samples, 6))
    wrench = np.empty((n_demos, n_samples, 6))
    labels = np.empty((n_demos, n_samples), dtype=int)
    for n in range(n_demos):
        b1, b2 = ends + rng.integers(-boundary_jitter, boundary_jitter + 1, size=2)
        label = np.ones(n_samples, dtype=int)
        label[b1:] = 2
        label[b2:] = 3
        labels[n] = label
        wrench[n] = PHASE_WRENCH[label - 1] + PHASE_NOISE[label - 1, None] * rng.normal(size=(n_samples, 6))
        # Progress runs through the reference's phase bands at this demo's own boundaries.
        progress = np.interp(np.arange(n_samples), [0, b1, b2, n_samples - 1],
                             [0.0, ends[0] / n_samples, ends[1] / n_samples, 1.0])
        pose[n] = _pose_at(progress, 0.02 * rng.normal(size=6)) + 0.002 * rng.normal(size=(n_samples, 6))
    split = np.array(["train"] * (n_demos - n_test) + ["test"] * n_test)
    return AlignedDataset(
        time=time, pose=pose, wrench=wrench, labels=labels, split=split,
        outlier_score=np.zeros(n_demos), outlier=np.zeros(n_demos, dtype=bool),
        position_scale=0.25, orientation_scale=0.8, wrench_scale=20.0, force_scale=20.0, torque_scale=20.0,
        contact_pose=np.tile([1.0, 0, 0, 0, 0.5, 0.0, 0.4], (n_demos, 1)),
        reference_index=0, primitive_lengths=np.array(lengths),
        orientation_representation="euler", demo_names=np.array([f"synthetic_{n:02d}" for n in range(n_demos)]),
        objects=np.array(objects if objects is not None else [""] * n_demos),
        event_times=np.zeros((n_demos, 2)), true_event_times=np.full((n_demos, 2), np.nan),
        cutoff_hz=10.0, order=4, sample_rate_hz=rate, normal_force_index=2, pitch_torque_index=4,
        tool_inertia_compensated=False, lift_loads=np.full(n_demos, 3.0), empty_lift_loads=np.zeros(0),
        X_FT=np.eye(4), X_ST=np.eye(4),
        segment_durations=np.array([[np.sum(l == k) / rate for k in (1, 2, 3)] for l in labels]),
        true_labels=labels.copy())


def save_as_dataset_file(dataset, path, objects=None):
    """Writes the synthetic dataset with the project's dataset writer (for CLI tests); objects:
    each demo's object name (default: the dataset's own)."""
    from dataclasses import replace

    from drake_lfd.io.dataset_file import save_dataset

    if objects is not None:
        dataset = replace(dataset, objects=np.array(objects))
    return save_dataset(dataset, path)
