"""A tank of water at rest: hydrostatic pressure, no leakage, exact mass (analytic oracle)."""
import functools

import numpy as np
import pytest

import itsph

G = 9.81


@pytest.mark.slow  # 13.9 s (global) and 33.6 s (individual) on one core of a 2-core AMD EPYC VM
@pytest.mark.parametrize("scheme", [
    "global", "individual",
    # "dfsph:<scheme>": under pressure_solver = dfsph, whose oracle is the same (incompressible) column
    pytest.param("dfsph:global", marks=pytest.mark.xfail(strict=True, reason=(
        "DFSPH at the peer's tolerance (0.05%) reads the column's pressure to within a few per cent only, "
        "and which few depends on the rounding: measured 2026-12-25 with the gradients stored in single "
        "precision +4.6 / +6.1 / +7.2% (level -0.03 r); the same run in double had read -1.7 / -0.1 / +1.2%, "
        "plain Jacobi +1.6 / +1.4 / +5.1%; at a 0.01% tolerance -7 / -4 / +1% (single) and -12 / -14 / -11% "
        "(double); the fluid never comes to rest (rms 5 cm/s at 0.05%, 3 cm/s at 0.01%; issue 28)"))),
    pytest.param("dfsph:individual-binned", marks=pytest.mark.xfail(strict=True, reason=(
        "DFSPH, individual steps, measured 2026-12-25: bins -3.3 / -2.4 / -3.4% (2026-12-24, plain Jacobi: "
        "-9.2 / -6.6 / -7.9%), but 86% active (the wall friction's bound keeps the walls' neighbours short; "
        "issue 28)"))),
])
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

    solver, _, scheme = scheme.rpartition(":")  # "dfsph:<scheme>": under pressure_solver = dfsph
    scene = itsph.Scene.builtin("hydrostatic-tank", particles=3000, scheme=scheme, pressure_solver=solver or "wcsph")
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
    if scheme != "global":
        assert sim.stats["avg_active_fraction"] < 0.5  # most particles sleep at any step


@functools.lru_cache(maxsize=None)
def continuity_tank(scheme):
    """The tank under density_model = continuity (Fourtakas diffusion, hydrostatic start), 1500
    particles to 2 s: p/(rho0 g d) - 1 averaged over the last half second in three depth bins away
    from the walls (d from the level mass conservation gives), the kinetic energy per unit mass
    every 0.01 s, and the guard's corrections. Each scheme at its defaults: under continuity the
    individual schemes' acoustic cap defaults to lambda_c = 0.2, as the global scheme's (at 0, a
    particle at rest steps dt_max, c dt / h = 2.5, and the tank rings: measured KE 3.8e-3 J/kg,
    p -3...-4%)."""
    scene = itsph.Scene.builtin("hydrostatic-tank", particles=1500, scheme=scheme, density_model="continuity",
                                density_diffusion="fourtakas", initial_pressure="hydrostatic")
    sim = itsph.Simulation(scene)
    p = sim.params
    h = p.support
    lo, hi = np.array(scene.container.lo), np.array(scene.container.hi)
    surface = lo[1] + sim.world.total_mass / (p.rest_density * (hi[0] - lo[0]) * (hi[2] - lo[2]))
    edges = np.linspace(2 * h, surface - lo[1] - 2 * h, 4)
    sums, refs, ke = np.zeros(3), np.zeros(3), []
    while sim.time < 2.0 - 1e-9:
        sim.advance(min(2.0, sim.time + 0.01))
        x, v = np.array(sim.positions), np.array(sim.velocities)
        ke.append(0.5 * np.mean(np.sum(v * v, axis=1)))
        if sim.time > 1.5 - 1e-9:
            depth = surface - x[:, 1]
            away = np.all((x[:, [0, 2]] > lo[[0, 2]] + 2 * h) & (x[:, [0, 2]] < hi[[0, 2]] - 2 * h), axis=1)
            for k in range(3):
                sel = away & (depth >= edges[k]) & (depth < edges[k + 1])
                sums[k] += np.array(sim.pressures)[sel].sum()
                refs[k] += (p.rest_density * G * depth[sel]).sum()
    rel = sums / refs - 1
    print(f"continuity tank, {scheme}: pressure / (rho0 g d) - 1 = {np.round(rel, 4)}, KE per 0.5 s "
          f"{[f'{np.mean(ke[k:k + 50]):.2e}' for k in range(0, len(ke), 50)]} J/kg, "
          f"corrections {sim.stats['boundary_corrections']}")
    return rel, np.array(ke), sim.stats["boundary_corrections"]


@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_continuity_tank_settles_near_hydrostatic(scheme):
    """Under the continuity model the tank stays near hydrostatic and its kinetic energy stays
    low: p within 10% of rho0 g d in every bin (measured +5.8...+6.9% global, +6.3...+7.6%
    individual), KE over the last half second below 1e-3 J/kg (measured 3.1e-4 and 3.3e-4), no guard
    correction. Catches an individual scheme whose acoustic cap stays off under continuity
    (lambda_c 0: KE 3.8e-3 J/kg), dρ/dt taken from v(t) instead of the step's new velocities (forward
    Euler for ρ and v, every acoustic mode amplified: measured +10...+19% and KE 5.8e-3 global,
    +47% and 1.7e-2 with 16,470 corrections individual), and a non-conservative or mis-signed
    boundary term of dρ/dt (the column sinks into the floor or lifts off it)."""
    rel, ke, corrections = continuity_tank(scheme)
    assert np.all(np.abs(rel) < 0.10)
    assert np.mean(ke[-50:]) < 1e-3
    assert corrections == 0


@pytest.mark.xfail(strict=True, reason="continuity + Fourtakas diffusion reads p +5.8...+6.9% (global) and "
                   "+6.3...+7.6% (individual) of rho0 g d, and its KE does not halve (3.5e-4 -> 3.1e-4 J/kg); "
                   "it rang at +10...+47% before dρ/dt took the step's new velocities; see "
                   "bench/validation/REPORT.md. Strict: when it passes, drop this mark.")
@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_continuity_tank_is_hydrostatic_within_1_percent(scheme):
    """Issue 15's tank target under density_model = continuity (the run of continuity_tank): p
    within 1% of rho0 g d in three depth bins away from the walls, d from the level mass
    conservation gives, and the kinetic energy of the last half second below half that of the
    first. Catches a continuity density that drifts from hydrostatic (a non-conservative or
    mis-signed boundary term, diffusion of the hydrostatic gradient) and a tank that keeps ringing."""
    rel, ke, _ = continuity_tank(scheme)
    assert np.all(np.abs(rel) < 0.01)
    assert np.mean(ke[-50:]) < 0.5 * np.mean(ke[:50])


def test_compressible_column_matches_a_numerical_integration():
    """validation.CompressibleColumn, the tank's pressure oracle for the model's own Tait fluid,
    against a Runge-Kutta integration of dp/dz = g ρ(p) and dM/dz = ρ(p) (tests/reference.py): its
    height and pressures to 1e-9, its density to 1e-9, in the incompressible limit (c large) the
    height mass/ρ0 and p = ρ0 g z, and the drop below the incompressible level about H g/(2c²) of
    H. Catches a wrong exponent (1/γ for 1/(γ−1), γ for γ/(γ−1)), B taken as ρ0 c² instead of
    ρ0 c²/γ (the drop then 7× smaller), a depth measured from the floor, and a column that holds
    another mass than it was given."""
    from itsph.validation import CompressibleColumn
    from reference import compressible_column

    g, rho0 = 9.81, 1000.0
    for mass, c, gamma in ((300.009, 24.26, 7.0), (550.0, 32.85, 7.0), (300.0, 5.0, 7.0), (300.0, 10.0, 1.5)):
        column = CompressibleColumn(mass, rho0, c, gamma, g)
        height, depths, pressures = compressible_column(mass, rho0, c, gamma, g)
        assert column.height == pytest.approx(height, rel=1e-9), (mass, c, gamma)
        assert np.allclose(column.pressure(depths), pressures, rtol=1e-9, atol=1e-9 * g * mass)
        assert column.pressure(column.height) == pytest.approx(g * mass, rel=1e-12)  # the weight of the column
        b = rho0 * c * c / gamma
        assert np.allclose(column.density(depths), rho0 * (1 + pressures / b) ** (1 / gamma), rtol=1e-9)
        drop = mass / rho0 - column.height
        assert drop > 0
        if c > 20:  # weakly compressible: the first-order drop
            assert drop == pytest.approx(height * g * height / (2 * c * c), rel=0.02)
    stiff = CompressibleColumn(300.0, rho0, 1e6, 7.0, g)
    assert stiff.height == pytest.approx(0.3, rel=1e-9)
    assert np.allclose(stiff.pressure([0.0, 0.1, 0.3]), rho0 * g * np.array([0.0, 0.1, 0.3]), rtol=1e-8)
    assert stiff.pressure(-0.1) == 0
    for bad, field in ((dict(mass_per_area=-1.0), "mass_per_area"), (dict(gamma=1.0), "gamma"),
                       (dict(speed_of_sound=float("nan")), "speed_of_sound")):
        kwargs = {**dict(mass_per_area=300.0, rest_density=rho0, speed_of_sound=24.0, gamma=7.0, g=g), **bad}
        with pytest.raises(ValueError, match=field):
            CompressibleColumn(**kwargs)
