"""Checks on a stream read from a bag: stamps in order and distinct, values finite, long enough."""

import numpy as np

from drake_lfd.errors import DemoFormatError

QUATERNION_NORM_TOLERANCE = 1e-3
_SHOWN = 5


def where_in_stream(indices, t):
    """'#i (t=... s), ...' for the first few message indices."""
    shown = ", ".join(f"#{i} (t={t[i]:.6f} s)" for i in indices[:_SHOWN])
    return shown + (", ..." if len(indices) > _SHOWN else "")


def stamp_order(path, stream, t, sort_stamps):
    """Indices that put the stream in stamp order; rejects backwards stamps unless sorting, and duplicates.

    t: the stream's stamps in seconds, used only to say where.
    """
    stamps = stream.stamps_ns
    backwards = np.flatnonzero(np.diff(stamps) < 0) + 1
    if len(backwards) and not sort_stamps:
        raise DemoFormatError(
            f"{path}: topic {stream.topic}: {len(backwards)} timestamp(s) go backwards, at message "
            f"{where_in_stream(backwards, t)}; pass sort_stamps=True (--sort-stamps) to sort them")
    order = np.argsort(stamps, kind="stable")
    duplicates = np.flatnonzero(np.diff(stamps[order]) == 0) + 1
    if len(duplicates):
        raise DemoFormatError(
            f"{path}: topic {stream.topic}: {len(duplicates)} duplicate timestamp(s), at message "
            f"{where_in_stream(order[duplicates], t)}; each message needs its own stamp")
    return order


def require_finite(path, stream, name, values, t):
    """Rejects NaN/inf in values (N, d), saying how many and in which messages."""
    bad_rows = np.flatnonzero(~np.isfinite(values).all(axis=1))
    if len(bad_rows):
        count = int((~np.isfinite(values)).sum())
        raise DemoFormatError(
            f"{path}: topic {stream.topic} field {name}: {count} non-finite value(s) (NaN/inf) in "
            f"{len(bad_rows)} message(s): {where_in_stream(bad_rows, t)}")


def require_unit_quaternions(path, stream, quat, t):
    """Rejects orientations that are not unit quaternions (e.g. an all-zero Pose)."""
    off = np.flatnonzero(np.abs(np.linalg.norm(quat, axis=1) - 1.0) > QUATERNION_NORM_TOLERANCE)
    if len(off):
        raise DemoFormatError(
            f"{path}: topic {stream.topic} field orientation: {len(off)} quaternion(s) are not of unit "
            f"norm (tolerance {QUATERNION_NORM_TOLERANCE}): {where_in_stream(off, t)}")


def require_duration(path, stream, t, min_duration):
    """Rejects a stream with fewer than two messages or spanning less than min_duration seconds."""
    if len(t) < 2:
        raise DemoFormatError(f"{path}: topic {stream.topic} has {len(t)} message(s); need at least 2")
    span = float(t[-1] - t[0])
    if span < min_duration:
        stamps = "header stamps" if stream.has_header else "receive times (no header)"
        raise DemoFormatError(
            f"{path}: topic {stream.topic}: {len(t)} messages span {span:.4f} s by their {stamps}; "
            f"a usable recording lasts at least min_duration={min_duration} s")
