"""`aerobalance reproduce --quick`: the report is produced and complete (issue 10)."""

import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from aerobalance import cli
from aerobalance.assumptions import ASSUMPTIONS
from aerobalance.claims import CLAIMS, REPRODUCED

DOCS = Path(__file__).resolve().parents[1] / "docs"


class _Collect(HTMLParser):
    """Collects image sources and checks that every opened element is closed in order."""

    VOID = {"meta", "img", "br", "hr", "link", "input"}

    def __init__(self):
        super().__init__()
        self.images, self.stack, self.errors = [], [], []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs)["src"])
        elif tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1] if self.stack else 'nothing'}")
        else:
            self.stack.pop()


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    assert cli.main(["reproduce", "--quick", "--no-progress", "--out", str(out)]) == 0
    return out


def test_html_parses_and_every_figure_exists(report):
    parser = _Collect()
    parser.feed((report / "index.html").read_text())
    assert parser.errors == [] and parser.stack == []
    assert len(parser.images) >= 15
    missing = [src for src in parser.images if not (report / src).is_file()]
    assert missing == []
    md = (report / "summary.md").read_text()
    for src in re.findall(r"!\[[^]]*\]\(([^)]+)\)", md):
        assert (report / src).is_file(), src


def test_claim_table_has_a_row_per_claim_and_a_reason_for_every_not(report):
    md = (report / "summary.md").read_text()
    rows = [line for line in md.splitlines() if re.match(r"\| R\d+ \|", line)]
    assert [r.split("|")[1].strip() for r in rows] == [c.id for c in CLAIMS]
    assert [c.id for c in CLAIMS] == [f"R{i}" for i in range(1, 32)]
    for row in rows:
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", row.strip().strip("|"))]
        status, reason = cells[4], cells[5]
        assert status in (REPRODUCED, "not reproduced", "not applicable")
        assert status == REPRODUCED or reason, row
    counts = json.loads((report / "reproduce.json").read_text())["claims"]
    assert sum(counts.values()) == len(CLAIMS)


def test_every_assumption_is_in_the_report_and_the_docs(report):
    md = (report / "summary.md").read_text()
    docs = (DOCS / "assumptions.md").read_text()
    for item, _default in ASSUMPTIONS:
        assert f"| {item} |" in md
        assert item in docs, f"docs/assumptions.md does not list '{item}'"


def _chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(not _chromium() and not os.environ.get("CI"), reason="no headless Chromium here")
def test_every_figure_loads_in_headless_chromium(report):
    """A real browser opens the report from disk and loads every image (naturalWidth > 0)."""
    assert _chromium(), "CI installs chromium (.ci/run); it is missing"
    parser = _Collect()
    parser.feed((report / "index.html").read_text())
    probe = report / "probe.html"
    probe.write_text(
        "<html><body><script>"
        f"const srcs = {json.dumps(parser.images)}; let left = srcs.length; const bad = [];"
        "for (const s of srcs) { const i = new Image();"
        " i.onload = () => { if (!i.naturalWidth) bad.push(s); if (--left == 0) done(); };"
        " i.onerror = () => { bad.push(s); if (--left == 0) done(); }; i.src = s; }"
        "function done() { document.body.setAttribute('data-result', JSON.stringify(bad)); }"
        "</script></body></html>"
    )
    out = subprocess.run(
        [
            _chromium(),
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={report / 'chromium-profile'}",
            "--virtual-time-budget=20000",
            "--dump-dom",
            probe.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    found = re.search(r"data-result=\"([^\"]*)\"", out.stdout)
    assert found, out.stdout[-2000:] + out.stderr[-2000:]
    assert json.loads(found.group(1).replace("&quot;", '"')) == []
