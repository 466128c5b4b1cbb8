"""End to end on synthetic demos with known phases."""

import numpy as np
import pytest

from drake_lfd.errors import ConfigError, DemoFormatError
from drake_lfd.preprocess.config import PreprocessConfig
from drake_lfd.preprocess.pipeline import preprocess_demonstrations
from drake_lfd.preprocess.relativize import absolute_pose
from drake_lfd.preprocess.synthetic import synthetic_demonstrations


def test_dataset_shapes_and_fields(pipeline_result):
    d = pipeline_result.dataset
    N, S = d.pose.shape[:2]
    assert (N, S) == (8, len(d.time)) and d.wrench.shape == (N, S, 6) and d.labels.shape == (N, S)
    assert d.time[0] == 0.0 and np.all(np.diff(d.time) > 0)
    assert np.all(np.diff(d.labels, axis=1) >= 0) and set(np.unique(d.labels)) == {1, 2, 3}
    assert d.primitive_lengths.sum() == S
    assert np.array_equal(d.primitive_lengths, np.bincount(d.labels[d.reference_index], minlength=4)[1:])
    assert np.max(np.abs(d.wrench)) <= 1.0 + 1e-9 and d.split[d.reference_index] == "train"
    assert set(d.split) == {"train", "test"}
    assert d.outlier[6] and int(np.argmax(d.outlier_score)) == 6


def test_segmentation_matches_sidecar_phases(pipeline_result):
    d = pipeline_result.dataset
    clean = np.arange(len(d.demo_names)) != 6        # the injected noisy demo aside
    for i in np.flatnonzero(clean):
        demo = pipeline_result.demos[i]
        tolerance = 0.02 * (demo.t[-1] - demo.t[0])
        assert np.all(np.abs(d.event_times[i] - d.true_event_times[i]) <= tolerance), d.demo_names[i]


def test_aligned_labels_follow_the_warp(pipeline_result):
    # After alignment, each demo's impact lands near the reference's (DTW aligns the events).
    d = pipeline_result.dataset
    first2 = np.argmax(d.labels == 2, axis=1)
    first3 = np.argmax(d.labels == 3, axis=1)
    ref = d.reference_index
    clean = np.arange(len(d.demo_names)) != 6
    assert np.all(np.abs(first2[clean] - first2[ref]) <= 3)
    assert np.all(np.abs(first3[clean] - first3[ref]) <= 3)


def test_reference_pose_undoes_to_the_recorded_tool_pose(pipeline_result):
    d = pipeline_result.dataset
    ref = d.reference_index
    p_BT, _ = absolute_pose(d.pose[ref] * d.pose_scale_vector, d.contact_pose[ref],
                            d.orientation_representation)
    assert np.allclose(p_BT, pipeline_result.demos[ref].p_BT, atol=1e-9)


def test_user_reference_drop_and_euler():
    demos = synthetic_demonstrations(4, seed=2)
    config = PreprocessConfig(reference="demo02", drop=["demo04"], orientation_representation="euler",
                              separate_force_torque_scales=True)
    d = preprocess_demonstrations(demos, config)
    assert d.demo_names.tolist() == ["demo01", "demo02", "demo03"]
    assert d.reference_index == 1 and d.header["dropped"] == ["demo04"]
    # Peaks may fall between reference samples after warping: at most 1, well above 1/5.
    assert d.force_scale > d.torque_scale and 0.5 < np.max(np.abs(d.wrench[..., 3:])) <= 1.0 + 1e-9


def test_bad_inputs_raise_project_errors():
    demos = synthetic_demonstrations(2, seed=2)
    with pytest.raises(ConfigError, match="reference"):
        preprocess_demonstrations(demos, PreprocessConfig(reference="nope"))
    with pytest.raises(ConfigError, match="orientation_representation"):
        preprocess_demonstrations(demos, PreprocessConfig(orientation_representation="quat"))
    from dataclasses import replace
    bad = replace(demos[0], wrench_t=demos[0].wrench_t[::-1].copy())
    with pytest.raises(DemoFormatError, match="wrench_t"):
        preprocess_demonstrations([bad, demos[1]])
    flat = replace(demos[0], F_S=np.zeros_like(demos[0].F_S))
    with pytest.raises(DemoFormatError, match="demo01: wrench: no contact: .* the normal force by at most 0 N"):
        preprocess_demonstrations([flat, demos[1]], PreprocessConfig(tare_tool_weight=False))
