"""Reading bags other people recorded with other tools (tests/data/third_party, see its README.md).

Expected counts come from the files' own metadata.yaml, the README and `rosbag info`-style
facts stated there, not from our reader.
"""

import numpy as np
import pytest

from drake_lfd.errors import DemoFormatError
from drake_lfd.io.rosbag.info import inspect_bag
from drake_lfd.io.rosbag.demo_bags import load_demonstration

INVARIANTS = "invariants_py_ros"
FOXGLOVE = "formats/ros1_foxglove_rosbag"
ROSBAG2 = "formats/rosbag2"


@pytest.mark.parametrize("name,count", [("demo.bag", 1740), ("example_pose_data.bag", 1178)])
def test_pose_without_header(third_party, name, count):
    demo = load_demonstration(third_party / INVARIANTS / name, require_wrench=False)
    assert demo.p_BF.shape == (count, 3)
    np.testing.assert_allclose(np.linalg.norm(demo.quat_BF, axis=1), 1.0, atol=1e-9)
    assert demo.source["stamps"]["pose"] == "receive time (message has no header)"
    assert demo.F_S.shape == (0, 6) and demo.joints_t is None


def test_demo_bag_rate_and_duration(third_party):
    demo = load_demonstration(third_party / INVARIANTS / "demo.bag", require_wrench=False)
    span = demo.pose_t[-1] - demo.pose_t[0]
    assert span == pytest.approx(29.15, abs=0.01)            # README: ~29 s
    assert (len(demo.pose_t) - 1) / span == pytest.approx(60, abs=1)  # README: ~60 Hz


def test_pose_stamped_uses_header_stamps(third_party):
    demo = load_demonstration(third_party / INVARIANTS / "forced_gestures_pose_stamped.bag",
                              require_wrench=False)
    assert len(demo.pose_t) == 748
    assert demo.source["stamps"]["pose"] == "header"
    assert 0.0 < demo.pose_t[0] < 0.002                      # README: stamps start at 0.001 s


def test_missing_wrench_names_the_topics_present(third_party):
    with pytest.raises(DemoFormatError, match=r"demo\.bag: no wrench topic .*the bag has pose_data "
                                              r"\(geometry_msgs/msg/Pose\)"):
        load_demonstration(third_party / INVARIANTS / "demo.bag")


def test_messages_packed_into_40_ms_are_too_short(third_party):
    with pytest.raises(DemoFormatError, match=r"geforceerd_trial1_pose\.bag: topic pose_data: 747 "
                                              r"messages span 0\.0396 s by their receive times"):
        load_demonstration(third_party / INVARIANTS / "geforceerd_trial1_pose.bag", require_wrench=False)


def test_ros1_compressions_give_identical_arrays(third_party):
    loaded = [load_demonstration(third_party / FOXGLOVE / name, topics={"pose": "/tf"},
                                 pose_frame="turtle1", require_wrench=False)
              for name in ("example.bag", "example-bz2.bag", "example-lz4.bag")]
    assert len(loaded[0].pose_t) == 1344
    for other in loaded[1:]:
        np.testing.assert_array_equal(other.pose_t, loaded[0].pose_t)
        np.testing.assert_array_equal(other.p_BF, loaded[0].p_BF)
        np.testing.assert_array_equal(other.quat_BF, loaded[0].quat_BF)
    assert loaded[0].source["frame_ids"]["pose"] == "world"
    counts = [sum(t.read for t in inspect_bag(third_party / FOXGLOVE / name).topics)
              for name in ("example.bag", "example-bz2.bag", "example-lz4.bag")]
    assert counts == [8647] * 3                              # README: 8,647 messages


def test_tf_topic_needs_a_child_frame(third_party):
    with pytest.raises(DemoFormatError, match="is a TF topic; pass pose_frame"):
        load_demonstration(third_party / FOXGLOVE / "example.bag", topics={"pose": "/tf"},
                           require_wrench=False)
    with pytest.raises(DemoFormatError, match="no transform to child frame 'panda_link8'"):
        load_demonstration(third_party / FOXGLOVE / "example.bag", topics={"pose": "/tf"},
                           pose_frame="panda_link8", require_wrench=False)


@pytest.mark.parametrize("path,message", [
    (f"{FOXGLOVE}/empty-file.bag", r"empty-file\.bag: empty file \(0 bytes\)"),
    (f"{FOXGLOVE}/no-messages.bag", r"no-messages\.bag: the bag holds no messages"),
    (f"{ROSBAG2}/ros2bag__empty_bag", r"ros2bag__empty_bag: the bag holds no messages"),
    (f"{ROSBAG2}/rosbag2_py__sqlite3_reindex_test_bags_multiple_files",
     r"split ROS2 bag without metadata\.yaml \(3 storage files"),
    (f"{ROSBAG2}/rosbag2_tests__sqlite3_wrong_rmw_test",
     r"wrong_rmw_test: cannot read the bag: .*Serialization format \{'wrong_format'\} is not supported"),
    (f"{ROSBAG2}/rosbag2_tests__mcap_bag_with_topics_and_service_events",
     r"service_events: cannot read the bag: "),
    (f"{ROSBAG2}/rosbag2_py__mcap_talker", r"mcap_talker: no pose topic .*/topic \(std_msgs/msg/String\)"),
])
def test_clear_errors(third_party, path, message):
    with pytest.raises(DemoFormatError, match=message):
        load_demonstration(third_party / path)


@pytest.mark.parametrize("folder,expected_storage", [
    ("rosbag2_tests__sqlite3_cdr_test", "ros2 sqlite3"),
    ("rosbag2_tests__mcap_cdr_test", "ros2 mcap"),
    ("rosbag2_tests__reindex_file_compression", "ros2 sqlite3 (zstd file compression)"),
    ("rosbag2_tests__reindex_message_compression", "ros2 sqlite3 (zstd message compression)"),
    ("rosbag2_py__mcap_wbag", "ros2 mcap"),
])
def test_ros2_folders_read_every_message_metadata_lists(third_party, folder, expected_storage):
    yaml = pytest.importorskip("yaml")
    meta = yaml.safe_load((third_party / ROSBAG2 / folder / "metadata.yaml").read_text())
    expected = {t["topic_metadata"]["name"]: t["message_count"]
                for t in meta["rosbag2_bagfile_information"]["topics_with_message_count"]}
    summary = inspect_bag(third_party / ROSBAG2 / folder)
    assert summary.storage == expected_storage
    assert {t.topic: t.read for t in summary.topics} == expected
    assert not summary.notes


@pytest.mark.parametrize("folder", ["rosbag2_py__sqlite3_talker", "rosbag2_py__mcap_talker"])
def test_qos_mismatch_is_detected_and_read_from_the_storage_file(third_party, folder):
    """rosbags yields nothing from these folders; we notice, say so, and read the file directly."""
    summary = inspect_bag(third_party / ROSBAG2 / folder)
    assert {t.topic: t.read for t in summary.topics}["/topic"] == 10   # metadata.yaml: 10
    assert "QoS does not match" in summary.notes[0]
    assert summary.storage.endswith("storage files read directly")


def test_single_storage_files_open_directly(third_party):
    summary = inspect_bag(third_party / ROSBAG2 / "rosbag2_py__sqlite3_reindex_test_bags_multiple_files"
                          / "multiple_files_0.db3")
    assert summary.storage == "ros2 sqlite3 file"
    assert [(t.topic, t.msgtype, t.read) for t in summary.topics] == [("/chatter", "std_msgs/msg/String",
                                                                      1324)]
    mcap = inspect_bag(third_party / ROSBAG2 / "rosbag2_py__mcap_talker" / "talker.mcap")
    assert {t.topic: t.read for t in mcap.topics} == {"/parameter_events": 0, "/rosout": 10, "/topic": 10}
