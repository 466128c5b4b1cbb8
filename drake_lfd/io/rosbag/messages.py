"""ROS messages <-> demonstration rows, and the ROS conventions converted in one place.

ROS writes quaternions (x, y, z, w) and stamps as (sec, nanosec); the package uses
(w, x, y, z) and float seconds. Only this module converts between the two.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from drake_lfd.io.rosbag.topics import (
    FRANKA_STATE, JOINT_STATE, POSE, POSE_STAMPED, TF_MESSAGES, TRANSFORM_STAMPED, WRENCH_STAMPED)

NS_PER_S = 1_000_000_000


def quat_from_ros(xyzw):
    """(N, 4) ROS (x, y, z, w) -> (N, 4) (w, x, y, z)."""
    return np.asarray(xyzw, dtype=float)[:, [3, 0, 1, 2]]


def quat_to_ros(wxyz):
    """(N, 4) (w, x, y, z) -> (N, 4) ROS (x, y, z, w)."""
    return np.asarray(wxyz, dtype=float)[:, [1, 2, 3, 0]]


def stamp_ns(stamp):
    """A ROS time (sec, nanosec) as integer nanoseconds."""
    return stamp.sec * NS_PER_S + stamp.nanosec


def seconds_from_ns(ns):
    """Integer nanoseconds (N,) -> float seconds (N,), splitting off whole seconds first."""
    ns = np.asarray(ns, dtype=np.int64)
    return (ns // NS_PER_S).astype(float) + (ns % NS_PER_S).astype(float) * 1e-9


def ns_from_seconds(t):
    """Float seconds (N,) -> integer nanoseconds (N,), to the nearest nanosecond."""
    t = np.asarray(t, dtype=float)
    sec = np.floor(t)
    return sec.astype(np.int64) * NS_PER_S + np.round((t - sec) * 1e9).astype(np.int64)


def _header(msg, child_frame_id=""):
    return stamp_ns(msg.header.stamp), (msg.header.frame_id, child_frame_id)


def _point(v):
    return (v.x, v.y, v.z)


def _xyzw(q):
    return (q.x, q.y, q.z, q.w)


def pose_rows(msg, msgtype, pose_frame=None):
    """[(stamp_ns or None, (frame_id, child_frame_id), row)] for each pose in `msg` (the child
    frame id of a transform, "" otherwise).

    A row is (px, py, pz, qx, qy, qz, qw) in ROS order, or FrankaState's O_T_EE (16 values,
    column-major); `pose_arrays` turns a stream of them into package arrays. A stamp of
    None means the message has no header (geometry_msgs/Pose).
    """
    if msgtype == POSE_STAMPED:
        return [(*_header(msg), _point(msg.pose.position) + _xyzw(msg.pose.orientation))]
    if msgtype == POSE:
        return [(None, ("", ""), _point(msg.position) + _xyzw(msg.orientation))]
    if msgtype == TRANSFORM_STAMPED:
        if pose_frame is not None and msg.child_frame_id != pose_frame:
            return []
        return [(*_header(msg, msg.child_frame_id),
                 _point(msg.transform.translation) + _xyzw(msg.transform.rotation))]
    if msgtype in TF_MESSAGES:
        return [row for transform in msg.transforms if transform.child_frame_id == pose_frame
                for row in pose_rows(transform, TRANSFORM_STAMPED)]
    return [(*_header(msg), tuple(msg.O_T_EE))]  # FRANKA_STATE


def pose_arrays(msgtype, rows):
    """Rows from `pose_rows` (N, 7 or 16) -> p (N, 3), quat (N, 4) as (w, x, y, z)."""
    rows = np.asarray(rows, dtype=float).reshape(len(rows), -1)
    if msgtype != FRANKA_STATE:
        return rows[:, :3], quat_from_ros(rows[:, 3:7])
    X = rows.reshape(-1, 4, 4).transpose(0, 2, 1)  # column-major -> row-major
    if not len(X) or not np.isfinite(X).all():
        return X[:, :3, 3], np.full((len(X), 4), np.nan)  # validation reports the non-finite rows
    return X[:, :3, 3], quat_from_ros(Rotation.from_matrix(X[:, :3, :3]).as_quat())


def wrench_rows(msg, msgtype):
    """[(stamp_ns, (frame_id, ""), [Fx, Fy, Fz, Tx, Ty, Tz])]."""
    if msgtype == WRENCH_STAMPED:
        return [(*_header(msg), _point(msg.wrench.force) + _point(msg.wrench.torque))]
    return [(*_header(msg), tuple(msg.K_F_ext_hat_K))]  # FRANKA_STATE


def joint_rows(msg, msgtype):
    """[(stamp_ns, (frame_id, ""), (names, positions))]; FrankaState's names are implied."""
    if msgtype == JOINT_STATE:
        return [(*_header(msg), (tuple(msg.name), tuple(msg.position)))]
    return [(*_header(msg), ((), tuple(msg.q)))]  # FRANKA_STATE


ROWS = {"pose": pose_rows, "wrench": wrench_rows, "joints": joint_rows}
