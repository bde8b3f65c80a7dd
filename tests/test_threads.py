"""Results do not depend on the number of OpenMP threads: bit-identical state."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

SCRIPT = """
import json, sys, numpy as np, itsph
scene, particles, scheme, until = sys.argv[2], int(sys.argv[3]), sys.argv[4], float(sys.argv[5])
sim = itsph.Simulation(itsph.Scene.builtin(scene, particles=particles, scheme=scheme), **json.loads(sys.argv[6]))
sim.advance(until)
order = np.argsort(sim.ids)
bodies = np.array([list(b["position"]) + list(b["orientation"]) + list(b["velocity"]) for b in sim.bodies]).reshape(-1, 10)
np.savez(sys.argv[1], x=np.array(sim.positions)[order], v=np.array(sim.velocities)[order],
         rho=np.array(sim.densities)[order], steps=sim.stats["steps"], bodies=bodies)
"""


def run(threads, path, scene, particles, scheme, until, settings):
    # passive waits: on a loaded machine spinning OpenMP threads lose their core (results are the same)
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive")
    subprocess.run([sys.executable, "-c", SCRIPT, str(path), scene, str(particles), scheme, str(until), json.dumps(settings)], check=True,
                   env=env)
    return np.load(path)


@pytest.mark.parametrize("scene,particles,scheme,until,min_steps,min_speed,settings", [
    ("dam-break", 4000, "global", 0.08, 100, 0.5, {}),
    ("dam-break", 600, "individual", 0.05, 100, 0.3, {}),
    ("dam-break", 600, "individual", 0.05, 100, 0.3, {"neighbor_skin": 1.0}),  # Verlet lists, filtered in parallel
    ("floating-box", 600, "individual", 0.04, 20, 0.05, {}),  # a body: Bullet and Eqs. 12-14 in the loop
    # DFSPH: the solves' average errors are summed in fixed blocks (their stops too)
    ("dam-break", 4000, "global", 0.08, 20, 0.5, {"pressure_solver": "dfsph", "dfsph_max_error": 0.01}),
    ("floating-box", 600, "global", 0.04, 8, 0.05, {"pressure_solver": "dfsph"}),
    # DFSPH under the individual schemes: the touched sleeping particles and the limiter's
    # scatter are gathered in row order, the stops averaged over the fluid in fixed blocks
    ("dam-break", 2000, "individual", 0.1, 20, 0.5, {"pressure_solver": "dfsph"}),
    ("floating-box", 600, "individual-binned", 0.04, 8, 0.05, {"pressure_solver": "dfsph"}),
])
def test_one_and_two_threads_agree_bit_for_bit(tmp_path, scene, particles, scheme, until, min_steps, min_speed,
                                               settings):
    a = run(1, tmp_path / "one.npz", scene, particles, scheme, until, settings)
    b = run(2, tmp_path / "two.npz", scene, particles, scheme, until, settings)
    assert a["steps"] == b["steps"] > min_steps
    for key in ("x", "v", "rho", "bodies"):
        assert np.array_equal(a[key], b[key]), key
    # and the flow did move (a test of a frozen state would pass trivially)
    assert np.abs(a["v"]).max() > min_speed
    if scene == "floating-box":
        assert a["bodies"].shape == (1, 10) and a["bodies"][0, 7:].any()  # the body moved
