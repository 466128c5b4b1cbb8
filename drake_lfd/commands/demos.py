"""`drake-lfd demos SUBCOMMAND`: work with demonstration bags (`demos info PATH...`).

A subcommand is a `register_<name>(commands)` function below, listed in SUBCOMMANDS.
"""

import sys

from drake_lfd.errors import ConfigError, DrakeLfdError


def parse_topics(pairs):
    """["pose=/a", "joints="] -> {"pose": "/a", "joints": None}: FIELD=TOPIC, empty = do not read."""
    topics = {}
    for pair in pairs or ():
        name, sep, topic = pair.partition("=")
        if not sep or not name:
            raise ConfigError(f"--topic {pair!r}: expected FIELD=TOPIC, e.g. pose=/franka/flange_pose")
        topics[name] = topic or None
    return topics


def add_topic_option(parser):
    parser.add_argument("--topic", action="append", metavar="FIELD=TOPIC", default=[],
                        help="topic of a demo field (pose, wrench, joints), instead of detecting it "
                             "by message type; FIELD= skips the field")


def run_info(args):
    from drake_lfd.io.bag_info import format_summary, inspect_bag

    topics = parse_topics(args.topic)
    failed = 0
    for i, path in enumerate(args.paths):
        if i:
            print()
        try:
            print(format_summary(inspect_bag(path, topics)))
        except DrakeLfdError as error:
            failed += 1
            print(f"drake-lfd demos info: error: {error}", file=sys.stderr)
    return 2 if failed else 0


def register_info(commands):
    parser = commands.add_parser(
        "info", help="topics, types, counts, rates, duration and demo fields of bags",
        description="Like `rosbag info`, for demonstrations: per bag its storage, topics with "
                    "message types, counts and rates, duration, and which topic gives the pose, "
                    "wrench and joints (or why none does).")
    parser.add_argument("paths", nargs="+", metavar="PATH",
                        help=".bag files, ROS2 bag folders, or .db3/.mcap files")
    add_topic_option(parser)
    parser.set_defaults(func=run_info)


SUBCOMMANDS = [register_info]


def register(subparsers):
    parser = subparsers.add_parser("demos", help="inspect demonstration bags",
                                   description="Work with demonstration bags.")
    commands = parser.add_subparsers(dest="demos_command", metavar="SUBCOMMAND")
    for register_subcommand in SUBCOMMANDS:
        register_subcommand(commands)

    def show_help(args):
        parser.print_help()
        return 2

    parser.set_defaults(func=show_help)
