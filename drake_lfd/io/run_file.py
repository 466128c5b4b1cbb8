"""A closed-loop run on disk: `run.npz` (every logged signal, time-major, plus a JSON header)
and `run.bag` with the demonstrations' topics, so the ingest tools read a run like a demo."""

import json

import numpy as np

from drake_lfd.errors import DatasetFileError
from drake_lfd.io.atomic import atomic_path
from drake_lfd.io.npz_archive import read_npz_with_header

RUN_FORMAT = "drake-lfd-run"
RUN_VERSION = 1


def save_run(path, signals, header):
    """signals: name -> (t (N,), data (N, d)); header: JSON-able dict (result, scenario...)."""
    arrays = {}
    for name, (t, data) in signals.items():
        arrays[f"{name}.t"] = np.asarray(t, dtype=float)
        arrays[f"{name}.data"] = np.asarray(data, dtype=float)
    header = dict(header, format=RUN_FORMAT, version=RUN_VERSION, signals=sorted(signals))
    arrays["header"] = np.array(json.dumps(header))
    with atomic_path(path) as tmp:
        np.savez_compressed(tmp, **arrays)
    return path


def load_run(path):
    """(signals, header) of a run file; DatasetFileError naming the file and field otherwise."""
    arrays, header = read_npz_with_header(path, DatasetFileError, "run")
    if header.get("format") != RUN_FORMAT or header.get("version") != RUN_VERSION:
        raise DatasetFileError(f"{path}: header: expected {RUN_FORMAT} version {RUN_VERSION}, "
                               f"got {header.get('format')} version {header.get('version')}")
    try:
        signals = {name: (arrays[f"{name}.t"], arrays[f"{name}.data"]) for name in header["signals"]}
    except KeyError as error:
        raise DatasetFileError(f"{path}: field {error}: expected every signal the header lists") from None
    return signals, header
