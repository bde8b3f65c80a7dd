"""The committed type stubs python/itsph/_core.pyi are what pybind11-stubgen makes of the built
itsph._core (scripts/stubs.sh, with its flags, into a temporary file).

Catches: a binding added, removed, renamed or re-documented without regenerating the stubs
(bash scripts/stubs.sh), and a hand edit of the .pyi. Only trailing whitespace is ignored; the
stubs depend on the versions of pybind11 and pybind11-stubgen, both pinned in pyproject.toml.
"""
import difflib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "python" / "itsph" / "_core.pyi"


def normalised(text: str) -> list[str]:
    return [line.rstrip() for line in text.rstrip().splitlines()]


def test_committed_stubs_match_the_built_module(tmp_path):
    fresh = tmp_path / "_core.pyi"
    # the interpreter running the tests imports the same itsph._core (installed or on PYTHONPATH)
    res = subprocess.run(["bash", str(ROOT / "scripts" / "stubs.sh"), str(fresh)], capture_output=True, text=True,
                         env=dict(os.environ, PYTHON=sys.executable), timeout=120)
    assert res.returncode == 0, f"scripts/stubs.sh failed (is pybind11-stubgen installed? the test extra):\n{res.stderr}"
    new, old = normalised(fresh.read_text()), normalised(COMMITTED.read_text())
    diff = "\n".join(difflib.unified_diff(old, new, "committed _core.pyi", "pybind11-stubgen", lineterm="", n=1))
    assert new == old, f"python/itsph/_core.pyi is out of date; run bash scripts/stubs.sh\n{diff[:4000]}"
