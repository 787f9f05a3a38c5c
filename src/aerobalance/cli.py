"""The command line: a thin front end. Each subcommand lives in :mod:`aerobalance.commands`.

A command module defines ``add(subparsers)``, which registers its parser and sets
``func(args) -> int``. Bad input (a flag, a file, a field, an output path) ends the command with
one clear line, exit 2; an unexpected error prints one line naming the file its full traceback
was written to, exit 1. No traceback reaches the terminal.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
import tempfile
import time
import traceback
from pathlib import Path

from . import commands
from ._version import __version__
from .model.core import ModelError

# errors that mean "the input is wrong", reported in one line with exit 2; OSError covers an
# --out that cannot be written, a scenario that cannot be read (each names its path)
EXPECTED = (ModelError, FileNotFoundError, ValueError, OSError)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``aerobalance run: error: ... (see --help)``), exit 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="aerobalance", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"aerobalance {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        importlib.import_module(f"{commands.__name__}.{info.name}").add(sub)
    return parser


def _message(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.strerror:
        return f"{exc.filename}: {exc.strerror}" if exc.filename else exc.strerror
    return " ".join(str(exc).split()) or type(exc).__name__  # one line, whatever the message held


def write_traceback(command: str) -> Path:
    """The current exception's full traceback, in a file of the temporary folder."""
    path = Path(tempfile.gettempdir()) / f"aerobalance-{command}-{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}.txt"
    path.write_text(f"aerobalance {__version__} {' '.join(sys.argv)}\n{traceback.format_exc()}")
    return path


def main(argv=None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a bad flag (one line printed): its exit code
        return int(exc.code or 0)
    try:
        return int(args.func(args) or 0)
    except EXPECTED as exc:
        print(f"aerobalance {args.command}: error: {_message(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"aerobalance {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug, not bad input: one line and where the details are
        try:
            where = f"the full traceback is in {write_traceback(args.command)}"
        except OSError:
            where = "no traceback file could be written"
        print(
            f"aerobalance {args.command}: internal error {type(exc).__name__}: {_message(exc)[:200]}; {where}; "
            "please report it",
            file=sys.stderr,
        )
        return 1


if __name__ == "__main__":
    sys.exit(main())
