"""`drake-lfd demos SUBCOMMAND`: work with demonstration bags (`demos info PATH...`,
`demos record --objects ... --out DIR`).

A subcommand is a `register_<name>(commands)` function below, listed in SUBCOMMANDS.
"""

import sys

from drake_lfd.errors import ConfigError, DrakeLfdError


def add_topic_option(parser):
    parser.add_argument("--topic", action="append", metavar="FIELD=TOPIC", default=[],
                        help="topic of a demo field (pose, wrench, joints), instead of detecting it "
                             "by message type; FIELD= skips the field")


def run_info(args):
    from drake_lfd.io.rosbag.info import format_summary, inspect_bag
    from drake_lfd.io.rosbag.topics import topics_from_options
    from drake_lfd.io.yaml_config import load_rig_description

    topics = topics_from_options(args.topic)
    rig = load_rig_description(args.rig)
    failed = 0
    for i, path in enumerate(args.paths):
        if i:
            print()
        try:
            print(format_summary(inspect_bag(path, topics, rig)))
        except DrakeLfdError as error:
            failed += 1
            print(f"drake-lfd demos info: error: {error}", file=sys.stderr)
    return 2 if failed else 0


def register_info(commands):
    parser = commands.add_parser(
        "info", help="topics, types, counts, rates, duration and demo fields of bags",
        description="Like `rosbag info`, for demonstrations: per bag its storage, topics with "
                    "message types, counts and rates, duration, which topic gives the pose, "
                    "wrench and joints (or why none does), their stamps (backwards, duplicates, gaps, "
                    "jitter), and whether it loads against the rig (its checks and the data's digest).")
    parser.add_argument("paths", nargs="+", metavar="PATH",
                        help=".bag files, ROS2 bag folders, or .db3/.mcap files")
    add_topic_option(parser)
    parser.add_argument("--rig", metavar="FILE",
                        help="the recordings' rig (YAML, see models/rigs/scoop_rig.yaml; ours by default)")
    parser.set_defaults(func=run_info)


def format_record_table(rows):
    lines = [f"{'demo':<28} {'object':<13} {'attempts':<10}  {'success':<7} {'lift [cm]':>9}"]
    for row in rows:
        attempts = f"{row['attempts']}" + (" (1 miss)" if "miss" in row["kinds"] else "")
        lines.append(f"{row['path'].name:<28} {row['object']:<13} {attempts:<10}  "
                     f"{'yes' if row['success'] else 'no':<7} {100 * row['lift_height']:>9.1f}")
    return "\n".join(lines)


def run_record(args):
    from pathlib import Path

    from drake_lfd.demos.recording import record_demos, record_misses
    from drake_lfd.station.scenario import parse_objects

    if args.per_object < 1:
        raise ConfigError(f"--per-object {args.per_object}: expected 1 or more")
    compression = None if args.compression == "none" else args.compression
    if compression and args.storage != "ros1":
        raise ConfigError(f"--compression {compression}: only ros1 bags are chunk-compressed "
                          f"(--storage {args.storage} writes uncompressed ROS2 bags)")
    if args.misses_per_object < 0:
        raise ConfigError(f"--misses-per-object {args.misses_per_object}: expected 0 or more")
    if args.misses_per_object and not args.failures_out:
        raise ConfigError("--misses-per-object: give --failures-out DIR for them")
    objects = parse_objects(args.objects)
    failures = Path(args.failures_out) if args.failures_out else None
    rows = record_demos(Path(args.out), objects, args.per_object, args.seed, args.storage, compression,
                        failures_dir=failures, teacher=args.teacher)
    if args.misses_per_object:
        rows += record_misses(failures, objects, args.misses_per_object, args.seed, args.storage, compression)
    print(format_record_table(rows))
    return 0


def register_record(commands):
    parser = commands.add_parser(
        "record", help="record demos of a simulated kinesthetic teacher as bags",
        description="A simulated teacher scoops each object per_object times through the "
                    "simulated station, varying its motion like a person; every successful demo "
                    "(ground truth: lifted on the scoop) is written as a bag of flange pose "
                    "(100 Hz), sensor wrench (1 kHz) and joints (100 Hz), with a JSON sidecar "
                    "(object, seed, scenario, motion, attempts, true phase boundaries).")
    parser.add_argument("--objects", default="all", help="'all' or e.g. book,plate (default: all)")
    parser.add_argument("--per-object", type=int, default=3, help="demos per object (default: 3)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the teacher's draws (default: 0)")
    parser.add_argument("--out", required=True, metavar="DIR", help="folder for the bags")
    parser.add_argument("--storage", choices=("ros1", "sqlite3", "mcap"), default="ros1",
                        help="bag format (default: ros1 .bag files)")
    parser.add_argument("--compression", choices=("none", "lz4", "bz2"), default="none",
                        help="chunk compression of ros1 bags (default: none)")
    parser.add_argument("--failures-out", metavar="DIR",
                        help="also write each demo's failed attempts here, one bag each (success false)")
    parser.add_argument("--misses-per-object", type=int, default=0,
                        help="and this many deliberately missed slides per object (default: 0)")
    parser.add_argument("--teacher", choices=("steady", "human"), default="steady",
                        help="steady: the scripted teacher's smooth strokes (the shipped demos); human: "
                             "with a person's tremor (8-12 Hz), uneven stroke speeds, a hesitation, press "
                             "wander and the odd re-grasp (demos/human_hand.py)")
    parser.set_defaults(func=run_record)


SUBCOMMANDS = [register_info, register_record]


def register(subparsers):
    parser = subparsers.add_parser("demos", help="inspect or record demonstration bags",
                                   description="Work with demonstration bags.")
    commands = parser.add_subparsers(dest="demos_command", metavar="SUBCOMMAND")
    for register_subcommand in SUBCOMMANDS:
        register_subcommand(commands)

    def show_help(args):
        parser.print_help()
        return 2

    parser.set_defaults(func=show_help)
