"""Individual time stepping (paper Algorithm 1) and its binned variant: reduction to the
global (or constant) scheme, the step and activity rules against a NumPy reference, and
flows where sleeping particles must wake in time."""
import numpy as np
import pytest

import itsph
import reference as ref
from itsph import Box, _core, make_params
from itsph.validation import front_error
from test_dam_break import surge_front


def run_steps(scheme, steps, force_all_active=False, **settings):
    scene = itsph.Scene.builtin("dam-break", particles=3000)
    lam = {k: getattr(scene.params, k) for k in ("lambda_v", "lambda_f", "lambda_c")}  # the global rule
    sim = itsph.Simulation(scene, scheme=scheme, force_all_active=force_all_active, **lam, **settings)
    for _ in range(steps):
        sim.step()
    order = np.argsort(sim.ids)
    return sim, {k: np.array(getattr(sim, k))[order] for k in ("positions", "velocities", "densities")}


CONTINUITY = dict(density_model="continuity", density_diffusion="fourtakas", initial_pressure="hydrostatic")


@pytest.mark.parametrize("model", [{}, CONTINUITY], ids=["summation", "continuity"])
def test_all_active_reduces_to_global_scheme(model):
    """Under either density model. Catches, with continuity, a density that the individual
    scheme advances other than by the global Euler step (ρ_last + Δt' dρ/dt_last), or a
    dρ/dt recorded from another state than the one the global scheme uses."""
    g, a = run_steps("global", 200, **model)
    i, b = run_steps("individual", 200, force_all_active=True, **model)
    assert i.time == g.time and i.stats["avg_active_fraction"] == 1.0
    for key in a:
        scale = np.abs(a[key]).max()
        assert np.abs(a[key] - b[key]).max() <= 1e-12 * scale, key
    assert np.abs(a["velocities"]).max() > 0.1  # the column is collapsing


def test_binned_all_active_reduces_to_constant_scheme():
    """With every particle forced active and dt_max below every condition step, every
    particle sits in bin 0 and the binned scheme is the constant scheme at dt_max."""
    c, a = run_steps_at("constant", 150, dt_fixed=5e-5)
    b, x = run_steps_at("individual-binned", 150, force_all_active=True, dt_max=5e-5)
    assert np.all(np.array(b.world.bins) == 0) and b.time == pytest.approx(c.time, rel=1e-12)
    for key in a:
        scale = np.abs(a[key]).max()
        assert np.abs(a[key] - x[key]).max() <= 1e-12 * scale, key
    assert np.abs(a["velocities"]).max() > 0.05  # the column is collapsing


def run_steps_at(scheme, steps, **settings):
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=3000), scheme=scheme, **settings)
    for _ in range(steps):
        sim.step()
    order = np.argsort(sim.ids)
    return sim, {k: np.array(getattr(sim, k))[order] for k in ("positions", "velocities", "densities")}


def bin_of(dt, dt_max):
    """The bin of the largest step dt_max / 2^b <= dt (NumPy reference)."""
    b = np.zeros(len(dt), dtype=np.int64)
    while np.any(fix := (dt_max * 2.0 ** -b > dt) & (b < 40)):
        b[fix] += 1
    return b


def random_cloud(scheme):
    rng = np.random.default_rng(7)
    r = 0.01
    h = 4 * r
    g = np.arange(0.03, 0.13, 2 * r)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()] + rng.uniform(-0.2, 0.2, (X.size, 3)) * 2 * r
    v = rng.normal(0, 0.3, x.shape) * rng.uniform(0, 1, (len(x), 1)) ** 4  # a wide range of speeds
    xb = np.c_[rng.uniform(0, 0.16, 100), np.full(100, 0.015), rng.uniform(0, 0.16, 100)]
    params = make_params(particle_radius=r, scheme=scheme, reorder_every=0, dt_max=2e-3)
    w = _core.World(params, Box((-0.02, -0.02, -0.02), (0.18, 0.18, 0.18)), x, v, xb)
    return w, x, v, xb, params, h


def test_step_and_activity_rules_match_reference():
    w, x, v, xb, params, h = random_cloud("individual")
    w.step()  # step 0: every particle active at t = 0
    a0 = np.array(w.accelerations)
    psi = ref.boundary_psi(np.array(w.boundary_volumes), 1000.0)
    rate = ref.density_rate(x, v, np.array(w.boundary_positions), np.zeros_like(xb), psi, w.mass, h)
    assert np.max(np.abs(np.array(w.density_rate) - rate)) < 1e-10 * np.abs(rate).max()  # Eq. 1 from v(0) (summation: line 11, beside the forces)
    cond = np.minimum.reduce([params.lambda_v * h / np.linalg.norm(v, axis=1),
                              params.lambda_f * np.sqrt(h / np.linalg.norm(a0, axis=1)),
                              np.full(len(x), params.dt_max)])
    nbrs = ref.neighbor_sets(x, x, h)
    ind = np.array([cond[list(s)].min() for s in nbrs])
    assert np.allclose(w.condition_dt, cond, rtol=1e-14, atol=0)
    assert np.allclose(w.individual_dt, ind, rtol=1e-14, atol=0)
    assert w.time == pytest.approx(ind.min(), rel=1e-14)
    assert len(np.unique(ind)) > 10  # the rule is exercised, not a constant
    w.step()  # step 1 at t = dt: active iff t_last + dt_i <= t (Eq. 22)
    expected = ind <= ind.min() * (1 + 1e-14)
    assert np.array_equal(np.array(w.active).astype(bool), expected)
    assert 0 < expected.sum() < len(x)
    assert np.array_equal(np.array(w.t_last)[expected], np.full(expected.sum(), w.last_report["t"]))


def test_binned_rules_match_reference():
    """Bins of the first step from the paper's Δt_i (NumPy): quantised down, then raised to
    at least (the neighbours' bins - 2), i.e. no step more than 4x a neighbour's; every
    particle due at the first point of its bin's grid."""
    w, x, v, xb, params, h = random_cloud("individual-binned")
    w.step()
    a0 = np.array(w.accelerations)
    cond = np.minimum.reduce([params.lambda_v * h / np.linalg.norm(v, axis=1),
                              params.lambda_f * np.sqrt(h / np.linalg.norm(a0, axis=1)),
                              np.full(len(x), params.dt_max)])
    nbrs = [list(s) for s in ref.neighbor_sets(x, x, h)]
    wanted = bin_of(np.array([cond[s].min() for s in nbrs]), params.dt_max)
    bins = np.array([max(wanted[i], wanted[s].max() - 2) for i, s in enumerate(nbrs)])
    assert np.array_equal(np.array(w.bins), bins)
    assert np.any(bins > wanted)  # the 4x rule is exercised
    assert len(np.unique(bins)) >= 3
    assert np.array_equal(np.array(w.due_ticks), 2 ** (40 - bins))
    assert np.array_equal(np.array(w.individual_dt), params.dt_max * 2.0 ** -bins)
    assert w.time == params.dt_max * 2.0 ** -bins.max()


def test_binned_steps_grow_slowly_and_only_at_synchronisation_points():
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=3000), scheme="individual-binned")
    tau = sim.params.dt_max * 2.0 ** -40
    last_bin = {}
    grown = 0
    for _ in range(400):
        tick = round(sim.time / tau)
        sim.step()
        ids, bins = np.array(sim.ids), np.array(sim.world.bins).astype(np.int64)
        due = np.array(sim.world.due_ticks)
        assert np.all(due % (2 ** (40 - bins)) == 0) and np.all(due > tick)  # on the grid of its bin
        for i in np.flatnonzero(np.array(sim.world.active)):
            old = last_bin.get(ids[i])
            if old is not None and bins[i] < old:
                assert bins[i] == old - 1  # at most x2
                assert tick % 2 ** (40 - bins[i]) == 0  # at a synchronisation point of the grown step
                grown += 1
            last_bin[ids[i]] = bins[i]
    assert grown > 100  # the rule was exercised
    assert sim.stats["avg_active_fraction"] < 0.9


def test_inactive_particles_are_skipped_for_real():
    """Sleeping rows are extrapolated, not evaluated (Algorithm 1, lines 3-11). After every
    step, each inactive particle has: rho = rho_last + (t - t_last) drho/dt exactly (line 9),
    with rho_last, drho/dt and t_last recorded here from the step where it was last active;
    t_last and drho/dt unchanged; its acceleration bit-identical to that step's although it
    has moved since (a recomputation at the moved positions would change it); and the step's
    neighbour lists have rows for the active particles only. The rows the guard put back
    restart at t + dt (their count is the step's boundary_corrections). Catches an engine that
    re-evaluates sleeping particles, freezes their density at rho_last, extrapolates it from
    the wrong time, or counts skipped work as evaluations."""
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=3000), scheme="individual")
    w = sim.world
    n = w.fluid_count
    known = np.zeros(n, dtype=bool)  # by id: recorded at its last update
    t_rec, rho_rec, drho_rec, a_rec, x_rec = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, 3)), np.zeros((n, 3))
    rows_sum = checked = moved = 0
    for _ in range(300):
        rep = sim.step()
        t = rep["t"]  # the time of the step's evaluations (its start)
        ids, act = np.array(w.ids), np.array(w.active).astype(bool)
        rho, drho, t_last = np.array(w.densities), np.array(w.density_rate), np.array(w.t_last)
        a, x = np.array(w.accelerations), np.array(w.positions)
        offsets, _ = w.fluid_neighbors()
        b_offsets, _ = w.boundary_neighbors()
        assert len(offsets) - 1 == len(b_offsets) - 1 == act.sum() == rep["active"]  # lists for the active rows only
        rows_sum += len(offsets) - 1
        put_back = t_last == w.time  # the guard restarts a corrected particle at t + dt
        assert put_back.sum() == rep["boundary_corrections"]
        assert np.all(t_last[act & ~put_back] == t)
        sleep = ~act & ~put_back & known[ids]
        k = ids[sleep]
        assert np.array_equal(t_last[sleep], t_rec[k])
        assert np.array_equal(drho[sleep], drho_rec[k])
        assert np.array_equal(rho[sleep], rho_rec[k] + (t - t_rec[k]) * drho_rec[k])  # line 9, bit for bit
        assert np.array_equal(a[sleep], a_rec[k])  # no force evaluation
        checked += sleep.sum()
        moved += np.any(x[sleep] != x_rec[k], axis=1).sum()
        k = ids[act]
        t_rec[k], rho_rec[k], drho_rec[k], a_rec[k], x_rec[k] = t, rho[act], drho[act], a[act], x[act]
        known[k] = True
        known[ids[put_back]] = False  # restarted from the wall: its last state is no longer the recorded one
    # the sensitivity of the acceleration check: the forces at the moved positions (all rows, global stages)
    k = ids[sleep]  # the rows asleep in the last step
    w.build_grid()
    w.find_neighbors()
    w.compute_density_pressure()
    w.compute_accelerations()
    fresh = np.array(w.accelerations)[np.argsort(w.ids)]
    diff = np.linalg.norm(fresh[k] - a_rec[k], axis=1) / np.linalg.norm(a_rec[k], axis=1)
    print(f"skipped evaluations: {checked} sleeping rows checked over 300 steps, {moved} of them moved since "
          f"their update, {rows_sum} rows evaluated of {300 * n}, corrections {sim.stats['boundary_corrections']}; "
          f"re-evaluated after the last step, the {len(k)} sleeping rows' accelerations change by "
          f"{np.median(diff):.2e} (median, relative), {np.mean(diff > 0):.3f} of them at all")
    assert checked > 0.3 * 300 * n  # the check was exercised on most rows
    assert moved > 0.9 * checked  # they did move: re-evaluated, their accelerations would differ
    assert np.mean(diff > 0) > 0.9  # the bit-identity check above would see a re-evaluation
    assert sim.stats["evaluations"] == rows_sum  # evaluations counts the rows evaluated
    assert rows_sum < 0.9 * 300 * n  # most steps update only a part


def test_dam_break_front_close_to_global():
    Tg, Zg, _ = surge_front(particles=5000, scheme="global")
    Ti, Zi, sim = surge_front(particles=5000, scheme="individual")
    zi = np.interp(Tg, Ti, Zi)
    rel = np.abs(zi - Zg) / Zg
    print(f"dam break, individual vs global front: max relative difference {rel.max():.4f}, "
          f"average active fraction {sim.stats['avg_active_fraction']:.3f}, "
          f"M&M RMS error {front_error(Ti, Zi, 0.0):.3f}")
    assert rel.max() <= 0.05
    assert sim.stats["avg_active_fraction"] < 0.9


def pool_with_block(scheme):
    scene = itsph.Scene.box_tank((0, 0, 0), (0.4, 0.6, 0.2), particle_radius=0.005, scheme=scheme)
    scene.add_fluid_block((0, 0, 0), (0.4, 0.1, 0.2)).add_fluid_block((0.15, 0.25, 0.05), (0.25, 0.35, 0.15))
    scene.auto_speed_of_sound()
    return scene, None


def jet_into_pool(scheme):
    scene = itsph.Scene.box_tank((0, 0, 0), (0.5, 1.0, 0.1), particle_radius=0.005, scheme=scheme,
                                 speed_of_sound=50.0)
    scene.add_fluid_block((0, 0, 0), (0.5, 0.1, 0.1)).add_fluid_block((0.02, 0.15, 0.03), (0.08, 0.19, 0.07))
    return scene, (4.0, -1.0, 0.0)


@pytest.mark.parametrize("scheme", ["individual", "individual-binned"])
@pytest.mark.parametrize("make,until", [(pool_with_block, 0.5), (jet_into_pool, 0.3)])
def test_sleeping_particles_wake_in_time(make, until, scheme):
    """A falling block or a jet reaches sleeping water: the non-penetration guard must never
    act (zero corrections), i.e. the boundary particles stopped every particle before a wall.
    Catches an engine that wakes sleepers too late: they keep extrapolating their old velocity
    into the boundary layer, until the guard puts them back on the wall."""
    scene, jet_velocity = make(scheme)
    sim = itsph.Simulation(scene)
    if jet_velocity is not None:  # before the first step every particle is active, so this is the state
        jet = np.array(sim.positions)[:, 1] > 0.14
        sim.velocities[jet] = jet_velocity
    sim.advance(until)  # a blow-up raises
    print(f"{make.__name__}, {scheme}: {sim.world.fluid_count} particles, average active fraction "
          f"{sim.stats['avg_active_fraction']:.3f}, wall corrections {sim.stats['boundary_corrections']}")
    assert sim.stats["boundary_corrections"] == 0  # nobody reached a wall: the boundary particles stopped them
    assert sim.stats["avg_active_fraction"] < 0.9
