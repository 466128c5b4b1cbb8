"""`drake-lfd preprocess` on recordings from another rig: named topics, backwards stamps sorted
on request, bad options and a skipped required field as one-line errors; an invalid recording
left out on request."""

import dataclasses

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from drake_lfd.cli import main
from drake_lfd.errors import DemoFormatError
from drake_lfd.io.dataset_file import load_dataset
from drake_lfd.io.rosbag import writer
from drake_lfd.io.rosbag.demo_bags import DEFAULT_FRAME_IDS, load_demonstration, write_demo_bag
from drake_lfd.preprocess.synthetic import synthetic_demonstrations

TOPICS = {"pose": "/arm/tool_pose", "wrench": "/wrist/ft", "joints": "/arm/joints"}


def write_with_swapped_pose_stamps(path, demo):
    """The demo as a bag whose pose messages 20 and 21 are received in order but carry each
    other's header stamps (a driver stamping out of order)."""
    typestore = get_typestore(Stores.ROS1_NOETIC)
    records = writer._records(demo, typestore, TOPICS, DEFAULT_FRAME_IDS, writer.RECEIVE_LATENCY)
    a, b = [i for i, r in enumerate(records) if r[1] == "pose"][20:22]
    records[a][3].header, records[b][3].header = records[b][3].header, records[a][3].header
    writer._write(writer.Ros1Writer(path), records, typestore, typestore.serialize_ros1)
    return path


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    """Three synthetic demos on another rig's topic names; the second stamped out of order."""
    folder = tmp_path_factory.mktemp("rig")
    paths = []
    for i, demo in enumerate(synthetic_demonstrations(n=3, seed=2)):
        path = folder / f"rig_{i}.bag"
        paths.append(str(write_with_swapped_pose_stamps(path, demo) if i == 1
                         else write_demo_bag(path, demo, topics=TOPICS)))
    return paths


def test_named_topics_and_sorted_stamps_preprocess(recordings, tmp_path, capsys):
    out = tmp_path / "d.npz"
    argv = ["preprocess", *recordings, "-o", str(out), "--topic", "pose=/arm/tool_pose", "--topic", "wrench=/wrist/ft"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "rig_1.bag" in err and "go backwards" in err and "--sort-stamps" in err and not out.exists()
    assert main(argv + ["--sort-stamps"]) == 0
    assert load_dataset(out).pose.shape[0] == 3


@pytest.mark.parametrize("option, message", [
    ("bogus=/x", "--topic 'bogus=/x': unknown field 'bogus'; expected one of pose, wrench, joints"),
    ("pose", "--topic 'pose': expected FIELD=TOPIC"),
    ("pose=/franka/flange_pose", "pose topic '/franka/flange_pose' is not in the bag"),
])
def test_bad_topic_options_are_one_line_errors(recordings, tmp_path, capsys, option, message):
    assert main(["preprocess", *recordings, "-o", str(tmp_path / "d.npz"), "--topic", option, "--sort-stamps"]) == 2
    # One error line of its own (the progress bar closes first).
    errors = [line for line in capsys.readouterr().err.splitlines() if "error:" in line]
    assert len(errors) == 1 and errors[0].startswith("drake-lfd preprocess: error: ") and message in errors[0]


def test_a_required_field_cannot_be_skipped(recordings):
    with pytest.raises(DemoFormatError, match=r"rig_0\.bag: topics: pose cannot be skipped"):
        load_demonstration(recordings[0], topics={"pose": None})
    assert load_demonstration(recordings[0], topics={"joints": None}).q is None


def test_a_bad_rig_file_is_one_line_error(recordings, tmp_path, capsys):
    rig = tmp_path / "rig.yaml"
    rig.write_text("pose_of: wrist\n")
    for path, message in ((tmp_path / "none.yaml", "none.yaml: no such rig description file"),
                          (rig, "rig.yaml: field 'pose_of' = 'wrist': expected one of ('flange', 'tool')")):
        assert main(["preprocess", *recordings, "-o", str(tmp_path / "d.npz"), "--rig", str(path)]) == 2
        errors = [line for line in capsys.readouterr().err.splitlines() if "error:" in line]
        assert len(errors) == 1 and message in errors[0]


def test_skip_invalid_leaves_out_a_recording_beyond_the_sensors_range_and_says_so(tmp_path, capsys):
    """A session with one demo whose impact saturated the sensor (teacher session 9's demo 11 read
    13.2 N*m against the Gamma's 10): refused as a whole by default; with --skip-invalid the rest
    are preprocessed and the dataset's header names the one left out and why."""
    demos = synthetic_demonstrations(n=4, seed=3)
    torque = np.array(demos[2].F_S)
    torque[800, 4] = 13.2
    demos[2] = dataclasses.replace(demos[2], F_S=torque)
    paths = [str(write_demo_bag(tmp_path / f"demo_{i}.bag", demo)) for i, demo in enumerate(demos)]
    out = tmp_path / "d.npz"
    assert main(["preprocess", *paths, "-o", str(out)]) == 2
    assert "demo_2.bag" in capsys.readouterr().err and not out.exists()
    assert main(["preprocess", *paths, "-o", str(out), "--skip-invalid"]) == 0
    err = capsys.readouterr().err
    assert "skipped a recording" in err and "demo_2.bag" in err and "Ty = 13.2" in err
    dataset = load_dataset(out)
    assert dataset.pose.shape[0] == 3 and dataset.header["demo_names"] == ["demo_0", "demo_1", "demo_3"]
    [skipped] = dataset.header["skipped_recordings"]
    assert skipped["path"] == paths[2] and "beyond the sensor's range" in skipped["error"]
