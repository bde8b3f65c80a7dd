"""The DFSPH pressure solver (pressure_solver = "dfsph") against its NumPy reference and its oracles.

The reference (tests/reference.py: dfsph_operator, dfsph_jacobi, dfsph_step) builds the solves'
matrix densely from the pressure acceleration and Eq. 1 and runs projected Jacobi on it, so a
wrong DFSPH factor (the diagonal), a wrong sign, a wrong source or a wrong stopping rule in the
engine gives other velocities, pressures or iteration counts.
"""
import numpy as np
import pytest

import reference as ref
from itsph import Box, Scene, Simulation, _core, make_params

R = 0.01
H = 4 * R
DOMAIN = Box((-0.02, -0.02, -0.02), (0.16, 0.16, 0.16))
G = np.array([0.0, -9.81, 0.0])


def cloud(seed, jitter=0.15, speed=0.3):
    """A jittered 6 x 6 x 6 block of fluid resting on a patch of floor particles."""
    rng = np.random.default_rng(seed)
    d = 2 * R
    g = 0.03 + d * np.arange(6)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()] + rng.uniform(-jitter, jitter, (X.size, 3)) * d
    fx, fz = np.meshgrid(np.arange(-0.01, 0.16, d), np.arange(-0.01, 0.16, d), indexing="ij")
    xb = np.c_[fx.ravel(), np.full(fx.size, 0.03 - d), fz.ravel()]
    v = rng.normal(0, speed, x.shape)
    return x, v, xb


def params(**settings):
    base = dict(particle_radius=R, pressure_solver="dfsph", scheme="constant", dt_fixed=2e-3, reorder_every=0,
                speed_of_sound=20.0, viscosity=0.0, boundary_friction=0.0)
    base.update(settings)
    return make_params(**base)


def in_start_order(w, a):
    """Rows of a world array in the order of the particles it was given."""
    return np.asarray(a)[np.argsort(np.asarray(w.ids))]


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("stopping", ["fixed", "tolerance"])
@pytest.mark.parametrize("chebyshev", [0.0, 0.9])
def test_two_steps_match_the_dense_reference(seed, stopping, chebyshev):
    """Two steps (the second warm-started from the first) against dfsph_step: positions,
    velocities, both solves' pressures and the iteration counts, with plain relaxed Jacobi and
    with Chebyshev's weights (a weight off by one iteration, or taken from the wrong iterate,
    moves the pressures and the counts)."""
    x, v, xb = cloud(seed)
    dt = 2e-3
    its = dict(dfsph_min_iterations=12, dfsph_max_iterations=12, dfsph_min_iterations_v=7, dfsph_max_iterations_v=7)
    if stopping == "tolerance":  # a tight tolerance: several iterations, decided by the error
        its = dict(dfsph_max_error=0.002, dfsph_max_error_v=0.02)
    w = _core.World(params(dfsph_chebyshev=chebyshev, **its), DOMAIN, x, v, xb)
    mass = w.mass
    assert mass == pytest.approx(ref.lattice_mass(1000.0, H, 2 * R), rel=1e-12)
    psi = ref.boundary_psi(np.asarray(w.boundary_volumes), 1000.0)
    xb_engine = np.asarray(w.boundary_positions)
    p, pv = np.zeros(len(x)), np.zeros(len(x))
    kw = {}
    if stopping == "fixed":
        kw = dict(iterations=(12, 12), iterations_v=(7, 7))
    else:
        kw = dict(max_error=0.002, max_error_v=0.02)
    kw["chebyshev"] = chebyshev
    X, V = x, v
    for step in range(2):
        out = ref.dfsph_step(X, V, xb_engine, psi, mass, H, dt, G, p, pv, dt_tolerance=dt, **kw)
        w.step()
        assert np.abs(in_start_order(w, w.densities) - out["rho"]).max() < 1e-12 * 1000  # Eq. 9, in the factors' pass
        assert w.last_report["density_iterations"] == out["iterations"]
        assert w.last_report["divergence_iterations"] == out["iterations_v"]
        scale_v = np.abs(out["v"]).max()
        assert np.abs(in_start_order(w, w.velocities) - out["v"]).max() < 1e-9 * scale_v
        assert np.abs(in_start_order(w, w.positions) - out["x"]).max() < 1e-12
        assert np.abs(in_start_order(w, w.dfsph_pressures) - out["p"]).max() < 1e-8 * out["p"].max()
        assert np.abs(in_start_order(w, w.dfsph_divergence_pressures) - out["pv"]).max() < 1e-8 * out["pv"].max()
        acting = out["p"] + out["pv"] / dt  # the frames' pressure: both solves' over the step
        assert np.allclose(in_start_order(w, w.pressures), acting, rtol=0, atol=1e-8 * acting.max())
        X, V, p, pv = out["x"], out["v"], out["p"], out["pv"]
    assert out["p"].max() > 0 and out["p"].min() == 0  # both sides of the projection are exercised
    if stopping == "tolerance":
        assert out["iterations"] > 2 and out["iterations_v"] > 1


def test_operator_diagonal_is_the_dfsph_factor():
    """The dense operator's diagonal equals the closed form the engine iterates with:
    -A_ii / tau = (D_i + (k_b - 1) B_i).D_i + sum_j m^2 |grad W_ij|^2, B_i = sum_k Psi_k grad W_ik
    (the DFSPH factor with Akinci walls, k_b = 2). And the trade sph/dfsph.hpp describes: with
    k_b = 1 the operator would be symmetric (K = M^T), with the paper's k_b = 2 it is not."""
    x, _, xb = cloud(3)
    vol = ref.akinci_volumes(xb, H)
    psi = ref.boundary_psi(vol, 1000.0)
    m = ref.lattice_mass(1000.0, H, 2 * R)
    g = ref._grads(ref.pair_offsets(x, x), H)
    b = np.einsum("j,ijk->ik", psi, ref._grads(ref.pair_offsets(x, xb), H))
    d = m * g.sum(axis=1) + b
    for kb in (2.0, 1.0):
        M, K = ref.dfsph_operator(x, xb, psi, m, H, kb=kb)
        closed = np.einsum("ik,ik->i", d + (kb - 1) * b, d) + m * m * np.einsum("ijk,ijk->i", g, g)
        assert np.allclose(np.diag(K @ M), closed, rtol=1e-12)  # A = -tau K M, tau = 1 here
        symmetric = np.allclose(K, M.T, rtol=0, atol=1e-9 * np.abs(M).max())
        assert symmetric == (kb == 1.0)


def test_viscosity_and_friction_are_taken_after_the_divergence_solve():
    """With viscosity and wall friction: the non-pressure accelerations are those of the
    velocities the divergence solve left (SPlisHSPlasH's order), the reference's a_np(v)."""
    x, v, xb = cloud(4)
    its = dict(dfsph_min_iterations=6, dfsph_max_iterations=6, dfsph_min_iterations_v=4, dfsph_max_iterations_v=4)
    alpha, sigma, c = 0.2, 0.5, 20.0
    w = _core.World(params(viscosity=alpha, boundary_friction=sigma, **its), DOMAIN, x, v, xb)
    m = ref.lattice_mass(1000.0, H, 2 * R)
    xb_e = np.asarray(w.boundary_positions)
    psi = ref.boundary_psi(np.asarray(w.boundary_volumes), 1000.0)
    rho = ref.density(x, xb_e, psi, m, H)

    def a_np(vel):
        return (G + ref.viscosity_acceleration(x, vel, rho, m, H, c, alpha)
                + ref.friction_acceleration(x, vel, rho, xb_e, np.zeros_like(xb_e), psi, H, c, sigma))

    out = ref.dfsph_step(x, v, xb_e, psi, m, H, 2e-3, a_np, np.zeros(len(x)), np.zeros(len(x)),
                         iterations=(6, 6), iterations_v=(4, 4), chebyshev=w.params.dfsph_chebyshev)
    w.step()
    assert np.abs(in_start_order(w, w.velocities) - out["v"]).max() < 1e-9 * np.abs(out["v"]).max()


@pytest.mark.parametrize("setting, value, field", [
    ("density_model", "continuity", "density_model"),
    ("wall_pressure", "extrapolated", "wall_pressure"),
])
def test_settings_dfsph_does_not_support_are_refused_by_name(setting, value, field):
    with pytest.raises(ValueError, match=f"{field} = '{value}' must not be used with pressure_solver = 'dfsph'"):
        make_params(pressure_solver="dfsph", **{setting: value})


def test_iteration_bounds_are_checked():
    with pytest.raises(ValueError, match="dfsph_min_iterations must be at most dfsph_max_iterations"):
        make_params(pressure_solver="dfsph", dfsph_min_iterations=5, dfsph_max_iterations=4)
    with pytest.raises(ValueError, match="dfsph_max_error must be finite and > 0"):
        make_params(dfsph_max_error=0.0)


def test_wcsph_world_has_no_dfsph_state():
    x, v, xb = cloud(0)
    w = _core.World(make_params(particle_radius=R, reorder_every=0), DOMAIN, x, v, xb)
    w.step()
    assert w.dfsph_pressures.size == 0 and w.last_report["density_iterations"] == 0
    assert w.last_report["stage_s"]["pressure_solve"] < 1e-3


def test_naming_dfsph_brings_its_settings_and_explicit_ones_win():
    """pressure_solver = dfsph resets the weakly compressible set a scene brings (SPHERIC's
    continuity + Fourtakas + extrapolated walls) and sets lambda_v to the peer's CFL; settings
    given beside it win, in any order; under wcsph nothing changes."""
    s = Scene.builtin("dam-break-obstacle", 2000)
    assert (s.params.density_model, s.params.wall_pressure) == ("continuity", "extrapolated")
    d = Scene.builtin("dam-break-obstacle", 2000, pressure_solver="dfsph")
    assert (d.params.density_model, d.params.density_diffusion, d.params.wall_pressure) == \
        ("summation", "none", "mirrored")
    assert d.params.lambda_v == 0.2 and d.params.viscosity == s.params.viscosity  # the rest of the set stays
    assert make_params(lambda_v=0.3, pressure_solver="dfsph").lambda_v == 0.3
    assert make_params(pressure_solver="dfsph", scheme="global").lambda_v == 0.2
    assert make_params(scheme="global").lambda_v == 0.4
    assert make_params(pressure_solver="wcsph", density_model="continuity").density_model == "continuity"
    with pytest.raises(ValueError, match="pressure_solver must be 'wcsph' or 'dfsph', got 'iisph'"):
        make_params(pressure_solver="iisph")


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_chebyshev_weights_reach_the_tolerance_in_fewer_iterations(seed):
    """At a tight tolerance, Chebyshev's weights (ρ 0.9, the default) stop the density solve in at
    most 0.7 of plain relaxed Jacobi's iterations (measured on these clouds: 0.42–0.59), with the
    density error within the tolerance and at the same solution: the pressures' mean deviation
    from the converged one (1e-7 %) is below 1% of their mean (measured 0.03–0.5%; plain Jacobi
    stops at 0.2–0.6%). Catches weights that do not accelerate (reset each iteration, or applied
    to the wrong iterate) and weights that overshoot: started from the second iteration instead of
    the third, they stopped 3.5–5.7% away."""
    tol = 0.0005
    runs = {}
    for chebyshev, tolerance in ((0.0, 1e-7), (0.0, tol), (0.9, tol)):
        x, v, xb = cloud(seed)
        w = _core.World(params(dfsph_chebyshev=chebyshev, dfsph_max_error=tolerance, dfsph_max_iterations=20000),
                        DOMAIN, x, v, xb)
        w.step()
        assert w.last_report["density_error"] <= tolerance
        runs[chebyshev, tolerance] = (w.last_report["density_iterations"], in_start_order(w, w.dfsph_pressures))
    (plain, _), (fast, p_fast), (_, p_exact) = runs[0.0, tol], runs[0.9, tol], runs[0.0, 1e-7]
    assert fast <= 0.7 * plain
    assert np.abs(p_fast - p_exact).mean() < 0.01 * p_exact.mean()
