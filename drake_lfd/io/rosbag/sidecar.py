"""The JSON sidecar our recorder writes beside a bag (object, seed, scenario, outcome, phases)."""

import json
from pathlib import Path

import numpy as np

from drake_lfd.errors import DemoFormatError
from drake_lfd.io.atomic import atomic_path


def sidecar_path(bag_path):
    """`demo.bag` -> `demo.bag.json`; a ROS2 folder `demo/` -> `demo.json` beside it."""
    bag_path = Path(bag_path)
    return bag_path.parent / f"{bag_path.name}.json"


def read_sidecar(bag_path):
    """The sidecar's dict, or None when the bag has none."""
    path = sidecar_path(bag_path)
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise DemoFormatError(f"{path}: sidecar of {bag_path} is not readable JSON: {err}") from err
    if not isinstance(data, dict):
        raise DemoFormatError(f"{path}: sidecar of {bag_path} must hold a JSON object, "
                              f"not {type(data).__name__}")
    return data


def _plain(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot write {type(value).__name__} to a JSON sidecar")


def sidecar_text(sidecar):
    """The JSON text for a sidecar dict (numpy values become plain numbers and lists)."""
    return json.dumps(sidecar, indent=2, sort_keys=True, default=_plain) + "\n"


def write_sidecar_text(bag_path, text):
    """Writes the sidecar of `bag_path` atomically; None removes a stale one."""
    path = sidecar_path(bag_path)
    if text is None:
        path.unlink(missing_ok=True)
        return
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
