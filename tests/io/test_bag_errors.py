"""Every bad bag gives one DemoFormatError that names the file and says what is wrong."""

import numpy as np
import pytest

from bag_fixtures import make_demo, stream_records, write_raw_bag
from drake_lfd.errors import DemoFormatError
from drake_lfd.io.rosbag.demo_bags import load_demonstration, write_demo_bag


def test_nan_values_are_counted_and_located(tmp_path, messages):
    def wrench(i):
        return [np.nan, 0, 0, 0, np.inf, 0] if i in (40, 41) else np.ones(6)
    path = write_raw_bag(tmp_path / "nan.bag", stream_records(messages, 150, 100.0, ("pose", "wrench"),
                                                             values=wrench))
    with pytest.raises(DemoFormatError) as info:
        load_demonstration(path)
    text = str(info.value)
    assert "nan.bag" in text and "/ft_sensor/wrench" in text
    assert "4 non-finite value(s)" in text and "in 2 message(s)" in text and "#40" in text


def test_nan_in_pose_is_rejected(tmp_path):
    demo = make_demo()
    demo.p_BF[5, 1] = np.nan
    path = write_demo_bag(tmp_path / "d.bag", demo)
    with pytest.raises(DemoFormatError, match=r"/franka/flange_pose field position: 1 non-finite"):
        load_demonstration(path)


def test_backwards_stamps_are_rejected_or_sorted(tmp_path, messages):
    records = stream_records(messages, 150, 100.0, ("pose", "wrench"))
    # Two pose messages whose header stamps are swapped (received in order, stamped out of order).
    (a, b) = [i for i, r in enumerate(records) if r[0] == "/franka/flange_pose"][20:22]
    stamp_a, stamp_b = records[a][3].header.stamp, records[b][3].header.stamp
    records[a][3].header.stamp, records[b][3].header.stamp = stamp_b, stamp_a
    path = write_raw_bag(tmp_path / "back.bag", records)
    with pytest.raises(DemoFormatError, match=r"back\.bag: topic /franka/flange_pose: 1 timestamp\(s\) "
                                              r"go backwards.*sort_stamps=True"):
        load_demonstration(path)
    demo = load_demonstration(path, sort_stamps=True)
    assert np.all(np.diff(demo.pose_t) > 0)
    assert len(demo.pose_t) == 150


def test_duplicate_stamps_are_rejected(tmp_path):
    demo = make_demo()
    demo.wrench_t[7:10] = demo.wrench_t[6]
    path = write_demo_bag(tmp_path / "dup.bag", demo)
    with pytest.raises(DemoFormatError, match=r"dup\.bag: topic /ft_sensor/wrench: 3 duplicate timestamp"):
        load_demonstration(path, sort_stamps=True)


def test_too_short_recording(tmp_path):
    path = write_demo_bag(tmp_path / "short.bag", make_demo(duration=0.5))
    with pytest.raises(DemoFormatError, match=r"short\.bag: topic /franka/flange_pose: 50 messages span "
                                              r"0\.4900 s.*min_duration=1\.0"):
        load_demonstration(path)
    assert len(load_demonstration(path, min_duration=0.3).pose_t) == 50


def test_wrong_message_type_on_the_configured_topic(tmp_path, demo):
    path = write_demo_bag(tmp_path / "d.bag", demo)
    with pytest.raises(DemoFormatError, match=r"d\.bag: pose topic '/ft_sensor/wrench' has message type "
                                              r"geometry_msgs/msg/WrenchStamped, which cannot give the pose"):
        load_demonstration(path, topics={"pose": "/ft_sensor/wrench"})


def test_missing_topics_list_what_the_bag_has(tmp_path, demo):
    path = write_demo_bag(tmp_path / "d.bag", demo)
    with pytest.raises(DemoFormatError, match=r"wrench topic '/netft/data' is not in the bag; it has "
                                              r"/franka/flange_pose \(geometry_msgs/msg/PoseStamped\)"):
        load_demonstration(path, topics={"wrench": "/netft/data"})
    with pytest.raises(DemoFormatError, match="unknown demonstration field"):
        load_demonstration(path, topics={"force": "/ft_sensor/wrench"})


def test_two_candidate_topics_are_ambiguous(tmp_path, messages):
    records = stream_records(messages, 150, 100.0, ("pose", "wrench"))
    records += [("/other/wrench", t, ns, m) for topic, t, ns, m in records if topic == "/ft_sensor/wrench"]
    # The default topic wins when present ...
    assert load_demonstration(write_raw_bag(tmp_path / "two.bag", records)).source["topics"]["wrench"] \
        == "/ft_sensor/wrench"
    # ... otherwise two topics of one kind are ambiguous.
    renamed = [("/rig/wrench" if r[0] == "/ft_sensor/wrench" else r[0], *r[1:]) for r in records]
    path = write_raw_bag(tmp_path / "two_b.bag", renamed)
    with pytest.raises(DemoFormatError, match=r"two_b\.bag: several topics could give the wrench: "
                                              r"/other/wrench, /rig/wrench"):
        load_demonstration(path)
    assert load_demonstration(path, topics={"wrench": "/rig/wrench"}).source["topics"]["wrench"] \
        == "/rig/wrench"


def test_joint_states_are_picked_by_name(tmp_path, messages):
    names = ["panda_finger_joint1"] + [f"panda_joint{i}" for i in (7, 6, 5, 4, 3, 2, 1)]
    records = stream_records(messages, 150, 100.0, ("pose", "wrench"))
    for i in range(150):
        ns = 1_000 * 10**9 + i * 10_000_000 + 1
        records.append(("/joint_states", "sensor_msgs/msg/JointState", ns,
                        messages.joint_state(ns, names, [0.04] + [7, 6, 5, 4, 3, 2, 1])))
    demo = load_demonstration(write_raw_bag(tmp_path / "j.bag", records))
    np.testing.assert_array_equal(demo.q[0], [1, 2, 3, 4, 5, 6, 7])


def test_pose_without_header_uses_receive_times(tmp_path, messages):
    records = [("pose_data", "geometry_msgs/msg/Pose", 7 * 10**9 + i * 16_666_667,
                messages.pose([i, 0, 0], [0, 0, 0, 1])) for i in range(120)]
    demo = load_demonstration(write_raw_bag(tmp_path / "p.bag", records), require_wrench=False)
    assert demo.pose_t[1] - demo.pose_t[0] == pytest.approx(0.016666667, abs=1e-9)
    assert demo.source["stamps"]["pose"].startswith("receive time")


def test_not_a_bag(tmp_path):
    (tmp_path / "notes.txt").write_text("hello")
    with pytest.raises(DemoFormatError, match=r"notes\.txt: not a bag"):
        load_demonstration(tmp_path / "notes.txt")
    with pytest.raises(DemoFormatError, match="no such file or folder"):
        load_demonstration(tmp_path / "missing.bag")
    with pytest.raises(DemoFormatError, match="folder without metadata.yaml is not a ROS2 bag"):
        load_demonstration(tmp_path)
