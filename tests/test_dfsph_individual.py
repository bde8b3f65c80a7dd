"""The individual schemes under DFSPH (pressure_solver = "dfsph", scheme = "individual" or
"individual-binned"): the active-set solve against its dense NumPy reference, the step rules
(the limiter between neighbours' steps, the horizons, the friction's bound where there is
friction), the reductions to the global and constant schemes, and flows in which sleeping
particles must wake in time."""
import numpy as np
import pytest

import itsph
import reference as ref
from itsph import Box, _core, make_params

R = 0.01
H = 4 * R
DOMAIN = Box((-0.2, -0.02, -0.2), (0.4, 0.4, 0.4))
G = np.array([0.0, -9.81, 0.0])
TICK_BITS = 40


def cloud(seed=7):
    """A jittered 6 x 6 x 6 block over a patch of floor, with a wide range of speeds."""
    rng = np.random.default_rng(seed)
    d = 2 * R
    g = 0.03 + d * np.arange(6)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()] + rng.uniform(-0.15, 0.15, (X.size, 3)) * d
    fx, fz = np.meshgrid(np.arange(-0.01, 0.16, d), np.arange(-0.01, 0.16, d), indexing="ij")
    xb = np.c_[fx.ravel(), np.full(fx.size, 0.03 - d), fz.ravel()]
    v = rng.normal(0, 0.6, x.shape) * rng.uniform(0, 1, (len(x), 1)) ** 2
    return x, v, xb


def world(scheme, x, v, xb, **settings):
    base = dict(particle_radius=R, pressure_solver="dfsph", scheme=scheme, reorder_every=0, speed_of_sound=20.0,
                viscosity=0.0, boundary_friction=0.0, dt_max=0.02)
    base.update(settings)
    return _core.World(make_params(**base), DOMAIN, x, v, xb)


def in_start_order(w, a):
    return np.asarray(a)[np.argsort(np.asarray(w.ids))]


def horizons(w, scheme):
    """Each particle's horizon in the step just taken: the binned scheme's time to the due tick,
    the continuous scheme's committed Δt_i."""
    if scheme == "individual":
        return np.array(w.individual_dt)
    tau = w.params.dt_max * 2.0 ** -TICK_BITS
    return (np.array(w.due_ticks, dtype=np.int64) - round(w.last_report["t"] / tau)) * tau


@pytest.mark.parametrize("scheme", ["individual", "individual-binned"])
@pytest.mark.parametrize("stopping", ["fixed", "tolerance"])
def test_active_set_step_matches_the_dense_reference(scheme, stopping):
    """The second step, in which some particles sleep, against dfsph_active_step: the active
    rows' densities and both pressures, the iteration counts, and every particle's velocity
    after the step (the sleeping ones' through the impulses). Catches sleeping particles that
    do not respond (a near-singular row: one particle woken alone got 1.2 MPa), that respond
    without receiving the impulse, that push with a held divergence pressure, a horizon other
    than the particle's own, or neighbours' v* without their held acceleration."""
    x, v, xb = cloud()
    its = dict(dfsph_min_iterations=9, dfsph_max_iterations=9, dfsph_min_iterations_v=5, dfsph_max_iterations_v=5)
    kw = dict(iterations=(9, 9), iterations_v=(5, 5))
    if stopping == "tolerance":
        its, kw = dict(dfsph_max_error=0.002, dfsph_max_error_v=0.02), dict(max_error=0.002, max_error_v=0.02)
    w = world(scheme, x, v, xb, **its)
    mass = w.mass
    psi = ref.boundary_psi(np.asarray(w.boundary_volumes), 1000.0)
    xb_e = np.asarray(w.boundary_positions)
    error, error_v = np.zeros(len(x)), np.zeros(len(x))  # each particle's error in its last solve
    sleeping = beyond = impulses = 0
    for _ in range(7):  # the first step: every particle active, each over its own horizon
        before = {k: in_start_order(w, getattr(w, k)) for k in ("positions", "velocities", "accelerations",
                                                                "densities", "dfsph_pressures", "dfsph_divergence_pressures")}
        dt_tolerance = w.last_report["dt"] if w.step_count else w.params.dt_max
        w.step()
        active = in_start_order(w, w.active).astype(bool)
        horizon = in_start_order(w, horizons(w, scheme))
        dt = w.last_report["dt"]
        assert np.all(horizon[active] >= dt * (1 - 1e-12))
        out = ref.dfsph_active_step(before["positions"], before["velocities"], before["accelerations"], active,
                                    horizon, before["densities"], xb_e, psi, mass, H, dt, np.tile(G, (len(x), 1)),
                                    before["dfsph_pressures"], before["dfsph_divergence_pressures"], error, error_v,
                                    dt_tolerance=dt_tolerance, **kw)
        error, error_v = out["error"], out["error_v"]
        assert w.last_report["density_iterations"] == out["iterations"]
        assert w.last_report["divergence_iterations"] == out["iterations_v"]
        assert np.abs(in_start_order(w, w.densities)[active] - out["rho"]).max() < 1e-9
        p = in_start_order(w, w.dfsph_pressures)[active]
        assert np.abs(p - out["p"]).max() <= 1e-8 * out["p"].max()
        pv = in_start_order(w, w.dfsph_divergence_pressures)[active]
        assert np.abs(pv - out["pv"]).max() <= 1e-8 * np.abs(out["pv"]).max()
        vel = in_start_order(w, w.velocities)
        assert np.abs(vel - out["v"]).max() < 1e-9 * np.abs(out["v"]).max()
        asleep = ~active
        sleeping += bool(asleep.sum() >= 10 and out["p"].max() > 0)
        beyond += bool(np.any(horizon[active] > 1.5 * dt) and np.any(horizon[active] < 1.5 * dt))
        moved = np.linalg.norm(vel - (before["velocities"] + dt * before["accelerations"]), axis=1)
        impulses += bool(asleep.any() and moved[asleep].max() > 1e-4)
    assert sleeping >= 2 and beyond >= 2 and impulses >= 2  # sleeping neighbours, horizons, impulses: exercised


def test_forced_active_individual_is_global_and_binned_is_constant():
    """Every particle forced active: the individual scheme under DFSPH takes the global
    scheme's steps (the landing on output times included) and the binned one the constant
    scheme's, to 1e-12 (in fact bit for bit). Catches a solve over the active rows that differs
    from the solve over all particles, a horizon other than Δt when every particle is due, or
    a step rule that differs from Eq. 19 with DFSPH's bounds."""
    scene = itsph.Scene.builtin("dam-break", particles=3000, pressure_solver="dfsph")
    runs = {}
    for scheme, forced, settings in [("global", False, {}), ("individual", True, {}),
                                     ("constant", False, dict(dt_fixed=5e-5)),
                                     ("individual-binned", True, dict(dt_max=5e-5))]:
        sim = itsph.Simulation(scene, scheme=scheme, force_all_active=forced, **settings)
        for _ in range(60):
            sim.step()
        sim.advance(sim.time + 0.0031)  # a landing (an output time)
        runs[scheme] = (sim.time, np.array(sim.positions)[np.argsort(sim.ids)], sim.stats["density_iterations"])
    for a, b in [("global", "individual"), ("constant", "individual-binned")]:
        assert runs[a][0] == pytest.approx(runs[b][0], abs=1e-15)
        assert np.abs(runs[a][1] - runs[b][1]).max() <= 1e-12
        assert runs[a][2] == runs[b][2]
