"""`drake-lfd campaign`: N randomized closed-loop episodes in parallel, and their report."""

from pathlib import Path

from drake_lfd.app.ablations import ABLATIONS
from drake_lfd.errors import ConfigError
from drake_lfd.station.scenario import OBJECTS, parse_objects


def register(subparsers):
    parser = subparsers.add_parser(
        "campaign", help="randomized closed-loop episodes in parallel: success table per object",
        description="Each episode moves the stack (+-3 cm x/y, +-2 cm height) and the object "
                    "(+-1 cm, +-10 deg); the controller knows the stack's x/y within 5 mm and "
                    "finds its height by contact.")
    parser.add_argument("--skill", required=True, type=Path, help="skill file (drake-lfd train)")
    parser.add_argument("--episodes", type=int, default=20, help="number of episodes (default 20)")
    parser.add_argument("--objects", default="all", help="all, or a comma list of " + ", ".join(OBJECTS))
    parser.add_argument("--seed", type=int, default=0, help="seed of the draws (default 0)")
    parser.add_argument("--workers", type=int, default=0, help="processes (default: all cores)")
    parser.add_argument("--inject-miss", action="store_true",
                        help="shift every first slide beside the object, to measure the retry")
    parser.add_argument("--ablation", default="full", choices=list(ABLATIONS),
                        help="the controller with one hand rule removed or put back: " +
                             "; ".join(f"{name}: {text}" for name, (text, _, _) in ABLATIONS.items()))
    parser.add_argument("-o", "--out", type=Path, default=Path("runs/campaign"), help="report folder")
    parser.set_defaults(func=run)


def run(args):
    from tqdm import tqdm

    from drake_lfd.analysis.campaign_report import COLUMNS, run_campaign_to_folder
    from drake_lfd.io.tables import markdown_table

    objects = parse_objects(args.objects)
    if args.episodes < 1:
        raise ConfigError(f"--episodes: expected a positive number, got {args.episodes}")
    rows, paths = run_campaign_to_folder(args.skill, args.episodes, objects, args.seed, args.out,
                                         workers=args.workers or None, inject_miss=args.inject_miss,
                                         ablation=args.ablation,
                                         progress=lambda it, total: tqdm(it, total=total, desc="episodes"))
    print(markdown_table(rows, COLUMNS))
    for path in paths:
        print(f"wrote {path}")
    return 0
