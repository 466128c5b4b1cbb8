"""Checks of a recording against the rig it claims to be from (robot/rig_description.py): frame
ids, the sensor's range, how fast the pose moves, stamp gaps. Each failure is one
DemoFormatError naming the file, the topic and the messages."""

import numpy as np

from drake_lfd.errors import DemoFormatError
from drake_lfd.io.rosbag.checks import where_in_stream

WRENCH_COMPONENTS = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz")


def check_against_rig(path, streams, pose, wrench, rig):
    """streams: {field: Stream}; pose (t, p, quat) and wrench (t, F) as read (stamp order)."""
    check_frames(path, streams["pose"], rig.pose_frame_id, rig.pose_child_frame_id, "pose")
    require_no_gaps(path, streams["pose"], pose[0], rig.max_stamp_gap_periods)
    require_plausible_motion(path, streams["pose"], *pose, rig.max_speed_m_s, rig.max_angular_speed_rad_s)
    if "wrench" in streams:
        check_frames(path, streams["wrench"], rig.wrench_frame_id, "", "wrench")
        require_no_gaps(path, streams["wrench"], wrench[0], rig.max_stamp_gap_periods)
        require_in_range(path, streams["wrench"], *wrench, rig.wrench_range())


def _frame(frames):
    parent, child = frames
    return repr(parent) + (f" -> {child!r}" if child else "")


def check_frames(path, stream, parent_id, child_id, field):
    """The stream's header frame id (and a transform's child frame id) is one, the rig's."""
    seen = list(stream.frames.items())
    if len(seen) > 1:
        (first, _), (second, at) = seen[:2]
        raise DemoFormatError(f"{path}: topic {stream.topic}: the frame id changes from {_frame(first)} to "
                              f"{_frame(second)} at message #{at}")
    if not seen:
        return
    parent, child = seen[0][0]
    fix = "describe the recording's rig with --rig FILE (see models/rigs/scoop_rig.yaml)"
    if parent_id and child_id and (parent, child) == (child_id, parent_id):
        raise DemoFormatError(f"{path}: topic {stream.topic}: the {field} is of {child!r} in {parent!r}; the rig "
                              f"expects {child_id!r} in {parent_id!r}: parent and child look inverted")
    for got, expected, what in ((parent, parent_id, f"{field}_frame_id"), (child, child_id, "pose_child_frame_id")):
        if got and expected and got != expected:
            raise DemoFormatError(f"{path}: topic {stream.topic}: frame id {got!r}, but the rig expects "
                                  f"{expected!r} (its {what}); {fix}")


def require_no_gaps(path, stream, t, max_periods):
    """No interval between stamps longer than max_periods median intervals."""
    dt = np.diff(t)
    period = float(np.median(dt))
    gaps = np.flatnonzero(dt > max_periods * period) + 1
    if len(gaps):
        k = gaps[np.argmax(dt[gaps - 1])]
        raise DemoFormatError(
            f"{path}: topic {stream.topic}: {len(gaps)} stamp gap(s) longer than {max_periods:g} median intervals "
            f"({max_periods * period * 1e3:.1f} ms), the longest {dt[k - 1]:.6g} s before message "
            f"{where_in_stream([k], t)}; gaps at {where_in_stream(gaps, t)}")


def require_plausible_motion(path, stream, t, p, quat, max_speed, max_angular_speed):
    """No step of the pose faster than the rig can move (over max(interval, median interval))."""
    dt = np.diff(t)
    dt = np.maximum(dt, np.median(dt))
    speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt
    dots = np.clip(np.abs(np.einsum("ij,ij->i", quat[1:], quat[:-1])), 0.0, 1.0)
    angular = 2.0 * np.arccos(dots) / dt
    for values, bound, unit, what in ((speed, max_speed, "m/s", "position"),
                                      (angular, max_angular_speed, "rad/s", "orientation")):
        fast = np.flatnonzero(values > bound) + 1
        if len(fast):
            raise DemoFormatError(
                f"{path}: topic {stream.topic} field {what}: {len(fast)} step(s) faster than the rig's "
                f"{bound:g} {unit} (up to {values.max():.4g} {unit}), at message {where_in_stream(fast, t)}")


def require_in_range(path, stream, t, F, limits):
    """Every wrench component within the sensor's range."""
    beyond = np.abs(F) > limits
    rows = np.flatnonzero(beyond.any(axis=1))
    if len(rows):
        row, column = np.unravel_index(np.argmax(np.abs(F) / limits), F.shape)
        raise DemoFormatError(
            f"{path}: topic {stream.topic} field wrench: {len(rows)} reading(s) beyond the sensor's range "
            f"(|F| <= {limits[:3].tolist()} N, |T| <= {limits[3:].tolist()} N*m), e.g. "
            f"{WRENCH_COMPONENTS[column]} = {F[row, column]:.4g}, at message {where_in_stream(rows, t)}")
