"""Demonstrations from ROS bags, and bags from demonstrations: the public entry points.

`load_demonstration` reads a ROS1 .bag, a ROS2 bag folder (sqlite3 or mcap, compressed
or not) or a single .db3/.mcap file into a `Demonstration`; `write_demo_bag` writes one
as a real rig would record it. Any bad input raises one DemoFormatError naming the file.
"""

from pathlib import Path

import numpy as np

from drake_lfd.errors import DemoFormatError
from drake_lfd.io.rosbag.digest import SIDECAR_KEY, verify_streams
from drake_lfd.io.rosbag.checks import (
    require_duration, require_finite, require_unit_quaternions, stamp_order)
from drake_lfd.io.rosbag.messages import pose_arrays, seconds_from_ns
from drake_lfd.io.rosbag.reader import open_bag, read_streams
from drake_lfd.io.rosbag.rig_checks import check_against_rig
from drake_lfd.io.rosbag.sidecar import read_sidecar, sidecar_path
from drake_lfd.io.rosbag.topics import (
    DEFAULT_FRAME_IDS, DEFAULT_TOPICS, FRANKA_STATE, JOINT_NAMES, TF_MESSAGES, describe_topics,
    resolve_topics)
from drake_lfd.io.rosbag.writer import write_demo_bag
from drake_lfd.preprocess.demonstration import Demonstration

__all__ = ["DEFAULT_FRAME_IDS", "DEFAULT_TOPICS", "MIN_DURATION", "load_demonstration",
           "sidecar_path", "write_demo_bag"]

# Shorter recordings cannot hold an approach, a slide and a lift.
MIN_DURATION = 1.0


def load_demonstration(path, topics=None, sort_stamps=False, min_duration=MIN_DURATION,
                       require_wrench=True, pose_frame=None, rig=None) -> Demonstration:
    """Reads one demonstration from a bag.

    topics: {"pose": ..., "wrench": ..., "joints": ...}; a field left out is found by
        message type (the default topic if present, else the only topic of a fitting type);
        a field given as None is not read. Pose: PoseStamped, Pose (stamped with the bag's
        receive time), TransformStamped, FrankaState (O_T_EE), or a TF topic with
        `pose_frame` naming the child frame. Wrench: WrenchStamped or FrankaState
        (K_F_ext_hat_K). Joints (optional): JointState (panda_joint1..7, or 7 positions)
        or FrankaState (q).
    sort_stamps: sort messages whose stamps go backwards instead of rejecting the bag.
    min_duration: the shortest usable recording, seconds, for pose and wrench alike.
    require_wrench: False accepts pose-only recordings (empty wrench arrays).
    rig: a RigDescription (robot/rig_description.py) to check the recording against: its frame
        ids, the sensor's range, the fastest plausible motion, stamp gaps (io/rosbag/rig_checks.py);
        None checks none of these. `drake-lfd preprocess` passes one (ours by default).
    """
    path = Path(path)
    with open_bag(path) as bag:
        if bag.message_count == 0:
            raise DemoFormatError(f"{path}: the bag holds no messages "
                                  f"(topics: {describe_topics(bag.topic_types)})")
        required = ("pose", "wrench") if require_wrench else ("pose",)
        chosen = resolve_topics(path, bag.topic_types, topics, required)
        if bag.topic_types[chosen["pose"]] in TF_MESSAGES and pose_frame is None:
            raise DemoFormatError(f"{path}: pose topic {chosen['pose']} is a TF topic; "
                                  f"pass pose_frame=<child frame id> to choose the transform")
        streams = read_streams(bag, chosen, pose_frame)
        storage, notes, topics_in_bag = bag.storage, bag.notes, list(bag.topic_types)
    sidecar = read_sidecar(path)
    digests = (sidecar or {}).pop(SIDECAR_KEY, None)
    verified = verify_streams(path, topics_in_bag, streams, digests) if digests else []
    t_pose, p_BF, quat_BF = _pose(path, streams["pose"], sort_stamps, min_duration, pose_frame)
    wrench_t, F_S = np.empty(0), np.empty((0, 6))
    if "wrench" in streams:
        wrench_t, F_S = _wrench(path, streams["wrench"], sort_stamps, min_duration)
    if rig is not None:
        check_against_rig(path, streams, (t_pose, p_BF, quat_BF), (wrench_t, F_S), rig)
    joints_t, q = None, None
    if "joints" in streams and streams["joints"].rows:
        joints_t, q = _joints(path, streams["joints"], sort_stamps)
    source = {
        "path": str(path),
        "name": path.stem if path.is_file() else path.name,
        "storage": storage,
        "topics": {f: s.topic for f, s in streams.items()},
        "message_types": {f: s.msgtype for f, s in streams.items()},
        "frame_ids": {f: s.frame_id for f, s in streams.items()},
        "stamps": {f: "header" if s.has_header else "receive time (message has no header)"
                   for f, s in streams.items()},
        "notes": notes,
        "verified_topics": verified,
    }
    if pose_frame is not None:
        source["pose_frame"] = pose_frame
    return Demonstration(pose_t=t_pose, p_BF=p_BF, quat_BF=quat_BF, wrench_t=wrench_t, F_S=F_S,
                         joints_t=joints_t, q=q, source=source, sidecar=sidecar or None)


def _ordered_stamps(path, stream, sort_stamps, min_duration):
    t = seconds_from_ns(stream.stamps_ns)
    order = stamp_order(path, stream, t, sort_stamps)
    require_duration(path, stream, t[order], min_duration)
    return t[order], order


def _pose(path, stream, sort_stamps, min_duration, pose_frame):
    if not stream.rows and stream.msgtype in TF_MESSAGES:
        raise DemoFormatError(f"{path}: topic {stream.topic} has no transform to child frame "
                              f"{pose_frame!r}")
    t, order = _ordered_stamps(path, stream, sort_stamps, min_duration)
    p, quat = pose_arrays(stream.msgtype, stream.rows)
    if stream.msgtype == FRANKA_STATE:
        require_finite(path, stream, "O_T_EE", np.asarray(stream.rows)[order], t)
    require_finite(path, stream, "position", p[order], t)
    require_finite(path, stream, "orientation", quat[order], t)
    require_unit_quaternions(path, stream, quat[order], t)
    return t, p[order], quat[order]


def _wrench(path, stream, sort_stamps, min_duration):
    t, order = _ordered_stamps(path, stream, sort_stamps, min_duration)
    F = np.asarray(stream.rows, dtype=float).reshape(-1, 6)[order]
    require_finite(path, stream, "K_F_ext_hat_K" if stream.msgtype == FRANKA_STATE else "wrench", F, t)
    return t, F


def _joints(path, stream, sort_stamps):
    t, order = _ordered_stamps(path, stream, sort_stamps, min_duration=0.0)
    columns = {}
    q = np.empty((len(stream.rows), len(JOINT_NAMES)))
    for i, (names, positions) in enumerate(stream.rows):
        key = (names, len(positions))
        if key not in columns:
            columns[key] = _joint_columns(path, stream, names, positions)
        q[i] = [positions[j] for j in columns[key]]
    require_finite(path, stream, "position", q[order], t)
    return t, q[order]


def _joint_columns(path, stream, names, positions):
    """Where panda_joint1..7 sit in a JointState: by name, else the 7 positions in order."""
    if set(JOINT_NAMES) <= set(names) and len(names) == len(positions):
        return [names.index(n) for n in JOINT_NAMES]
    if len(positions) == len(JOINT_NAMES) and len(names) in (0, len(positions)):
        return list(range(len(JOINT_NAMES)))
    raise DemoFormatError(
        f"{path}: topic {stream.topic} field position: expected the 7 arm joints "
        f"({', '.join(JOINT_NAMES)}) or 7 positions; got names {list(names)} and "
        f"{len(positions)} position(s)")
