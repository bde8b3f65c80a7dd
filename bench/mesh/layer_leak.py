"""Where fluid gets into a floating sphere's boundary layer: every particle the guard corrects.

    PYTHONPATH=python python bench/mesh/layer_leak.py [--density 500] [--until 0.325] [--width 2.0]
        [--depth 1.0] [--at-rest]

The scene is bench/mesh/floating_sphere.py's. The run goes step by step; after a step in which the
guard corrected particles, the particles lying on the layer's hull (within 1e-9 m of its nearest
plane, where the guard put them) are listed: their height above the water level and above the
sphere's centre, polar angle, density, pressure, the pressure p_k extrapolated to the nearest body
particle, and the distance from the corrected point to the nearest body particle against the
layer's typical one (a hole of the Poisson-disk layer shows as a large one). A summary per 0.025 s
closes the run.
"""
from __future__ import annotations

import argparse

import numpy as np

import itsph
from itsph import mesh
from floating_sphere import floating_sphere, water_level


def hull_distance(local: np.ndarray, planes: np.ndarray) -> np.ndarray:
    """max over the planes of n·x − d: < 0 inside the layer's hull, 0 on it."""
    return (local @ planes[:, :3].T - planes[:, 3]).max(axis=1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--density", type=float, default=500.0)
    ap.add_argument("--until", type=float, default=0.325)
    ap.add_argument("--width", type=float, default=2.0)
    ap.add_argument("--depth", type=float, default=1.0)
    ap.add_argument("--every", type=float, default=0.025)
    ap.add_argument("--at-rest", action="store_true", help="release the sphere at its draft")
    a = ap.parse_args()
    scene, width = floating_sphere(10, a.density, width=a.width, depth=a.depth, at_rest=a.at_rest)
    sim = itsph.Simulation(scene)
    body, _ = scene.meshes[0]
    p = sim.params
    planes = mesh.layer_planes(body.pieces[0], p.body_layer_depth * p.particle_radius)
    world = sim.world
    static = world.boundary_count - len(body.surface(p.spacing, p.body_layer_depth * p.particle_radius))
    gaps = []
    rows = []
    next_print = a.every
    level = None  # updated every `every` (the bisection is slow)
    while sim.time < a.until - 1e-9:
        world.step()
        n = world.last_report["boundary_corrections"]
        b = sim.bodies[0]
        if level is None:
            level = water_level(sim, width)
        if n:
            c = np.asarray(b["position"])
            rot = mesh.quat_matrix(b["orientation"])
            x = sim.positions
            local = (x - c) @ rot
            on = np.flatnonzero(np.abs(hull_distance(local, planes)) < 1e-9)
            bx = world.boundary_positions[static:]
            pk = np.asarray(world.boundary_pressures)  # p_k of the body particles as this step used them
            for i in on:
                dist = np.linalg.norm(bx - x[i], axis=1)
                k = int(np.argmin(dist))
                r = x[i] - c
                polar = np.degrees(np.arccos(r[1] / np.linalg.norm(r)))
                rows.append((sim.time, x[i][1] - level, r[1], polar, sim.densities[i], sim.pressures[i],
                             pk[k], dist[k] / p.spacing, np.linalg.norm(sim.velocities[i])))
        if sim.time >= next_print - 1e-12:
            level = water_level(sim, width)
            verts = body.world_vertices(b["position"], b["orientation"])
            frac = mesh.submerged_volume(verts, body.triangles, level) / body.volume
            recent = [r for r in rows if r[0] > next_print - a.every]
            print(f"t {sim.time:.3f}: fraction {frac:.4f}, centre {b['position'][1]:.5f} m, level {level:.5f} m, "
                  f"corrections {sim.stats['boundary_corrections']}", flush=True)
            if recent:
                arr = np.array(recent)
                print("   corrected: height above level / d: median {:.2f} (min {:.2f}, max {:.2f}); polar angle "
                      "median {:.0f} deg (min {:.0f}, max {:.0f}); rho median {:.1f}; p median {:.1f} Pa; p_k nearest "
                      "median {:.1f} Pa; nearest body particle / d median {:.2f}; |v| median {:.3f} m/s".format(
                          np.median(arr[:, 1]) / p.spacing, arr[:, 1].min() / p.spacing, arr[:, 1].max() / p.spacing,
                          np.median(arr[:, 3]), arr[:, 3].min(), arr[:, 3].max(), np.median(arr[:, 4]),
                          np.median(arr[:, 5]), np.median(arr[:, 6]), np.median(arr[:, 7]), np.median(arr[:, 8])),
                      flush=True)
            next_print += a.every
    if rows:
        np.save("/tmp/layer_leak_rows.npy", np.array(rows))


if __name__ == "__main__":
    main()
