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
