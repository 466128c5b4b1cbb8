"""The thesis's settings on our demos, beside its published numbers: preprocess (the preset's
config) -> train -> evaluate -> thesis_comparison.md, tables 5.1-5.4 and the integrated run with
each number as "ours (thesis, ours - thesis)", and the thesis's qualitative findings checked."""

from dataclasses import asdict
from pathlib import Path

import numpy as np

from drake_lfd.analysis.evaluation_report import evaluate_skill
from drake_lfd.app.jobs import preprocess_bags, train_skill_file
from drake_lfd.io.atomic import atomic_path
from drake_lfd.io.tables import markdown_table, write_csv
from drake_lfd.analysis.thesis_preset import load_published_numbers
from drake_lfd.learning.skill import DEFAULT_DEMO_STACK
from drake_lfd.paths import DEMOS_DIR, THESIS_PUBLISHED, demo_bags

HMM_METRICS = ("accuracy", "precision", "recall", "f1")
POSE_METRICS = ("position_mse", "position_rmse", "position_variance", "orientation_mse", "orientation_rmse",
                "orientation_variance")


def reproduce_thesis(preset, out, progress=None, demos_dir=DEMOS_DIR):
    """Runs the preset on the demos in `demos_dir` (default: the shipped ones) into `out` ->
    (comparison path, rows of the comparison, the qualitative findings)."""
    out = Path(out)
    demos = demo_bags(demos_dir)
    dataset = preprocess_bags(demos, preset.preprocess, out / "dataset.npz", progress=progress is not None).dataset
    skill = train_skill_file(out / "dataset.npz", preset.training_config(), out / "skill.npz", DEFAULT_DEMO_STACK,
                             progress=progress)
    _, _, tables = evaluate_skill(skill, dataset, out / "evaluation", "The thesis preset on our demos",
                                  preset.evaluate_components, progress=progress)
    rows = comparison_rows(tables, load_published_numbers(THESIS_PUBLISHED))
    findings = qualitative_findings(tables, skill)
    return write_comparison(out, rows, findings, dataset, skill), rows, findings


def write_comparison(out, rows, findings, dataset, skill):
    """thesis_comparison.md, and thesis_hmm.csv / thesis_pose.csv (ours, thesis, difference per
    metric) into `out` -> the markdown's path."""
    out = Path(out)
    for name, hmm in (("thesis_hmm.csv", True), ("thesis_pose.csv", False)):
        write_csv(out / name, [{k: v for k, v in r.items() if k != "cells"} for r in rows
                               if (r["table"] in ("5.1", "5.2")) == hmm])
    path = out / "thesis_comparison.md"
    with atomic_path(path) as tmp:
        tmp.write_text(comparison_markdown(rows, findings, dataset, skill))
    return path


def _ours_hmm(tables, row):
    """Our Viterbi decoding scored against our labels: the thesis decoded offline with Viterbi
    against its own segmentation."""
    return next((r for r in tables["switcher_metrics"] if r["split"] == row.split and r["decoder"] == "viterbi"
                 and r["against"] == "labels" and r["force_components"] == row.force_components
                 and r["gaussians"] == row.gaussians), None)


def _ours_pose(table, split, gaussians=None):
    return next((r for r in table if r["split"] == split and (gaussians is None or r.get("gaussians") == gaussians)
                 and r.get("demo", "all") == "all"), None)


def comparison_rows(tables, published):
    """One row per published row: its table, keys, and per metric (ours, thesis, difference)."""
    rows = []
    for row in published.hmm:
        ours = _ours_hmm(tables, row)
        rows.append(_row(row.table, row.split, f"{row.force_components} components, {row.gaussians} Gaussians",
                         HMM_METRICS, ours, asdict(row)))
    for row in published.gmr:
        rows.append(_row(row.table, row.split, f"{row.gaussians} Gaussians", POSE_METRICS,
                         _ours_pose(tables["gmr_metrics"], row.split, row.gaussians), asdict(row)))
    for row in published.integrated:
        rows.append(_row(row.table, row.split, "integrated HMM + GMR", POSE_METRICS,
                         _ours_pose(tables["integrated_metrics"], row.split), asdict(row)))
    return rows


def _row(table, split, what, metrics, ours, theirs):
    row = {"table": table, "split": split, "setting": what, "cells": {}}
    for metric in metrics:
        mine = None if ours is None else float(ours[metric])
        thesis = theirs[metric]
        row[f"{metric}_ours"], row[f"{metric}_thesis"] = mine, thesis
        row[f"{metric}_difference"] = None if mine is None or thesis is None else mine - thesis
        row["cells"][metric] = ("-" if mine is None else f"{mine:.4g}") + (
            " (n/a)" if thesis is None else f" ({thesis:.4g}, {row[f'{metric}_difference']:+.3g})"
            if mine is not None else f" ({thesis:.4g})")
    return row


def qualitative_findings(tables, skill):
    """The thesis's findings, each with what we found: [(finding, thesis, ours, holds)]."""
    test = [r for r in tables["switcher_metrics"] if r["split"] == "test" and r["decoder"] == "viterbi"
            and r["against"] == "labels"]
    best = max(test, key=lambda r: r["accuracy"])
    by_features = {f: float(np.mean([r["accuracy"] for r in test if r["force_components"] == f])) for f in (2, 3, 6)}
    gmr_test = [r for r in tables["gmr_metrics"] if r["split"] == "test"]
    best_gmr = min(gmr_test, key=lambda r: r["position_rmse"])
    return [
        ("2 Gaussians per state are best (test accuracy)", "2 components x 2 Gaussians, 0.965",
         f"{best['force_components']} components x {best['gaussians']} Gaussians, {best['accuracy']:.4f}",
         best["gaussians"] == 2),
        ("more force components are worse (test accuracy, mean over Gaussians)", "2: 0.955, 3: 0.953, 6: 0.885",
         ", ".join(f"{f}: {a:.4f}" for f, a in by_features.items()), by_features[6] < by_features[2]),
        ("15 GMM components are best (test position RMSE)", "15 Gaussians, 0.065",
         f"{best_gmr['gaussians']} Gaussians, {best_gmr['position_rmse']:.4f}", best_gmr["gaussians"] == 15),
        ("BIC's choice per primitive", "15 (the thesis's best)", ", ".join(map(str, skill.primitive_components)),
         None),
    ]


def comparison_markdown(rows, findings, dataset, skill):
    names = np.asarray(dataset.demo_names)
    lines = ["# The thesis preset on our demos, beside the thesis's numbers", "",
             f"Dataset: {dataset.summary()}; dropped: {', '.join(dataset.header.get('dropped', [])) or 'none'}; "
             f"test demos: {', '.join(names[dataset.split == 'test'])}. Skill: {type(skill.hmm).__name__}, pose "
             f"components per primitive {', '.join(map(str, skill.primitive_components))}.", "",
             "Each cell: ours (thesis, ours - thesis). HMM rows: our Viterbi path against our segmentation's "
             "labels (the thesis scored its own labels); normalized units, orientation as Euler angles. The "
             "variance is eq. 5.7 taken literally (the variance of the predictions over all samples and "
             "dimensions), which may not be what the thesis computed; compare it with care.", ""]
    for group, metrics in (("HMM (tables 5.1, 5.2)", HMM_METRICS), ("GMR and integrated (tables 5.3, 5.4, "
                                                                    "sections 5.4.1, 5.4.2)", POSE_METRICS)):
        chosen = [r for r in rows if (r["table"] in ("5.1", "5.2")) == (metrics == HMM_METRICS)]
        lines += [f"## {group}", "", markdown_table(
            [{"table": r["table"], "split": r["split"], "setting": r["setting"], **r["cells"]} for r in chosen],
            [("table", "Table"), ("split", "Set"), ("setting", "Setting")] + [(m, m.replace("_", " ")) for m in metrics]),
            ""]
    lines += ["## The thesis's findings", "", markdown_table(
        [{"finding": f, "thesis": t, "ours": o, "holds": "-" if h is None else ("yes" if h else "no")}
         for f, t, o, h in findings],
        [("finding", "Finding"), ("thesis", "Thesis"), ("ours", "Ours"), ("holds", "Holds here")]), ""]
    return "\n".join(lines)
