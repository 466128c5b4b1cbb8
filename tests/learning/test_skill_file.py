"""Skill files: training builds one, it round-trips, and every defect is a SkillFileError."""

import dataclasses
import json
import typing
import zipfile

import numpy as np
import pytest

from drake_lfd.errors import SkillFileError
from drake_lfd.io.skill_file import FORMAT_VERSION, load_skill, save_skill
from drake_lfd.learning import skill as skill_module
from drake_lfd.learning.lift_check import LiftLoadModel
from drake_lfd.learning.header_fields import SkillHeaderError
from drake_lfd.learning.skill import SkillPreprocessing, SkillProvenance, build_skill
from drake_lfd.learning.training import TrainingConfig
from drake_lfd.preprocess.config import ORIENTATION_REPRESENTATIONS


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
    assert type(loaded.hmm).__name__ == "GmmHsmm"
    for name in ("startprob", "next_state", "hazard", "weights", "means", "covariances"):
        np.testing.assert_array_equal(getattr(loaded.hmm, name), getattr(skill.hmm, name))
    np.testing.assert_array_equal(loaded.switch_thresholds, skill.switch_thresholds)
    np.testing.assert_array_equal(loaded.pose_gmm.covariances, skill.pose_gmm.covariances)
    np.testing.assert_array_equal(loaded.features.mean, skill.features.mean)
    assert loaded.features.names == ["normal_force", "pitch_torque"]
    assert loaded.preprocessing == skill.preprocessing
    assert loaded.provenance == skill.provenance
    assert loaded.provenance.numpy_version == np.__version__
    assert loaded.provenance.config == TrainingConfig(candidates=(3, 4, 5))
    assert loaded.preprocessing.orientation_representation == "euler"
    assert loaded.preprocessing.contact_pose_B.shape == (7,) and loaded.preprocessing.order == 4
    np.testing.assert_array_equal(loaded.X_FT, skill.X_FT)
    np.testing.assert_array_equal(loaded.bic_values, skill.bic_values)
    x = np.array([0.1, -0.2])
    np.testing.assert_array_equal(loaded.hmm.filter_step(None, x), skill.hmm.filter_step(None, x))
    np.testing.assert_allclose(loaded.primitive_offsets, skill.time[[0, 89, 261]])


def test_the_failure_model_round_trips_and_a_bad_one_is_refused(skill, tmp_path):
    model = LiftLoadModel(1.7, 1.2, 0.29, 0.08)
    path = save_skill(dataclasses.replace(skill, lift_load_model=model), tmp_path / "with_model.npz")
    assert load_skill(path).lift_load_model == model
    assert load_skill(save_skill(skill, tmp_path / "without.npz")).lift_load_model is None
    rewrite(path, lift_load_model=np.array([1.7, 1.2, 0.29, 0.0, 0.5]))
    with pytest.raises(SkillFileError, match="lift_load_model"):
        load_skill(path)


def test_merged_time_stays_inside_the_active_primitive(skill):
    dt = skill.sample_period
    assert skill.merged_time(1, 0.0) == pytest.approx(89 * dt)
    assert skill.merged_time(1, 1e3) == pytest.approx((89 + 171) * dt)
    assert skill.merged_time(0, -1.0) == 0.0


@pytest.mark.parametrize("field, make_bad, message", [
    ("hmm_means", lambda a: a[:, :, :1], "hmm_means"),
    ("gmm_covariances", lambda a: a * np.where(np.eye(7), -1.0, 1.0), "positive definite"),
    ("hmm_covariances", lambda a: a + np.triu(np.ones(a.shape[-2:]), 1), "symmetric"),
    ("hsmm_next_state", lambda a: np.full_like(a, 1 / 3), "left-to-right"),
    ("hsmm_hazard", lambda a: a + 1.0, "probabilities in"),
    ("switch_thresholds", lambda a: a * 0.0, "strictly between 0 and 1"),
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
    rewrite(skill_path, header=dict(header, format_version=FORMAT_VERSION + 1))
    with pytest.raises(SkillFileError, match="format version"):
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


# --- The typed header: every field by name, each defect one SkillFileError naming file and field.

def read_header(path):
    with np.load(path, allow_pickle=False) as archive:
        return json.loads(str(archive["header"]))


def edited(header, field, value=None, remove=False):
    """A copy of header with the dotted `field` set to value (or removed)."""
    header = json.loads(json.dumps(header))
    *parents, last = field.split(".")
    node = header
    for name in parents:
        node = node[name]
    if remove:
        del node[last]
    else:
        node[last] = value
    return header


def assert_one_line_error(path, field, match):
    with pytest.raises(SkillFileError) as info:
        load_skill(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and "\n" not in message, message
    assert f"field '{field}'" in message and match in message, message


# The fields a file may lack (written before them) are read as their rule before: tested below.
_CONFIG_FIELDS = [f.name for f in dataclasses.fields(TrainingConfig) if f.name != "threshold_tolerance"]
_HEADER_FIELDS = (["format", "format_version", "feature_names", "preprocessing", "provenance"]
                  + [f"preprocessing.{f.name}" for f in dataclasses.fields(SkillPreprocessing)]
                  + [f"provenance.{f.name}" for f in dataclasses.fields(SkillProvenance)]
                  + [f"provenance.config.{name}" for name in _CONFIG_FIELDS])


@pytest.mark.parametrize("field", _HEADER_FIELDS)
def test_a_missing_header_field_is_named(skill_path, field):
    header = read_header(skill_path)
    rewrite(skill_path, header=edited(header, field, remove=True))
    assert_one_line_error(skill_path, field, "missing")


def _rotated_contact(header):
    p = list(header["preprocessing"]["contact_pose_B"])
    return p[:3] + [2 * q for q in p[3:]]


@pytest.mark.parametrize("field, bad, message", [
    ("preprocessing", "scales", "expected a JSON object"),
    ("preprocessing.position_scale", float("nan"), "finite"),
    ("preprocessing.position_scale", "0.25", "expected a number"),
    ("preprocessing.orientation_scale", 0.0, "positive"),
    ("preprocessing.force_scale", True, "expected a number"),
    ("preprocessing.torque_scale", [1.0], "expected a number"),
    ("preprocessing.torque_scale", None, "expected a number"),
    ("preprocessing.orientation_representation", "quaternion", "one of 'euler', 'rotvec'"),
    ("preprocessing.orientation_representation", 1, "one of"),
    ("preprocessing.cutoff_hz", 30.0, "Nyquist"),
    ("preprocessing.cutoff_hz", float("inf"), "finite"),
    ("preprocessing.order", 4.0, "expected an integer"),
    ("preprocessing.order", 0, ">= 1"),
    ("preprocessing.sample_rate_hz", -50.0, "positive"),
    ("preprocessing.normal_force_index", 6, "in 0..5"),
    ("preprocessing.pitch_torque_index", -1, "in 0..5"),
    ("preprocessing.reference_index", 99, "demo_names"),
    ("preprocessing.contact_pose_B", [0.5, 0.0, 0.4, 1.0, 0.0, 0.0], "7 numbers"),
    ("preprocessing.contact_pose_B", _rotated_contact, "unit quaternion"),
    ("preprocessing.contact_pose_B", [0.5, 0.0, float("nan"), 1.0, 0.0, 0.0, 0.0], "finite"),
    ("preprocessing.contact_pose_B", "origin", "list of numbers"),
    ("preprocessing.demo_stack_pose", [0.5, 0.0, 0.4], "4 numbers"),
    ("preprocessing.normal_force_profile", [1.0, 2.0], "one force per sample"),
    ("preprocessing.normal_force_profile", [[1.0, 2.0]], "list of numbers"),
    ("preprocessing.contact_stiffness", 0.0, "positive"),
    ("preprocessing.contact_stiffness", "stiff", "expected a number"),
    ("preprocessing.unexpected", 1.0, "unexpected field"),
    ("provenance.train_demos", ["nobody"], "names from demo_names"),
    ("provenance.train_demos", [], "non-empty list"),
    ("provenance.demo_names", "synthetic_00", "list of names"),
    ("provenance.config", [], "expected a JSON object"),
    ("provenance.config.n_features", 4, "one of 2, 3, 6"),
    ("provenance.config.components", "many", "'auto' or an integer"),
    ("provenance.config.candidates", "3..5", "list of component counts"),
    ("provenance.config.hmm_variant", "other", "one of 'explicit-duration'"),
    ("provenance.config.drop_outliers", "no", "true or false"),
    ("provenance.config.seed", 1.5, "expected an integer"),
    ("provenance.config.threshold_tolerance", -1.0, "expected a number >= 0.0"),
    ("provenance.config.extra", 1, "unexpected field"),
    ("provenance.dataset_header", [], "JSON object"),
    ("provenance.hmm_log_likelihood_trace", [-10.0, float("nan")], "finite"),
    ("provenance.numpy_version", "", "non-empty string"),
    ("provenance.date", "yesterday", "ISO 8601"),
    ("feature_names", ["drag_force"], "feature_indices"),
    ("comment", "hello", "unexpected field"),
])
def test_a_bad_header_field_is_named(skill_path, field, bad, message):
    header = read_header(skill_path)
    value = bad(header) if callable(bad) else bad
    rewrite(skill_path, header=edited(header, field, value))
    assert_one_line_error(skill_path, field, message)


@pytest.mark.parametrize("field, make_bad, message", [
    ("X_FT", lambda X: X @ np.diag([1.0, 1.1, 1.0, 1.0]), "rigid transform"),     # not orthonormal
    ("X_FT", lambda X: np.diag([1.0, 1.0, -1.0, 1.0]) @ X, "rigid transform"),    # a reflection
    ("X_ST", lambda X: X + np.outer(np.eye(4)[3], [0, 0, 0.5, 0]), "rigid transform"),  # last row
    ("X_ST", lambda X: np.where(np.eye(4, dtype=bool), np.nan, X), "finite"),
])
def test_transforms_must_be_rigid(skill_path, field, make_bad, message):
    with np.load(skill_path, allow_pickle=False) as archive:
        bad = make_bad(archive[field])
    rewrite(skill_path, **{field: bad})
    assert_one_line_error(skill_path, field, message)


def test_a_file_written_before_the_threshold_tolerance_reads_as_exact_ties(skill_path):
    rewrite(skill_path, header=edited(read_header(skill_path), "provenance.config.threshold_tolerance", remove=True))
    assert load_skill(skill_path).provenance.config.threshold_tolerance == 0.0


def test_a_version_1_file_asks_to_retrain(skill_path):
    rewrite(skill_path, header=dict(read_header(skill_path), format_version=1))
    with pytest.raises(SkillFileError) as info:
        load_skill(skill_path)
    assert str(info.value) == (f"{skill_path}: skill file format version 1, expected {FORMAT_VERSION}: "
                               "retrain with `drake-lfd train`")


def _changed_behind_its_back(skill):
    preprocessing = dataclasses.replace(skill.preprocessing)
    object.__setattr__(preprocessing, "cutoff_hz", float("nan"))
    return dataclasses.replace(skill, preprocessing=preprocessing)


@pytest.mark.parametrize("make_bad, field", [
    (lambda s: dataclasses.replace(s, X_FT=np.diag([1.0, 2.0, 1.0, 1.0])), "X_FT"),
    (lambda s: dataclasses.replace(s, preprocessing=s.preprocessing.to_header()), "preprocessing"),
    (lambda s: dataclasses.replace(s, provenance=None), "provenance"),
    (lambda s: dataclasses.replace(s, preprocessing=dataclasses.replace(
        s.preprocessing, normal_force_profile=s.preprocessing.normal_force_profile[:-1])),
     "preprocessing.normal_force_profile"),
    (_changed_behind_its_back, "preprocessing.cutoff_hz"),
])
def test_save_refuses_a_bad_header_and_leaves_nothing(skill, tmp_path, make_bad, field):
    path = tmp_path / "bad.npz"
    with pytest.raises(SkillFileError) as info:
        save_skill(make_bad(skill), path)
    assert str(info.value).startswith(f"{path}: not written: field '{field}'")
    assert list(tmp_path.iterdir()) == []


def test_header_values_check_themselves(skill):
    pre = skill.preprocessing
    with pytest.raises(SkillHeaderError, match="field 'contact_pose_B': expected a unit quaternion"):
        dataclasses.replace(pre, contact_pose_B=np.r_[pre.contact_pose_B[:3], 0.0, 0.0, 0.0, 0.9])
    with pytest.raises(dataclasses.FrozenInstanceError):
        pre.cutoff_hz = 1.0
    with pytest.raises(ValueError, match="read-only"):
        pre.contact_pose_B[0] = 1.0
    with pytest.raises(SkillHeaderError, match="field 'config.hmm_tol': expected a positive number"):
        dataclasses.replace(skill.provenance, config=TrainingConfig(hmm_tol=0.0))
    assert SkillPreprocessing.from_header(pre.to_header()) == pre
    assert SkillProvenance.from_header(json.loads(json.dumps(skill.provenance.to_header()))) == skill.provenance
    np.testing.assert_array_equal(pre.wrench_scale_vector, [20.0] * 6)


def test_every_config_field_and_representation_has_a_rule():
    assert set(skill_module._CONFIG_CHECKS) == {f.name for f in dataclasses.fields(TrainingConfig)}
    assert set(skill_module._CONFIG_DEFAULTS) | set(_CONFIG_FIELDS) == set(skill_module._CONFIG_CHECKS)
    assert typing.get_args(skill_module.OrientationRepresentation) == ORIENTATION_REPRESENTATIONS


def test_a_dataset_value_the_skill_cannot_hold_is_named(synthetic_dataset):
    bad = dataclasses.replace(synthetic_dataset, cutoff_hz=30.0)
    with pytest.raises(SkillHeaderError, match="field 'cutoff_hz': expected a frequency below the Nyquist"):
        build_skill(bad, TrainingConfig(components=3))


def test_simulate_with_a_bad_skill_file_is_one_line(skill_path, tmp_path, capsys):
    from drake_lfd.cli import main

    rewrite(skill_path, header=edited(read_header(skill_path), "preprocessing.contact_pose_B", remove=True))
    code = main(["simulate", "--skill", str(skill_path), "--out", str(tmp_path / "run"),
                 "--diagrams", str(tmp_path / "diagrams")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.strip() == (f"drake-lfd simulate: error: {skill_path}: field 'preprocessing.contact_pose_B': "
                           "missing")
    assert not (tmp_path / "run").exists()
