"""`drake-lfd train dataset.npz -o skill.npz`: learn the switcher HMM and the pose GMM."""

import datetime
import functools
import platform

import numpy as np

import drake_lfd
from drake_lfd.errors import ConfigError, DatasetFileError
from drake_lfd.learning.training import (HMM_VARIANTS, TrainingConfig, train_pose, train_switcher,
                                         training_mask)

_PREPROCESSING_FIELDS = ("position_scale", "orientation_scale", "wrench_scale", "force_scale", "torque_scale",
                         "orientation_representation",
                         "cutoff_hz", "order", "sample_rate_hz", "normal_force_index", "pitch_torque_index",
                         "reference_index")


def _components(text):
    if text == "auto":
        return "auto"
    try:
        value = int(text)
    except ValueError:
        raise ConfigError(f"--components: expected 'auto' or a positive integer, got {text!r}") from None
    if value < 1:
        raise ConfigError(f"--components: expected a positive integer, got {value}")
    return value


def register(subparsers):
    parser = subparsers.add_parser("train", help="learn a skill (HMM switcher + merged pose GMM) from a dataset",
                                   description=__doc__)
    parser.add_argument("dataset", help="aligned dataset .npz from `drake-lfd preprocess`")
    parser.add_argument("-o", "--output", required=True, help="skill file to write (.npz)")
    parser.add_argument("--features", type=int, choices=(2, 3, 6), default=2,
                        help="force features: 2 {normal, pitch}, 3 {+drag}, 6 all (default 2)")
    parser.add_argument("--mixtures", type=int, default=2, help="Gaussians per HMM state (default 2)")
    parser.add_argument("--components", default="auto",
                        help="pose GMM components per primitive: auto (BIC over 3..35) or K (default auto)")
    parser.add_argument("--min-components", type=int, default=3, help="BIC sweep start (default 3)")
    parser.add_argument("--max-components", type=int, default=35, help="BIC sweep end, inclusive (default 35)")
    parser.add_argument("--hmm-variant", choices=HMM_VARIANTS, default="joint",
                        help="joint Baum-Welch over all demos, or the thesis's best single-demo model")
    parser.add_argument("--drop-outliers", action="store_true", help="leave demos flagged as outliers out")
    parser.add_argument("--seed", type=int, default=0, help="k-means seed (default 0)")
    parser.add_argument("--hmm-reg-covar", type=float, default=TrainingConfig.hmm_reg_covar,
                        help="variance floor added to the HMM's emission covariances, in standardized "
                             f"units (default {TrainingConfig.hmm_reg_covar})")
    parser.add_argument("--demo-stack", type=float, nargs=4, default=DEFAULT_DEMO_STACK,
                        metavar=("X", "Y", "Z", "YAW_DEG"),
                        help="where the stack stood during the demos: its frame K in the base frame "
                             "(default: the default scenario's 0.5 0 0.4 0)")
    parser.set_defaults(func=run)


# Where the stack stood while the demos were recorded ([x, y, z] of its frame K in B, and its
# yaw in degrees): the default scenario's, where the shipped demos were made.
DEFAULT_DEMO_STACK = (0.5, 0.0, 0.40, 0.0)


def build_skill(dataset, config, progress=None, demo_stack=DEFAULT_DEMO_STACK):
    """Trains on the dataset's training demos and returns a Skill (not yet saved)."""
    from drake_lfd.io.skill_file import Skill
    from drake_lfd.learning.contact_profile import mean_contact_pose, normal_force_profile

    mask = training_mask(dataset, config)
    hmm, features = train_switcher(dataset, mask, config)
    pose = train_pose(dataset, mask, config, progress=progress)
    curves = pose.bic_curves
    preprocessing = {name: _plain(getattr(dataset, name)) for name in _PREPROCESSING_FIELDS
                     if hasattr(dataset, name)}
    preprocessing["contact_pose_B"] = mean_contact_pose(dataset.contact_pose[mask]).tolist()
    preprocessing["demo_stack_pose"] = [float(v) for v in demo_stack]
    preprocessing["normal_force_profile"] = normal_force_profile(
        dataset.wrench[mask], getattr(dataset, "force_scale", dataset.wrench_scale),
        int(dataset.normal_force_index)).tolist()
    names = [str(n) for n in np.asarray(dataset.demo_names)]
    provenance = {
        "train_demos": [n for n, used in zip(names, mask) if used],
        "demo_names": names, "config": config.as_dict(),
        "dataset_header": getattr(dataset, "header", {}),
        "hmm_log_likelihood_trace": hmm.fit_report.log_likelihood_trace if hmm.fit_report else [],
        "drake_lfd_version": drake_lfd.__version__, "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    return Skill(
        hmm=hmm, features=features, pose_gmm=pose.merged, time=np.asarray(dataset.time, dtype=float),
        primitive_lengths=np.asarray(dataset.primitive_lengths, dtype=int),
        primitive_components=np.array([g.n_components for g in pose.primitive_gmms]),
        preprocessing=preprocessing, X_FT=np.asarray(dataset.X_FT, dtype=float),
        X_ST=np.asarray(dataset.X_ST, dtype=float), provenance=provenance,
        bic_n_components=None if curves[0] is None else curves[0].n_components,
        bic_values=None if curves[0] is None else np.stack([c.bic for c in curves]))


def _plain(value):
    value = np.asarray(value)
    return value.item() if value.ndim == 0 else value.tolist()


def run(args):
    from tqdm import tqdm

    from drake_lfd.io.dataset_file import load_dataset
    from drake_lfd.io.skill_file import save_skill

    if args.mixtures < 1:
        raise ConfigError(f"--mixtures: expected a positive integer, got {args.mixtures}")
    if not 1 <= args.min_components <= args.max_components:
        raise ConfigError("--min-components/--max-components: expected 1 <= min <= max")
    config = TrainingConfig(n_features=args.features, n_mixtures=args.mixtures,
                            components=_components(args.components),
                            candidates=tuple(range(args.min_components, args.max_components + 1)),
                            hmm_variant=args.hmm_variant, drop_outliers=args.drop_outliers, seed=args.seed,
                            hmm_reg_covar=args.hmm_reg_covar)
    dataset = load_dataset(args.dataset)
    try:
        skill = build_skill(dataset, config, progress=functools.partial(tqdm, leave=False),
                            demo_stack=tuple(args.demo_stack))
    except ValueError as error:
        raise DatasetFileError(f"{args.dataset}: cannot train on this dataset: {error}") from None
    path = save_skill(skill, args.output)
    counts = ", ".join(str(c) for c in skill.primitive_components)
    print(f"wrote {path}: HMM {skill.hmm.n_states} states x {skill.hmm.n_mixtures} mixtures over "
          f"{', '.join(skill.features.names)}; pose GMM components per primitive {counts}")
    return 0
