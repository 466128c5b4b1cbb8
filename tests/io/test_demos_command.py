"""`drake-lfd demos info` on bags we wrote and on a broken one."""

import re

from bag_fixtures import make_demo
from drake_lfd.cli import main
from drake_lfd.io.rosbag.demo_bags import write_demo_bag


def test_info_lists_topics_rates_duration_and_fields(tmp_path, capsys):
    path = write_demo_bag(tmp_path / "demo_01.bag", make_demo(duration=2.0, sidecar={"object": "book"}))
    assert main(["demos", "info", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"path:      {path}" in out
    assert "storage:   ros1" in out
    assert "duration:  1.999 s" in out  # first pose at 0, last wrench at 1.9993 s
    assert re.search(r"/franka/flange_pose\s+geometry_msgs/msg/PoseStamped\s+200 msgs\s+100\.00 Hz", out)
    assert re.search(r"/ft_sensor/wrench\s+geometry_msgs/msg/WrenchStamped\s+2000 msgs\s+1000\.00 Hz", out)
    assert re.search(r"/joint_states\s+sensor_msgs/msg/JointState\s+200 msgs", out)
    assert "  wrench  /ft_sensor/wrench (geometry_msgs/msg/WrenchStamped)" in out
    assert f"sidecar:   {tmp_path / 'demo_01.bag.json'}" in out


def test_info_says_which_fields_are_missing_and_continues_past_errors(tmp_path, capsys):
    pose_only = write_demo_bag(tmp_path / "pose", make_demo(wrench=False, joints=False), storage="mcap")
    empty = tmp_path / "empty.bag"
    empty.write_bytes(b"")
    assert main(["demos", "info", str(empty), str(pose_only), "--topic", "joints="]) == 2
    captured = capsys.readouterr()
    assert "empty.bag: empty file (0 bytes)" in captured.err
    assert "storage:   ros2 mcap" in captured.out
    assert "  wrench  no wrench topic (expected a geometry_msgs/msg/WrenchStamped" in captured.out
    assert "  joints  not read" in captured.out


def test_bad_topic_option_is_one_line_error(tmp_path, capsys):
    path = write_demo_bag(tmp_path / "d.bag", make_demo())
    assert main(["demos", "info", str(path), "--topic", "pose"]) == 2
    assert "expected FIELD=TOPIC" in capsys.readouterr().err


def test_info_reports_stamps_and_the_rig_check(tmp_path, capsys):
    """Backwards stamps, a gap and the jitter per demo field; the load check against our rig and
    against a rig file that names the recording's frames."""
    import dataclasses

    from rosbags.typesys import Stores, get_typestore

    from drake_lfd.io.rosbag import writer
    from drake_lfd.preprocess.synthetic import synthetic_demonstration

    demo = synthetic_demonstration(seed=1)
    wrench_t = demo.wrench_t.copy()
    wrench_t[3000:] += 0.5  # a 0.5 s gap: 500 wrench periods
    demo = dataclasses.replace(demo, wrench_t=wrench_t)
    typestore = get_typestore(Stores.ROS1_NOETIC)
    records = writer._records(demo, typestore, writer.DEFAULT_TOPICS, {**writer.DEFAULT_FRAME_IDS, "pose": "world"},
                              writer.RECEIVE_LATENCY)
    a, b = [i for i, r in enumerate(records) if r[1] == "pose"][20:22]
    records[a][3].header, records[b][3].header = records[b][3].header, records[a][3].header
    path = tmp_path / "other.bag"
    writer._write(writer.Ros1Writer(path), records, typestore, typestore.serialize_ros1)
    assert main(["demos", "info", str(path)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"  pose    \d+ stamps, 100\.00 Hz mean .* 1 backwards, 0 duplicate\(s\), 0 gap\(s\) > 25 intervals", out)
    assert re.search(r"  wrench  \d+ stamps, .* longest interval 501\.0 ms; 0 backwards, 0 duplicate\(s\), 1 gap\(s\)", out)
    assert ("check:     refused: topic /franka/flange_pose: frame id 'world', but the rig expects 'panda_link0' "
            "(its pose_frame_id)") in out
    rig = tmp_path / "rig.yaml"
    rig.write_text("pose_frame_id: world\nmax_stamp_gap_periods: 1000\n")
    assert main(["demos", "info", str(path), "--rig", str(rig)]) == 0
    assert "check:     loads; no digest" in capsys.readouterr().out
