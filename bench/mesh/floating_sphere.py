"""A sphere mesh floating in a square tank: its submerged volume against rho_b / rho0 of its volume.

    PYTHONPATH=python python bench/mesh/floating_sphere.py [--spacings 10] [--density 500 800] [--until 2]

The water level follows from mass conservation: the fluid's volume N m / rho_bar plus the
submerged volume of the mesh at its pose fill the tank's cross-section up to the level
(itsph.mesh.submerged_volume, solved by bisection). The submerged fraction is averaged over
the last quarter of the run. tests/test_mesh.py runs the same scene (floating_sphere()).
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import itsph
from itsph import mesh


def cap_height(fraction: float) -> float:
    """Height s / R of the cap holding `fraction` of a sphere's volume: s^2 (3 - s) / 4 = fraction."""
    lo, hi = 0.0, 2.0
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if mid * mid * (3 - mid) / 4 < fraction else (lo, mid)
    return (lo + hi) / 2


def floating_sphere(spacings: int, density: float, scheme: str = "global", diameter: float = 0.1,
                    width: float = 2.0, depth: float = 1.0, at_rest: bool = False, **settings):
    """A sphere mesh of `diameter` spanning `spacings` spacings in water `depth` diameters deep in a tank
    `width` diameters wide, released with its centre at the surface, or with `at_rest` at its Archimedes
    draft (a cap of density/1000 of its volume below the surface). Returns (scene, tank width)."""
    d = diameter / spacings
    w, h = round(width * spacings) * d, round(depth * spacings) * d
    scene = itsph.Scene.box_tank((0, 0, 0), (w, h + 1.5 * diameter, w), particle_radius=d / 2, scheme=scheme,
                                 **settings)
    scene.add_fluid_block((0, 0, 0), (w, h, w))
    scene.auto_speed_of_sound()
    centre = h + diameter / 2 * (1 - cap_height(density / 1000)) if at_rest else h
    scene.add_mesh_body("sphere.obj", density=density, scale=diameter / 2, position=(w / 2, centre, w / 2))
    return scene, w


def water_level(sim, width: float) -> float:
    """The level at which the fluid's volume and the body's submerged volume fill the tank [m]. The
    fluid's volume is N m / rho_bar, rho_bar the mean density of the particles more than h below the
    surface (near it the kernel's missing half lowers rho_i, which is no loss of volume)."""
    body, _ = sim.scene.meshes[0]
    b = sim.bodies[0]
    verts = body.world_vertices(b["position"], b["orientation"])
    p = sim.params
    volume = sim.world.fluid_count * p.spacing**3

    def level(volume):
        lo, hi = 0.0, sim.scene.container.hi[1]
        for _ in range(60):
            mid = (lo + hi) / 2
            if width * width * mid < volume + mesh.submerged_volume(verts, body.triangles, mid):
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2
    deep = sim.positions[:, 1] < level(volume) - p.support
    return level(volume * p.rest_density / float(np.mean(sim.densities[deep])))


def submerged_fraction(sim, width: float, until: float, every: float = 0.05, after: float | None = None) -> float:
    """Mean over (after, until] (default: the last quarter) of the submerged volume / the body's volume."""
    body, _ = sim.scene.meshes[0]
    fractions = []
    while sim.time < until - 1e-9:
        sim.advance(sim.time + every)
        if sim.time > (0.75 * until if after is None else after) + 1e-9:
            b = sim.bodies[0]
            level = water_level(sim, width)
            verts = body.world_vertices(b["position"], b["orientation"])
            fractions.append(mesh.submerged_volume(verts, body.triangles, level) / body.volume)
    return float(np.mean(fractions))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", type=int, nargs="+", default=[10])
    ap.add_argument("--density", type=float, nargs="+", default=[500.0, 800.0])
    ap.add_argument("--scheme", default="global")
    ap.add_argument("--until", type=float, default=2.0)
    a = ap.parse_args()
    for n in a.spacings:
        for rho in a.density:
            t0 = time.perf_counter()
            scene, w = floating_sphere(n, rho, a.scheme)
            sim = itsph.Simulation(scene)
            frac = submerged_fraction(sim, w, a.until)
            print(f"spacings {n}, rho_b {rho:g}, {a.scheme}: submerged fraction {frac:.4f} (expected {rho / 1000:.3f}, "
                  f"{100 * (frac / (rho / 1000) - 1):+.2f}%), {sim.world.fluid_count} fluid particles, corrections "
                  f"{sim.stats['boundary_corrections']}, {time.perf_counter() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main()
