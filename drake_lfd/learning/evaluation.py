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


def switcher_rows(dataset, config, grid=SWITCHER_GRID, progress=None):
    """Tables 5.1/5.2: per (features, mixtures), split and decoder (online filter, Viterbi):
    accuracy and macro precision, recall, F1 of the primitive over all samples of the split."""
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
            truth = dataset.labels[chosen]
            decoded = {"online": [hmm.filter(x).argmax(axis=1) + 1 for x in sequences],
                       "viterbi": [hmm.viterbi(x)[0] + 1 for x in sequences]}
            for decoder, predicted in decoded.items():
                scores = classification_scores(truth, np.array(predicted), classes)
                rows.append({"split": split, "decoder": decoder, "force_components": n_features,
                             "gaussians": n_mixtures, **scores})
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
    """The switcher's decisions (learning/switch_thresholds.py) per split and boundary: the
    skill's threshold and the decision's error against the labelled boundary, ms (mean and
    largest absolute), with how many demos never decided."""
    ms = 1e3 * skill.sample_period
    rows = []
    for split in SPLITS:
        chosen = _split_mask(dataset, split)
        if not chosen.any():
            continue
        sequences = [skill.features(w) for w in dataset.wrench[chosen]]
        labels = np.asarray(dataset.labels)[chosen]
        errors = decision_errors(skill.hmm, skill.switch_thresholds, sequences, labels)
        for b in range(errors.shape[1]):
            decided = [np.any(decisions(skill.hmm, skill.switch_thresholds, x)[0] >= b + 2) for x in sequences]
            rows.append({"split": split, "boundary": f"{b + 1}->{b + 2}",
                         "commanded": bool(COMMANDED[b]), "threshold": float(skill.switch_thresholds[b]),
                         "mean_error_ms": float(errors[:, b].mean() * ms), "max_error_ms": float(errors[:, b].max() * ms),
                         "undecided": int(len(decided) - sum(decided))})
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
            rows.append({"split": split, "demo": "all" if n is None else names[n],
                         "primitive_accuracy": float(np.mean(primitives == dataset.labels[demos])),
                         **pose_scores(dataset.pose[demos], poses, *scales)})
    return rows
