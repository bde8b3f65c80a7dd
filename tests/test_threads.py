"""Results do not depend on the number of OpenMP threads: bit-identical state."""
import os
import subprocess
import sys

import numpy as np

SCRIPT = """
import sys, numpy as np, itsph
sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=4000))
sim.advance(0.08)
order = np.argsort(sim.ids)
np.savez(sys.argv[1], x=np.array(sim.positions)[order], v=np.array(sim.velocities)[order],
         rho=np.array(sim.densities)[order], steps=sim.stats["steps"])
"""


def run(threads, path):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    subprocess.run([sys.executable, "-c", SCRIPT, str(path)], check=True, env=env)
    return np.load(path)


def test_one_and_two_threads_agree_bit_for_bit(tmp_path):
    a = run(1, tmp_path / "one.npz")
    b = run(2, tmp_path / "two.npz")
    assert a["steps"] == b["steps"] > 100
    for key in ("x", "v", "rho"):
        assert np.array_equal(a[key], b[key]), key
    # and the flow did move (a test of a frozen state would pass trivially)
    assert np.abs(a["v"]).max() > 0.5
