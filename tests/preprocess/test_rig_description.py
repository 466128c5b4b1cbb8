"""The rig description: ours as a file equals the built-in one, bad fields are named, and the
pipeline honours what the pose is of, the wrench's sign and an already-compensated wrench."""

import dataclasses

import numpy as np
import pytest

from drake_lfd.errors import ConfigError
from drake_lfd.io.yaml_config import load_rig_description
from drake_lfd.paths import MODELS_DIR
from drake_lfd.preprocess.frames import inverse_transform, rotation_from_wxyz, shift_wrench, tool_pose_from_flange
from drake_lfd.preprocess.pipeline import condition, run_pipeline
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.synthetic import synthetic_demonstrations
from drake_lfd.robot import rig
from drake_lfd.robot.rig_description import DEFAULT_RIG, FramePose, RigDescription


def test_our_rig_file_is_the_built_in_rig():
    loaded = load_rig_description(MODELS_DIR / "rigs" / "scoop_rig.yaml")
    assert np.allclose(loaded.X_FT(), rig.X_FT, atol=1e-15) and np.array_equal(DEFAULT_RIG.X_FT(), rig.X_FT)
    assert np.allclose(loaded.X_PS(), rig.X_FS, atol=1e-15)
    assert np.array_equal(loaded.tool_in_sensor(), rig.X_ST)
    plain = {k: v for k, v in loaded.to_dict().items() if k not in ("X_FS", "X_ST")}
    assert plain == {k: v for k, v in DEFAULT_RIG.to_dict().items() if k not in ("X_FS", "X_ST")}


@pytest.mark.parametrize("text, message", [
    ("pose_of: wrist\n", r"field 'pose_of' = 'wrist': expected one of \('flange', 'tool'\)"),
    ("X_ST: {rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 2]]}\n", r"field 'X_ST': expected a rotation matrix"),
    ("X_FS: {rpy_deg: [0, 60, 0], rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n",
     r"field 'X_FS': expected rpy_deg or rotation, not both"),
    ("force_range_N: [65, 65]\n", r"field 'force_range_N' = \[65.0, 65.0\]: expected 3 positive numbers"),
    ("sensor_range: 5\n", r"sensor_range"),
])
def test_bad_fields_are_named_with_the_file(tmp_path, text, message):
    path = tmp_path / "rig.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=rf"rig\.yaml: .*{message}"):
        load_rig_description(path)


@pytest.fixture(scope="module")
def demos():
    return synthetic_demonstrations(4, seed=3)


@pytest.fixture(scope="module")
def ours(demos):
    return run_pipeline(demos).dataset


def _same_dataset(a, b, atol):
    assert np.allclose(a.pose, b.pose, atol=atol) and np.allclose(a.wrench, b.wrench, atol=atol)
    assert np.array_equal(a.labels, b.labels)


def test_a_pose_of_the_tool_is_used_as_is(demos, ours):
    """The same demos recorded as tool poses, with a rig saying so: the same dataset."""
    as_tool = [dataclasses.replace(d, **dict(zip(("p_BF", "quat_BF"), tool_pose_from_flange(d.p_BF, d.quat_BF, rig.X_FT))))
               for d in demos]
    tool_rig = dataclasses.replace(DEFAULT_RIG, pose_of="tool")
    assert np.allclose(tool_rig.X_PS(), inverse_transform(rig.X_ST), atol=1e-15)
    _same_dataset(run_pipeline(as_tool, rig=tool_rig).dataset, ours, atol=1e-9)


def test_a_sensor_of_the_opposite_sign(demos, ours):
    flipped = [dataclasses.replace(d, F_S=-d.F_S) for d in demos]
    _same_dataset(run_pipeline(flipped, rig=dataclasses.replace(DEFAULT_RIG, wrench_sign=-1)).dataset, ours, atol=0)


def test_an_already_compensated_wrench_is_not_tared_again(demos):
    """A wrench free of the tool's load (as FrankaState's), said so by the rig, conditions to what
    our rig's tare gives on the raw one; tared again it would be off by the tool's weight."""
    config = PreprocessConfig(compensate_tool_inertia=False)  # the weight's tare alone
    demo = demos[0]
    tared = condition(demo, config)
    tared_T = tared.wrench_raw  # tared, in T, at the wrench's own rate, before the low-pass
    compensated = dataclasses.replace(demo, F_S=shift_wrench(tared_T, inverse_transform(rig.X_ST)))
    described = condition(compensated, config, dataclasses.replace(DEFAULT_RIG, wrench_load_compensated=True))
    assert np.allclose(described.wrench, tared.wrench, atol=1e-9)
    again = condition(compensated, config)
    weight = rig.TOOL_MASS * 9.81
    assert np.abs(np.linalg.norm(again.wrench[:, :3] - tared.wrench[:, :3], axis=1) - weight).max() < 1e-6


def test_another_rigs_transforms(demos):
    """A rig whose tool is 5 cm further out along z_S: the tool positions move by exactly that."""
    X_ST = rig.X_ST.copy()
    X_ST[:3, 3] += [0.0, 0.0, 0.05]
    longer = RigDescription(X_ST=FramePose(translation=X_ST[:3, 3].tolist(), rotation=X_ST[:3, :3].tolist()))
    ours, theirs = condition(demos[0], PreprocessConfig()), condition(demos[0], PreprocessConfig(), longer)
    offset_B = rotation_from_wxyz(ours.quat_BT).apply(rig.X_ST[:3, :3].T @ [0.0, 0.0, 0.05])  # R_BT R_TS p_S
    assert np.allclose(theirs.p_BT - ours.p_BT, offset_B, atol=1e-12)
    assert np.allclose(theirs.quat_BT, ours.quat_BT, atol=1e-15)
