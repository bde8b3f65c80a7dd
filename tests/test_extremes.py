"""Stability at the extremes: step factors far above their defaults, very light, very heavy
and very fast bodies, no viscosity, a stiff equation of state, one particle, no fluid, a
particle leaving the domain, a long rest. Each test asserts the physical outcome, or that
the engine stops with a clear error (BlowUpError naming step, time and particle); the
measured numbers are in bench/trade/EXTREMES.md."""
import re

import numpy as np
import pytest

import itsph
import reference as ref
from itsph import metrics

G = 9.81
SCHEMES = ["global", "individual"]
BLOW_UP = re.compile(r"blew up at step \d+, t = [0-9.e+-]+ s: fluid particle id \d+ has x = ")


def run(sim, until):
    """Advance; return None, or the BlowUpError raised."""
    try:
        sim.advance(until)
    except itsph.BlowUpError as err:
        return err
    return None


def blow_up_is_reported(sim, err, energy=None):
    """The BlowUpError names the step that failed, its time and a fluid particle whose state
    is indeed broken (non-finite, or outside the domain, or with outflow = remove at or above
    the speed of sound): the state after the failed step is what the views show. With
    outflow = remove the report may instead be the energy bound's: then it names the fastest
    particle, and `energy` (the run's (E0, potential range)) recomputed here from the views and
    the escaped particles' energy must exceed the bound."""
    m = re.search(r"blew up at step (\d+), t = ([0-9.e+-]+) s: fluid particle id (\d+) has x = ", str(err))
    assert m, str(err)
    assert "try a smaller time step" in str(err)
    step, t, pid = int(m[1]), float(m[2]), int(m[3])
    assert step == sim.stats["steps"]  # the step that failed is not counted
    assert sim.time < t <= sim.time + sim.params.dt_max * (1 + 1e-9)
    row = int(np.flatnonzero(np.array(sim.ids) == pid)[0])
    x, v = np.array(sim.positions)[row], np.array(sim.velocities)[row]
    lo, hi = np.array(sim.world.domain.lo), np.array(sim.world.domain.hi)
    if "mechanical energy" in str(err):
        assert sim.params.outflow == "remove" and energy is not None
        assert np.linalg.norm(v) == np.linalg.norm(sim.velocities, axis=1).max()
        e0, scale = energy
        now = metrics.energy(sim.positions, sim.velocities, sim.world.mass, np.array(sim.params.gravity))["total"]
        assert (now + sim.stats["escaped_energy"] - e0) / scale > 0.5
        return step, t, pid
    fast = sim.params.outflow == "remove" and np.linalg.norm(v) >= sim.params.speed_of_sound
    assert fast or not (np.isfinite(x).all() and np.isfinite(v).all() and np.all((x >= lo) & (x <= hi))), (x, v)
    return step, t, pid


# --- step factors ------------------------------------------------------------------------

@pytest.mark.parametrize("outflow", ["error", "remove"])
@pytest.mark.parametrize("cap", [True, False], ids=["capped", "uncapped"])
@pytest.mark.parametrize("factor", [10, 100])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_step_factors_far_above_defaults(scheme, factor, cap, outflow):
    """A dam break of 500 particles over 0.15 s with lambda_v and lambda_f at k x the scheme's
    defaults. With the acoustic cap lambda_c = 0.2 the cap binds at every step (dt = lambda_c h / c),
    so the factors do not matter: the run must be stable, with its mechanical energy never above
    its start by more than 2% of the initial potential energy range, density error < 3% and the
    front run out. Without the cap dt_max = 5 ms is the only bound left: the run must either stop
    with a BlowUpError naming the failed step, its time and a particle that is indeed broken, or
    keep the same energy bound (no silent explosion inside the tank). Catches a cap that does
    not bind, an explosion the blow-up check misses (NaN or energy from nowhere) and a blow-up
    report naming the wrong step, time or particle. With outflow = remove the domain's top no
    longer catches runaways (measured: lambda x 10 uncapped under the individual scheme blows up
    through the top at 8.2 m/s, its fastest particle at 11.9 m/s = Mach 0.60, having gained 8.3
    potential ranges): the same must hold, so this catches detectors (Mach 1, the energy bound)
    that let an explosion out through the top."""
    scene = itsph.Scene.builtin("dam-break", particles=500, scheme=scheme)
    p = scene.params
    sim = itsph.Simulation(scene, lambda_v=factor * p.lambda_v, lambda_f=factor * p.lambda_f,
                           lambda_c=0.2 if cap else 0.0, outflow=outflow)
    m, g = sim.world.mass, np.array(p.gravity)
    e0 = metrics.energy(sim.positions, sim.velocities, m, g)["total"]
    scale = metrics.potential_range(sim.positions, m, g)
    gain, err = 0.0, None
    while err is None and sim.time < 0.15 - 1e-12:
        err = run(sim, min(0.15, sim.time + 0.01))
        if err is None:
            e = metrics.energy(sim.positions, sim.velocities, m, g)["total"] + sim.stats["escaped_energy"]
            gain = max(gain, (e - e0) / scale)
    print(f"{scheme}, lambda x{factor}, {'capped' if cap else 'uncapped'}, outflow {outflow}: "
          f"{'stable' if err is None else 'blow-up'}, escaped {sim.stats['escaped']} "
          f"after {sim.stats['steps']} steps, t = {sim.time:.4f} s, max energy gain {gain:.4f} of the potential range, "
          f"max density error {sim.stats['max_density_error']:.4f}, corrections {sim.stats['boundary_corrections']}"
          + (f": {err}" if err else ""))
    if cap:
        assert err is None
        cap_dt = 0.2 * p.support / p.speed_of_sound  # the cap binds: each 0.01 s sample takes ceil(0.01 / cap_dt) steps
        assert sim.stats["steps"] == 15 * int(np.ceil(0.01 / cap_dt - 1e-9))
        assert sim.stats["max_density_error"] < 0.03
        assert np.max(sim.positions[:, 0]) > 0.15  # the front ran out
    if err is None:
        assert gain < 0.02
    else:
        blow_up_is_reported(sim, err, (e0, scale))


# --- bodies ----------------------------------------------------------------------------------

WIDTH, DEPTH, SIDE = 0.12, 0.06, 0.04


def body_in_pool(density, scheme, bottom=DEPTH, velocity=(0, 0, 0), **settings):
    """A 4 cm box over a pool 0.12 m wide and 6 cm deep (r = 5 mm, 864 particles)."""
    scene = itsph.Scene.box_tank((0, 0, 0), (WIDTH, 0.25, WIDTH), particle_radius=0.005, scheme=scheme)
    scene.add_fluid_block((0, 0, 0), (WIDTH, DEPTH, WIDTH))
    scene.auto_speed_of_sound()
    scene.set(**settings)
    scene.add_body((SIDE, SIDE, SIDE), density, (WIDTH / 2, bottom + SIDE / 2, WIDTH / 2), velocity=velocity)
    return scene


@pytest.mark.parametrize("scheme", SCHEMES)
def test_very_light_body_floats_high(scheme):
    """0.05 rho0: Archimedes puts 5% of it (2 mm) under water; the boundary particles alone
    keep the fluid out of the box and the tank: the guard never acts. Catches a body that
    sinks or flies, and a body or wall layer the fluid passes through (the guard would count
    every particle it puts back)."""
    sim = itsph.Simulation(body_in_pool(50.0, scheme))
    surface = sim.world.total_mass / 1000.0 / WIDTH**2  # flat surface height, body not counted
    bottoms = []
    while sim.time < 0.5 - 1e-9:
        assert run(sim, sim.time + 0.05) is None
        bottoms.append(sim.bodies[0]["position"][1] - SIDE / 2)
    print(f"light body, {scheme}: bottom {np.round(bottoms, 4)} m, surface {surface:.4f} m, "
          f"max density error {sim.stats['max_density_error']:.4f}, {sim.stats['steps']} steps, "
          f"corrections {sim.stats['boundary_corrections']}")
    assert all(surface - 0.2 * SIDE < y < surface + 0.01 for y in bottoms)  # afloat: draft < 20%, not flying
    assert sim.stats["boundary_corrections"] == 0


@pytest.mark.parametrize("scheme", SCHEMES)
def test_very_heavy_body_sinks_to_the_floor(scheme):
    """20 rho0 released at the surface: on the floor at t = 0.3 s, at rest. While it sinks
    through the water, no fluid particle crosses its layer or a wall: the guard never acts
    until the box's bottom is within one spacing of the floor. There it squeezes out the
    last film, thinner than the two layers, and the guard puts back what a step carries
    through (measured: global 12 corrections in 2 steps at the landing; individual 448 over
    310 steps to t = 0.24 s, the trapped particles being put back again as they wake): at
    most 25 and 600. Catches a body that does not sink or bounces, and fluid pushed through
    the body or the floor during the descent."""
    sim = itsph.Simulation(body_in_pool(20000.0, scheme))
    gap = 2 * sim.params.particle_radius
    early = 0  # corrections while the box was more than one spacing above the floor
    while sim.time < 0.3 - 1e-12:
        n = sim.step()["boundary_corrections"]
        early += n if sim.bodies[0]["position"][1] - SIDE / 2 > gap else 0
    b = sim.bodies[0]
    print(f"heavy body, {scheme}: centre {b['position'][1]:.4f} m, max density error "
          f"{sim.stats['max_density_error']:.4f}, {sim.stats['steps']} steps, "
          f"corrections {sim.stats['boundary_corrections']} ({early} before the landing)")
    assert b["position"][1] == pytest.approx(SIDE / 2, abs=0.005)
    assert np.linalg.norm(b["velocity"]) < 0.1
    assert early == 0
    assert sim.stats["boundary_corrections"] <= (25 if scheme == "global" else 600)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_fast_body_bounds_the_step(scheme):
    """A box at 20 m/s 1 cm above still water: no step may move it more than lambda_v h
    (before this bound, the individual scheme's first step was 1.1 ms: 2.3 cm, into the water)."""
    sim = itsph.Simulation(body_in_pool(500.0, scheme, bottom=DEPTH + 0.01, velocity=(0, -20, 0)))
    lam_h = sim.params.lambda_v * sim.params.support
    for _ in range(5):
        y = sim.bodies[0]["position"][1]
        sim.step()
        assert y - sim.bodies[0]["position"][1] <= lam_h * (1 + 1e-3)  # (+ g dt during the step)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_body_hits_water_at_20_m_per_s(scheme):
    """c raised to 10 x 20 m/s (the rule c = 10 v_max) with the acoustic cap on in both schemes:
    stable, density within 10%. (At the default c = 10.8 m/s the impact is supersonic: the
    water is compressed by 55% and 4 fluid particles end up inside the box; with c = 200 m/s
    but no cap the global scheme stops the box dead in one step. See EXTREMES.md.)"""
    sim = itsph.Simulation(body_in_pool(500.0, scheme, bottom=DEPTH + 0.005, velocity=(0, -20, 0),
                                        speed_of_sound=200.0, lambda_c=0.2))
    assert run(sim, 0.0025) is None
    b = sim.bodies[0]
    print(f"20 m/s impact, {scheme}: body bottom {b['position'][1] - SIDE / 2:.4f} m, v {b['velocity'][1]:.2f} m/s, "
          f"max density error {sim.stats['max_density_error']:.4f}, {sim.stats['steps']} steps, "
          f"corrections {sim.stats['boundary_corrections']}")
    assert -20 < b["velocity"][1] < -1  # braked by the water, still going down
    assert b["position"][1] - SIDE / 2 < DEPTH - 0.01  # it is in the water
    assert sim.stats["max_density_error"] < 0.10
    assert sim.stats["boundary_corrections"] == 0


# --- fluid -----------------------------------------------------------------------------------

@pytest.mark.parametrize("scheme", SCHEMES)
def test_zero_viscosity_dam_break(scheme):
    """No viscosity: the dam break runs to 0.15 s with density error < 5%, its front out past
    0.15 m, and the wall particles alone hold the fluid (the guard never acts). Catches an
    inviscid run that explodes, stalls, or splashes through the walls."""
    scene = itsph.Scene.builtin("dam-break", particles=500, scheme=scheme, viscosity=0.0)
    sim = itsph.Simulation(scene)
    assert run(sim, 0.15) is None
    print(f"inviscid dam break, {scheme}: {sim.stats['steps']} steps, max density error "
          f"{sim.stats['max_density_error']:.4f}, corrections {sim.stats['boundary_corrections']}")
    assert sim.stats["boundary_corrections"] == 0 and sim.stats["max_density_error"] < 0.05
    assert np.max(sim.positions[:, 0]) > 0.15


@pytest.mark.parametrize("scheme", SCHEMES)
def test_stiff_equation_of_state(scheme):
    """c x 10 in a dam break of 300 particles over 0.05 s. Tait: the compression goes as
    (v/c)^2, 100x smaller. The global scheme's step follows c (lambda_c h / c), so there the
    density error must be at least 50x smaller (measured 158x). The individual scheme has no
    acoustic bound (lambda_c = 0: its step count only doubled, 101 -> 204, while c grew 10x;
    the faster waves are not resolved), so there only at least 5x (measured 7x). Catches an
    equation of state whose stiffness does not scale as c^2 (B ~ c gives 10x), or ignores c."""
    scene = itsph.Scene.builtin("dam-break", particles=300, scheme=scheme)
    c = scene.params.speed_of_sound
    errors = {}
    for k in (1, 10):
        sim = itsph.Simulation(scene, speed_of_sound=k * c)
        assert run(sim, 0.05) is None
        assert sim.stats["boundary_corrections"] == 0, k
        errors[k] = sim.stats["max_density_error"]
    print(f"stiff EOS, {scheme}: max density error {errors[1]:.5f} at c = {c:.1f} m/s, "
          f"{errors[10]:.5f} at 10c")
    assert 0 < errors[10] < errors[1] / (50 if scheme == "global" else 5)


# --- degenerate scenes -----------------------------------------------------------------------

def single_particle(scheme, height=0.205):
    scene = itsph.Scene.box_tank((0, 0, 0), (0.1, 0.3, 0.1), particle_radius=0.005, scheme=scheme)
    scene.add_fluid_block((0.045, height - 0.005, 0.045), (0.055, height + 0.005, 0.055))
    return scene


@pytest.mark.parametrize("scheme", SCHEMES)
def test_single_particle_falls_freely_and_lands(scheme):
    sim = itsph.Simulation(single_particle(scheme))
    assert sim.world.fluid_count == 1
    t = 0.15
    sim.advance(t)
    y = sim.positions[0, 1]
    # semi-implicit Euler: v exact, y below the parabola by at most g t dt_max / 2
    assert sim.velocities[0, 1] == pytest.approx(-G * t, rel=1e-9)
    assert 0 <= (0.205 - G * t * t / 2) - y <= G * t * sim.params.dt_max / 2
    sim.advance(0.5)
    r = sim.params.particle_radius
    print(f"single particle, {scheme}: y = {sim.positions[0, 1]:.5f} m, v = {sim.velocities[0]}, "
          f"corrections {sim.stats['boundary_corrections']}")
    assert 0 <= sim.positions[0, 1] <= 2 * r  # on the floor
    assert np.linalg.norm(sim.velocities[0]) < 0.1


@pytest.mark.parametrize("scheme", SCHEMES)
def test_body_without_fluid_falls_freely(scheme):
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 2, 1), particle_radius=0.05, scheme=scheme)
    scene.add_body((0.3, 0.3, 0.3), 500, (0.5, 1.5, 0.5))
    sim = itsph.Simulation(scene)
    assert sim.world.fluid_count == 0
    sim.advance(0.3)
    b = sim.bodies[0]
    assert b["velocity"][1] == pytest.approx(-G * 0.3, rel=1e-9)
    assert 0 <= (1.5 - G * 0.09 / 2) - b["position"][1] <= G * 0.3 * sim.params.dt_max / 2


@pytest.mark.parametrize("scheme", SCHEMES)
def test_empty_scene_runs(scheme):
    """No fluid, no body: the clock runs (global: dt = lambda_c h / c; individual: dt_max)."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.1, 0.3, 0.1), particle_radius=0.005, scheme=scheme)
    sim = itsph.Simulation(scene)
    sim.advance(0.1)
    p = sim.params
    dt = 0.2 * p.support / p.speed_of_sound if scheme == "global" else p.dt_max
    assert sim.time == pytest.approx(0.1, abs=1e-12)
    assert sim.stats["steps"] == int(np.ceil(0.1 / dt - 1e-9))


@pytest.mark.parametrize("scheme", SCHEMES)
def test_particle_leaving_the_domain(scheme):
    """Defined behaviour: through a wall, the non-penetration guard puts the particle back on
    it (counted); up out of the open top, past the domain (the container plus its own height
    plus h), a BlowUpError names the particle and says it left the domain; NaN is reported."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.1, 0.2, 0.1), particle_radius=0.005, scheme=scheme)
    scene.add_fluid_block((0.045, 0.045, 0.045), (0.055, 0.055, 0.055))
    sim = itsph.Simulation(scene)
    sim.velocities[0] = (30, 0, 0)  # before the first step: every particle is active then
    assert run(sim, 0.02) is None
    assert sim.stats["boundary_corrections"] >= 1
    assert 0 <= sim.positions[0, 0] <= 0.1 and sim.velocities[0, 0] <= 0
    sim = itsph.Simulation(scene)
    sim.velocities[0] = (0, 30, 0)
    err = run(sim, 0.1)
    assert err is not None and BLOW_UP.search(str(err)) and "outside the domain" in str(err)
    assert "particle id 0 " in str(err)
    sim = itsph.Simulation(scene)
    sim.velocities[0] = (np.nan, 0, 0)
    err = run(sim, 0.01)
    assert err is not None and BLOW_UP.search(str(err)) and "nan" in str(err)


def test_tank_at_rest_for_20_seconds():
    """216 particles, individual scheme. Bound: the mechanical energy (kinetic + potential; the
    Tait elastic energy is not in it, so it swaps a little with that as the tank rings) never
    rises above its start by more than 2% of the initial potential energy range
    (metrics.potential_range; measured: 1.0%, in the first 0.5 s of settling), and does not
    grow over the run: its mean over the last 5 s is within 0.5% of its mean over the first 5 s
    (measured: 0.45% both). The tank never quite settles (WCSPH rings): the final kinetic
    energy is below 2% of that range (measured 0.7%, rms speed 6 cm/s)."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.06, 0.1, 0.06), particle_radius=0.005, scheme="individual")
    scene.add_fluid_block((0, 0, 0), (0.06, 0.06, 0.06))
    scene.auto_speed_of_sound()
    sim = itsph.Simulation(scene)
    rec = metrics.record(sim, until=20.0, every=0.5)
    drift = rec.drift()
    rel = (rec.energy - rec.energy[0]) / rec.potential_range
    first, last = rel[rec.t <= 5].mean(), rel[rec.t >= 15].mean()
    print(f"tank at rest 20 s: {sim.world.fluid_count} particles, {sim.stats['steps']} steps, "
          f"avg dt {sim.stats['avg_dt']:.2e} s, energy drift {drift}, mean drift first 5 s {first:.4f}, last 5 s "
          f"{last:.4f}, max compression {rec.density_max_compression.max():.4f}, final kinetic energy "
          f"{rec.kinetic[-1]:.2e} J (potential range {rec.potential_range:.4f} J)")
    assert drift["max_gain"] < 0.02
    assert last <= first + 0.005
    assert rec.kinetic[-1] < 0.02 * rec.potential_range
    assert sim.stats["boundary_corrections"] == 0  # the wall particles alone held the fluid, for 20 s
