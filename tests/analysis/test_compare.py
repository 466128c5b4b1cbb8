"""compare_run on fake runs built from shipped demos, cross-checked with dtaidistance and closed forms."""

import numpy as np
import pytest
from dtaidistance import dtw_ndim
from scipy.spatial.transform import Rotation

from drake_lfd.analysis.compare import common_scales, compare_run, features, pose_errors, summarize
from drake_lfd.analysis.recording import label_bands, load_run_recording, phase_bands
from drake_lfd.preprocess.config import PreprocessConfig

CONFIG = PreprocessConfig()


def _rows(run_folder, demo_recordings):
    run, header = load_run_recording(run_folder, CONFIG)
    return run, header, {r.demo: r for r in compare_run(run, demo_recordings, CONFIG)}


def test_run_equal_to_a_demo_has_zero_distance_and_error(notebook_run, demo_recordings):
    _, _, rows = _rows(notebook_run, demo_recordings)
    same = rows["demo_05_notebook"]
    assert same.dtw_distance == pytest.approx(0.0, abs=1e-9)
    assert same.position_rmse_mm == pytest.approx(0.0, abs=1e-6)
    assert same.orientation_rmse_deg == pytest.approx(0.0, abs=1e-4)
    assert rows["demo_13_wooden_block"].dtw_distance > 1.0


def test_slowed_demo_is_close_and_other_object_is_far(slow_notebook_run, demo_recordings):
    run, _, rows = _rows(slow_notebook_run, demo_recordings)
    same, other = rows["demo_05_notebook"], rows["demo_13_wooden_block"]
    # The run spans 1.2x the demo's time from contact to its end.
    assert run.t[-1] == pytest.approx(1.2 * demo_recordings[0].t[-1], rel=0.02)
    # DTW undoes the slowdown: what is left is interpolation between 100 Hz samples.
    assert same.position_rmse_mm < 1.0
    assert same.orientation_rmse_deg < 0.1
    assert other.dtw_distance > 3 * same.dtw_distance
    assert other.position_rmse_mm > 10 * same.position_rmse_mm


def test_dtw_distance_matches_dtaidistance(slow_notebook_run, demo_recordings):
    run, _, rows = _rows(slow_notebook_run, demo_recordings)
    scales = common_scales([run, *demo_recordings], CONFIG)
    a = features(run, scales, CONFIG)
    for demo in demo_recordings:
        b = features(demo, scales, CONFIG)
        assert rows[demo.name].dtw_distance == pytest.approx(dtw_ndim.distance(a, b), rel=1e-9)


def test_pose_errors_closed_form():
    run = np.zeros((4, 6))
    run[:, :3] = [0.003, 0.004, 0.0]
    run[:, 3:] = Rotation.from_euler("z", 0.1).as_rotvec()
    demo = np.zeros((4, 6))
    demo[:, 3:] = Rotation.from_euler("z", 0.03).as_rotvec()
    position, angle = pose_errors(run, demo, "rotvec")
    np.testing.assert_allclose(position, 0.005, rtol=1e-12)
    np.testing.assert_allclose(angle, 0.07, rtol=1e-9)


def test_summary_closest_and_same_object_mean(notebook_run, demo_recordings):
    _, header, rows = _rows(notebook_run, demo_recordings)
    summary = summarize(list(rows.values()), header["scenario"]["object"])
    assert summary.closest == "demo_05_notebook"
    assert summary.run_object == "notebook" and summary.same_object_count == 1
    assert summary.same_object_dtw_distance == rows["demo_05_notebook"].dtw_distance
    assert summarize(list(rows.values())).same_object_dtw_distance is None


def test_bands_from_labels_and_sidecar_phases():
    t = np.arange(8) * 0.5
    assert label_bands(t, [1, 1, 2, 2, 2, 3, 3, 3], t_contact=1.0) == [
        (1, -1.0, 0.0), (2, 0.0, 1.5), (3, 1.5, 2.5)]
    sidecar = {"phases": {"approach_end": 11.0, "sliding_end": 12.5, "end": 14.0}}
    assert phase_bands(sidecar, t_start=10.0, t_contact=11.0) == [
        (1, -1.0, 0.0), (2, 0.0, 1.5), (3, 1.5, 3.0)]
    assert phase_bands(None, 0.0, 0.0) == []
