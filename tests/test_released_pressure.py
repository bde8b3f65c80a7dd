"""The released start (initial_pressure = "released", sph/released_pressure.hpp): the pressure
of a fluid at the instant it is released, against the NumPy reference of the same lattice
problem, against the hydrostatic start in a tank, and against the analytic pressure of a
released dam-break column (Penney & Thornhill's series)."""
import numpy as np
import pytest

import itsph
import reference as ref
from itsph import Box, _core, make_params

RHO0, G = 1000.0, 9.81


def column(layers, width=0.1, height=0.2, deep=3, **settings):
    """A column of width × height against the back wall x = 0 of an open tank, `deep` layers
    across z (the side walls make it a plane problem), under the continuity model."""
    r = height / layers / 2
    scene = itsph.Scene.box_tank((0, 0, 0), (2 * width, 1.5 * height, 2 * deep * r), particle_radius=r,
                                 density_model="continuity", initial_pressure="released", **settings)
    scene.add_fluid_block((0, 0, 0), (width, height, 2 * deep * r))
    return itsph.Simulation(scene)


def test_released_pressure_matches_reference():
    """ρ and p at t = 0 against a dense NumPy solve of the same lattice problem (six neighbour
    sites each: a particle's p_j, a wall's mirror p_i + d ρ0 g·n, a free site's −p_i), to 1e-9.
    Catches a wrong stencil: the mirror's sign or factor, a free face not at half a spacing, a
    wall site taken for a free one, and the wrong inverse of the equation of state."""
    sim = column(8)
    x, r = np.array(sim.positions), sim.params.particle_radius
    lo, hi = np.zeros(3), np.array([0.2, 0.3, 6 * r])  # column()'s container
    tol = 1e-9 * 2 * r

    def solid(p):  # scene_setup.cpp lattice_site_is_solid: less than r inside a wall, the top open
        inside = np.all(p[[0, 2]] >= lo[[0, 2]] + r - tol) and np.all(p[[0, 2]] <= hi[[0, 2]] - r + tol) \
            and p[1] >= lo[1] + r - tol
        return not inside

    p_ref = ref.released_pressure(x, 2 * r, RHO0, sim.params.gravity, solid)
    p = np.array(sim.world.pressures)
    assert np.max(np.abs(p - p_ref)) < 1e-9 * np.max(p_ref)
    c = sim.params.speed_of_sound
    rho_ref = RHO0 * (1 + p_ref * 7 / (RHO0 * c * c)) ** (1 / 7)
    assert np.max(np.abs(np.array(sim.world.densities) - rho_ref)) < 1e-9 * RHO0


def test_released_column_matches_penney_thornhill():
    """A 2D column (a = 0.1 m, H = 0.2 m, 20 layers) against p = ρ0 g [(H − y) − (2/H) Σ_n
    cosh(k_n x) cos(k_n y)/(k_n² cosh(k_n a))]: within 1% of ρ0 g H everywhere (measured
    0.43%; 0.86% at 10 layers, 0.22% at 40, the error made at the open face's foot, where the
    pressure gradient is singular). The hydrostatic start is off by up to 63% there. Catches a
    solve that leaves the open face at the hydrostatic pressure or fixes p = 0 on a wall."""
    sim = column(20)
    x, p = np.array(sim.positions), np.array(sim.world.pressures)
    exact = ref.penney_thornhill_pressure(x[:, 0], x[:, 1], 0.1, 0.2, RHO0, G)
    err = np.abs(p - exact) / (RHO0 * G * 0.2)
    print(f"released column, {len(x)} particles: max |p - p_PT| = {err.max():.4f} rho0 g H")
    assert err.max() < 0.01
    hydrostatic = RHO0 * G * (0.2 - x[:, 1])
    assert np.max(np.abs(hydrostatic - exact)) / (RHO0 * G * 0.2) > 0.5  # the oracle differs from the other start


def test_released_start_in_a_tank_is_hydrostatic():
    """Fluid at rest in a tank (walls on every side but the top) is hydrostatic: the released
    start equals the hydrostatic start to 1e-12. Catches a side wall treated as a free face
    (the pressure would fall beside it) and a mirror that does not carry ρ0 g d."""
    out = {}
    for start in ("hydrostatic", "released"):
        scene = itsph.Scene.builtin("hydrostatic-tank", 1500, density_model="continuity", initial_pressure=start)
        out[start] = np.array(itsph.Simulation(scene).world.densities)
    assert np.max(np.abs(out["released"] - out["hydrostatic"])) < 1e-12 * RHO0
    assert np.ptp(out["hydrostatic"]) > 1e-3  # a deep enough tank for the comparison to mean something


def test_released_start_needs_walls_and_a_free_surface():
    """A world built from particles has no walls to solve against, and a container full of fluid
    has no free surface (nothing fixes the pressure): both are refused naming the setting.
    Catches a solve that silently returns zeros or an arbitrary constant."""
    x = [[0.01 * i, 0.01, 0.01] for i in range(1, 4)]
    params = make_params(particle_radius=0.005, density_model="continuity", initial_pressure="released")
    with pytest.raises(ValueError, match="initial_pressure = released needs a scene's walls"):
        _core.World(params, Box((0, 0, 0), (0.1, 0.1, 0.1)), x, np.zeros((3, 3)), np.zeros((0, 3)))
    scene = itsph.Scene.box_tank((0, 0, 0), (0.04, 0.04, 0.04), particle_radius=0.005, open_top=False,
                                 density_model="continuity", initial_pressure="released")
    scene.add_fluid_block((0, 0, 0), (0.04, 0.04, 0.04))
    with pytest.raises(ValueError, match="initial_pressure = released: the fluid around particle 0 has no free surface"):
        itsph.Simulation(scene)
