"""Saving and loading an `AlignedDataset` as .npz (no pickle) with a JSON header.

Every dataclass field is one array of the archive (scalars as 0-d arrays, strings as
unicode arrays); "header" holds a JSON string with the format version, the config used,
the demo names and provenance. `load_dataset` checks the version, every field's presence,
dtype and shape, and the labels, and raises DatasetFileError naming the file and field.
"""

import json
from dataclasses import fields
from pathlib import Path

import numpy as np

from drake_lfd.errors import DatasetFileError
from drake_lfd.io.npz_archive import read_npz_with_header
from drake_lfd.io.atomic import atomic_path
from drake_lfd.preprocess.aligned_dataset import FORMAT_VERSION, AlignedDataset
from drake_lfd.preprocess.config import ORIENTATION_REPRESENTATIONS

_FLOATS = ("position_scale", "orientation_scale", "wrench_scale", "force_scale", "torque_scale",
           "cutoff_hz", "sample_rate_hz")
_INTS = ("reference_index", "order", "normal_force_index", "pitch_torque_index")
_STRINGS = ("orientation_representation",)


def save_dataset(dataset, path):
    """Writes `dataset` to `path` (.npz) atomically, after reading it back with `load_dataset`:
    a dataset that would not load raises DatasetFileError and nothing is written."""
    arrays = {f.name: np.asarray(getattr(dataset, f.name)) for f in fields(AlignedDataset)
              if f.name != "header"}
    header = dict(dataset.header, format_version=FORMAT_VERSION)
    arrays["header"] = np.array(json.dumps(header, default=str))
    with atomic_path(path) as tmp:
        np.savez(tmp, **arrays)
        try:
            load_dataset(tmp)
        except DatasetFileError as error:
            raise DatasetFileError(f"{path}: not written: it would not load back: "
                                   f"{str(error).replace(str(tmp), 'the file')}") from None
    return Path(path)


def _shape_checks(a, N, S):
    """field -> (expected shape, dtype kind(s))."""
    return {"time": ((S,), "f"), "pose": ((N, S, 6), "f"), "wrench": ((N, S, 6), "f"),
            "labels": ((N, S), "iu"), "split": ((N,), "U"), "outlier_score": ((N,), "f"),
            "outlier": ((N,), "b"), "contact_pose": ((N, 7), "f"), "primitive_lengths": ((3,), "iu"),
            "demo_names": ((N,), "U"), "objects": ((N,), "U"), "event_times": ((N, 2), "f"), "true_event_times": ((N, 2), "f"),
            "segment_durations": ((N, 3), "f"), "true_labels": ((N, S), "iu"), "lift_loads": ((N,), "f"),
            "empty_lift_loads": ((a["empty_lift_loads"].size,), "f"),
            "X_FT": ((4, 4), "f"), "X_ST": ((4, 4), "f"),
            **{k: ((), "f") for k in _FLOATS}, **{k: ((), "iu") for k in _INTS},
            **{k: ((), "U") for k in _STRINGS}, "tool_inertia_compensated": ((), "b")}


def load_dataset(path):
    """Reads and validates an AlignedDataset written by `save_dataset`."""
    path = Path(path)

    def fail(field, expected):
        raise DatasetFileError(f"{path}: field '{field}': expected {expected}")

    arrays, header = read_npz_with_header(path, DatasetFileError, "dataset")
    if not isinstance(header, dict) or header.get("format_version") != FORMAT_VERSION:
        fail("header", f"format_version {FORMAT_VERSION}, got "
                       f"{header.get('format_version') if isinstance(header, dict) else header!r}")
    names = [f.name for f in fields(AlignedDataset) if f.name != "header"]
    for name in names:
        if name not in arrays:
            fail(name, "the field to be present")
    if arrays["pose"].ndim != 3:
        fail("pose", f"shape (N, S, 6), got {arrays['pose'].shape}")
    N, S = arrays["pose"].shape[:2]
    for name, (shape, kinds) in _shape_checks(arrays, N, S).items():
        a = arrays[name]
        if a.shape != shape or a.dtype.kind not in kinds:
            fail(name, f"shape {shape} of kind {kinds!r}, got {a.shape} {a.dtype}")
        if a.dtype.kind == "f" and name not in ("true_event_times",) and not np.all(np.isfinite(a)):
            fail(name, "finite values")
    labels = arrays["labels"]
    if labels.size and (labels.min() < 1 or labels.max() > 3):
        fail("labels", "values in {1, 2, 3}")
    if np.any(np.diff(labels, axis=1) < 0):
        fail("labels", "labels non-decreasing along time in every demo")
    truth = arrays["true_labels"]
    if truth.size and (truth.min() < 0 or truth.max() > 3 or np.any(np.diff(truth, axis=1) < 0)
                       or np.any((truth.min(axis=1) == 0) & (truth.max(axis=1) != 0))):
        fail("true_labels", "per demo all 0 (no truth) or non-decreasing values in {1, 2, 3}")
    if not set(arrays["split"].tolist()) <= {"train", "test"}:
        fail("split", "'train' or 'test' per demo")
    if not 0 <= int(arrays["reference_index"]) < N:
        fail("reference_index", f"an index in [0, {N})")
    if int(arrays["primitive_lengths"].sum()) != S:
        fail("primitive_lengths", f"lengths summing to the {S} samples")
    for name in ("position_scale", "orientation_scale", "wrench_scale", "force_scale", "torque_scale"):
        if not float(arrays[name]) > 0:
            fail(name, "a positive scale")
    if str(arrays["orientation_representation"]) not in ORIENTATION_REPRESENTATIONS:
        fail("orientation_representation", f"one of {ORIENTATION_REPRESENTATIONS}")
    values = {k: (arrays[k].item() if arrays[k].ndim == 0 else arrays[k]) for k in names}
    return AlignedDataset(**values, header=header)
