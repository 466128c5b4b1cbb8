"""FrankaState recordings (franka_ros) with `examples/rig_franka_state.yaml`: O_T_EE is the tool's
pose and K_F_ext_hat_K is already free of the tool's load. Conditioned with that rig they give
what our rig gives on the same demos recorded by our sensor."""

import numpy as np
import pytest

from bag_fixtures import REPO, Messages, write_raw_bag
from drake_lfd.cli import main
from drake_lfd.io.dataset_file import load_dataset
from drake_lfd.io.rosbag.demo_bags import load_demonstration, write_demo_bag
from drake_lfd.io.yaml_config import load_rig_description
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.pipeline import condition
from drake_lfd.preprocess.sync import interpolate_pose
from drake_lfd.preprocess.frames import rotation_from_wxyz, tool_pose_from_flange
from drake_lfd.preprocess.synthetic import synthetic_demonstrations
from drake_lfd.robot import rig
from drake_lfd.robot.rig_description import DEFAULT_RIG

TOPIC = "/franka_state_controller/franka_states"


def write_franka_state_bag(path, demo):
    """The demo as a FrankaState stream at the wrench's 1 kHz: O_T_EE the tool pose (column-major),
    K_F_ext_hat_K the load-compensated wrench in the tool frame."""
    c = condition(demo, PreprocessConfig())
    inside = (c.wrench_t >= demo.pose_t[0]) & (c.wrench_t <= demo.pose_t[-1])
    t = c.wrench_t[inside]
    p_BT, quat_BT = tool_pose_from_flange(*interpolate_pose(demo.pose_t, demo.p_BF, demo.quat_BF, t), rig.X_FT)
    X = np.tile(np.eye(4), (len(t), 1, 1))
    X[:, :3, :3] = rotation_from_wxyz(quat_BT).as_matrix()
    X[:, :3, 3] = p_BT
    msgs = Messages()
    records = []
    for k, stamp in enumerate(np.round(t * 1e9).astype(np.int64).tolist()):
        records.append((TOPIC, "franka_msgs/msg/FrankaState", stamp + 500_000,
                        msgs.franka_state(stamp, np.zeros(7), c.wrench_raw[inside][k], X[k].T.ravel())))
    return write_raw_bag(path, records)


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    folder = tmp_path_factory.mktemp("franka")
    demos = synthetic_demonstrations(3, seed=5)
    config = folder / "fixed_rate.yaml"
    config.write_text("time_base_rate_hz: 100.0\nwrench_resampling: linear\n")
    franka = [str(write_franka_state_bag(folder / f"fr_{i}.bag", d)) for i, d in enumerate(demos)]
    ours = [str(write_demo_bag(folder / f"ours_{i}.bag", d)) for i, d in enumerate(demos)]
    return folder, config, franka, ours


def test_franka_state_with_its_rig_conditions_like_our_rig(recordings):
    """Tool pose and T-frame wrench on the common 100 Hz time base agree to 1e-12 m and 1e-5 N
    away from the ends (0.1 s: the zero-phase filter's edges see 50 ms more wrench in our bags)."""
    folder, config, franka, ours = recordings
    rig_file = load_rig_description(REPO / "examples" / "rig_franka_state.yaml")
    settings = PreprocessConfig(time_base_rate_hz=100.0, wrench_resampling="linear")
    for theirs_path, ours_path in zip(franka, ours):
        theirs = condition(load_demonstration(theirs_path, topics={"pose": TOPIC, "wrench": TOPIC}, rig=rig_file),
                           settings, rig_file)
        mine = condition(load_demonstration(ours_path, rig=DEFAULT_RIG), settings)
        assert np.array_equal(theirs.t, mine.t)
        inner = slice(10, len(mine.t) - 10)
        assert np.abs(theirs.p_BT[inner] - mine.p_BT[inner]).max() < 1e-12
        assert np.abs(theirs.wrench[inner] - mine.wrench[inner]).max() < 1e-5


def test_preprocess_with_the_rig_file(recordings, tmp_path):
    folder, config, franka, _ = recordings
    out = tmp_path / "fr.npz"
    assert main(["preprocess", *franka, "-o", str(out), "--config", str(config),
                 "--rig", str(REPO / "examples" / "rig_franka_state.yaml"),
                 "--topic", f"pose={TOPIC}", "--topic", f"wrench={TOPIC}"]) == 0
    dataset = load_dataset(out)
    assert dataset.header["rig"]["pose_of"] == "tool" and dataset.tool_inertia_compensated
    assert np.allclose(dataset.X_ST, np.eye(4)) and dataset.pose.shape[0] == 3
