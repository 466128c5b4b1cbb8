"""A recording checked against its rig (robot/rig_description.py): frame ids, the sensor's range,
plausible motion and stamp gaps, each refused in one error naming file, topic and message."""

import dataclasses

import numpy as np
import pytest

from bag_fixtures import Messages, write_raw_bag
from drake_lfd.errors import DemoFormatError
from drake_lfd.io.rosbag.demo_bags import load_demonstration, write_demo_bag
from drake_lfd.preprocess.synthetic import synthetic_demonstration
from drake_lfd.robot.rig_description import DEFAULT_RIG


@pytest.fixture(scope="module")
def clean():
    return synthetic_demonstration(seed=4)


def _bag(tmp_path, demo, **kwargs):
    return write_demo_bag(tmp_path / "d.bag", demo, **kwargs)


def test_a_plausible_recording_of_our_rig_passes(tmp_path, clean):
    loaded = load_demonstration(_bag(tmp_path, clean), rig=DEFAULT_RIG)
    assert np.array_equal(loaded.F_S, clean.F_S)


@pytest.mark.parametrize("field, frame, message", [
    ("pose", "world", r"topic /franka/flange_pose: frame id 'world', but the rig expects 'panda_link0' \(its pose_frame_id\)"),
    ("wrench", "gamma", r"topic /ft_sensor/wrench: frame id 'gamma', but the rig expects 'ft_sensor' \(its wrench_frame_id\)"),
])
def test_another_rigs_frame_ids_are_refused_unless_described(tmp_path, clean, field, frame, message):
    path = _bag(tmp_path, clean, frame_ids={field: frame})
    with pytest.raises(DemoFormatError, match=rf"d\.bag: {message}; describe the recording's rig with --rig FILE"):
        load_demonstration(path, rig=DEFAULT_RIG)
    assert load_demonstration(path).source["frame_ids"][field] == frame  # no rig, no check
    described = dataclasses.replace(DEFAULT_RIG, **{f"{field}_frame_id": frame})
    assert load_demonstration(path, rig=described).source["frame_ids"][field] == frame


def _transform_bag(path, parent_child_per_message, n=150):
    """TransformStamped poses at 100 Hz (slow, plausible motion) and WrenchStamped beside them."""
    msgs = Messages()
    t = msgs.types
    records = []
    for i in range(n):
        ns = 1_000 * 10**9 + i * 10**7
        parent, child = parent_child_per_message(i)
        transform = t["geometry_msgs/msg/Transform"](
            translation=t["geometry_msgs/msg/Vector3"](0.5 + 0.001 * i, 0.0, 0.4),
            rotation=t["geometry_msgs/msg/Quaternion"](0.0, 0.0, 0.0, 1.0))
        records.append(("/arm/flange", "geometry_msgs/msg/TransformStamped", ns,
                        t["geometry_msgs/msg/TransformStamped"](header=msgs.header(ns, parent), child_frame_id=child,
                                                                transform=transform)))
        records.append(("/ft_sensor/wrench", "geometry_msgs/msg/WrenchStamped", ns + 1000,
                        msgs.wrench_stamped(ns + 1000, np.zeros(6))))
    return write_raw_bag(path, records)


def test_an_inverted_transform_is_named(tmp_path):
    path = _transform_bag(tmp_path / "inverted.bag", lambda i: ("panda_link8", "panda_link0"))
    with pytest.raises(DemoFormatError, match=r"inverted\.bag: topic /arm/flange: the pose is of 'panda_link0' in "
                                              r"'panda_link8'; the rig expects 'panda_link8' in 'panda_link0': "
                                              r"parent and child look inverted"):
        load_demonstration(path, rig=DEFAULT_RIG)
    right = _transform_bag(tmp_path / "right.bag", lambda i: ("panda_link0", "panda_link8"))
    assert load_demonstration(right, rig=DEFAULT_RIG).source["frame_ids"]["pose"] == "panda_link0"


def test_a_frame_id_that_changes_mid_recording_is_refused(tmp_path):
    path = _transform_bag(tmp_path / "changes.bag",
                          lambda i: ("panda_link0", "panda_link8" if i < 70 else "panda_hand"))
    with pytest.raises(DemoFormatError, match=r"changes\.bag: topic /arm/flange: the frame id changes from "
                                              r"'panda_link0' -> 'panda_link8' to 'panda_link0' -> 'panda_hand' at "
                                              r"message #70"):
        load_demonstration(path, rig=DEFAULT_RIG)


def _set(field, index, value):
    def edit(demo):
        array = np.array(getattr(demo, field))
        array[index] = value
        return dataclasses.replace(demo, **{field: array})
    return edit


@pytest.mark.parametrize("edit, message", [
    # One bit flipped in a force sample: beyond the sensor's range.
    (_set("F_S", (1234, 2), -3e154), r"topic /ft_sensor/wrench field wrench: 1 reading\(s\) beyond the sensor's range "
                                     r".* Fz = -3e\+154, at message #1234 \(t="),
    # A flipped position (0.6 m -> 1e-157 m): a step out and one back, faster than the rig moves.
    (_set("p_BF", (321, 0), 1e-157), r"topic /franka/flange_pose field position: 2 step\(s\) faster than the rig's "
                                     r"3 m/s .* at message #321 \(t=.*#322"),
    # A stamp 10^6 s late (received last, so the bag holds it last): one gap of ~10^6 s.
    (_set("pose_t", 300, 1e6 + 103.0), r"topic /franka/flange_pose: 1 stamp gap\(s\) longer than 25 median intervals "
                                       r"\(250\.0 ms\), the longest 999997 s before message #599"),
])
def test_a_damaged_sample_is_refused_naming_its_message(tmp_path, clean, edit, message):
    path = _bag(tmp_path, edit(clean))
    with pytest.raises(DemoFormatError, match=r"d\.bag: " + message):
        load_demonstration(path, rig=DEFAULT_RIG)
    load_demonstration(path)  # without a rig nothing says so
