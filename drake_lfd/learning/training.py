"""Training the two halves of a skill from an AlignedDataset-like object (duck-typed:
time, pose, wrench, labels, split, outlier, primitive_lengths, normal_force_index,
pitch_torque_index), restricted to a boolean mask of demos."""

from dataclasses import dataclass
from functools import partial

import numpy as np

from drake_lfd.errors import ConfigError

from drake_lfd.learning.blas_threads import single_blas_thread
from drake_lfd.learning.features import ForceFeatures, feature_indices, wrench_point_shift
from drake_lfd.learning.hmm import GmmHmm, fit_best_single_demo
from drake_lfd.learning.hsmm import GmmHsmm
from drake_lfd.learning.pose_model import fit_pose_model, primitive_training_data

HMM_VARIANTS = ("explicit-duration", "joint", "best-single-demo")
# The explicit-duration model's longest tracked segment: this many standard deviations past the
# longest mean duration (the hazard beyond is held), samples.
DURATION_SPAN_SIGMAS = 8.0


@dataclass(frozen=True)
class TrainingConfig:
    """n_features: 2, 3 or 6 force features; n_mixtures: per HMM state; components: "auto"
    (BIC over `candidates`) or a fixed count per primitive; hmm_variant: "explicit-duration"
    (learning/hsmm.py: Gaussian durations from the demos' own segment lengths, EM over all
    demos), "joint" Baum–Welch of the ordinary HMM over all demos or the thesis's
    "best-single-demo"; drop_outliers: leave the training demos preprocessing flagged as outliers
    out (the default, as the thesis does: one mis-segmented demo, its contact labelled 0.9 s late
    and 23 cm forward, moved the mean contact pose 2 cm onto the objects' tops)."""

    n_features: int = 2
    n_mixtures: int = 2
    components: object = "auto"
    candidates: tuple = tuple(range(3, 36))
    hmm_variant: str = "explicit-duration"
    drop_outliers: bool = True
    # The point the switcher's wrench is taken about (learning/features.py): "tool" (the blade
    # tip) or "sensor" (the thesis's, with the contact's lever arm in the pitch torque).
    wrench_point: str = "tool"
    gmm_reg_covar: float = 1e-8
    gmm_tol: float = 1e-10
    gmm_max_iter: int = 500
    gmm_n_init: int = 1
    # Variance floor on the HMM's emissions, standardized units: a few demos teach very tight
    # free-air statistics (the pitch torque's std is 0.04 N*m); 0.3 keeps a single inertial
    # spike in closed loop from flipping the left-to-right filter into contact for good.
    hmm_reg_covar: float = 0.3
    hmm_tol: float = 1e-6
    hmm_max_iter: int = 100
    seed: int = 0
    # The switch thresholds' choice (learning/switch_thresholds.py): a threshold whose mean
    # decision error on the training demos is within this many samples of the least counts as
    # tied with it, and ties go to the threshold nearest 1/2 (0: exact ties only).
    threshold_tolerance: float = 0.0

    def as_dict(self):
        return {name: (list(v) if isinstance(v, tuple) else v) for name, v in vars(self).items()}


def training_mask(dataset, config):
    """Demos used for training: the train split, less the flagged outliers unless kept."""
    mask = np.asarray(dataset.split) == "train"
    if config.drop_outliers:
        mask &= ~np.asarray(dataset.outlier, dtype=bool)
    if not mask.any():
        raise ValueError("no training demos (split == 'train'" + (", not flagged as an outlier" if config.drop_outliers
                                                                    else "") + ") in the dataset")
    return mask


def train_switcher(dataset, mask, config):
    """(GmmHmm, ForceFeatures) from the masked demos' wrenches and labels."""
    indices = feature_indices(config.n_features, int(dataset.normal_force_index),
                              int(dataset.pitch_torque_index))
    shift = wrench_point_shift(config.wrench_point, dataset.X_ST, dataset.force_scale, dataset.torque_scale)
    features = ForceFeatures.fit(dataset.wrench[mask], indices, shift)
    sequences = [features(w) for w in dataset.wrench[mask]]
    states = [np.asarray(l, dtype=int) - 1 for l in dataset.labels[mask]]
    options = dict(reg_covar=config.hmm_reg_covar, tol=config.hmm_tol, max_iter=config.hmm_max_iter,
                   seed=config.seed)
    fit = {"joint": GmmHmm.fit, "best-single-demo": fit_best_single_demo}.get(config.hmm_variant)
    if config.hmm_variant == "explicit-duration":
        fit = partial(fit_explicit_duration, segment_samples(dataset, mask))
    if fit is None:
        raise ValueError(f"hmm_variant must be one of {HMM_VARIANTS}, got {config.hmm_variant!r}")
    with single_blas_thread():
        return fit(sequences, states, config.n_mixtures, **options), features


def segment_samples(dataset, mask):
    """Per primitive, the masked demos' segment lengths in samples of the dataset's time base:
    their own durations before alignment (AlignedDataset.segment_durations), since alignment
    gives every demo the reference's lengths."""
    period = float(dataset.time[1] - dataset.time[0])
    return list(np.asarray(dataset.segment_durations, dtype=float)[mask].T / period)


def fit_explicit_duration(durations, sequences, states, n_mixtures, *, reg_covar, tol, max_iter, seed):
    """GmmHsmm: labels and the demos' own segment lengths (`durations`, per primitive) start it;
    EM over all sequences fits the emissions with the durations held (the aligned sequences'
    segments all have the reference's lengths: they would teach a timer)."""
    longest = max(np.mean(d) + DURATION_SPAN_SIGMAS * max(np.std(d), 1.0) for d in durations[:-1])
    initial = GmmHsmm.from_labels(sequences, states, n_mixtures, max_duration=int(np.ceil(longest)),
                                  durations=durations, reg_covar=reg_covar, seed=seed)
    return initial.baum_welch(sequences, reg_covar=reg_covar, tol=tol, max_iter=max_iter, update_durations=False)


def train_pose(dataset, mask, config, progress=None):
    """PoseModel (per-primitive GMMs, merged GMM, BIC curves) from the masked demos."""
    data = primitive_training_data(dataset.time, dataset.pose[mask], dataset.labels[mask],
                                   dataset.primitive_lengths)
    with single_blas_thread():
        return fit_pose_model(data, config.components, candidates=config.candidates, progress=progress,
                              reg_covar=config.gmm_reg_covar, tol=config.gmm_tol,
                              max_iter=config.gmm_max_iter, n_init=config.gmm_n_init, seed=config.seed)


def parse_components(text):
    """"auto" or a positive integer (as text) -> "auto" or the int; ConfigError otherwise."""
    if text == "auto":
        return "auto"
    try:
        value = int(text)
    except ValueError:
        raise ConfigError(f"--components: expected 'auto' or a positive integer, got {text!r}") from None
    if value < 1:
        raise ConfigError(f"--components: expected a positive integer, got {value}")
    return value
