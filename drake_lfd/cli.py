"""The `drake-lfd` command: a thin layer over the library; subcommands live in commands/."""

import argparse
import importlib
import pkgutil
import sys

from drake_lfd import commands
from drake_lfd.errors import DrakeLfdError


def build_parser():
    parser = argparse.ArgumentParser(
        prog="drake-lfd",
        description="Learning from demonstration for scooping with a Franka Panda, in Drake.")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module_info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{commands.__name__}.{module_info.name}")
        module.register(subparsers)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "func"):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except DrakeLfdError as error:
        print(f"drake-lfd {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"drake-lfd {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
