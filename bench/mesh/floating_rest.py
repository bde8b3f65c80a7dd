"""Sphere meshes of 300-900 kg/m^3 released at their Archimedes draft, to rest: the submerged fraction
against rho_b / rho0.

    PYTHONPATH=python python bench/mesh/floating_rest.py [--density 300 500 700 900] [--until 1.0]
        [--window 0.3] [--width 2.0] [--depth 1.0]

Scene: bench/mesh/floating_sphere.py's (10 spacings per diameter, global scheme), the sphere placed
with a cap of rho_b / rho0 of its volume below the surface (at_rest). Every 0.025 s: the submerged
fraction (the level from mass conservation, water_level) and the guard's corrections. Settled: the
fraction's mean over the last `window` seconds, with its spread there (max - min) against the spread
over the first `window` seconds (the heave's decay).
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import itsph
from itsph import mesh
from floating_sphere import floating_sphere, water_level


def fraction_series(rho: float, until: float, width: float, depth: float, every: float = 0.025):
    """(times, submerged fractions, corrections, fluid count) of the sphere of density `rho` released at its draft."""
    scene, w = floating_sphere(10, rho, width=width, depth=depth, at_rest=True)
    sim = itsph.Simulation(scene)
    body, _ = scene.meshes[0]
    times, fractions = [], []
    while sim.time < until - 1e-9:
        sim.advance(sim.time + every)
        b = sim.bodies[0]
        verts = body.world_vertices(b["position"], b["orientation"])
        times.append(sim.time)
        fractions.append(mesh.submerged_volume(verts, body.triangles, water_level(sim, w)) / body.volume)
    return np.array(times), np.array(fractions), sim.stats["boundary_corrections"], sim.world.fluid_count


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--density", type=float, nargs="+", default=[300.0, 500.0, 700.0, 900.0])
    ap.add_argument("--until", type=float, default=1.0)
    ap.add_argument("--window", type=float, default=0.3)
    ap.add_argument("--width", type=float, default=2.0)
    ap.add_argument("--depth", type=float, default=1.0)
    a = ap.parse_args()
    for rho in a.density:
        t0 = time.perf_counter()
        t, frac, corrections, n = fraction_series(rho, a.until, a.width, a.depth)
        late, early = frac[t > a.until - a.window - 1e-9], frac[t <= a.window + 1e-9]
        expected = rho / 1000
        print(f"rho_b {rho:g}: fractions {' '.join(f'{f:.4f}' for f in frac)}", flush=True)
        print(f"rho_b {rho:g}: mean over the last {a.window:g} s {np.mean(late):.4f} (expected {expected:.3f}, "
              f"{100 * (np.mean(late) / expected - 1):+.2f}%), spread there {np.ptp(late):.4f} against "
              f"{np.ptp(early):.4f} over the first {a.window:g} s; {n} fluid particles, corrections {corrections}, "
              f"{time.perf_counter() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main()
