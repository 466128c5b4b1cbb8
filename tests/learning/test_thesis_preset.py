"""The thesis preset: the settings it claims, the published numbers by table, and the comparison
of an evaluation with them (each cell ours, thesis and their difference)."""

from pathlib import Path

import pytest

from drake_lfd.analysis.evaluation_report import evaluate_skill
from drake_lfd.analysis.thesis_comparison import comparison_rows, qualitative_findings, write_comparison
from drake_lfd.app.jobs import preprocess_bags
from drake_lfd.io.dataset_file import load_dataset
from drake_lfd.analysis.thesis_preset import load_published_numbers, load_thesis_preset
from drake_lfd.paths import DEMOS_DIR, THESIS_PUBLISHED
from synthetic_scoop_dataset import make_dataset, save_as_dataset_file

PRESET = Path(__file__).resolve().parents[2] / "examples" / "thesis_preset.yaml"


@pytest.fixture(scope="module")
def preset():
    return load_thesis_preset(PRESET)


def test_the_preset_is_the_thesiss_settings(preset):
    config = preset.training_config()
    assert preset.preprocess.orientation_representation == "euler" and preset.preprocess.drop_outliers
    assert config.hmm_variant == "best-single-demo" and config.components == "auto"
    assert config.candidates == tuple(range(3, 36)) and (config.n_features, config.n_mixtures) == (2, 2)


STEADY_DEMOS = Path(__file__).resolve().parents[2] / "data" / "demos_steady"


@pytest.mark.skipif(not STEADY_DEMOS.is_dir(), reason="the steady teacher's demos are in the repository only")
def test_the_preset_drops_the_outlier_and_splits_11_3(preset, tmp_path):
    # The steady teacher's clumsy plate demo is an outlier the thesis's rule flags.
    demos = sorted(str(p) for p in STEADY_DEMOS.glob("*.bag"))
    dataset = preprocess_bags(demos, preset.preprocess, tmp_path / "d.npz", progress=False).dataset
    assert dataset.header["dropped"] == ["demo_10_plate"] and len(dataset.demo_names) == 14
    assert (dataset.split == "train").sum() == 11 and (dataset.split == "test").sum() == 3
    assert dataset.orientation_representation == "euler"


def test_the_preset_on_the_shipped_demos_drops_none_and_splits_12_3(preset, tmp_path):
    demos = sorted(str(p) for p in DEMOS_DIR.glob("*.bag"))
    dataset = preprocess_bags(demos, preset.preprocess, tmp_path / "d.npz", progress=False).dataset
    assert dataset.header["dropped"] == [] and len(dataset.demo_names) == 15
    assert (dataset.split == "train").sum() == 12 and (dataset.split == "test").sum() == 3
    assert not dataset.tool_inertia_compensated  # the thesis tared the weight only


def test_the_published_numbers_by_table():
    published = load_published_numbers(THESIS_PUBLISHED)
    assert [len(published.hmm), len(published.gmr), len(published.integrated)] == [18, 10, 2]
    best = next(r for r in published.hmm if (r.table, r.force_components, r.gaussians) == ("5.2", 2, 2))
    assert (best.accuracy, best.f1) == (0.965, 0.961)
    assert next(r for r in published.gmr if (r.table, r.gaussians) == ("5.4", 15)).position_rmse == 0.065
    assert next(r for r in published.integrated if r.split == "test").orientation_rmse == 0.157
    assert {r.table for r in published.hmm} == {"5.1", "5.2"} and {r.table for r in published.gmr} == {"5.3", "5.4"}


def test_an_evaluation_beside_the_published_numbers(tmp_path):
    from drake_lfd.learning.skill import build_skill
    from drake_lfd.learning.training import TrainingConfig

    synthetic = make_dataset(n_demos=5, n_samples=220, lengths=(45, 86, 89), n_test=2, boundary_jitter=6)
    skill = build_skill(synthetic, TrainingConfig(candidates=(3, 4)))
    dataset = load_dataset(save_as_dataset_file(synthetic, tmp_path / "d.npz"))
    _, _, tables = evaluate_skill(skill, dataset, tmp_path / "e", "t", components=(5, 15))
    rows = comparison_rows(tables, load_published_numbers(THESIS_PUBLISHED))
    assert len(rows) == 30
    hmm = next(r for r in rows if (r["table"], r["setting"]) == ("5.2", "2 components, 2 Gaussians"))
    ours = next(r for r in tables["switcher_metrics"] if (r["split"], r["decoder"], r["against"], r["force_components"],
                                                          r["gaussians"]) == ("test", "viterbi", "labels", 2, 2))
    assert hmm["accuracy_ours"] == ours["accuracy"] and hmm["accuracy_difference"] == ours["accuracy"] - 0.965
    unreadable = next(r for r in rows if (r["table"], r["setting"]) == ("5.2", "6 components, 3 Gaussians"))
    assert unreadable["cells"]["accuracy"].endswith("(n/a)") and unreadable["accuracy_difference"] is None
    missing = next(r for r in rows if (r["table"], r["setting"]) == ("5.3", "10 Gaussians"))
    assert missing["position_rmse_ours"] is None and missing["cells"]["position_rmse"] == "- (0.062)"
    findings = qualitative_findings(tables, skill)
    assert [f[0].split(" ")[0] for f in findings] == ["2", "more", "15", "BIC's"]
    path = write_comparison(tmp_path / "c", rows, findings, dataset, skill)
    text = path.read_text()
    assert "## The thesis's findings" in text and "| 5.2 | test | 2 components, 2 Gaussians |" in text
    assert (tmp_path / "c" / "thesis_hmm.csv").read_text().count("\n") == 19  # header + 18 rows


def test_the_preset_runs_on_other_demos_or_says_there_are_none(tmp_path, capsys):
    from drake_lfd.cli import main
    from drake_lfd.paths import demo_bags

    assert demo_bags(DEMOS_DIR) == sorted(str(p) for p in DEMOS_DIR.glob("*.bag"))
    assert main(["thesis", "--preset", str(PRESET), "--demos", str(tmp_path), "-o", str(tmp_path / "out")]) == 2
    assert f"{tmp_path}: no .bag files" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
