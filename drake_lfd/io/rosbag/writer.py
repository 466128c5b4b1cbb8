"""Writing a Demonstration as a bag, the way a real rig records one (ROS1 .bag, or ROS2 sqlite3/mcap)."""

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Ros1Writer
from rosbags.rosbag2 import StoragePlugin, Writer as Ros2Writer
from rosbags.typesys import Stores, get_typestore

from drake_lfd.errors import ConfigError
from drake_lfd.io.atomic import atomic_path
from drake_lfd.io.rosbag.digest import SIDECAR_KEY, stream_digest
from drake_lfd.io.rosbag.messages import NS_PER_S, ROWS, ns_from_seconds, quat_to_ros
from drake_lfd.io.rosbag.sidecar import sidecar_text, write_sidecar_text
from drake_lfd.io.rosbag.topics import (
    DEFAULT_FRAME_IDS, DEFAULT_TOPICS, JOINT_NAMES, JOINT_STATE, POSE_STAMPED, WRENCH_STAMPED)

STORAGES = ("ros1", "sqlite3", "mcap")
ROS1_COMPRESSIONS = ("lz4", "bz2")
# Header stamp -> bag receive time: the transport delay a recorder sees on a local machine.
RECEIVE_LATENCY = 0.0005
_ROS2_PLUGINS = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}
_ROS2_VERSION = 8


def write_demo_bag(path, demo, storage="ros1", topics=None, frame_ids=None,
                   receive_latency=RECEIVE_LATENCY, compression=None):
    """Writes `demo` as a bag at `path` (a .bag file for "ros1", a folder for "sqlite3"/"mcap").

    Flange pose as geometry_msgs/PoseStamped, sensor wrench as geometry_msgs/WrenchStamped
    and joints (when the demo has them) as sensor_msgs/JointState named panda_joint1..7,
    each with its header stamp and a bag receive time `receive_latency` seconds later.
    topics and frame_ids override DEFAULT_TOPICS and DEFAULT_FRAME_IDS per field.
    compression: None, or "lz4" / "bz2" chunk compression of a ROS1 bag. The JSON sidecar
    beside the bag (see `sidecar_path`) holds demo.sidecar and each topic's digest
    (io/rosbag/digest.py), with which the loader tells a damaged copy.
    Atomic: on failure neither the bag nor the sidecar is left behind. Returns the path.
    """
    path = Path(path)
    _check_target(path, storage, compression)
    topics = {**DEFAULT_TOPICS, **(topics or {})}
    frame_ids = {**DEFAULT_FRAME_IDS, **(frame_ids or {})}
    typestore = get_typestore(Stores.ROS1_NOETIC if storage == "ros1" else Stores.ROS2_HUMBLE)
    records = _records(demo, typestore, topics, frame_ids, receive_latency)
    sidecar = sidecar_text({**(demo.sidecar or {}), SIDECAR_KEY: record_digests(records)})
    if storage == "ros1":
        with atomic_path(path) as tmp:
            tmp.unlink()  # rosbags' writer creates the file itself
            writer = Ros1Writer(tmp)
            if compression:
                writer.set_compression(Ros1Writer.CompressionFormat[compression.upper()])
            _write(writer, records, typestore, typestore.serialize_ros1)
            write_sidecar_text(path, sidecar)
    else:
        with _atomic_folder(path) as tmp:
            writer = Ros2Writer(tmp, version=_ROS2_VERSION, storage_plugin=_ROS2_PLUGINS[storage])
            _write(writer, records, typestore, typestore.serialize_cdr)
            write_sidecar_text(path, sidecar)
    return path


def _check_target(path, storage, compression):
    if storage not in STORAGES:
        raise ConfigError(f"{path}: unknown bag storage {storage!r}; expected one of {', '.join(STORAGES)}")
    if compression is not None and (storage != "ros1" or compression not in ROS1_COMPRESSIONS):
        raise ConfigError(f"{path}: compression {compression!r} is not available for {storage} bags; "
                          f"expected None, or for ros1 one of {', '.join(ROS1_COMPRESSIONS)}")
    if (storage == "ros1") != (path.suffix == ".bag"):
        raise ConfigError(f"{path}: a {storage} bag must be written to "
                          f"{'a .bag file' if storage == 'ros1' else 'a folder name without .bag'}")


@contextlib.contextmanager
def _atomic_folder(target):
    """Like atomic_path, for a ROS2 bag folder: yields a staging path named like the target."""
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        yield staging / target.name
        if target.exists():
            os.replace(target, staging / "replaced")
        os.replace(staging / target.name, target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _records(demo, typestore, topics, frame_ids, receive_latency):
    """[(receive_ns, field, message)] for every message of the demo, in receive order."""
    types = typestore.types
    ros1 = "seq" in dict(typestore.fielddefs["std_msgs/msg/Header"][1])

    def headers(field, t):
        stamps = ns_from_seconds(t)
        for seq, ns in enumerate(stamps.tolist()):
            stamp = types["builtin_interfaces/msg/Time"](sec=ns // NS_PER_S, nanosec=ns % NS_PER_S)
            extra = {"seq": seq} if ros1 else {}
            yield types["std_msgs/msg/Header"](stamp=stamp, frame_id=frame_ids[field], **extra)

    def vector(name, v):
        return types[f"geometry_msgs/msg/{name}"](*v)

    records = []

    def add(field, t, messages):
        receive = ns_from_seconds(np.asarray(t) + receive_latency).tolist()
        records.extend(zip(receive, [field] * len(receive), messages))

    xyzw = quat_to_ros(demo.quat_BF).tolist()
    add("pose", demo.pose_t, [
        types[POSE_STAMPED](header=h, pose=types["geometry_msgs/msg/Pose"](
            position=vector("Point", p), orientation=vector("Quaternion", q)))
        for h, p, q in zip(headers("pose", demo.pose_t), demo.p_BF.tolist(), xyzw)])
    if len(demo.wrench_t):
        add("wrench", demo.wrench_t, [
            types[WRENCH_STAMPED](header=h, wrench=types["geometry_msgs/msg/Wrench"](
                force=vector("Vector3", w[:3]), torque=vector("Vector3", w[3:])))
            for h, w in zip(headers("wrench", demo.wrench_t), demo.F_S.tolist())])
    if demo.joints_t is not None and demo.q is not None:
        empty = np.empty(0)
        add("joints", demo.joints_t, [
            types[JOINT_STATE](header=h, name=list(JOINT_NAMES), position=np.asarray(q, dtype=float),
                               velocity=empty, effort=empty)
            for h, q in zip(headers("joints", demo.joints_t), demo.q)])
    records.sort(key=lambda r: r[0])
    return [(ns, field, topics[field], msg) for ns, field, msg in records]


_MSGTYPES = {"pose": POSE_STAMPED, "wrench": WRENCH_STAMPED, "joints": JOINT_STATE}


def record_digests(records):
    """{topic: digest} of the records as the reader will see them (the reader's own row functions)."""
    streams = {}
    for _, field, topic, msg in records:
        stamps, frames, rows = streams.setdefault(topic, ([], {}, []))
        for stamp, frame, row in ROWS[field](msg, _MSGTYPES[field]):
            frames.setdefault(frame, len(rows))
            stamps.append(stamp)
            rows.append(row)
    return {topic: stream_digest(*stream) for topic, stream in streams.items()}


def _write(writer, records, typestore, serialize):
    with writer:
        connections = {}
        for receive_ns, field, topic, msg in records:
            if field not in connections:
                connections[field] = writer.add_connection(topic, _MSGTYPES[field], typestore=typestore)
            writer.write(connections[field], receive_ns, serialize(msg, _MSGTYPES[field]))
