"""`drake-lfd evaluate` end to end on a synthetic dataset and skill."""

import csv

import pytest

from drake_lfd.cli import main
from drake_lfd.learning.skill import build_skill
from drake_lfd.io.skill_file import save_skill
from drake_lfd.learning.training import TrainingConfig
from synthetic_scoop_dataset import make_dataset, save_as_dataset_file


def test_evaluate_writes_tables_and_figures(tmp_path):
    # A small dataset (the command fits 9 HMMs and 3 GMMs per component count).
    synthetic_dataset = make_dataset(n_demos=5, n_samples=220, lengths=(45, 86, 89), n_test=2,
                                     boundary_jitter=6)
    skill = build_skill(synthetic_dataset, TrainingConfig(candidates=(3, 4)))
    dataset = save_as_dataset_file(synthetic_dataset, tmp_path / "dataset.npz", objects=["a", "b", "a", "a", "b"])
    skill_path = save_skill(skill, tmp_path / "skill.npz")
    out = tmp_path / "report"
    assert main(["evaluate", str(skill_path), str(dataset), "-o", str(out), "--components", "4"]) == 0
    report = (out / "report.md").read_text()
    for title in ("Table 5.1", "Table 5.2", "Table 5.3", "Table 5.4", "Integrated", "boundaries", "Switch decisions"):
        assert title in report
    with open(out / "switcher_metrics.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert len(rows) == 9 * 2 * 2 * 2                        # grid x splits x decoders x (labels, truth)
    best = [r for r in rows if r["force_components"] == "2" and r["gaussians"] == "2" and r["split"] == "test"]
    assert {r["against"] for r in best} == {"labels", "truth"}
    assert all(float(r["accuracy"]) >= 0.99 for r in best)
    with open(out / "integrated_metrics.csv") as stream:
        integrated = {(r["split"], r["demo"]): r for r in csv.DictReader(stream)}
    # The lift is decided from the slide's duration model: the synthetic slides spread by
    # +-12 of 440 samples around it.
    assert float(integrated["test", "all"]["primitive_accuracy"]) >= 0.96
    rmse = float(integrated["test", "all"]["position_rmse"])
    assert float(integrated["test", "all"]["position_rmse_mm"]) == pytest.approx(rmse * 0.25 * 1e3)
    with open(out / "per_object.csv") as stream:
        per_object = {(r["split"], r["object"]): r for r in csv.DictReader(stream)}
    assert set(per_object) == {("train", "a"), ("train", "b"), ("train", "all"), ("test", "a"), ("test", "b"),
                               ("test", "all")}
    assert [int(per_object["test", o]["demos"]) for o in ("a", "b", "all")] == [1, 1, 2]
    assert float(per_object["test", "all"]["position_rmse_mm"]) == pytest.approx(
        float(integrated["test", "all"]["position_rmse_mm"]))
    assert "## Per object" in report
    for png in ("bic_curves.png", "gmm_ellipses.png", "trajectories.png", "hmm_states.png", "hmm_states_train.png",
                "concatenation.png", "integrated_test_positions.png", "integrated_test_orientation.png"):
        assert (out / png).stat().st_size > 1000


def test_event_errors_against_the_teachers_phases():
    from types import SimpleNamespace

    import numpy as np

    from drake_lfd.learning.evaluation import event_error_rows

    dataset = SimpleNamespace(
        demo_names=np.array(["a", "b", "c"]), split=np.array(["train", "test", "test"]),
        event_times=np.array([[10.00, 12.0], [20.0, 22.030], [30.0, 32.0]]),
        true_event_times=np.array([[10.01, 12.0], [20.0, 22.0], [np.nan, np.nan]]))
    rows = {r["demo"]: r for r in event_error_rows(dataset)}
    assert rows["a"]["impact_error_ms"] == pytest.approx(-10.0) and rows["b"]["lift_error_ms"] == pytest.approx(30.0)
    assert "c" not in rows                                     # no sidecar phases: not scored
    assert rows["mean |error| (test)"]["lift_error_ms"] == pytest.approx(30.0)
    assert rows["max |error| (train)"]["impact_error_ms"] == pytest.approx(10.0)
