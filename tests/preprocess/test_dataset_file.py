import zipfile

import numpy as np
import pytest

from drake_lfd.errors import DatasetFileError
from drake_lfd.io.dataset_file import load_dataset, save_dataset
from drake_lfd.preprocess.aligned_dataset import FORMAT_VERSION


def _rewrite(src, dst, **changes):
    with np.load(src, allow_pickle=False) as archive:
        arrays = {k: archive[k] for k in archive.files}
    arrays.update(changes)
    for k in [k for k, v in changes.items() if v is None]:
        del arrays[k]
    np.savez(dst, **arrays)


def test_round_trip(pipeline_result, tmp_path):
    d = pipeline_result.dataset
    path = save_dataset(d, tmp_path / "ds.npz")
    e = load_dataset(path)
    for name in ("time", "pose", "wrench", "labels", "split", "outlier_score", "outlier", "contact_pose",
                 "primitive_lengths", "demo_names", "X_FT", "X_ST", "event_times"):
        assert np.array_equal(getattr(e, name), getattr(d, name)), name
    for name in ("position_scale", "orientation_scale", "wrench_scale", "reference_index", "cutoff_hz",
                 "order", "sample_rate_hz", "normal_force_index", "pitch_torque_index",
                 "orientation_representation"):
        assert getattr(e, name) == getattr(d, name), name
    assert e.header["config"] == d.header["config"] and e.header["format_version"] == FORMAT_VERSION
    assert list(tmp_path.iterdir()) == [path]          # no temporary file left behind


def test_tampered_and_truncated_files_raise(pipeline_result, tmp_path):
    good = save_dataset(pipeline_result.dataset, tmp_path / "good.npz")
    labels = pipeline_result.dataset.labels.copy()
    labels[0, 5] = 3
    cases = {"labels": dict(labels=labels), "pose": dict(pose=np.zeros((2, 3))),
             "header": dict(header=np.array('{"format_version": 99}')),
             "split": dict(split=np.array(["train"] * 7 + ["tset"])), "X_FT": dict(X_FT=None)}
    for field, change in cases.items():
        bad = tmp_path / f"bad_{field}.npz"
        _rewrite(good, bad, **change)
        with pytest.raises(DatasetFileError, match=f"bad_{field}.npz.*'{field}'"):
            load_dataset(bad)
    truncated = tmp_path / "truncated.npz"
    truncated.write_bytes(good.read_bytes()[:2000])
    with pytest.raises(DatasetFileError, match="truncated.npz"):
        load_dataset(truncated)
    with pytest.raises(DatasetFileError, match="missing.npz"):
        load_dataset(tmp_path / "missing.npz")
    assert zipfile.is_zipfile(good)


@pytest.mark.parametrize("field, value, message", [
    ("labels", lambda d: d.labels[:, ::-1], "labels non-decreasing"),
    ("force_scale", lambda d: np.nan, "field 'force_scale': expected finite values"),
])
def test_a_dataset_that_would_not_load_back_is_not_written(pipeline_result, tmp_path, field, value, message):
    import dataclasses

    bad = dataclasses.replace(pipeline_result.dataset, **{field: value(pipeline_result.dataset)})
    path = tmp_path / "d.npz"
    with pytest.raises(DatasetFileError, match=rf"d\.npz: not written: it would not load back: the file: .*{message}"):
        save_dataset(bad, path)
    assert list(tmp_path.iterdir()) == []
