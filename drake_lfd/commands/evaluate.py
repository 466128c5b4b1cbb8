"""`drake-lfd evaluate skill.npz dataset.npz -o DIR`: the thesis's tables 5.1–5.4, the
integrated HMM + GMR run, boundary jumps, and figures, as markdown + CSV + PNG."""

import functools
from pathlib import Path


def register(subparsers):
    parser = subparsers.add_parser("evaluate", help="tables, metrics and figures of a skill on a dataset",
                                   description=__doc__)
    parser.add_argument("skill", help="skill file from `drake-lfd train`")
    parser.add_argument("dataset", help="aligned dataset .npz (train and test demos)")
    parser.add_argument("-o", "--output", required=True, help="folder for report.md, CSVs and PNGs")
    parser.add_argument("--components", type=int, nargs="+", default=None,
                        help="component counts of tables 5.3/5.4 (default 5 10 15 20 30)")
    parser.set_defaults(func=run)


def run(args):
    from tqdm import tqdm

    from drake_lfd.analysis.evaluation_report import evaluate_skill
    from drake_lfd.errors import DatasetFileError
    from drake_lfd.io.dataset_file import load_dataset
    from drake_lfd.io.skill_file import load_skill

    skill = load_skill(args.skill)
    dataset = load_dataset(args.dataset)
    title = f"Evaluation of {Path(args.skill).name} on {Path(args.dataset).name}"
    try:
        report, figures, _ = evaluate_skill(skill, dataset, args.output, title, args.components,
                                         progress=functools.partial(tqdm, leave=False))
    except DatasetFileError as error:
        raise DatasetFileError(f"{args.dataset}: {error}") from None
    print(f"wrote {report} ({len(figures)} figures, 3 CSV tables)")
    return 0
