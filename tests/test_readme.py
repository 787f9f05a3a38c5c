"""Every command the README's Use section shows runs as written and exits 0."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import aerobalance

ROOT = Path(__file__).resolve().parents[1]


def use_section() -> tuple[list[str], list[str]]:
    """The shell command lines and the Python blocks of the README's ``## Use`` section."""
    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Use\n", 1)[1].split("\n## ", 1)[0]
    shell, python = [], []
    for lang, body in re.findall(r"```(\w+)\n(.*?)```", section, re.S):
        if lang == "sh":
            shell += [line for line in body.splitlines() if line.strip()]
        elif lang == "python":
            python.append(body)
    return shell, python


SHELL, PYTHON = use_section()


def test_the_use_section_shows_commands():
    assert len(SHELL) >= 8 and all(line.startswith("aerobalance ") for line in SHELL) and PYTHON


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A fresh folder with the repository's examples/ (the README's sweep spec) and an environment
    whose ``aerobalance`` and ``python`` are this interpreter's, importing this checkout."""
    work = tmp_path_factory.mktemp("readme")
    shutil.copytree(ROOT / "examples", work / "examples")
    env = dict(
        os.environ,
        PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
        PYTHONPATH=str(Path(aerobalance.__file__).parents[1]),
        MPLBACKEND="Agg",
    )
    return work, env


@pytest.mark.slow
@pytest.mark.parametrize("line", SHELL, ids=[line.split("#")[0].strip() for line in SHELL])
def test_readme_command_runs_as_written(line, workdir):
    # in the README's order: `run out/sb10/scenario.toml` reads what the line before it wrote
    work, env = workdir
    done = subprocess.run(["bash", "-c", line], cwd=work, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, f"{line}\nexit {done.returncode}\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"


@pytest.mark.slow
@pytest.mark.parametrize("block", PYTHON)
def test_readme_python_runs_as_written(block, workdir):
    work, env = workdir
    done = subprocess.run([sys.executable, "-c", block], cwd=work, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, f"{block}\n{done.stderr[-2000:]}"
