"""`drake-lfd preprocess DEMOS... -o dataset.npz [--config preprocess.yaml] [--plots DIR]`."""


def run(args):
    from drake_lfd.app.jobs import preprocess_bags
    from drake_lfd.io.yaml_config import load_preprocess_config

    result = preprocess_bags(args.demos, load_preprocess_config(args.config), args.output)
    print(f"wrote {args.output}: {result.dataset.summary()}")
    if args.plots:
        from drake_lfd.analysis.preprocess_plots import save_figures
        for path in save_figures(result, args.plots):
            print(f"wrote {path}")
    return 0


def register(subparsers):
    parser = subparsers.add_parser(
        "preprocess", help="bags -> aligned, labelled dataset (.npz)",
        description="Synchronize, transform, filter, score outliers, split, relativize, normalize, "
                    "DTW-align and segment demonstrations into an AlignedDataset file.")
    parser.add_argument("demos", nargs="+", metavar="DEMO", help="bag files or ROS2 bag folders")
    parser.add_argument("-o", "--output", required=True, help="dataset file to write (.npz)")
    parser.add_argument("--config", help="preprocess YAML (see examples/preprocess.yaml)")
    parser.add_argument("--plots", metavar="DIR", help="write the preprocessing figures (PNG) here")
    parser.set_defaults(func=run)
