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
