"""Reading our `.npz` + JSON-header files (datasets, skills, runs): no pickle, one error type."""

import json
import zipfile
from pathlib import Path

import numpy as np


def read_npz_with_header(path, error_type, what):
    """(arrays without 'header', header dict) of `path`; `error_type` naming the file on a
    missing or unreadable file, a missing header or one that is not a JSON object."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as archive:
            arrays = {name: archive[name] for name in archive.files}
    except FileNotFoundError:
        raise error_type(f"{path}: no such {what} file") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as error:
        raise error_type(f"{path}: not a readable .npz {what} file ({error})") from None
    if "header" not in arrays:
        raise error_type(f"{path}: field 'header' missing (expected the JSON header)")
    try:
        header = json.loads(str(arrays.pop("header")))
    except json.JSONDecodeError as error:
        raise error_type(f"{path}: field 'header' is not JSON ({error})") from None
    if not isinstance(header, dict):
        raise error_type(f"{path}: field 'header': expected a JSON object, got {header!r}")
    return arrays, header
