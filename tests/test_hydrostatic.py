"""A tank of water at rest: hydrostatic pressure, no leakage, exact mass (analytic oracle)."""
import numpy as np
import pytest

import itsph

G = 9.81


@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_tank_at_rest_has_hydrostatic_pressure(scheme):
    """Averaged over the last second of three: p = rho0 g d within 5% in three depth bins
    away from the walls, d measured from the surface that the fluid's mass fills at rho0;
    that free surface (metrics.water_level, the top particles + r) stays within 0.75 r of it
    (measured: global -0.43 r, individual -0.17 r; the column's own compression, H g / 2c^2,
    is 0.1 r, the rest presumably the top layer, short of neighbours, settling); the wall
    particles alone hold the fluid: the guard never acts. Catches a wrong pressure (EOS, kernel, boundary
    term), a fluid that sinks into or floats on the wall layer (a wrong boundary volume
    moves the surface by a fraction of a spacing), and leaks through a wall."""
    from itsph import metrics  # (local: the module's imports are left as they are)

    scene = itsph.Scene.builtin("hydrostatic-tank", particles=3000, scheme=scheme)
    sim = itsph.Simulation(scene)
    p = sim.params
    h = p.support
    lo, hi = np.array(scene.container.lo), np.array(scene.container.hi)
    area = (hi[0] - lo[0]) * (hi[2] - lo[2])
    mass0 = sim.world.total_mass
    # the free surface at rest: the column height the fluid's mass fills at rest density
    surface = lo[1] + mass0 / (p.rest_density * area)

    sim.advance(2.0)  # settle
    # WCSPH pressure rings acoustically: average over a second of samples
    depth_edges = np.linspace(2 * h, surface - lo[1] - 2 * h, 4)
    sums = np.zeros(len(depth_edges) - 1)
    refs = np.zeros_like(sums)
    counts = np.zeros_like(sums)
    v_max, levels = [], []
    while sim.time < 3.0 - 1e-9:
        sim.advance(min(3.0, sim.time + 0.01))
        x, pr = np.array(sim.positions), np.array(sim.pressures)
        levels.append(metrics.water_level(x, p.particle_radius, tank=(lo[[0, 2]], hi[[0, 2]])))
        depth = surface - x[:, 1]
        away = np.all((x[:, [0, 2]] > lo[[0, 2]] + 2 * h) & (x[:, [0, 2]] < hi[[0, 2]] - 2 * h), axis=1)
        for k, (a, b) in enumerate(zip(depth_edges[:-1], depth_edges[1:])):
            sel = away & (depth >= a) & (depth < b)
            sums[k] += pr[sel].sum()
            refs[k] += (p.rest_density * G * depth[sel]).sum()
            counts[k] += sel.sum()
        v_max.append(np.linalg.norm(sim.velocities, axis=1).max())
    rel = sums / refs - 1
    level = (np.mean(levels) - surface) / p.particle_radius
    print(f"hydrostatic tank, {scheme}, {sim.world.fluid_count} particles, average active fraction "
          f"{sim.stats['avg_active_fraction']:.3f}: depth bins {np.round(depth_edges, 3)} m, "
          f"pressure / (rho0 g d) - 1 = {np.round(rel, 4)}, samples {counts.astype(int)}, "
          f"max speed in the last second {max(v_max):.3f} m/s, water level - mass surface {level:+.3f} r, "
          f"corrections {sim.stats['boundary_corrections']}")
    assert np.all(counts > 0)
    assert np.all(np.abs(rel) < 0.05)
    assert abs(level) < 0.75
    assert sim.stats["boundary_corrections"] == 0
    assert sim.world.fluid_count == len(np.unique(sim.ids))
    if scheme == "individual":
        assert sim.stats["avg_active_fraction"] < 0.5  # most particles sleep at any step
