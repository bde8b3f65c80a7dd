"""Density, pressure, accelerations and Akinci volumes against the NumPy references."""
import numpy as np
import pytest

import reference as ref
from itsph import Box, _core, make_params

R = 0.01
DOMAIN = Box((-0.02, -0.02, -0.02), (0.14, 0.14, 0.14))


def rel_err(a, b):
    return np.max(np.abs(np.asarray(a) - b)) / max(np.max(np.abs(b)), 1e-300)


def cloud(seed, n=160, nb=90, jitter=0.3):
    """A jittered lattice of fluid (densities near rho0) beside a patch of boundary particles."""
    rng = np.random.default_rng(seed)
    d = 2 * R
    g = np.arange(0.03, 0.12, d)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()][:n] + rng.uniform(-jitter, jitter, (min(n, X.size), 3)) * d
    xb = np.c_[rng.uniform(0, 0.13, nb), np.zeros(nb) + 0.012, rng.uniform(0, 0.13, nb)]
    v = rng.normal(0, 0.5, x.shape)
    return x, v, xb


def world(params, x, v, xb):
    w = _core.World(params, DOMAIN, x, v, xb)
    w.build_grid()
    w.find_neighbors()
    w.compute_density_pressure()
    w.compute_accelerations()
    return w


def state(w):
    return (np.array(w.positions), np.array(w.velocities), np.array(w.boundary_positions),
            np.array(w.boundary_volumes))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_density_pressure_and_each_acceleration_term(seed):
    x, v, xb = cloud(seed)
    base = dict(particle_radius=R, gravity=(0, -9.81, 0), speed_of_sound=20.0)
    h, rho0, c = 4 * R, 1000.0, 20.0
    m = ref.lattice_mass(rho0, h, 2 * R)

    # pressure only: no viscosity, no friction
    w = world(make_params(viscosity=0.0, boundary_friction=0.0, **base), x, v, xb)
    X, V, XB, VB = state(w)
    psi = ref.boundary_psi(VB, rho0)
    assert rel_err(VB, ref.akinci_volumes(XB, h)) < 1e-12
    rho = ref.density(X, XB, psi, m, h)
    p = ref.tait_pressure(rho, rho0, c)
    assert rel_err(w.densities, rho) < 1e-12
    assert rel_err(w.pressures, p) < 1e-10
    assert p.max() > 0 and p.min() == 0  # both branches of the clamp are exercised
    a_p = ref.pressure_acceleration(X, rho, p, XB, psi, m, h) + np.array([0, -9.81, 0])
    assert rel_err(w.accelerations, a_p) < 1e-10

    # + viscosity
    w = world(make_params(viscosity=0.1, boundary_friction=0.0, **base), x, v, xb)
    a_v = ref.viscosity_acceleration(X, V, rho, m, h, c, 0.1)
    assert np.abs(a_v).max() > 1e-3 * np.abs(a_p).max()
    assert rel_err(w.accelerations, a_p + a_v) < 1e-10

    # + friction at the boundary (Eq. 11)
    w = world(make_params(viscosity=0.0, boundary_friction=0.5, **base), x, v, xb)
    a_f = ref.friction_acceleration(X, V, rho, XB, np.zeros_like(XB), psi, h, c, 0.5)
    assert np.abs(a_f).max() > 1e-3 * np.abs(a_p).max()
    assert rel_err(w.accelerations, a_p + a_f) < 1e-10


def test_negative_pressure_with_adhesion():
    x, v, xb = cloud(5)
    x = 0.06 + (x - 0.06) * 1.03  # expanded: densities below rho0
    w = world(make_params(particle_radius=R, clamp_negative_pressure=False, adhesion=1.0, viscosity=0.0,
                          boundary_friction=0.0, gravity=(0, 0, 0)), x, np.zeros_like(x), xb)
    X, _, XB, VB = state(w)
    h = 4 * R
    m = ref.lattice_mass(1000.0, h, 2 * R)
    psi = ref.boundary_psi(VB, 1000.0)
    rho = ref.density(X, XB, psi, m, h)
    p = ref.tait_pressure(rho, 1000.0, w.params.speed_of_sound, clamp=False)
    assert p.min() < 0
    assert rel_err(w.pressures, p) < 1e-10
    assert rel_err(w.accelerations, ref.pressure_acceleration(X, rho, p, XB, psi, m, h, adhesion=1.0)) < 1e-10


def test_single_particle_has_its_own_density():
    x = np.array([[0.06, 0.06, 0.06]])
    w = world(make_params(particle_radius=R), x, np.zeros_like(x), np.zeros((0, 3)))
    assert w.densities[0] == pytest.approx(w.mass * ref.kernel_w(0.0, 4 * R), rel=1e-14)
    assert np.allclose(w.accelerations, [[0, -9.81, 0]], atol=0)


def test_fluid_lattice_is_at_rest_density():
    d = 2 * R
    g = np.arange(0, 0.12, d)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    w = world(make_params(particle_radius=R), x, np.zeros_like(x), np.zeros((0, 3)))
    x = np.array(w.positions)  # rows are in grid order now
    inner = np.all((x >= 2 * d - 1e-12) & (x <= g[-1] - 2 * d + 1e-12), axis=1)
    assert inner.sum() > 0
    assert np.allclose(np.asarray(w.densities)[inner], 1000.0, rtol=1e-12)


def test_box_surface_sampling_and_akinci_volumes():
    box = Box((0, 0, 0), (0.1, 0.05, 0.07))
    pts = _core.sample_box_surface(box, 0.02, False)
    assert len(np.unique(pts.round(12), axis=0)) == len(pts)  # corners and edges once
    on_face = np.isclose(pts, 0).any(axis=1) | np.isclose(pts, [0.1, 0.05, 0.07]).any(axis=1)
    assert on_face.all()
    assert rel_err(_core.akinci_volumes(pts, 0.04), ref.akinci_volumes(pts, 0.04)) < 1e-12
    open_top = _core.sample_box_surface(box, 0.02, True)
    assert not np.any(np.isclose(open_top[:, 1], 0.05) & ~np.isclose(open_top[:, 0], 0)
                      & ~np.isclose(open_top[:, 0], 0.1) & ~np.isclose(open_top[:, 2], 0)
                      & ~np.isclose(open_top[:, 2], 0.07))


def test_boundary_density_near_flat_wall_edge_and_corner():
    """gamma_b = 0.7 keeps the first fluid layer within 1.5% below rho0 at walls, edges, corners."""
    scene_params = make_params(particle_radius=0.01, gravity=(0, 0, 0))
    setup = _core.SceneSetup()
    setup.container = Box((0, 0, 0), (0.2, 0.2, 0.2))
    setup.open_top = False
    setup.fluid_blocks = [Box((0, 0, 0), (0.2, 0.2, 0.2))]
    w = _core.World(scene_params, setup)
    w.build_grid()
    w.find_neighbors()
    w.compute_density_pressure()
    x, rho = np.array(w.positions), np.array(w.densities)
    walls = ((x < 0.015) | (x > 0.185)).sum(axis=1)
    for k in (1, 2, 3):
        assert np.all(rho[walls == k] < 1000.0) and np.all(rho[walls == k] > 985.0), k


@pytest.mark.parametrize("seed", [0, 1])
def test_extrapolated_wall_pressure_matches_reference(seed):
    """wall_pressure = extrapolated: each static particle's p_k (Adami et al. 2012) and the
    pressure acceleration with p_k in Eq. 10 against the references, to 1e-10. Catches the
    mirrored p_i left in the pair term, p_k of the wrong particle (an index off by the
    static/dynamic split), and the hydrostatic term ρ_i g·(x_k − x_i) of the wrong sign."""
    x, v, xb = cloud(seed)
    params = make_params(viscosity=0.0, boundary_friction=0.0, particle_radius=R, speed_of_sound=20.0,
                         wall_pressure="extrapolated")
    w = _core.World(params, DOMAIN, x, v, xb)
    w.build_grid()
    w.find_neighbors()
    w.compute_density_pressure()
    w.compute_body_pressures()
    w.compute_accelerations()
    X, _, XB, VB = state(w)
    h, rho0 = 4 * R, 1000.0
    m = ref.lattice_mass(rho0, h, 2 * R)
    psi = ref.boundary_psi(VB, rho0)
    rho = ref.density(X, XB, psi, m, h)
    p = ref.tait_pressure(rho, rho0, 20.0)
    pb = ref.body_pressure(XB, X, rho, p, h, (0, -9.81, 0))
    assert rel_err(w.wall_pressures, pb) < 1e-10
    assert (pb > 0).sum() > 10 and np.abs(pb - np.median(p)).max() > 1.0  # p_k differs from a mirror
    a = ref.pressure_acceleration(X, rho, p, XB, psi, m, h, pb=pb) + np.array([0, -9.81, 0])
    assert rel_err(w.accelerations, a) < 1e-10
    mirrored = ref.pressure_acceleration(X, rho, p, XB, psi, m, h) + np.array([0, -9.81, 0])
    assert rel_err(mirrored, a) > 1e-3


@pytest.mark.parametrize("support_factor", [2, 3])
def test_wendland_density_accelerations_and_rate_match_reference(support_factor, monkeypatch):
    """kernel = wendland: Akinci volumes, ρ (Eq. 9), the pressure + viscosity + friction
    acceleration and dρ/dt (Eq. 1, continuity with Fourtakas diffusion) of a jittered cloud
    against the references to 1e-10, at the cubic's support 2d and a wider 3d. Catches a pair
    loop (the SSE lanes or the scalar tail) that still evaluates the cubic spline, a neighbour
    search that does not follow the wider support (pairs between 2d and 3d missing), and a
    lattice mass of the wrong kernel."""
    monkeypatch.setattr(ref, "KERNEL", "wendland")
    x, v, xb = cloud(4)
    rho0, c = 1000.0, 20.0
    h = support_factor * 2 * R
    params = make_params(particle_radius=R, speed_of_sound=c, kernel="wendland", support_factor=support_factor,
                         viscosity=0.1, boundary_friction=0.5)
    assert params.support == pytest.approx(h)
    w = world(params, x, v, xb)
    X, V, XB, VB = state(w)
    m = ref.lattice_mass(rho0, h, 2 * R)
    assert w.mass == pytest.approx(m, rel=1e-13)
    assert rel_err(VB, ref.akinci_volumes(XB, h)) < 1e-12
    psi = ref.boundary_psi(VB, rho0)
    rho = ref.density(X, XB, psi, m, h)
    p = ref.tait_pressure(rho, rho0, c)
    assert rel_err(w.densities, rho) < 1e-12
    a = (ref.pressure_acceleration(X, rho, p, XB, psi, m, h) + ref.viscosity_acceleration(X, V, rho, m, h, c, 0.1)
         + ref.friction_acceleration(X, V, rho, XB, np.zeros_like(XB), psi, h, c, 0.5) + np.array([0, -9.81, 0]))
    assert rel_err(w.accelerations, a) < 1e-10
    # the pairs beyond the cubic's support matter: ρ without them differs
    far = np.linalg.norm(ref.pair_offsets(X, X), axis=2) >= 4 * R
    assert support_factor == 2 or np.abs(m * (ref.kernel_w(np.linalg.norm(ref.pair_offsets(X, X), axis=2), h)
                                              * far).sum(axis=1)).max() > 1e-2 * rho0
    cw = _core.World(make_params(particle_radius=R, speed_of_sound=c, kernel="wendland", support_factor=support_factor,
                                 density_model="continuity", density_diffusion="fourtakas",
                                 initial_pressure="hydrostatic"), DOMAIN, x, v, xb)
    cw.build_grid()
    cw.find_neighbors()
    Xc, Vc, rc = np.array(cw.positions), np.array(cw.velocities), np.array(cw.densities)
    rate = (ref.density_rate(Xc, Vc, np.array(cw.boundary_positions), np.zeros_like(xb), psi, m, h)
            + ref.density_diffusion(Xc, rc, m, h, c, 0.1, "fourtakas"))
    assert rel_err(cw.compute_density_rates(), rate) < 1e-10
