"""Does a hydrostatic start change the SPHERIC front's lag? (bench/validation/REPORT.md, item 1)

    python bench/validation/hydrostatic_start.py [--particles 15000]

Runs dam-break-obstacle (global stepping) to 0.34 s twice: from the built-in lattice (p = 0
everywhere, the column must first compress), and with the column pre-compressed to its
hydrostatic density, y' = y - (g/c^2)(H y - y^2/2) (Tait, small compression: the layer at
height y carries the weight of the water above it). Prints when the front passes x = 1.9,
1.7 and 1.488 m (H3) and H4 at 0.1, 0.2, 0.3 s for both.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from spheric_options import scene  # the engine's defaults (summation density), as measured


def run(particles: int, precompress: bool) -> dict:
    import itsph
    sim = itsph.Simulation(scene(particles))
    c, g = sim.params.speed_of_sound, abs(sim.params.gravity[1])
    x = sim.positions
    top = x[:, 1].max() + sim.params.particle_radius
    if precompress:
        y = x[:, 1].copy()
        x[:, 1] = y - (g / c ** 2) * (top * y - y ** 2 / 2)
    rows = []
    while sim.time < 0.34:
        sim.advance(sim.time + 0.002)
        p = sim.sample_probes()
        rows.append((sim.time, p["front"], p["H4"]))
    f = np.array(rows)
    return {"passes": {X: float(f[np.argmax(f[:, 1] <= X), 0]) for X in (1.9, 1.7, 1.488)},
            "H4": [float(np.interp(t, f[:, 0], f[:, 2])) for t in (0.1, 0.2, 0.3)]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=15000)
    a = ap.parse_args(argv)
    for pre in (True, False):
        r = run(a.particles, pre)
        label = "hydrostatic start" if pre else "lattice start    "
        print(f"{label}: front passes " + ", ".join(f"x = {X} m at {t:.3f} s" for X, t in r["passes"].items())
              + "; H4 at 0.1/0.2/0.3 s: " + ", ".join(f"{h:.4f}" for h in r["H4"]) + " m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
