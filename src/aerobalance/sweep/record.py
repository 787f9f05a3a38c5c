"""The record of a sweep folder: ``runs.jsonl``, append-only, resumable."""

from __future__ import annotations

import json
import os
from pathlib import Path

from ..outputs import strict_json

RECORD = "runs.jsonl"


class Record:
    """The append-only JSON-lines record of a sweep folder (``runs.jsonl``).

    Each finished run is one line, flushed and fsynced before the next chunk is recorded, so a
    SIGKILL loses at most the runs in flight. A torn last line (killed mid-write) is ignored on
    reading and closed by a newline before the next append.
    """

    def __init__(self, folder):
        self.path = Path(folder) / RECORD

    def lines(self) -> list[dict]:
        if not self.path.exists():
            return []
        out = []
        for line in self.path.read_text().splitlines():
            try:
                item = json.loads(line)
            except json.JSONDecodeError:
                continue
            if isinstance(item, dict):
                out.append(item)
        return out

    def finished(self, metrics) -> dict[str, dict]:
        """{run id: latest record} of the runs that recorded every wanted metric."""
        done = {}
        for item in self.lines():
            if "run_id" in item and all(m in item.get("metrics", {}) for m in metrics):
                done[item["run_id"]] = item
        return done

    def append(self, items: list[dict]) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        torn = False
        if self.path.exists() and self.path.stat().st_size > 0:
            with open(self.path, "rb") as fh:
                fh.seek(-1, os.SEEK_END)
                torn = fh.read(1) != b"\n"
        with open(self.path, "a") as fh:
            if torn:
                fh.write("\n")
            for item in items:
                fh.write(strict_json(item) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    def next_invocation(self) -> int:
        return 1 + max((item.get("invocation", 0) for item in self.lines()), default=0)
