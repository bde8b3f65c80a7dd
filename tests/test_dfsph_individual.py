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
    """Each particle's time from the step just taken (its start t) to its next update: the binned
    scheme's due tick; the continuous scheme's t_last + Δt_i (Δt_i committed for the active),
    at least the step."""
    t = w.last_report["t"]
    if scheme == "individual":
        return np.maximum(np.array(w.t_last) + np.array(w.individual_dt) - t, w.last_report["dt"])
    tau = w.params.dt_max * 2.0 ** -TICK_BITS
    return (np.array(w.due_ticks, dtype=np.int64) - round(t / tau)) * tau


@pytest.mark.parametrize("scheme", ["individual", "individual-binned"])
@pytest.mark.parametrize("stopping", ["fixed", "tolerance"])
def test_active_set_step_matches_the_dense_reference(scheme, stopping):
    """The second step, in which some particles sleep, against dfsph_active_step: the active
    rows' densities and both pressures, the iteration counts, and every particle's velocity
    after the step (the sleeping ones' through the impulses). Catches sleeping particles that
    do not answer (a near-singular row: one particle woken alone got 1.2 MPa), that answer
    with the full push instead of its change over their remaining sleep (the tank at rest
    rang), that answer without receiving the impulse, that push with a held divergence
    pressure, a horizon other than the particle's own, or neighbours' v* without their held
    acceleration."""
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
                                    horizon, horizon, before["densities"], xb_e, psi, mass, H, dt,
                                    np.tile(G, (len(x), 1)),
                                    before["dfsph_pressures"], before["dfsph_divergence_pressures"], error, error_v,
                                    dt_tolerance=dt_tolerance, chebyshev=w.params.dfsph_chebyshev, **kw)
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


@pytest.mark.parametrize("dt_max", [0.02, 0.017])
def test_step_rules_match_reference(dt_max):
    """The first step of a block at rest on a floor, under individual + dfsph, against NumPy:
    Δt'_i = min(dt_max, λ_ν h / (c σ)) for a particle with boundary neighbours and λ_ν h / (c α)
    without (the wall friction acts only there); Δt_i = min over the neighbours of Δt'_j; the
    limiter, Δt_i <= 2 min_j Δt_j (step_ratio 2, which dfsph brings); the system step the least
    of them; each particle's horizon rounded down to whole steps. Catches the friction's bound
    applied everywhere (every step the wall's), a missing limiter (the block's top at dt_max
    beside particles at a quarter of it) and an unquantised horizon (then the particle is
    updated at the first system time after it: up to twice as late as its solve assumed)."""
    x, _, xb = cloud()
    x = np.round((x - 0.03) / (2 * R)) * 2 * R + 0.03 + np.random.default_rng(1).uniform(-0.1, 0.1, x.shape) * R
    alpha, sigma, c, lam_nu = 0.01, 0.1, 20.0, 0.25
    w = world("individual", x, np.zeros_like(x), xb, viscosity=alpha, boundary_friction=sigma, dt_max=dt_max,
              lambda_f=100.0)
    assert w.params.step_ratio == 2 and w.params.lambda_nu == lam_nu
    w.step()
    x0 = in_start_order(w, w.positions)  # (moved by one step: the lists were made before)
    at_wall = np.array([len(s) > 0 for s in ref.neighbor_sets(x, np.asarray(w.boundary_positions), H)])
    cond = np.minimum(dt_max, lam_nu * H / (c * np.where(at_wall, sigma, alpha)))
    nbrs = [list(s) for s in ref.neighbor_sets(x, x, H)]
    ind = np.array([cond[s].min() for s in nbrs])
    lim = np.array([min(ind[i], 2 * ind[s].min()) for i, s in enumerate(nbrs)])
    dt = lim.min()
    committed = np.maximum(1, np.floor(lim / dt)) * dt
    assert np.allclose(in_start_order(w, w.condition_dt), cond, rtol=1e-14, atol=0)
    assert w.last_report["dt"] == pytest.approx(dt, rel=1e-14)
    assert np.allclose(in_start_order(w, w.individual_dt), committed, rtol=1e-14, atol=0)
    assert at_wall.any() and not at_wall.all() and np.any(lim < ind)  # both bounds and the limiter exercised
    assert np.any(committed < lim) == (dt_max == 0.017)  # the rounding, where the steps are not multiples
    assert np.abs(x0 - x).max() < 1e-3


def pool_with_block():
    scene = itsph.Scene.box_tank((0, 0, 0), (0.4, 0.6, 0.2), particle_radius=0.005, pressure_solver="dfsph")
    scene.add_fluid_block((0, 0, 0), (0.4, 0.1, 0.2)).add_fluid_block((0.15, 0.25, 0.05), (0.25, 0.35, 0.15))
    scene.auto_speed_of_sound()
    return scene, None


def jet_into_pool():
    scene = itsph.Scene.box_tank((0, 0, 0), (0.5, 1.0, 0.1), particle_radius=0.005, speed_of_sound=50.0,
                                 pressure_solver="dfsph")
    scene.add_fluid_block((0, 0, 0), (0.5, 0.1, 0.1)).add_fluid_block((0.02, 0.15, 0.03), (0.08, 0.19, 0.07))
    return scene, (4.0, -1.0, 0.0)


@pytest.mark.parametrize("scheme", ["individual", "individual-binned"])
@pytest.mark.parametrize("make,until", [(pool_with_block, 0.5), (jet_into_pool, 0.3)])
def test_sleeping_particles_wake_in_time(make, until, scheme):
    """A falling block or a jet reaches sleeping water under DFSPH: the boundary particles stop
    every particle (the guard never acts) while most of the pool sleeps. Catches sleepers woken
    too late — a particle entering a sleeping one's support after its last update is in neither
    its list nor its step (the limiter's scatter over the active particles' fresh lists wakes
    it) — and a solve that lets the jet through the sleeping pool."""
    scene, jet_velocity = make()
    sim = itsph.Simulation(scene, scheme=scheme)
    if jet_velocity is not None:
        jet = np.array(sim.positions)[:, 1] > 0.14
        sim.velocities[jet] = jet_velocity
    sim.advance(until)  # a blow-up raises
    print(f"{make.__name__}, dfsph {scheme}: {sim.world.fluid_count} particles, average active fraction "
          f"{sim.stats['avg_active_fraction']:.3f}, wall corrections {sim.stats['boundary_corrections']}")
    assert sim.stats["boundary_corrections"] == 0
    assert sim.stats["avg_active_fraction"] < 0.9
