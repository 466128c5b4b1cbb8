"""`drake-lfd thesis --preset examples/thesis_preset.yaml -o DIR`: the thesis's settings on the
shipped demos, its tables beside the numbers it publishes."""

from pathlib import Path


def register(subparsers):
    parser = subparsers.add_parser(
        "thesis", help="the thesis's settings on the shipped demos, beside its published numbers",
        description="Preprocess, train and evaluate with the preset (Euler angles, BIC over 3..35, the "
                    "thesis's HMM variant, its outlier dropped, an 11/3 split), then print tables 5.1-5.4 "
                    "and the integrated results beside data/thesis/published.yaml.")
    parser.add_argument("--preset", type=Path, default=Path("examples/thesis_preset.yaml"),
                        help="the preset (default examples/thesis_preset.yaml)")
    parser.add_argument("-o", "--out", type=Path, default=Path("thesis"), help="output folder (default thesis/)")
    parser.add_argument("--demos", type=Path, default=None, metavar="DIR",
                        help="the demos' folder of .bag files (default: the shipped demos)")
    parser.set_defaults(func=run)


def run(args):
    import functools

    from tqdm import tqdm

    from drake_lfd.analysis.thesis_comparison import reproduce_thesis
    from drake_lfd.analysis.thesis_preset import load_thesis_preset

    from drake_lfd.paths import DEMOS_DIR

    preset = load_thesis_preset(args.preset)
    path, _, findings = reproduce_thesis(preset, args.out, progress=functools.partial(tqdm, leave=False),
                                         demos_dir=args.demos or DEMOS_DIR)
    for finding, thesis, ours, holds in findings:
        print(f"{finding}: thesis {thesis}; ours {ours}" + ("" if holds is None else f" ({'holds' if holds else 'does not hold'})"))
    print(f"wrote {path}")
    return 0
