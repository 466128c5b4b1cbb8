"""write_demo_bag -> load_demonstration, checked against rosbags' own reading of the written file."""

import json

import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores

from bag_fixtures import Messages, make_demo, write_raw_bag
from drake_lfd.errors import ConfigError, DemoFormatError
from drake_lfd.io.rosbag.demo_bags import DEFAULT_TOPICS, load_demonstration, sidecar_path, write_demo_bag

STORAGES = [("ros1", "demo.bag"), ("sqlite3", "demo"), ("mcap", "demo")]


@pytest.mark.parametrize("storage,name", STORAGES)
def test_round_trip_keeps_values_and_stamps(tmp_path, storage, name):
    demo = make_demo(sidecar={"object": "book", "seed": np.int64(7), "phases": np.array([1.5, 3.0])})
    path = write_demo_bag(tmp_path / name, demo, storage=storage)
    back = load_demonstration(path)
    # Float64 values go through the bag untouched; stamps through integer nanoseconds.
    np.testing.assert_array_equal(back.p_BF, demo.p_BF)
    np.testing.assert_array_equal(back.quat_BF, demo.quat_BF)
    np.testing.assert_array_equal(back.F_S, demo.F_S)
    np.testing.assert_array_equal(back.q, demo.q)
    for read, written in [(back.pose_t, demo.pose_t), (back.wrench_t, demo.wrench_t),
                          (back.joints_t, demo.joints_t)]:
        assert np.max(np.abs(read - written)) <= 1e-9
    assert back.sidecar == {"object": "book", "seed": 7, "phases": [1.5, 3.0]}
    assert back.source["topics"] == DEFAULT_TOPICS
    assert back.source["frame_ids"]["pose"] == "panda_link0"
    assert back.source["frame_ids"]["wrench"] == "ft_sensor"


@pytest.mark.parametrize("storage,name", STORAGES)
def test_written_bag_reads_as_a_rig_recording_with_rosbags(tmp_path, storage, name):
    """Independent check with rosbags alone: ROS quaternion order, header stamps, receive times."""
    demo = make_demo(duration=1.2)
    path = write_demo_bag(tmp_path / name, demo, storage=storage, receive_latency=0.002)
    seen = {}
    with AnyReader([path]) as reader:
        for connection, receive_ns, raw in reader.messages():
            msg = reader.deserialize(raw, connection.msgtype)
            seen.setdefault(connection.topic, []).append((connection.msgtype, receive_ns, msg))
    pose_type, receive_ns, first_pose = seen["/franka/flange_pose"][0]
    assert pose_type == "geometry_msgs/msg/PoseStamped"
    o = first_pose.pose.orientation
    np.testing.assert_array_equal([o.w, o.x, o.y, o.z], demo.quat_BF[0])
    stamp_ns = first_pose.header.stamp.sec * 10**9 + first_pose.header.stamp.nanosec
    assert stamp_ns == round(demo.pose_t[0] * 1e9)
    assert receive_ns - stamp_ns == 2_000_000
    wrenches = seen["/ft_sensor/wrench"]
    assert len(wrenches) == len(demo.wrench_t)
    assert wrenches[0][0] == "geometry_msgs/msg/WrenchStamped"
    assert wrenches[0][2].header.frame_id == "ft_sensor"
    assert wrenches[3][2].wrench.torque.y == demo.F_S[3, 4]
    joints = seen["/joint_states"][0][2]
    assert list(joints.name) == [f"panda_joint{i}" for i in range(1, 8)]
    receive_order = [r for msgs in seen.values() for _, r, _ in msgs]
    assert len(receive_order) == len(demo.pose_t) + len(demo.wrench_t) + len(demo.joints_t)


def test_pose_only_demo_writes_no_wrench_topic_and_reads_back_only_when_optional(tmp_path):
    demo = make_demo(wrench=False, joints=False)
    path = write_demo_bag(tmp_path / "pose_only.bag", demo)
    back = load_demonstration(path, require_wrench=False)
    assert back.F_S.shape == (0, 6) and back.q is None
    np.testing.assert_array_equal(back.p_BF, demo.p_BF)
    with pytest.raises(DemoFormatError, match="no wrench topic.*/franka/flange_pose"):
        load_demonstration(path)


def test_custom_topics_and_frame_ids(tmp_path, demo):
    topics = {"pose": "/rig/pose", "wrench": "/rig/ft"}
    path = write_demo_bag(tmp_path / "d.bag", demo, topics=topics, frame_ids={"wrench": "gamma"})
    back = load_demonstration(path, topics=topics)
    assert back.source["topics"]["wrench"] == "/rig/ft"
    assert back.source["frame_ids"]["wrench"] == "gamma"
    # Auto-detection finds them too: one topic of each kind.
    assert load_demonstration(path).source["topics"]["pose"] == "/rig/pose"


@pytest.mark.parametrize("storage,name", STORAGES)
def test_failed_write_leaves_nothing_and_keeps_the_old_bag(tmp_path, monkeypatch, storage, name):
    old = write_demo_bag(tmp_path / name, make_demo(seed=1, sidecar={"run": 1}), storage=storage)

    def fail(*args):
        raise OSError("disk full")

    monkeypatch.setattr("drake_lfd.io.rosbag.writer.write_sidecar_text", fail)
    with pytest.raises(OSError, match="disk full"):
        write_demo_bag(tmp_path / name, make_demo(seed=2, sidecar={"run": 2}), storage=storage)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([name, sidecar_path(old).name])
    back = load_demonstration(old)
    np.testing.assert_array_equal(back.p_BF, make_demo(seed=1).p_BF)
    assert back.sidecar == {"run": 1}


@pytest.mark.parametrize("storage,name", STORAGES[1:])
def test_overwriting_a_ros2_folder_replaces_it(tmp_path, storage, name):
    write_demo_bag(tmp_path / name, make_demo(seed=1), storage=storage)
    write_demo_bag(tmp_path / name, make_demo(seed=2), storage=storage)
    np.testing.assert_array_equal(load_demonstration(tmp_path / name).p_BF, make_demo(seed=2).p_BF)
    # The folder and its sidecar (every bag we write has one: its data's digest).
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([name, sidecar_path(tmp_path / name).name])


def test_bad_storage_or_suffix_is_a_config_error(tmp_path, demo):
    with pytest.raises(ConfigError, match="unknown bag storage 'hdf5'"):
        write_demo_bag(tmp_path / "d.bag", demo, storage="hdf5")
    with pytest.raises(ConfigError, match="must be written to a .bag file"):
        write_demo_bag(tmp_path / "d", demo, storage="ros1")
    assert list(tmp_path.iterdir()) == []


def test_sidecar_that_is_not_an_object_is_rejected(tmp_path, demo):
    path = write_demo_bag(tmp_path / "d.bag", demo)
    sidecar_path(path).write_text(json.dumps([1, 2]))
    with pytest.raises(DemoFormatError, match=r"d\.bag\.json: sidecar .* must hold a JSON object"):
        load_demonstration(path)


@pytest.mark.parametrize("store,storage,name", [(Stores.ROS1_NOETIC, None, "f.bag"),
                                                (Stores.ROS2_HUMBLE, "mcap", "f"),
                                                (Stores.ROS2_HUMBLE, "sqlite3", "f")])
def test_franka_state_gives_pose_wrench_and_joints(tmp_path, store, storage, name):
    """FrankaState from the bag's embedded definition; O_T_EE is column-major."""
    from scipy.spatial.transform import Rotation
    msgs = Messages(store)
    rotations = Rotation.random(150, random_state=3)
    records = []
    for i, R in enumerate(rotations):
        X = np.eye(4)
        X[:3, :3] = R.as_matrix()
        X[:3, 3] = [0.3 + i * 1e-3, -0.1, 0.5]
        ns = 5 * 10**9 + i * 10_000_000
        records.append(("/franka_state_controller/franka_states", "franka_msgs/msg/FrankaState", ns,
                        msgs.franka_state(ns, np.full(7, i * 0.01), np.arange(6.0) + i,
                                          X.flatten(order="F"))))
    path = write_raw_bag(tmp_path / name, records, store=store, storage=storage)
    back = load_demonstration(path)
    xyzw = rotations.as_quat()
    expected = np.column_stack([xyzw[:, 3], xyzw[:, :3]])
    # Same rotation, up to the quaternion's sign.
    np.testing.assert_allclose(np.abs(np.sum(back.quat_BF * expected, axis=1)), 1.0, atol=1e-12)
    np.testing.assert_allclose(back.p_BF[:, 0], 0.3 + np.arange(150) * 1e-3, atol=1e-15)
    np.testing.assert_array_equal(back.F_S[10], np.arange(6.0) + 10)
    np.testing.assert_array_equal(back.q[20], np.full(7, 0.2))
    assert back.source["message_types"]["wrench"] == "franka_msgs/msg/FrankaState"
