"""The thesis's chapter-5 evaluation as rows of numbers (tables 5.1–5.4 and the integrated
HMM + GMR run), on a dataset's train and test demos. Formatting lives in the evaluate command."""

import dataclasses

import numpy as np

from drake_lfd.learning.gmr import gmr
from drake_lfd.learning.metrics import classification_scores, regression_scores
from drake_lfd.learning.pose_model import primitive_training_data
from drake_lfd.learning.rollout import integrated_rollout
from drake_lfd.learning.switch_thresholds import COMMANDED, decision_errors, decisions
from drake_lfd.learning.training import train_pose, train_switcher, training_mask

SWITCHER_GRID = tuple((f, m) for f in (2, 3, 6) for m in (1, 2, 3))
GMR_COMPONENTS = (5, 10, 15, 20, 30)
SPLITS = ("train", "test")


def _split_mask(dataset, split):
    return np.asarray(dataset.split) == split


def references(dataset, chosen):
    """{name: (n, S) labels} to score the chosen demos against: the segmentation's "labels",
    and the teacher's "truth" (the sidecars' phases) when every chosen demo has it."""
    out = {"labels": np.asarray(dataset.labels)[chosen]}
    truth = np.asarray(dataset.true_labels)[chosen]
    if truth.size and np.all(truth.min(axis=1) > 0):
        out["truth"] = truth
    return out


def switcher_rows(dataset, config, grid=SWITCHER_GRID, progress=None):
    """Tables 5.1/5.2: per (features, mixtures), split, decoder (online filter, Viterbi) and
    reference (the segmentation's labels, the teacher's true phases): accuracy and macro
    precision, recall, F1 of the primitive over all samples of the split."""
    mask = training_mask(dataset, config)
    classes = list(range(1, 4))
    rows = []
    for n_features, n_mixtures in (progress(grid) if progress else grid):
        hmm, features = train_switcher(
            dataset, mask, dataclasses.replace(config, n_features=n_features, n_mixtures=n_mixtures))
        for split in SPLITS:
            chosen = _split_mask(dataset, split)
            if not chosen.any():
                continue
            sequences = [features(w) for w in dataset.wrench[chosen]]
            decoded = {"online": [hmm.filter(x).argmax(axis=1) + 1 for x in sequences],
                       "viterbi": [hmm.viterbi(x)[0] + 1 for x in sequences]}
            for against, truth in references(dataset, chosen).items():
                for decoder, predicted in decoded.items():
                    scores = classification_scores(truth, np.array(predicted), classes)
                    rows.append({"split": split, "decoder": decoder, "against": against,
                                 "force_components": n_features, "gaussians": n_mixtures, **scores})
    return rows


def pose_scores(true, predicted, position_scale, orientation_scale):
    """Position (first 3) and orientation (last 3) MSE/RMSE/variance in normalized units, and
    RMSE in mm and degrees (normalized value × scale; scales in m and rad)."""
    position = regression_scores(true[..., :3], predicted[..., :3])
    orientation = regression_scores(true[..., 3:], predicted[..., 3:])
    row = {f"position_{k}": v for k, v in position.items()}
    row.update({f"orientation_{k}": v for k, v in orientation.items()})
    row["position_rmse_mm"] = position["rmse"] * position_scale * 1e3
    row["orientation_rmse_deg"] = float(np.degrees(orientation["rmse"] * orientation_scale))
    return row


def gmr_rows(dataset, config, components=GMR_COMPONENTS, progress=None):
    """Tables 5.3/5.4: per component count, GMR of the merged model over the tiled time axis
    vs each demo's primitives resampled to the reference lengths (the training targets)."""
    mask = training_mask(dataset, config)
    rows = []
    for k in (progress(components) if progress else components):
        merged = train_pose(dataset, mask, dataclasses.replace(config, components=k)).merged
        regressor = gmr(merged, [0], list(range(1, 7)))
        for split in SPLITS:
            chosen = _split_mask(dataset, split)
            if not chosen.any():
                continue
            data = np.concatenate(primitive_training_data(
                dataset.time, dataset.pose[chosen], dataset.labels[chosen], dataset.primitive_lengths))
            predicted = regressor.predict_mean(data[:, 0])
            rows.append({"split": split, "gaussians": k, **pose_scores(
                data[:, 1:], predicted, float(dataset.position_scale), float(dataset.orientation_scale))})
    return rows


def decision_rows(skill, dataset):
    """The switcher's decisions (learning/switch_thresholds.py) per split, reference (labels,
    truth) and boundary: the skill's threshold and the decision's error against the boundary,
    ms (mean and largest absolute), with how many demos never decided."""
    ms = 1e3 * skill.sample_period
    rows = []
    for split in SPLITS:
        chosen = _split_mask(dataset, split)
        if not chosen.any():
            continue
        sequences = [skill.features(w) for w in dataset.wrench[chosen]]
        decided = [decisions(skill.hmm, skill.switch_thresholds, x)[0] for x in sequences]
        for against, labels in references(dataset, chosen).items():
            errors = decision_errors(skill.hmm, skill.switch_thresholds, sequences, labels)
            for b in range(errors.shape[1]):
                rows.append({"split": split, "against": against, "boundary": f"{b + 1}->{b + 2}",
                             "commanded": bool(COMMANDED[b]), "threshold": float(skill.switch_thresholds[b]),
                             "mean_error_ms": float(errors[:, b].mean() * ms),
                             "max_error_ms": float(errors[:, b].max() * ms),
                             "undecided": int(sum(not np.any(d >= b + 2) for d in decided))})
    return rows


def integrated_runs(skill, dataset):
    """Each demo's wrench through the skill's switcher online and the pose from GMR at the
    time within the active primitive: {demo index: (primitives 1-based, beliefs, poses)}."""
    runs = {}
    for n, wrench in enumerate(dataset.wrench):
        primitives, beliefs, poses = integrated_rollout(skill, wrench)
        runs[n] = (primitives + 1, beliefs, poses)
    return runs


def integrated_rows(runs, dataset):
    """Per demo and per split (all samples pooled): primitive accuracy and pose errors."""
    scales = float(dataset.position_scale), float(dataset.orientation_scale)
    names = [str(n) for n in np.asarray(dataset.demo_names)]
    rows = []
    for split in SPLITS:
        chosen = np.flatnonzero(_split_mask(dataset, split))
        if not len(chosen):
            continue
        for n in list(chosen) + [None]:
            demos = chosen if n is None else [n]
            primitives = np.array([runs[i][0] for i in demos])
            poses = np.array([runs[i][2] for i in demos])
            against = references(dataset, demos)
            truth = against.get("truth")
            rows.append({"split": split, "demo": "all" if n is None else names[n],
                         "primitive_accuracy": float(np.mean(primitives == against["labels"])),
                         "primitive_accuracy_truth": float("nan") if truth is None else float(np.mean(primitives == truth)),
                         **pose_scores(dataset.pose[demos], poses, *scales)})
    return rows


def object_rows(skill, runs, dataset):
    """Per split and object (then all): demos, the skill's switcher online (most probable
    primitive) and Viterbi accuracy against the labels and the truth, and the integrated run's
    position and orientation RMSE (mm, deg)."""
    objects = np.array([str(o) or "(unknown)" for o in np.asarray(dataset.objects)])
    scales = float(dataset.position_scale), float(dataset.orientation_scale)
    rows = []
    for split in SPLITS:
        in_split = _split_mask(dataset, split)
        for name in sorted(set(objects[in_split])) + ["all"]:
            demos = np.flatnonzero(in_split & ((objects == name) | (name == "all")))
            if not len(demos):
                continue
            sequences = [skill.features(dataset.wrench[n]) for n in demos]
            decoded = {"online": np.array([skill.hmm.filter(x).argmax(axis=1) + 1 for x in sequences]),
                       "viterbi": np.array([skill.hmm.viterbi(x)[0] + 1 for x in sequences])}
            row = {"split": split, "object": name, "demos": len(demos)}
            against = references(dataset, demos)
            for decoder, predicted in decoded.items():
                for reference in ("labels", "truth"):
                    row[f"{decoder}_{reference}"] = (float(np.mean(predicted == against[reference]))
                                                     if reference in against else float("nan"))
            scores = pose_scores(dataset.pose[demos], np.array([runs[n][2] for n in demos]), *scales)
            row.update(position_rmse_mm=scores["position_rmse_mm"], orientation_rmse_deg=scores["orientation_rmse_deg"])
            rows.append(row)
    return rows


def event_error_rows(dataset):
    """The segmentation's events against the teacher's (sidecar) phases, ms: per demo with
    truth the impact's and the lift's error (detected - true), then per split the mean
    absolute and the largest absolute error."""
    detected = np.asarray(dataset.event_times, dtype=float)
    true = np.asarray(dataset.true_event_times, dtype=float)
    errors = (detected - true) * 1e3
    names = [str(n) for n in np.asarray(dataset.demo_names)]
    has_truth = np.all(np.isfinite(true), axis=1)
    rows = [{"demo": names[n], "split": str(dataset.split[n]), "impact_error_ms": float(errors[n, 0]),
             "lift_error_ms": float(errors[n, 1])} for n in np.flatnonzero(has_truth)]
    for split in SPLITS:
        chosen = has_truth & _split_mask(dataset, split)
        if chosen.any():
            absolute = np.abs(errors[chosen])
            rows += [{"demo": f"mean |error| ({split})", "split": split, "impact_error_ms": float(absolute[:, 0].mean()),
                      "lift_error_ms": float(absolute[:, 1].mean())},
                     {"demo": f"max |error| ({split})", "split": split, "impact_error_ms": float(absolute[:, 0].max()),
                      "lift_error_ms": float(absolute[:, 1].max())}]
    return rows
