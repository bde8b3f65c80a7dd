"""Every file in examples/ runs, at a tiny size, and does what its docstring says.

Catches an example broken by an API change (they use only the public API: Scene, Simulation,
FrameWriter, scene files, the command line), and an example added without a run here.
"""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ENV = dict(os.environ, OMP_NUM_THREADS="1")
#: file -> (arguments of a tiny run, pattern its output must match)
RUNS = {
    "dam_break.py": (["--particles", "400", "--until", "0.05"], r"t = 0\.050 s  front x = 0\.\d+ m"),
    "floating_boxes.py": (["--radius", "0.015", "--until", "0.05"], r"box 1: centre at \(0\.\d+, 0\.\d+, 0\.\d+\) m"),
    "compare_schemes.py": (["--particles", "300", "--until", "0.02", "--schemes", "global,individual"],
                           r"front under individual: [+-]0\.\d+ m from global's"),
}


def run(args, cwd):
    proc = subprocess.run(args, capture_output=True, text=True, env=ENV, cwd=cwd, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_every_example_is_run_here():
    assert sorted(p.name for p in EXAMPLES.iterdir() if p.suffix in (".py", ".toml")) == \
        sorted([*RUNS, "floating_box.toml"])


@pytest.mark.parametrize("name", sorted(RUNS))
def test_example_script_runs(name, tmp_path):
    args, pattern = RUNS[name]
    out = run([sys.executable, str(EXAMPLES / name), *args], tmp_path)
    assert re.search(pattern, out), out


def test_dam_break_example_writes_paraview_frames(tmp_path):
    run([sys.executable, str(EXAMPLES / "dam_break.py"), "--particles", "400", "--until", "0.05", "--out", "frames"],
        tmp_path)
    assert len(list((tmp_path / "frames").glob("fluid_*.vtu"))) == 6  # the start and 5 callbacks


def test_compare_schemes_example_counts_what_each_scheme_evaluates(tmp_path):
    out = run([sys.executable, str(EXAMPLES / "compare_schemes.py"), "--particles", "300", "--until", "0.02",
               "--schemes", "global,individual"], tmp_path)
    rows = {line.split()[0]: line.split() for line in out.splitlines() if line.split()[:1] in (["global"], ["individual"])}
    assert rows["global"][3] == "100%"  # every particle every step
    assert int(rows["individual"][2].replace(",", "")) < int(rows["global"][2].replace(",", ""))


def test_scene_file_example_runs_with_its_probe(tmp_path):
    run([sys.executable, "-m", "itsph", "run", str(EXAMPLES / "floating_box.toml"), "--until", "0.02",
         "--probe-rate", "200", "--out", "run"], tmp_path)
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["bodies"] == 1 and summary["params"]["scheme"] == "individual"
    assert (tmp_path / "run" / "probes.csv").read_text().splitlines()[0] == "time,level"


def test_readme_fits_two_screens_and_its_python_example_runs():
    """The README stays short (its measurements live in docs/ and bench/) and its ten-line
    example runs, here with coarser particles for a shorter time."""
    readme = (EXAMPLES.parent / "README.md").read_text()
    assert len(readme.splitlines()) <= 200
    block = readme.split("## From Python\n\n```python\n", 1)[1].split("```", 1)[0]
    assert len(block.strip().splitlines()) <= 11
    tiny = block.replace("particle_radius=0.0075", "particle_radius=0.02").replace("sim.advance(1.0)", "sim.advance(0.02)")
    assert tiny != block
    proc = subprocess.run([sys.executable, "-c", tiny], capture_output=True, text=True, env=ENV, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("Simulation(scene='custom', scheme='individual', time=0.02 s")
