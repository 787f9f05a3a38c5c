"""The command line: a thin front end. Each subcommand lives in :mod:`aerobalance.commands`.

A command module defines ``add(subparsers)``, which registers its parser and sets
``func(args) -> int``. Errors from bad input end the command with one clear line, exit 2.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from . import commands
from ._version import __version__
from .model.core import ModelError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="aerobalance", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"aerobalance {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        importlib.import_module(f"{commands.__name__}.{info.name}").add(sub)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except (ModelError, FileNotFoundError, ValueError) as exc:
        print(f"aerobalance {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
