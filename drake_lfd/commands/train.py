"""`drake-lfd train dataset.npz -o skill.npz`: learn the switcher HMM and the pose GMM."""

import functools

from drake_lfd.errors import ConfigError
from drake_lfd.learning.skill import DEFAULT_DEMO_STACK
from drake_lfd.learning.features import WRENCH_POINTS
from drake_lfd.learning.training import HMM_VARIANTS, TrainingConfig, parse_components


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
    parser.add_argument("--hmm-variant", choices=HMM_VARIANTS, default=TrainingConfig.hmm_variant,
                        help="explicit-duration (HSMM, the default), joint Baum-Welch of the ordinary HMM "
                             "over all demos, or the thesis's best single-demo HMM")
    parser.add_argument("--wrench-point", choices=WRENCH_POINTS, default=TrainingConfig.wrench_point,
                        help="the switcher's wrench about the tool's origin (the blade tip, default) or the "
                             "sensor's (the thesis's: the pitch torque carries the contact's lever arm)")
    parser.add_argument("--keep-outliers", action="store_true",
                        help="train on the demos preprocessing flagged as outliers too (by default they are left out)")
    parser.add_argument("--seed", type=int, default=0, help="k-means seed (default 0)")
    parser.add_argument("--hmm-reg-covar", type=float, default=TrainingConfig.hmm_reg_covar,
                        help="variance floor added to the HMM's emission covariances, in standardized "
                             f"units (default {TrainingConfig.hmm_reg_covar})")
    parser.add_argument("--threshold-tolerance", type=float, default=TrainingConfig.threshold_tolerance,
                        help="switch thresholds whose mean decision error on the training demos is within "
                             "this many samples of the least tie, and ties go to the one nearest 1/2 "
                             f"(default {TrainingConfig.threshold_tolerance:g}: exact ties only)")
    parser.add_argument("--demo-stack", type=float, nargs=4, default=DEFAULT_DEMO_STACK,
                        metavar=("X", "Y", "Z", "YAW_DEG"),
                        help="where the stack stood during the demos: its frame K in the base frame "
                             "(default: the default scenario's 0.5 0 0.4 0)")
    parser.set_defaults(func=run)


def run(args):
    from tqdm import tqdm

    from drake_lfd.app.jobs import train_skill_file

    if not args.threshold_tolerance >= 0:
        raise ConfigError(f"--threshold-tolerance: expected a number of samples >= 0, got {args.threshold_tolerance}")
    if args.mixtures < 1:
        raise ConfigError(f"--mixtures: expected a positive integer, got {args.mixtures}")
    if not 1 <= args.min_components <= args.max_components:
        raise ConfigError("--min-components/--max-components: expected 1 <= min <= max")
    config = TrainingConfig(n_features=args.features, n_mixtures=args.mixtures,
                            components=parse_components(args.components),
                            candidates=tuple(range(args.min_components, args.max_components + 1)),
                            hmm_variant=args.hmm_variant, drop_outliers=not args.keep_outliers,
                            wrench_point=args.wrench_point, seed=args.seed,
                            hmm_reg_covar=args.hmm_reg_covar, threshold_tolerance=args.threshold_tolerance)
    skill = train_skill_file(args.dataset, config, args.output, args.demo_stack,
                             progress=functools.partial(tqdm, leave=False))
    path = args.output
    counts = ", ".join(str(c) for c in skill.primitive_components)
    print(f"wrote {path}: HMM {skill.hmm.n_states} states x {skill.hmm.n_mixtures} mixtures over "
          f"{', '.join(skill.features.names)}; pose GMM components per primitive {counts}")
    return 0
