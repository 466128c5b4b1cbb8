"""`drake-lfd preprocess DEMOS... -o dataset.npz [--config preprocess.yaml] [--plots DIR]
[--[no-]compensate-tool-inertia] [--failed-attempts DIR] [--topic FIELD=TOPIC]... [--sort-stamps]
[--rig RIG.yaml] [--skip-invalid]`."""

import argparse


def run(args):
    import dataclasses
    import sys

    from drake_lfd.app.jobs import preprocess_bags
    from drake_lfd.io.yaml_config import load_preprocess_config, load_rig_description

    config = load_preprocess_config(args.config)
    rig = load_rig_description(args.rig)
    if args.compensate_tool_inertia is not None:
        config = dataclasses.replace(config, compensate_tool_inertia=args.compensate_tool_inertia)
    from drake_lfd.io.rosbag.topics import topics_from_options

    result = preprocess_bags(args.demos, config, args.output, failure_paths=failed_attempt_paths(args.failed_attempts),
                             topics=topics_from_options(args.topic), sort_stamps=args.sort_stamps, rig=rig,
                             skip_invalid=args.skip_invalid)
    for skipped in result.dataset.header.get("skipped_recordings", []):
        print(f"drake-lfd preprocess: skipped a recording: {skipped['error']}", file=sys.stderr)
    print(f"wrote {args.output}: {result.dataset.summary()}")
    if args.plots:
        from drake_lfd.analysis.preprocess_plots import save_figures
        for path in save_figures(result, args.plots):
            print(f"wrote {path}")
    return 0


def failed_attempt_paths(folder):
    """The recordings in a folder of failed attempts (bag files and ROS2 bag folders), sorted."""
    from pathlib import Path

    from drake_lfd.errors import ConfigError

    if folder is None:
        return []
    folder = Path(folder)
    if not folder.is_dir():
        raise ConfigError(f"--failed-attempts {folder}: expected a folder of failed attempts' recordings")
    paths = sorted(p for p in folder.iterdir() if p.suffix == ".bag" or (p.is_dir() and (p / "metadata.yaml").exists()))
    if not paths:
        raise ConfigError(f"--failed-attempts {folder}: no recordings (.bag files or ROS2 bag folders) in it")
    return paths


def register(subparsers):
    parser = subparsers.add_parser(
        "preprocess", help="bags -> aligned, labelled dataset (.npz)",
        description="Synchronize, transform, filter, score outliers, split, relativize, normalize, "
                    "DTW-align and segment demonstrations into an AlignedDataset file.")
    parser.add_argument("demos", nargs="+", metavar="DEMO", help="bag files or ROS2 bag folders")
    parser.add_argument("-o", "--output", required=True, help="dataset file to write (.npz)")
    parser.add_argument("--config", help="preprocess YAML (see examples/preprocess.yaml)")
    parser.add_argument("--plots", metavar="DIR", help="write the preprocessing figures (PNG) here")
    parser.add_argument("--compensate-tool-inertia", action=argparse.BooleanOptionalAction, default=None,
                        help="remove (or not) the tool's inertial load from the wrench, besides its weight "
                             "(the config's compensate_tool_inertia, on by default); the skill's switcher "
                             "then does the same online")
    parser.add_argument("--topic", action="append", metavar="FIELD=TOPIC", default=[],
                        help="topic of a demo field (pose, wrench, joints) in every recording, instead of "
                             "detecting it by message type; joints= skips the joints")
    parser.add_argument("--sort-stamps", action="store_true",
                        help="sort messages whose stamps go backwards instead of refusing the recording")
    parser.add_argument("--rig", metavar="FILE",
                        help="the recordings' rig (YAML, see models/rigs/scoop_rig.yaml, ours and the default): "
                             "what the pose is of, sensor and tool frames, tool load, sensor range, frame ids")
    parser.add_argument("--failed-attempts", metavar="DIR",
                        help="recordings of failed attempts (empty lifts; sidecar success false): the "
                             "retry's failure model learns from them (`demos record --failures-out`)")
    parser.add_argument("--skip-invalid", action="store_true",
                        help="leave out a recording that cannot be read or fails the rig's checks (each named "
                             "with its error, and listed in the dataset's header) instead of stopping")
    parser.set_defaults(func=run)
