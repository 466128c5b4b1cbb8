"""Damaged copies of a recording (cut at a byte, bytes or a bit flipped anywhere) and the
verdict on each: refused with one DemoFormatError naming the copy, or read as exactly the
original; anything else (other data, another exception) is a defect. Shared by
tests/io/test_corruption.py (100 copies) and benchmarks/corrupt_copies.py (1,000)."""

import shutil
from pathlib import Path

import numpy as np

from drake_lfd.errors import DemoFormatError
from drake_lfd.io.rosbag.demo_bags import load_demonstration, write_demo_bag
from drake_lfd.io.rosbag.sidecar import sidecar_path
from drake_lfd.preprocess.demonstration import Demonstration

STORAGES = ("ros1", "sqlite3", "mcap")
SUFFIXES = {"ros1": ".bag", "sqlite3": ".db3", "mcap": ".mcap"}
ARRAYS = ("pose_t", "p_BF", "quat_BF", "wrench_t", "F_S", "joints_t", "q")


def small_recording(folder, storage, seed=0):
    """A 1.5 s recording (pose 50 Hz, wrench 200 Hz, joints) as one storage file with its
    sidecar beside it -> (file, the Demonstration read from the intact file)."""
    rng = np.random.default_rng(seed)
    t = 1000.0 + np.arange(0.0, 1.5, 0.02)
    wrench_t = 1000.0003 + np.arange(0.0, 1.5, 0.005)
    quat = rng.normal(size=(len(t), 4))
    demo = Demonstration(pose_t=t, p_BF=0.5 + 0.01 * np.cumsum(rng.normal(size=(len(t), 3)), axis=0) / 10,
                         quat_BF=quat / np.linalg.norm(quat, axis=1, keepdims=True), wrench_t=wrench_t,
                         F_S=rng.normal(scale=5.0, size=(len(wrench_t), 6)), joints_t=t + 1e-4,
                         q=rng.uniform(-2, 2, size=(len(t), 7)), sidecar={"object": "book"})
    folder = Path(folder)
    written = write_demo_bag(folder / f"rec_{storage}{'.bag' if storage == 'ros1' else ''}", demo, storage=storage)
    if storage == "ros1":
        return written, load_demonstration(written)
    file = next(written.glob(f"*{SUFFIXES[storage]}"))
    shutil.copyfile(sidecar_path(written), sidecar_path(file))
    return file, load_demonstration(file)


def damage(data, rng):
    """One damaged copy of bytes `data` and what was done to it."""
    kind = rng.integers(3)
    if kind == 0:
        n = int(rng.integers(0, len(data)))
        return data[:n], f"cut at byte {n}"
    copy = bytearray(data)
    if kind == 1:
        at = int(rng.integers(len(data)))
        bit = int(rng.integers(8))
        copy[at] ^= 1 << bit
        return bytes(copy), f"bit {bit} of byte {at} flipped"
    spots = rng.integers(0, len(data), size=int(rng.integers(1, 9)))
    for at in spots:
        copy[at] = int(rng.integers(256))
    return bytes(copy), f"bytes {sorted(spots.tolist())} overwritten"


def same_data(a, b):
    """True when two Demonstrations hold exactly the same arrays."""
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        if (x is None) != (y is None) or (x is not None and not np.array_equal(x, y)):
            return False
    return True


def verdict(path, original):
    """'refused' (one DemoFormatError naming the copy), 'exact', or 'DEFECT: ...'."""
    try:
        loaded = load_demonstration(path)
    except DemoFormatError as error:
        return "refused" if path.name in str(error) else f"DEFECT: error without the file's name: {error}"
    except Exception as error:  # the defect this exists to find
        return f"DEFECT: {type(error).__name__}: {error}"
    return "exact" if same_data(loaded, original) else "DEFECT: read as different data"


def damaged_copy_verdicts(folder, storage, n, seed):
    """[(what was done, verdict)] for n damaged copies of a small recording in `storage`."""
    folder = Path(folder)
    original_path, original = small_recording(folder, storage, seed)
    data = original_path.read_bytes()
    sidecar = sidecar_path(original_path).read_text()
    rng = np.random.default_rng(seed)
    results = []
    for i in range(n):
        damaged, what = damage(data, rng)
        copy = folder / f"copy_{storage}_{i}{SUFFIXES[storage]}"
        copy.write_bytes(damaged)
        sidecar_path(copy).write_text(sidecar)
        results.append((what, verdict(copy, original)))
        copy.unlink()
        sidecar_path(copy).unlink()
    return results
