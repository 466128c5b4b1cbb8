"""`drake-lfd quickstart`: the whole pipeline on the shipped demonstrations, into one report folder
(preprocess -> train -> evaluate -> simulate one pick -> compare). Exits 1 when the pick fails."""

from pathlib import Path


def register(subparsers):
    parser = subparsers.add_parser(
        "quickstart", help="preprocess -> train -> evaluate -> simulate -> compare, on the shipped demos")
    parser.add_argument("-o", "--out", type=Path, default=Path("report"), help="report folder (default report/)")
    parser.add_argument("--scenario", type=Path, help="scenario of the pick (default: the book's)")
    parser.add_argument("--components", default="15",
                        help="pose GMM components per primitive: 15 (the thesis's best, default) or auto (BIC, slower)")
    parser.set_defaults(func=run)


def run(args):
    from drake_lfd.analysis.quickstart import run_quickstart
    from drake_lfd.learning.training import parse_components

    result = run_quickstart(args.out, args.scenario, parse_components(args.components))
    print(f"\nreport: {result.index}")
    if not result.pick_succeeded:
        print("quickstart: the closed-loop pick failed (see the simulate step above)")
        return 1
    return 0
