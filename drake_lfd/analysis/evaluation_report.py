"""The evaluation report of a skill on a dataset: the thesis's tables 5.1-5.4, the
integrated HMM + GMR run, boundary jumps, and figures, as markdown + CSV + PNG."""

import functools
from pathlib import Path

import numpy as np

from drake_lfd.analysis.evaluation_figures import save_evaluation_figures
from drake_lfd.errors import DatasetFileError
from drake_lfd.io.atomic import atomic_path
from drake_lfd.io.tables import markdown_table, write_csv
from drake_lfd.learning import evaluation
from drake_lfd.learning.pose_model import boundary_jumps, split_merged

_SWITCHER_COLUMNS = [("against", "Against"), ("force_components", "Force Components"), ("gaussians", "Gaussians"),
                     ("accuracy", "Accuracy"), ("precision", "Precision"), ("recall", "Recall"),
                     ("f1", "F1 Score")]


def _pose_columns(orientation):
    return [("position_mse", "Position MSE"), ("position_rmse", "Position RMSE"),
            ("position_variance", "Position Variance"), ("orientation_mse", f"{orientation} MSE"),
            ("orientation_rmse", f"{orientation} RMSE"), ("orientation_variance", f"{orientation} Variance"),
            ("position_rmse_mm", "Position RMSE (mm)"), ("orientation_rmse_deg", f"{orientation} RMSE (deg)")]


def evaluate_skill(skill, dataset, out, title, components=None, progress=None):
    """Writes report.md, the CSV tables and the figures of `skill` on `dataset` into `out`;
    returns (report path, figure names, {table name: rows}). DatasetFileError if the dataset's
    time axis is not the skill's."""
    if dataset.pose.shape[1] != len(skill.time):
        raise DatasetFileError(f"dataset field 'time': expected the skill's {len(skill.time)} "
                               f"samples, got {dataset.pose.shape[1]}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    config = skill.provenance.config
    bar = (lambda desc: functools.partial(progress, desc=desc)) if progress else (lambda desc: None)
    switcher = evaluation.switcher_rows(dataset, config, progress=bar("HMM grid"))
    components = tuple(components or evaluation.GMR_COMPONENTS)
    regression = evaluation.gmr_rows(dataset, config, components, progress=bar("GMR"))
    runs = evaluation.integrated_runs(skill, dataset)
    integrated = evaluation.integrated_rows(runs, dataset)
    decisions = evaluation.decision_rows(skill, dataset)
    events = evaluation.event_error_rows(dataset)
    per_object = evaluation.object_rows(skill, runs, dataset)
    naive, merged = boundary_jumps(split_merged(skill.pose_gmm, skill.primitive_components), skill.pose_gmm,
                                   skill.time, skill.primitive_lengths)
    tables = {"switcher_metrics": switcher, "gmr_metrics": regression, "integrated_metrics": integrated,
              "switch_decisions": decisions, "event_errors": events, "per_object": per_object}
    for name, rows in tables.items():
        if rows:
            write_csv(out / f"{name}.csv", rows)
    figures = save_evaluation_figures(out, skill, dataset, runs)
    report = out / "report.md"
    _write_report(report, title, skill, dataset, tables, (naive, merged), figures)
    return report, figures, tables


def _switcher_text(skill):
    """One line on the skill's switcher: its kind and, for the explicit-duration model, the
    learned durations in s."""
    hmm = skill.hmm
    text = f"{type(hmm).__name__} {hmm.n_states} states x {hmm.n_mixtures} mixtures over {', '.join(skill.features.names)}"
    if hasattr(hmm, "duration_mean"):
        dt = skill.sample_period
        text += "; durations " + ", ".join(
            f"{m * dt:.2f} ± {s * dt:.2f} s" for m, s in zip(hmm.duration_mean, hmm.duration_std) if np.isfinite(m))
        text += " (the last primitive absorbing)"
    return text


def _press_text(skill):
    """What the demos say about the press: the contact stiffness (the derived gain's)."""
    stiffness = skill.preprocessing.contact_stiffness
    shown = ("no training demo showed one (the blade's depth does not follow its force beyond the noise): "
             "the derived gain takes the contact as rigid" if stiffness is None else f"{stiffness / 1e3:.1f} N/mm")
    return ("The contact's stiffness over the training demos' slides (the median of each demo's slope of "
            f"the normal force on the blade's depth below its contact height): {shown}. With the robot's "
            "servo it makes the press loop the controller derives its press gain from "
            "(app/press_loop.py; `python benchmarks/press_gain.py` prints the derivation).")


def _write_report(path, title, skill, dataset, tables, jumps, figures):
    switcher, regression, integrated, decisions, events, per_object = (
        tables[name] for name in ("switcher_metrics", "gmr_metrics", "integrated_metrics", "switch_decisions",
                                  "event_errors", "per_object"))
    orientation = "Euler" if skill.preprocessing.orientation_representation == "euler" else "Rotvec"
    pose_columns = _pose_columns(orientation)
    parts = [f"# {title}",
             f"Skill: {_switcher_text(skill)}; pose GMM components per primitive "
             f"{', '.join(map(str, skill.primitive_components))}. Demos: "
             f"{int(np.sum(dataset.split == 'train'))} train, {int(np.sum(dataset.split == 'test'))} test. "
             "Errors in normalized units unless marked mm/deg; orientation as "
             f"{skill.preprocessing.orientation_representation}. Primitives are scored against the "
             "segmentation's labels (what the models were trained on) and, where the recordings' "
             "sidecars have them, against the teacher's true phases (`truth`)."]
    if events:
        parts += ["## Segmentation events vs the teacher's phases",
                  "Detected impact (end of approach) and lift (end of slide) minus the sidecar's "
                  "approach_end and sliding_end, ms.",
                  markdown_table(events, [("demo", "Demo"), ("split", "Set"), ("impact_error_ms", "Impact (ms)"),
                                          ("lift_error_ms", "Lift (ms)")])]
    for number, split in (("5.1", "train"), ("5.2", "test")):
        for decoder in ("online", "viterbi"):
            rows = [r for r in switcher if r["split"] == split and r["decoder"] == decoder]
            if rows:
                parts += [f"## Table {number}: HMM primitive recognition, {split} set, "
                          f"{'online forward filter' if decoder == 'online' else 'Viterbi'}",
                          markdown_table(rows, _SWITCHER_COLUMNS)]
    for number, split in (("5.3", "train"), ("5.4", "test")):
        rows = [r for r in regression if r["split"] == split]
        if rows:
            parts += [f"## Table {number}: GMR of the merged model, {split} set",
                      markdown_table(rows, [("gaussians", "Number of Gaussians")] + pose_columns)]
    parts += ["## Integrated HMM + GMR (skill's models, online)",
              markdown_table(integrated, [("split", "Set"), ("demo", "Demo"),
                                          ("primitive_accuracy", "Primitive accuracy"),
                                          ("primitive_accuracy_truth", "Primitive accuracy (truth)")] + pose_columns)]
    parts += ["## Per object (skill's models)",
              "The split's demos of each object: the switcher's most probable primitive online and its Viterbi "
              "path, scored against the labels and the teacher's true phases, and the integrated run's pose "
              "error. The split's objects tell what a test figure covers.",
              markdown_table(per_object, [("split", "Set"), ("object", "Object"), ("demos", "Demos"),
                                          ("online_labels", "Online (labels)"), ("online_truth", "Online (truth)"),
                                          ("viterbi_labels", "Viterbi (labels)"), ("viterbi_truth", "Viterbi (truth)"),
                                          ("position_rmse_mm", "Position RMSE (mm)"),
                                          ("orientation_rmse_deg", "Orientation RMSE (deg)")])]
    parts += ["## Switch decisions (skill's model and learned thresholds, online)",
              "Primitive j+1 starts once the belief of having reached it is at least the threshold "
              "(learned on the training demos: least mean absolute error against the labelled "
              "boundaries). A commanded switch (the lift) is decided from the duration model while the "
              "slide is held. Error: decision vs labelled boundary.",
              markdown_table(decisions, [("split", "Set"), ("against", "Against"), ("boundary", "Boundary"), ("commanded", "Commanded"),
                                         ("threshold", "Threshold"), ("mean_error_ms", "Mean |error| (ms)"),
                                         ("max_error_ms", "Max |error| (ms)"), ("undecided", "Undecided")])]
    parts += ["## The press", _press_text(skill)]
    naive, merged = jumps
    parts += ["## Primitive boundaries",
              "Pose jump (normalized, Euclidean over 6 dims) between the last sample of a primitive and "
              "the first of the next: per-primitive GMRs concatenated vs GMR of the merged model.",
              markdown_table([{"boundary": f"{k + 1}->{k + 2}", "naive": float(a), "merged": float(b)}
                              for k, (a, b) in enumerate(zip(naive, merged))],
                             [("boundary", "Boundary"), ("naive", "Concatenated"), ("merged", "Merged")])]
    parts += ["## Figures"] + [f"![{name}]({name})" for name in figures]
    with atomic_path(path) as tmp:
        tmp.write_text("\n\n".join(parts) + "\n")
