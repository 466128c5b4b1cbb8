"""Helpers for bag tests: synthetic demonstrations, hand-made bags, the third-party recordings."""

from pathlib import Path

import numpy as np
from rosbags.rosbag1 import Writer as Ros1Writer
from rosbags.rosbag2 import StoragePlugin, Writer as Ros2Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from drake_lfd.preprocess.demonstration import Demonstration

REPO = Path(__file__).resolve().parents[2]

# A FrankaState of our own with the fields the reader uses (a real bag embeds the full
# definition; the reader only relies on these names and types).
FRANKA_STATE_MSG = """std_msgs/Header header
float64[7] q
float64[6] K_F_ext_hat_K
float64[16] O_T_EE
float64 time
"""


def make_demo(duration=2.0, pose_rate=100.0, wrench_rate=1000.0, t0=1000.0, seed=0, joints=True,
              wrench=True, sidecar=None):
    """A demonstration with random (but unit-quaternion) values at the rig's rates."""
    rng = np.random.default_rng(seed)
    pose_t = t0 + np.arange(0.0, duration, 1.0 / pose_rate)
    wrench_t = t0 + 0.0003 + np.arange(0.0, duration, 1.0 / wrench_rate)
    quat = rng.normal(size=(len(pose_t), 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    return Demonstration(
        pose_t=pose_t, p_BF=rng.normal(scale=0.5, size=(len(pose_t), 3)), quat_BF=quat,
        wrench_t=wrench_t if wrench else np.empty(0),
        F_S=rng.normal(scale=5.0, size=(len(wrench_t), 6)) if wrench else np.empty((0, 6)),
        joints_t=pose_t + 0.0001 if joints else None,
        q=rng.uniform(-2.0, 2.0, size=(len(pose_t), 7)) if joints else None,
        sidecar=sidecar)


def typestore_with_franka(store):
    typestore = get_typestore(store)
    typestore.register(get_types_from_msg(FRANKA_STATE_MSG, "franka_msgs/msg/FrankaState"))
    return typestore


def write_raw_bag(path, records, store=Stores.ROS1_NOETIC, storage=None):
    """Writes [(topic, msgtype, receive_ns, message)] as given (any order, any type) with rosbags.

    store ROS1_NOETIC writes a ROS1 .bag; a ROS2 store writes a folder with `storage`
    ("sqlite3" or "mcap"). FrankaState is registered in the typestore either way.
    """
    typestore = typestore_with_franka(store)
    ros1 = store == Stores.ROS1_NOETIC
    if ros1:
        writer, serialize = Ros1Writer(path), typestore.serialize_ros1
    else:
        plugin = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}[storage]
        writer, serialize = Ros2Writer(path, version=8, storage_plugin=plugin), typestore.serialize_cdr
    with writer:
        connections = {}
        for topic, msgtype, receive_ns, msg in records:
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=typestore)
            writer.write(connections[topic], receive_ns, serialize(msg, msgtype))
    return path


class Messages:
    """Builds ROS messages of one typestore (ROS1 headers carry a seq)."""

    def __init__(self, store=Stores.ROS1_NOETIC):
        self.store = store
        self.types = typestore_with_franka(store).types

    def header(self, ns, frame_id="panda_link0"):
        stamp = self.types["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9)
        extra = {"seq": 0} if self.store == Stores.ROS1_NOETIC else {}
        return self.types["std_msgs/msg/Header"](stamp=stamp, frame_id=frame_id, **extra)

    def pose(self, p, xyzw):
        t = self.types
        return t["geometry_msgs/msg/Pose"](position=t["geometry_msgs/msg/Point"](*p),
                                           orientation=t["geometry_msgs/msg/Quaternion"](*xyzw))

    def pose_stamped(self, ns, p, xyzw):
        return self.types["geometry_msgs/msg/PoseStamped"](header=self.header(ns), pose=self.pose(p, xyzw))

    def wrench_stamped(self, ns, w):
        t = self.types
        return t["geometry_msgs/msg/WrenchStamped"](
            header=self.header(ns, "ft_sensor"),
            wrench=t["geometry_msgs/msg/Wrench"](force=t["geometry_msgs/msg/Vector3"](*w[:3]),
                                                 torque=t["geometry_msgs/msg/Vector3"](*w[3:])))

    def joint_state(self, ns, names, positions):
        empty = np.empty(0)
        return self.types["sensor_msgs/msg/JointState"](
            header=self.header(ns, ""), name=list(names), position=np.asarray(positions, dtype=float),
            velocity=empty, effort=empty)

    def franka_state(self, ns, q, wrench, O_T_EE):
        return self.types["franka_msgs/msg/FrankaState"](
            header=self.header(ns, ""), q=np.asarray(q, dtype=float),
            K_F_ext_hat_K=np.asarray(wrench, dtype=float), O_T_EE=np.asarray(O_T_EE, dtype=float),
            time=ns * 1e-9)


def stream_records(msgs, n, rate, topic_kinds, t0_ns=1_000 * 10**9, values=None):
    """Pose + wrench records at `rate`: [(topic, msgtype, receive_ns, msg)], stamps = receive times."""
    rng = np.random.default_rng(1)
    records = []
    for i in range(n):
        ns = t0_ns + int(i * 1e9 / rate)
        if "pose" in topic_kinds:
            records.append(("/franka/flange_pose", "geometry_msgs/msg/PoseStamped", ns,
                            msgs.pose_stamped(ns, rng.normal(size=3), (0.0, 0.0, 0.0, 1.0))))
        if "wrench" in topic_kinds:
            w = rng.normal(size=6) if values is None else values(i)
            records.append(("/ft_sensor/wrench", "geometry_msgs/msg/WrenchStamped", ns,
                            msgs.wrench_stamped(ns, w)))
    return records


def third_party_root():
    """The third-party recordings committed with the tests (README.md, MANIFEST.tsv, LICENSE files)."""
    return REPO / "tests" / "data" / "third_party"
