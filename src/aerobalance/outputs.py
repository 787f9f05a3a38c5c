"""Output folders that cannot lie: staged writes, sanitised names, strict JSON, folder locks.

* :func:`staged_folder`: a run writes into a hidden temporary folder beside ``--out`` and renames
  it into place once every file is written, so a run killed midway leaves nothing at ``--out``
  that looks complete (only a ``.<name>.partial-<pid>`` folder, removed by the next run there).
  An ``--out`` holding an earlier output of the same command (its marker file: a run's
  ``summary.json``, ``pick.md`` for ``aerobalance pick``, …) is replaced as a whole, no stale file
  kept; any other non-empty folder is refused unless ``force``.
* :func:`default_folder`: ``out/<name>`` for a scenario or sweep name, kept under ``out/``.
* :func:`strict_json`: JSON without ``NaN``/``Infinity`` tokens (null instead, listed by path).
* :class:`FolderLock`: one writer per sweep folder; a second one is told which process holds it.
"""

from __future__ import annotations

import glob
import json
import math
import os
import re
import shutil
import time
from contextlib import contextmanager
from pathlib import Path

from .model.core import ModelError, field_error

RUN_MARKER = "summary.json"  # written last: a folder with it holds a complete run
_UNSAFE = re.compile(r"[^A-Za-z0-9_.+\-]")


def safe_name(name: str) -> str:
    """A scenario or sweep name as a relative path that stays where it is put: no absolute path,
    ``..`` or empty part; characters other than letters, digits and ``_ . + -`` become ``_``."""
    parts = [_UNSAFE.sub("_", p) for p in str(name).replace("\\", "/").split("/")]
    return "/".join(p for p in parts if p and set(p) != {"."}) or "unnamed"


def default_folder(name: str, *under: str) -> Path:
    """``out/<under…>/<name>``, the name made safe (:func:`safe_name`): always under ``out/``."""
    return Path("out", *under, safe_name(name))


def check_folder_target(out: Path, flag: str = "--out") -> None:
    """One-line errors for an ``--out`` that cannot become a folder (a file there or above)."""
    for p in (out, *out.parents):
        if p.exists() and not p.is_dir():
            what = "a folder path" if p == out else f"a path under folders ({p} is a file)"
            raise field_error(flag, what, str(out))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_abandoned(out: Path) -> None:
    """Delete ``.<name>.partial-<pid>`` / ``.old-<pid>`` folders left by killed runs."""
    for p in out.parent.glob(glob.escape(f".{out.name}.") + "*-*"):
        kind, _, pid = p.name[len(out.name) + 2 :].rpartition("-")
        if kind in ("partial", "old") and pid.isdigit() and not _alive(int(pid)):
            shutil.rmtree(p, ignore_errors=True)


@contextmanager
def staged_folder(out, force: bool = False, marker: str = RUN_MARKER):
    """Yield a temporary folder beside ``out``; on success rename it to ``out`` (replacing an earlier
    output as a whole), on any error delete it and leave ``out`` as it was.

    ``marker`` is the file that every complete output of the command holds (a run's
    ``summary.json``; ``pick.md``, ``compare.md``, … for the study commands): a folder holding it
    is an earlier output and is replaced. Raises a one-line error before anything runs when ``out``
    is a file, lies under a file, or is a non-empty folder without the marker (unless ``force``).
    """
    out = Path(out)
    check_folder_target(out)
    if Path.cwd().resolve().is_relative_to(out.resolve()) or out.resolve() == Path.home().resolve():
        raise field_error(
            "--out",
            "a folder that holds neither the working directory nor the home folder (it is replaced as a whole)",
            str(out),
        )
    if out.is_dir() and any(out.iterdir()) and not (force or (out / marker).is_file()):
        raise field_error(
            "--out",
            f"an empty folder or an earlier output (one with {marker}), or give --force to replace it",
            f"{out} holds other files",
        )
    tmp = out.parent / f".{out.name}.partial-{os.getpid()}"
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        _remove_abandoned(out)
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir()
    except OSError as exc:
        raise field_error("--out", "a folder that can be created and written", f"{out} ({exc.strerror})") from None
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if out.exists():
        old = out.parent / f".{out.name}.old-{os.getpid()}"
        os.rename(out, old)
        os.rename(tmp, out)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.rename(tmp, out)


def write_file_atomic(path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path`` and rename it into place."""
    path = Path(path)
    check_folder_target(path.parent)
    if path.is_dir():
        raise field_error("--out", "a file path (not a folder)", str(path))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


# --- strict JSON -----------------------------------------------------------------------------------
def finite_or_null(obj, path: str = "", replaced: list | None = None):
    """A copy of ``obj`` with every non-finite float as None; their paths appended to ``replaced``."""
    if isinstance(obj, float) and not math.isfinite(obj):
        if replaced is not None:
            replaced.append(path)
        return None
    if isinstance(obj, dict):
        return {k: finite_or_null(v, f"{path}.{k}" if path else str(k), replaced) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_or_null(v, f"{path}[{i}]", replaced) for i, v in enumerate(obj)]
    return obj


def strict_json(obj, **kwargs) -> str:
    """``json.dumps`` that never writes ``NaN``/``Infinity`` (invalid JSON): non-finite floats become
    null and, for a dict, their paths are listed under ``non_finite`` (the run's ``termination``
    says why they are not finite)."""
    replaced: list[str] = []
    clean = finite_or_null(obj, "", replaced)
    if replaced and isinstance(clean, dict):
        clean["non_finite"] = replaced
    return json.dumps(clean, allow_nan=False, **kwargs)


# --- one writer per folder -------------------------------------------------------------------------
class FolderLock:
    """An exclusive lock on ``folder/<name>``, holding the holder's pid and start time for the
    message a second writer gets.

    A POSIX record lock (``lockf``): released when the holder exits, even by SIGKILL, and not
    inherited by forked workers (which may outlive a killed sweep by a moment). It is per process:
    it keeps other processes out, not a second writer in the same process. The lock is held while
    this object lives (or until :meth:`release`).
    """

    def __init__(self, folder, name: str = "sweep.lock"):
        import fcntl

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        self.path = folder / name
        self._fh = open(self.path, "a+")
        try:
            fcntl.lockf(self._fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self._fh.seek(0)
            holder = self._fh.read().strip() or "another process"
            self._fh.close()
            raise ModelError(
                f"--out: must be a folder no other sweep is writing; {holder} holds {self.path}, got {str(folder)!r}"
            ) from None
        self._fh.seek(0)
        self._fh.truncate()
        self._fh.write(f"process {os.getpid()} (since {time.strftime('%Y-%m-%dT%H:%M:%S%z')})\n")
        self._fh.flush()

    def release(self) -> None:
        if not self._fh.closed:
            self._fh.close()  # closing the file releases the lock

    def __del__(self):
        self.release()
