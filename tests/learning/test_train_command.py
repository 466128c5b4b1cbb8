"""`drake-lfd train` end to end on a synthetic dataset file."""

import numpy as np
import pytest

from drake_lfd.cli import main
from drake_lfd.io.skill_file import load_skill
from synthetic_scoop_dataset import save_as_dataset_file


@pytest.fixture(scope="module")
def dataset_path(synthetic_dataset, tmp_path_factory):
    return save_as_dataset_file(synthetic_dataset, tmp_path_factory.mktemp("data") / "dataset.npz")


def test_train_writes_a_loadable_skill(dataset_path, tmp_path, capsys):
    out = tmp_path / "skill.npz"
    assert main(["train", str(dataset_path), "-o", str(out), "--features", "3", "--mixtures", "1",
                 "--min-components", "3", "--max-components", "4"]) == 0
    skill = load_skill(out)
    assert skill.features.names == ["drag_force", "normal_force", "pitch_torque"]
    assert skill.hmm.n_mixtures == 1
    assert set(skill.primitive_components) <= {3, 4}
    np.testing.assert_array_equal(skill.bic_n_components, [3, 4])
    assert skill.provenance.train_demos == tuple(f"synthetic_{n:02d}" for n in range(6))
    assert "wrote" in capsys.readouterr().out


def test_train_reports_bad_input_in_one_line(dataset_path, tmp_path, capsys):
    assert main(["train", str(tmp_path / "missing.npz"), "-o", str(tmp_path / "s.npz")]) == 2
    assert main(["train", str(dataset_path), "-o", str(tmp_path / "s.npz"), "--components", "many"]) == 2
    errors = capsys.readouterr().err.strip().splitlines()
    assert len(errors) == 2 and "missing.npz" in errors[0] and "--components" in errors[1]
    assert not (tmp_path / "s.npz").exists()


def test_train_chooses_the_thresholds_within_a_tolerance(dataset_path, tmp_path):
    out = tmp_path / "skill.npz"
    assert main(["train", str(dataset_path), "-o", str(out), "--components", "3", "--threshold-tolerance", "1e9"]) == 0
    skill = load_skill(out)
    assert skill.provenance.config.threshold_tolerance == 1e9
    np.testing.assert_array_equal(skill.switch_thresholds, [0.5, 0.5])   # every threshold ties: the nearest 1/2


def test_a_negative_threshold_tolerance_is_refused(dataset_path, tmp_path, capsys):
    assert main(["train", str(dataset_path), "-o", str(tmp_path / "s.npz"), "--threshold-tolerance", "-1"]) == 2
    assert "--threshold-tolerance" in capsys.readouterr().err and not (tmp_path / "s.npz").exists()


def test_train_leaves_the_flagged_outliers_out_unless_kept(synthetic_dataset, tmp_path):
    import dataclasses

    outlier = np.zeros(len(synthetic_dataset.demo_names), dtype=bool)
    outlier[0] = True   # synthetic_00, a training demo
    path = save_as_dataset_file(dataclasses.replace(synthetic_dataset, outlier=outlier), tmp_path / "flagged.npz")
    trained = {}
    for name, extra in (("dropped", []), ("kept", ["--keep-outliers"])):
        assert main(["train", str(path), "-o", str(tmp_path / f"{name}.npz"), "--components", "3", *extra]) == 0
        trained[name] = load_skill(tmp_path / f"{name}.npz").provenance
    assert trained["dropped"].train_demos == tuple(f"synthetic_{n:02d}" for n in range(1, 6))
    assert trained["dropped"].config.drop_outliers and not trained["kept"].config.drop_outliers
    assert trained["kept"].train_demos == tuple(f"synthetic_{n:02d}" for n in range(6))
