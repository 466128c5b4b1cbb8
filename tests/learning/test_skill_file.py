"""Skill files: training builds one, it round-trips, and every defect is a SkillFileError."""

import dataclasses
import json
import zipfile

import numpy as np
import pytest

from drake_lfd.errors import SkillFileError
from drake_lfd.io.skill_file import load_skill, save_skill


@pytest.fixture()
def skill_path(skill, tmp_path):
    return save_skill(skill, tmp_path / "skill.npz")


def rewrite(path, **changes):
    """Copies the archive at path with some arrays replaced (header as a dict)."""
    with np.load(path, allow_pickle=False) as archive:
        arrays = {k: archive[k] for k in archive.files}
    for name, value in changes.items():
        arrays[name] = np.array(json.dumps(value)) if name == "header" else value
    np.savez(path, **arrays)


def test_round_trip(skill, skill_path):
    loaded = load_skill(skill_path)
    for name in ("startprob", "transmat", "weights", "means", "covariances"):
        np.testing.assert_array_equal(getattr(loaded.hmm, name), getattr(skill.hmm, name))
    np.testing.assert_array_equal(loaded.pose_gmm.covariances, skill.pose_gmm.covariances)
    np.testing.assert_array_equal(loaded.features.mean, skill.features.mean)
    assert loaded.features.names == ["normal_force", "pitch_torque"]
    assert loaded.preprocessing == skill.preprocessing
    assert loaded.provenance["numpy_version"] == np.__version__
    np.testing.assert_array_equal(loaded.bic_values, skill.bic_values)
    x = np.array([0.1, -0.2])
    np.testing.assert_array_equal(loaded.hmm.filter_step(None, x), skill.hmm.filter_step(None, x))
    np.testing.assert_allclose(loaded.primitive_offsets, skill.time[[0, 89, 261]])


def test_merged_time_stays_inside_the_active_primitive(skill):
    dt = skill.sample_period
    assert skill.merged_time(1, 0.0) == pytest.approx(89 * dt)
    assert skill.merged_time(1, 1e3) == pytest.approx((89 + 171) * dt)
    assert skill.merged_time(0, -1.0) == 0.0


@pytest.mark.parametrize("field, make_bad, message", [
    ("hmm_means", lambda a: a[:, :, :1], "hmm_means"),
    ("gmm_covariances", lambda a: a * np.where(np.eye(7), -1.0, 1.0), "positive definite"),
    ("hmm_covariances", lambda a: a + np.triu(np.ones(a.shape[-2:]), 1), "symmetric"),
    ("hmm_transmat", lambda a: np.full_like(a, 1 / 3), "left-to-right"),
    ("gmm_weights", lambda a: a * 2, "summing to one"),
    ("feature_std", lambda a: -a, "positive"),
])
def test_tampered_arrays_are_rejected(skill_path, field, make_bad, message):
    with np.load(skill_path, allow_pickle=False) as archive:
        bad = make_bad(archive[field])
    rewrite(skill_path, **{field: bad})
    with pytest.raises(SkillFileError, match=message) as info:
        load_skill(skill_path)
    assert str(skill_path) in str(info.value) and field in str(info.value)


def test_other_version_and_missing_field_are_rejected(skill_path):
    with np.load(skill_path, allow_pickle=False) as archive:
        header = json.loads(str(archive["header"]))
    rewrite(skill_path, header=dict(header, format_version=2))
    with pytest.raises(SkillFileError, match="format_version"):
        load_skill(skill_path)
    rewrite(skill_path, header=header)
    with zipfile.ZipFile(skill_path) as archive:
        kept = {n: archive.read(n) for n in archive.namelist() if n != "gmm_means.npy"}
    with zipfile.ZipFile(skill_path, "w") as archive:
        for name, data in kept.items():
            archive.writestr(name, data)
    with pytest.raises(SkillFileError, match="gmm_means"):
        load_skill(skill_path)


def test_truncated_and_missing_files_are_rejected(skill_path):
    data = skill_path.read_bytes()
    skill_path.write_bytes(data[: len(data) // 2])
    with pytest.raises(SkillFileError, match="skill.npz"):
        load_skill(skill_path)
    with pytest.raises(SkillFileError, match="no such"):
        load_skill(skill_path.with_name("absent.npz"))


def test_save_refuses_an_invalid_skill_and_leaves_nothing(skill, tmp_path):
    bad = dataclasses.replace(skill, X_FT=np.eye(3))
    with pytest.raises(SkillFileError, match="X_FT"):
        save_skill(bad, tmp_path / "bad.npz")
    assert list(tmp_path.iterdir()) == []
