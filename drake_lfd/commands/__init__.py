"""Subcommands of `drake-lfd`: each module here defines `register(subparsers)`.

`register` adds one subcommand (or a group) and sets `func(args) -> int` on its parser.
Modules are discovered automatically, so adding a command never edits `cli.py`.
"""
