"""Generated bad (and good) input for ``aerobalance run``, and the classification of what it did.

A case is a scenario file mutated from a preset's own file (a value swapped for NaN, a string,
a huge number, a list one item too long, a key added or deleted, the file cut or given a bad
byte, …) plus CLI arguments (``--duration``, ``--format``, ``--out`` at a file, …). Each mutation
says by construction whether it makes the input invalid, independently of the schema it tests:
NaN is never a valid parameter, nor a string where a number stood, nor a third coordinate of a
point. Mutations whose validity depends on physics (a negative value, a zero, a key deleted)
are ``either``: the run may be refused or may run, but must end cleanly.

:func:`classify` runs one case through :func:`aerobalance.cli.main` in process and returns one of

* ``clear error``: exit 2, one line that names what is wrong (``must be`` / ``does not exist``);
* ``unclear error``: exit 2 with more than one line, or a line that names nothing;
* ``ran``: exit 0/1, a complete output folder with strict-JSON summary, a named cause (a run
  may end at its first step, say ``singular``), finite metrics and at least one step when it
  completed;
* ``silently wrong``: it ran although the case is invalid by construction, or its outputs are
  incomplete, not strict JSON, non-finite while "completed", or outside ``out/``;
* ``hang or crash``: an exception reached the caller, exit 1 with "internal error", or the case
  took longer than the time box.

Used by ``tests/test_fuzz.py`` (a few hundred cases in CI) and ``tests/fuzz/campaign.py``
(the long campaign behind docs/reliability.md).
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import os
import re
import shutil
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path

import tomli_w
from hypothesis import strategies as st

import aerobalance as ab
from aerobalance import cli
from aerobalance.kernel import CAUSES

# one preset per family: no law, static slider, pendulum, counterweight arm, wheel, dynamic
# slider, zero torque on the slider (3R, weighted), null space, payload picking
PRESETS = (
    "initial-2r",
    "sliding-battery",
    "pendulum",
    "dual-arm-xy",
    "reaction-wheel",
    "dynamic-sliding-battery",
    "arm-on-slider-3r",
    "initial-3r-nullspace",
    "pick/sliding-battery",
)
RUN_SECONDS = 0.02  # every case runs 20 steps of 1 ms: the campaign is about input, not dynamics
TIME_BOX = 30.0  # s; a case longer than this is a hang
# one line that names the field it is about ("aerobalance run: error: solver.method: ...", or
# "argument --duration: must be ...") or the file that is missing
CLEAR = re.compile(r"^aerobalance run: error: (argument )?[\w.\[\]<>/-]+: |does not exist")
CLASSES = ("clear error", "unclear error", "ran", "silently wrong", "hang or crash")

_BASES: dict[str, dict] = {}


def base_dict(name: str) -> dict:
    if name not in _BASES:
        d = ab.preset(name).to_dict()
        d["duration"] = RUN_SECONDS
        _BASES[name] = d
    return copy.deepcopy(_BASES[name])


def leaves(d, path=()):
    """(path, value) of every leaf and every table of a nested dict/list."""
    if isinstance(d, dict):
        for k, v in d.items():
            yield path + (k,), v
            yield from leaves(v, path + (k,))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            yield path + (i,), v
            yield from leaves(v, path + (i,))


def _set(d, path, value):
    for key in path[:-1]:
        d = d[key]
    if value is _DELETE:
        del d[path[-1]]
    else:
        d[path[-1]] = value


_DELETE = object()


@dataclass
class Case:
    """One generated input: the file's bytes, the CLI arguments and whether it is invalid."""

    preset: str
    text: bytes
    argv: list = field(default_factory=list)  # extra args; '{out}' is replaced by the output path
    out_kind: str = "fresh"  # fresh, earlier-run, file, under-file, other-files, none
    invalid: bool = False  # invalid by construction: must be refused
    what: str = ""


def _number_swaps(value):
    """(new value, invalid?, what) for a number leaf."""
    return st.one_of(
        st.sampled_from([math.nan, math.inf, -math.inf]).map(lambda v: (v, True, f"non-finite {v}")),
        st.sampled_from(["1.0", "fast", ""]).map(lambda v: (v, True, "a string for a number")),
        st.booleans().map(lambda v: (v, True, "a boolean for a number")),
        st.just(10**400).map(lambda v: (v, True, "a 401-digit integer")),
        st.sampled_from([1e300, -1e300]).map(lambda v: (v, True, f"beyond every physical bound {v:g}")),
        st.just([value, value]).map(lambda v: (v, True, "an array for a number")),
        st.just({"x": value}).map(lambda v: (v, True, "a table for a number")),
        st.floats(0.5, 2.0).map(lambda f: (value * f, False, "scaled by 0.5-2")),
        st.sampled_from([0, 0.0, -value, -1.0, 1e-12, 1e6]).map(lambda v: (v, None, f"edge value {v!r}")),
    )


def _overlaps(path, touched) -> bool:
    return any(path[: len(t)] == t or t[: len(path)] == path for t in touched)


def _mutation(d, touched=()):
    """A strategy of (path, new value or _DELETE, invalid: True/False/None, what) for dict d, on
    a path apart from the ``touched`` ones (a later mutation must not undo or hide inside one)."""
    items = [(p, v) for p, v in leaves(d) if not _overlaps(p, touched)]

    def for_leaf(item):
        path, value = item
        name = ".".join(map(str, path))
        options = [
            st.just((path, _DELETE, None, f"deleted {name}")),
            st.just(
                (
                    path,
                    [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]],
                    True,
                    f"deeply nested array at {name}",
                )
            ),
        ]
        if isinstance(value, bool):
            options += [st.sampled_from([1, "yes", 0.5]).map(lambda v: (path, v, True, f"{name}: {v!r} for a boolean"))]
        elif isinstance(value, (int, float)):
            options += [_number_swaps(value).map(lambda t: (path, *t[:2], f"{name}: {t[2]}"))]
        elif isinstance(value, str):
            options += [
                st.sampled_from([42, 1.5, True, ["x"]]).map(lambda v: (path, v, True, f"{name}: {v!r} for a string")),
                st.sampled_from(["", "no-such-name", "a" * 5000, "x\ny", "../../x", "/tmp/abs"]).map(
                    lambda v: (path, v, None, f"{name}: string {v[:12]!r}")
                ),
            ]
        elif isinstance(value, list):
            if value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                options += [
                    st.just((path, value + [0.1], True, f"{name}: one number too many")),
                    st.just((path, [str(v) for v in value], True, f"{name}: strings for numbers")),
                    st.just((path, [], None, f"{name}: empty")),
                ]
            else:
                options += [
                    st.just((path, value * 2000, None, f"{name}: repeated 2000 times")),
                    st.just((path, "x", True, f"{name}: a string for an array")),
                ]
        elif isinstance(value, dict):
            options += [
                st.just((path + ("no_such_key",), 1.0, True, f"unknown key in {name}")),
                st.just((path, 3.0, True, f"a number for table {name}")),
            ]
        return st.one_of(options)

    return st.sampled_from(items).flatmap(for_leaf)


@st.composite
def scenario_cases(draw) -> Case:
    """A preset's scenario file with one to three mutations, or a whole-file corruption."""
    preset = draw(st.sampled_from(PRESETS))
    d = base_dict(preset)
    kind = draw(st.sampled_from(["mutate"] * 8 + ["bytes", "huge", "bodies"]))
    if kind == "bytes":
        text = tomli_w.dumps(d).encode()
        how = draw(st.sampled_from(["cut", "byte", "garbage"]))
        at = draw(st.integers(1, len(text) - 1))
        if how == "cut":
            # a file cut short is often still valid TOML (it drops whole tables): either
            return Case(preset, text[:at], invalid=None, what=f"file cut at byte {at}")
        if how == "byte":
            return Case(preset, text[:at] + b"\xff\xfe" + text[at:], invalid=True, what="undecodable bytes")
        lines = text.splitlines(keepends=True)
        at = draw(st.integers(0, len(lines)))
        return Case(preset, b"".join(lines[:at] + [b"= = [[\n"] + lines[at:]), invalid=True, what="TOML syntax error")
    if kind == "huge":
        d["description"] = "x" * 3_000_000
        return Case(preset, tomli_w.dumps(d).encode(), invalid=True, what="3 MB file")
    if kind == "bodies":
        n = draw(st.sampled_from([100, 2000, 60000]))
        d["model"]["bodies"].update({f"fixed{i}": {"parent": d["model"]["base"]["name"]} for i in range(n)})
        return Case(preset, tomli_w.dumps(d).encode(), invalid=True, what=f"{n} fixed bodies")
    invalid, what, touched = False, [], []
    for _ in range(draw(st.integers(1, 3))):
        if not [p for p, _ in leaves(d) if not _overlaps(p, touched)]:
            break
        path, value, bad, text = draw(_mutation(d, touched))
        touched.append(path)
        _set(d, path, value)
        what.append(text)
        if bad is None and invalid is False:
            invalid = None
        elif bad:
            invalid = True
    try:
        text = tomli_w.dumps(d).encode()
    except (ValueError, TypeError, OverflowError):
        text = b"dt = nan\n" + tomli_w.dumps(base_dict(preset)).encode()
        invalid, what = True, what + ["(unwritable TOML: dt = nan instead)"]
    return Case(preset, text, invalid=invalid, what="; ".join(what))


@st.composite
def cli_cases(draw) -> Case:
    """A valid scenario file with bad or good CLI arguments."""
    case = (
        draw(scenario_cases())
        if draw(st.booleans())
        else Case("initial-2r", tomli_w.dumps(base_dict("initial-2r")).encode(), what="initial-2r")
    )
    duration = draw(st.sampled_from([None, "0.01", "0.03", "0", "-1", "nan", "inf", "1e9", "1e-9", "abc", "1e5"]))
    fmt = draw(st.sampled_from([None, "csv", "npz", "csv,npz", "xyz", "", ",", "mat"]))
    out_kind = draw(st.sampled_from(["fresh"] * 4 + ["earlier-run", "file", "under-file", "other-files", "none"]))
    argv, bad = [], []
    if duration is not None:
        argv += ["--duration", duration]
        if duration in ("0", "-1", "nan", "inf", "1e9", "1e-9", "abc", "1e5"):  # 1e5 s: over the 2 GiB budget
            bad.append(f"--duration {duration}")
    if fmt is not None:
        argv += ["--format", fmt]
        if fmt in ("xyz", "", ","):
            bad.append(f"--format {fmt!r}")
    if out_kind in ("file", "under-file", "other-files"):
        bad.append(f"--out at {out_kind}")
    invalid = True if bad else case.invalid
    return Case(case.preset, case.text, argv, out_kind, invalid, "; ".join([case.what] + bad))


def _field_at(path, d):
    """The schema Field of a concrete path of scenario dict d (None if it has none)."""
    from aerobalance import schema

    node, keys, i = schema.SCENARIO, list(path), 0
    while i < len(keys) and not isinstance(node, schema.Field):
        if isinstance(node, dict):
            node = node.get(keys[i])
            i += 1
        elif isinstance(node, schema.Each):
            node, i = node.fields, i + 1
        elif isinstance(node, schema.Plugins):
            item = d[keys[0]][keys[1]] if node.array else d[keys[0]]
            i += 1 if node.array else 0
            node = schema.PLUGINS[node.registry].get(item.get("type"), {})
        else:
            return None
        if node is None:
            return None
    return node if isinstance(node, schema.Field) else None


def boundary_cases(duration: float = 0.2):
    """Every numeric field of every preset of :data:`PRESETS` at each bound the schema accepts
    (low, high, −high, just above low): accepted values the compiled loop must survive, run for
    ``duration`` s and written as NPZ (at dt = 1e-6 s that is 200,000 rows). The schema defines
    the cases here; what is checked is that each one ends cleanly (a named cause or a clear
    error), never a crash in the loop."""
    for preset in PRESETS:
        base = base_dict(preset)
        base["duration"] = duration
        for path, value in list(leaves(base)):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                continue
            spec = _field_at(path[:-1] if isinstance(path[-1], int) else path, base)
            if spec is None or spec.kind not in ("number", "pair", "numbers", "name-numbers"):
                continue
            for bound in sorted(
                {spec.low, spec.high, -spec.high if spec.high else None, (spec.low or 0.0) + 1e-9} - {None}
            ):
                d = copy.deepcopy(base)
                _set(d, path, bound)
                yield Case(
                    preset,
                    tomli_w.dumps(d).encode(),
                    ["--format", "npz"],
                    invalid=None,
                    what=f"{preset}: {'.'.join(map(str, path))} = {bound:g}",
                )


# --- running and classifying a case -----------------------------------------------------------------
def _prepare_out(root: Path, kind: str) -> Path | None:
    out = root / "out" / "run"
    if kind == "earlier-run":
        out.mkdir(parents=True)
        (out / "summary.json").write_text("{}")
        (out / "wheel.png").write_text("stale")
    elif kind == "file":
        out.parent.mkdir(parents=True)
        out.write_text("a file")
    elif kind == "under-file":
        out.parent.mkdir(parents=True)
        out.parent.joinpath("f").write_text("a file")
        out = out.parent / "f" / "run"
    elif kind == "other-files":
        out.mkdir(parents=True)
        (out / "notes.txt").write_text("mine")
    elif kind == "none":
        return None
    return out


def _timeout(signum, frame):
    raise TimeoutError("time box")


def _complete_outputs(out: Path, formats) -> str | None:
    """Why the folder is not a complete, honest run, or None."""
    try:
        summary = json.loads((out / "summary.json").read_text(), parse_constant=lambda c: 1 / 0)
    except (OSError, ValueError, ZeroDivisionError) as exc:
        return f"summary.json missing or not strict JSON ({type(exc).__name__})"
    for name in ("scenario.toml", "model.json", *(f"timeseries.{f}" for f in formats)):
        if not (out / name).is_file():
            return f"{name} missing"
    if (out / "wheel.png").exists():
        return "a stale file of the earlier run kept"
    if summary.get("termination") not in CAUSES:
        return f"termination {summary.get('termination')!r} is not a named cause"
    if summary.get("steps", 0) < 1 and summary["termination"] == "completed":
        return "completed with zero steps"
    if summary["termination"] == "completed" and summary.get("non_finite"):
        return f"completed with non-finite metrics {summary['non_finite']}"
    return None


def classify(case: Case, root: Path) -> tuple[str, str]:
    """Run one case in ``root`` (a fresh folder, the working directory for the run) → (class, detail)."""
    root.mkdir(parents=True, exist_ok=True)
    scenario = root / "scenario.toml"
    scenario.write_bytes(case.text)
    out = _prepare_out(root, case.out_kind)
    argv = ["run", str(scenario), "--no-plots", *case.argv] + (["--out", str(out)] if out else [])
    fmt = case.argv[case.argv.index("--format") + 1] if "--format" in case.argv else "csv"
    formats = [f for f in fmt.split(",") if f]
    err = io.StringIO()
    cwd = os.getcwd()
    old = signal.signal(signal.SIGALRM, _timeout)
    signal.setitimer(signal.ITIMER_REAL, TIME_BOX)
    start = time.perf_counter()
    try:
        os.chdir(root)
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = cli.main(argv)
    except BaseException as exc:  # noqa: BLE001 - any escape is the finding
        return "hang or crash", f"{type(exc).__name__} escaped: {exc}"[:300]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
        os.chdir(cwd)
    elapsed = time.perf_counter() - start
    message = err.getvalue()
    if elapsed > TIME_BOX or "TimeoutError" in message:
        return "hang or crash", f"took {elapsed:.1f} s"
    if code == 2:
        lines = message.strip().splitlines()
        clear = len(lines) == 1 and bool(CLEAR.search(lines[0]))
        return ("clear error" if clear else "unclear error"), message.strip()[:300]
    if "internal error" in message:
        return "hang or crash", message.strip()[:300]
    if code not in (0, 1):
        return "unclear error", f"exit {code}: {message.strip()[:200]}"
    if out is None:  # the default folder: out/<sanitised name>, under root/out
        made = [p for p in (root / "out").rglob("summary.json")] if (root / "out").exists() else []
        if len(made) != 1:
            return "silently wrong", f"no single run folder under out/ (found {len(made)})"
        out = made[0].parent
    why = _complete_outputs(out, formats or ["csv"])
    if why:
        return "silently wrong", why
    if case.invalid:
        return "silently wrong", f"accepted an invalid input: {case.what}"[:300]
    return "ran", ""


def clean(root: Path) -> None:
    shutil.rmtree(root, ignore_errors=True)
