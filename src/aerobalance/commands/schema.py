"""``aerobalance schema [--out FILE]``: every scenario and sweep field, its type, unit and range."""

from __future__ import annotations


def add(sub):
    p = sub.add_parser("schema", help="list every scenario and sweep field with its allowed range (docs/scenario.md)")
    p.add_argument("--out", default=None, help="write the Markdown reference to this file (default: print it)")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..outputs import write_file_atomic
    from ..schema import markdown

    if args.out:
        write_file_atomic(args.out, markdown())
        print(f"wrote {args.out}")
    else:
        print(markdown(), end="")
    return 0
