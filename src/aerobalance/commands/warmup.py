"""``aerobalance warmup``: compile (or load) everything once, e.g. at install or image build time."""

from __future__ import annotations


def add(sub):
    p = sub.add_parser(
        "warmup",
        help="compile the simulation loops into numba's cache now, so that the first real command does not wait for it",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    from ..warmup import warmup

    seconds = warmup()
    print(f"warm: {', '.join(seconds)} in {sum(seconds.values()):.1f} s; later commands load them from the cache")
    return 0
