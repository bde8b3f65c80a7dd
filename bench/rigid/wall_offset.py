"""Where the settled fluid's Shepard-1/2 surface lies in front of a layer of boundary particles, in
particle radii r: at a tank's side wall and floor (tank at rest, 1 s), and at a floating cube's side
and bottom faces (1.5-2 s). The body layer depth that makes a body displace its geometric volume is
this distance (README, physics choices; bench/rigid/REPORT.md).

    python bench/rigid/wall_offset.py [N]     # N spacings per cube edge, default 8
"""
import sys

import numpy as np

import itsph
from itsph.validation import FLOATING_BOX_SIDE as SIDE, floating_box, shepard_sum  # shepard_sum: the probes' rule


def crossing(sim, start, direction, r, span=5.0):
    """Distance from `start` along `direction` to the first point with Shepard sum >= 1/2."""
    s = np.linspace(0.0, span * r, 600)
    q = np.asarray(start)[None, :] + s[:, None] * np.asarray(direction)[None, :]
    S = shepard_sum(q, np.array(sim.positions), np.array(sim.densities), sim.world.mass, sim.params.support)
    return float(s[np.nonzero(S >= 0.5)[0][0]])


def tank_at_rest(n):
    d = SIDE / n
    r = d / 2
    w, h = round(2.5 * SIDE / d) * d, round(1.25 * SIDE / d) * d
    scene = itsph.Scene.box_tank((0, 0, 0), (w, h + 2.5 * SIDE, w), particle_radius=r, scheme="global")
    scene.add_fluid_block((0, 0, 0), (w, h, w))
    sim = itsph.Simulation(scene)
    sim.advance(1.0)
    zs = np.linspace(0.3, 0.7, 9) * w  # the walls' layers sit r behind the faces x = 0 and y = 0
    side = np.mean([crossing(sim, (-r, h / 2, z), (1, 0, 0), r) for z in zs]) / r
    floor = np.mean([crossing(sim, (w / 2, -r, z), (0, 1, 0), r) for z in zs]) / r
    return side, floor


def floating_cube(n, density):
    scene, w, h = floating_box(n, density, "global", 2.5, 1.25)
    sim = itsph.Simulation(scene)
    r = scene.params.particle_radius
    layer = SIDE / 2 - sim.params.body_layer_depth * r  # half extent of the cube's layer box
    side, bottom = [], []
    for t in np.arange(1.5, 2.01, 0.1):
        sim.advance(t)
        c = np.array(sim.bodies[0]["position"])
        for u in np.linspace(-0.3, 0.3, 7) * SIDE:
            side.append(crossing(sim, (c[0] + layer, c[1] - 0.25 * SIDE, c[2] + u), (1, 0, 0), r))
            bottom.append(crossing(sim, (c[0] + u, c[1] - layer, c[2]), (0, -1, 0), r))
    return np.mean(side) / r, np.mean(bottom) / r, sim.params.body_layer_depth


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 8
    side, floor = tank_at_rest(n)
    print(f"N = {n}: tank at rest, from the wall layer: side wall {side:.3f} r, floor {floor:.3f} r", flush=True)
    for density in (500.0, 800.0):
        s, b, depth = floating_cube(n, density)
        print(f"N = {n}: floating cube rho_b = {density:.0f} (layer {depth:g} r deep), from its layer: "
              f"side {s:.3f} r, bottom {b:.3f} r", flush=True)


if __name__ == "__main__":
    main()
