"""A run or a demo conditioned like preprocessing and made relative to its own contact.

Conditioning is the pipeline's per-demo step (`condition`: time base, tool frame T via
rig.X_FT, tare, low-pass, resample); the contact is the configured contact event
(`detect_events`; the impact onset by default), and the pose is relativized to it
(`relativize_pose`). Times are seconds from that contact.
"""

from dataclasses import dataclass
from pathlib import Path
from typing import List, Optional, Tuple

import numpy as np

from drake_lfd.errors import DatasetFileError, DemoFormatError
from drake_lfd.preprocess.pipeline import condition
from drake_lfd.preprocess.relativize import relativize_pose
from drake_lfd.preprocess.segmentation import APPROACH, LIFTING, SLIDING, detect_events

# Sidecar phase boundaries (absolute stamps) that end each primitive.
_PHASE_ENDS = ((APPROACH, "approach_end"), (SLIDING, "sliding_end"), (LIFTING, "end"))


@dataclass(frozen=True)
class ContactRelative:
    """name, object (None if unknown), t (T,) s from contact, pose (T, 6) [p_BT - p_BTc,
    orientation of R_TcT in the config's representation], wrench (T, 6) tared, filtered,
    in T; bands: (primitive, start, end) in s from contact; duration of the recording, s."""
    name: str
    object: Optional[str]
    t: np.ndarray
    pose: np.ndarray
    wrench: np.ndarray
    bands: List[Tuple[int, float, float]]
    duration: float


def recorded_object(sidecar):
    """The object a sidecar or run header names (top level, or its scenario's), else None."""
    sidecar = sidecar or {}
    return sidecar.get("object") or (sidecar.get("scenario") or {}).get("object")


def phase_bands(sidecar, t_start, t_contact):
    """(primitive, start, end) bands from a sidecar's true phase stamps, relative to contact."""
    phases = (sidecar or {}).get("phases") or {}
    bands, start = [], t_start
    for primitive, key in _PHASE_ENDS:
        if key not in phases:
            break
        end = float(phases[key])
        bands.append((primitive, start - t_contact, end - t_contact))
        start = end
    return bands


def label_bands(t, labels, t_contact):
    """(primitive, start, end) bands of constant label runs of a logged signal (t (N,), labels (N,))."""
    t, labels = np.asarray(t, dtype=float), np.rint(np.ravel(labels)).astype(int)
    if len(t) == 0:
        return []
    cuts = np.flatnonzero(np.diff(labels)) + 1
    starts, ends = np.r_[0, cuts], np.r_[cuts, len(t) - 1]
    return [(int(labels[s]), float(t[s] - t_contact), float(t[e] - t_contact)) for s, e in zip(starts, ends)]


def contact_relative(demo, config, path, primitive_log=None):
    """ContactRelative of one Demonstration; `primitive_log` (t, labels) gives the bands of a
    run (its executed primitives), else the sidecar's true phases do. Errors name `path`."""
    try:
        c = condition(demo, config)
        events = detect_events(c.wrench, 1.0 / float(np.median(np.diff(c.t))), config, demo.name)
    except DemoFormatError as error:
        raise DemoFormatError(f"{path}: {error}") from None
    pose, _ = relativize_pose(c.p_BT, c.quat_BT, events.contact, config.orientation_representation)
    t_contact = float(c.t[events.contact])
    bands = (label_bands(*primitive_log, t_contact) if primitive_log is not None
             else phase_bands(demo.sidecar, float(c.t[0]), t_contact))
    return ContactRelative(demo.name, recorded_object(demo.sidecar), c.t - t_contact, pose, c.wrench,
                           bands, demo.duration)


def run_paths(path):
    """(run.bag, run.npz or None) of RUN given as its folder, its bag or its npz."""
    path = Path(path)
    if path.is_dir():
        bag, npz = path / "run.bag", path / "run.npz"
    elif path.suffix == ".npz":
        bag, npz = path.with_suffix(".bag"), path
    else:
        bag, npz = path, path.with_suffix(".npz")
    if not path.exists():
        raise DatasetFileError(f"{path}: no such run (expected a run folder, its run.bag or run.npz)")
    if not bag.is_file():
        raise DatasetFileError(f"{path}: not a run: {bag} is missing (drake-lfd simulate writes it)")
    return bag, (npz if npz.is_file() else None)


def load_run_recording(path, config):
    """(ContactRelative of the run, run header): the bag read as a demonstration, the run
    file's executed primitives as bands (none when the bag has no run.npz beside it)."""
    from drake_lfd.io.rosbag.demo_bags import load_demonstration
    from drake_lfd.io.run_file import load_run

    bag, npz = run_paths(path)
    demo = load_demonstration(bag)
    header, primitive_log = dict(demo.sidecar or {}), None
    if npz is not None:
        signals, header = load_run(npz)
        if "primitive" not in signals:
            raise DatasetFileError(f"{npz}: field 'primitive': expected the executed-primitive log")
        primitive_log = signals["primitive"]
    return contact_relative(demo, config, bag, primitive_log), header


def load_demo_recordings(paths, config, progress=False) -> List[ContactRelative]:
    """ContactRelative of each demo bag (true phase bands from the sidecars); `progress` shows
    a bar when stderr is a terminal."""
    from tqdm import tqdm

    from drake_lfd.io.rosbag.demo_bags import load_demonstration

    return [contact_relative(load_demonstration(p), config, p)
            for p in tqdm(list(paths), desc="reading demos", disable=None if progress else True)]

