"""`AlignedDataset`: the preprocessed demos, aligned on one time vector, with labels.

The contract between preprocessing and learning. Saved and loaded by
drake_lfd/io/dataset_file.py. N demos, S samples (the reference demo's time base).
"""

from dataclasses import dataclass, field

import numpy as np

from drake_lfd.preprocess.normalize import ScaleVectors

FORMAT_VERSION = 5


@dataclass
class AlignedDataset(ScaleVectors):
    """time (S,) s from 0; pose (N, S, 6) [x y z o1 o2 o3] of the tool frame relative to
    contact, normalized; wrench (N, S, 6) filtered T-frame [Fx Fy Fz Tx Ty Tz], normalized;
    labels (N, S) in {1, 2, 3}; split (N,) "train"/"test"; outlier_score (N,); outlier (N,);
    scales to undo the normalization (pose * [position]*3 + [orientation]*3, wrench *
    [force]*3 + [torque]*3; wrench_scale == force_scale == torque_scale unless separated);
    contact_pose (N, 7) [p_BT, quat_BT wxyz] at contact; objects (N,) each demo's object from its
    sidecar ("" unknown); event_times (N, 2) detected
    [impact, lift] stamps in each demo's own clock; true_event_times (N, 2) the sidecar's
    [approach_end, sliding_end] (NaN when absent); segment_durations (N, 3) s: each demo's
    approach, slide and lift in its own clock, before alignment (alignment gives every demo the
    reference's lengths; the duration models learn from these); true_labels (N, S) the
    sidecar's phases on the aligned time base, warped like the labels (0 where a demo has no
    sidecar phases); lift_loads (N,) N: each demo's load early in its lift, empty_lift_loads (M,):
the same of the recorded failed attempts (preprocess/lift_loads.py; M may be 0); filter
settings; tool_inertia_compensated: the wrench is also free of the
tool's inertial load (PreprocessConfig.compensate_tool_inertia); rig transforms; header:
    JSON-able provenance (config, sources, dropped demos)."""

    time: np.ndarray
    pose: np.ndarray
    wrench: np.ndarray
    labels: np.ndarray
    split: np.ndarray
    outlier_score: np.ndarray
    outlier: np.ndarray
    position_scale: float
    orientation_scale: float
    wrench_scale: float
    force_scale: float
    torque_scale: float
    contact_pose: np.ndarray
    reference_index: int
    primitive_lengths: np.ndarray
    orientation_representation: str
    demo_names: np.ndarray
    objects: np.ndarray
    event_times: np.ndarray
    true_event_times: np.ndarray
    segment_durations: np.ndarray
    true_labels: np.ndarray
    lift_loads: np.ndarray
    empty_lift_loads: np.ndarray
    cutoff_hz: float
    order: int
    sample_rate_hz: float
    normal_force_index: int
    pitch_torque_index: int
    tool_inertia_compensated: bool
    X_FT: np.ndarray
    X_ST: np.ndarray
    header: dict = field(default_factory=dict)

    def subset(self, which):
        """Boolean mask (N,) of the demos in split `which` ("train" or "test")."""
        return np.asarray(self.split) == which

    def summary(self):
        """One line: demos x samples, the reference and its primitive lengths, the split, outliers."""
        names = np.asarray(self.demo_names)
        return (f"{self.pose.shape[0]} demos x {self.pose.shape[1]} samples, reference "
                f"{names[self.reference_index]} (primitives {' / '.join(map(str, self.primitive_lengths))}), "
                f"{int(self.subset('train').sum())} train / {int(self.subset('test').sum())} test, "
                f"outliers: {', '.join(names[np.asarray(self.outlier, dtype=bool)]) or 'none'}")
