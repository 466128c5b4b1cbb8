"""`drake-lfd compare RUN DEMOS... -o DIR`: a closed-loop run against the demonstrations
(DTW distance, pose RMSE after alignment, per demo), as markdown + CSV + PNG."""


def register(subparsers):
    parser = subparsers.add_parser("compare", help="compare a simulated run with the demonstrations",
                                   description=__doc__)
    parser.add_argument("run", help="run folder (drake-lfd simulate --out), its run.bag or run.npz")
    parser.add_argument("demos", nargs="+", metavar="DEMO", help="demonstration bags")
    parser.add_argument("-o", "--output", required=True, help="folder for compare.md, compare.csv, compare_*.png")
    parser.add_argument("--config", help="preprocess YAML (default: the preprocessing defaults)")
    parser.set_defaults(func=run)


def run(args):
    from drake_lfd.analysis.compare_report import write_comparison_report
    from drake_lfd.io.yaml_config import load_preprocess_config

    config = load_preprocess_config(args.config).validate()
    text, paths = write_comparison_report(args.run, args.demos, args.output, config)
    print(text)
    for path in paths:
        print(f"wrote {path}")
    return 0
