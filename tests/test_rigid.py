"""Rigid bodies coupled through Bullet: Eqs. 12-14 against NumPy, Newton's third law,
free fall, buoyancy and a heavy box on the floor."""
import numpy as np
import pytest

import itsph
from itsph import metrics, validation
import reference as ref

G = 9.81
#: test_archimedes_draft's bounds against the mass-conservation level, per scheme (measured: its docstring)
# DFSPH's bounds are WCSPH global's (measured: 500 -2.3% / -0.8% at the probes, 900 +1.4% / +1.4%;
# the tilted 300 is a strict xfail, below).
CONSERVED_BOUND = {"global": 0.02, "individual": 0.035, "dfsph": 0.02}
PROBE_BOUND = {"global": 0.05, "individual": 0.05, "dfsph": 0.05}


def test_no_bullet_world_without_bodies():
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=500))
    assert not sim.world.has_bullet_world and sim.bodies == []
    assert np.all(sim.world.boundary_body == -1)


def test_free_fall_follows_the_analytic_solution():
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 2, 1), particle_radius=0.05, scheme="constant", dt_fixed=1e-6)
    scene.add_body((0.3, 0.3, 0.3), 500, (0.5, 1.5, 0.5))
    sim = itsph.Simulation(scene)
    assert sim.world.has_bullet_world and sim.world.fluid_count == 0
    sim.advance(0.05)
    y = sim.bodies[0]["position"][1]
    # semi-implicit Euler in Bullet: y_n = y0 - g dt^2 n (n + 1) / 2, i.e. g t dt / 2 = 2.5e-7 m below the parabola
    assert abs(y - (1.5 - G * 0.05**2 / 2)) < 1e-6
    assert sim.bodies[0]["velocity"][1] == pytest.approx(-G * 0.05, rel=1e-9)


def test_bodies_collide_with_each_other_and_the_floor():
    """Bullet alone (no fluid): a box dropped onto another comes to rest on top of it, and a
    box thrown at a wall stops at the wall instead of passing through."""
    side = 0.1
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 1, 0.4), particle_radius=0.01)
    scene.add_body((side, side, side), 500, (0.3, side / 2, 0.2))              # on the floor
    scene.add_body((side, side, side), 500, (0.3, 0.5, 0.2))                   # falls onto it
    scene.add_body((side, side, side), 500, (0.7, side / 2, 0.2), velocity=(3.0, 0, 0))  # towards x = 1
    sim = itsph.Simulation(scene)
    sim.advance(1.0)
    low, top, thrown = sim.bodies
    assert low["position"][1] == pytest.approx(side / 2, abs=2e-3)
    assert top["position"][1] == pytest.approx(1.5 * side, abs=3e-3)  # resting on the lower box
    assert abs(top["position"][0] - 0.3) < 0.02 and np.linalg.norm(top["velocity"]) < 0.05
    assert thrown["position"][0] <= 1 - side / 2 + 2e-3  # stopped by the wall


def fluid_around_body():
    """A fluid block in mid-air around a tilted, moving box, far from every wall."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.6, 0.6, 0.6), particle_radius=0.01, gravity=(0, -G, 0),
                                 speed_of_sound=20.0, open_top=False)
    scene.add_fluid_block((0.2, 0.2, 0.2), (0.4, 0.4, 0.4))
    c, s = np.cos(0.3), np.sin(0.3)
    scene.add_body((0.08, 0.06, 0.07), 700, (0.3, 0.31, 0.29), orientation=(c, s * 0.6, s * 0.8, 0.0),
                   velocity=(0.3, -0.2, 0.1), angular_velocity=(1.0, 0.5, -2.0))
    return scene


@pytest.mark.parametrize("extrapolated", [True, False], ids=["extrapolated-body-pressure", "mirrored-eq10"])
def test_eq12_to_14_match_reference_and_newtons_third_law(extrapolated):
    # pressures of both signs (no clamp; adhesion k = 1 for p < 0), so that every branch of Eq. 10 is used
    settings = dict(viscosity=0.0, boundary_friction=0.5, reorder_every=0, extrapolate_body_pressure=extrapolated,
                    clamp_negative_pressure=False, adhesion=1.0, body_layer_depth=0.5)  # fluid squeezed at the body
    sim = itsph.Simulation(fluid_around_body(), **settings)
    rng = np.random.default_rng(3)
    sim.velocities[:] = rng.normal(0, 0.2, sim.velocities.shape)
    sim.positions[:] += rng.normal(0, 0.004, sim.positions.shape)  # squeezed here, stretched there
    sim.step()  # one whole step: the forces Bullet got are in sim.bodies
    # the same initial state, run stage by stage to read the forces of that step
    sim2 = itsph.Simulation(fluid_around_body(), **settings)
    rng2 = np.random.default_rng(3)
    sim2.velocities[:] = rng2.normal(0, 0.2, sim2.velocities.shape)
    sim2.positions[:] += rng2.normal(0, 0.004, sim2.positions.shape)
    w2 = sim2.world
    w2.build_grid()
    w2.find_neighbors()
    w2.compute_density_pressure()
    w2.compute_body_pressures()
    w2.compute_accelerations()
    w2.compute_body_forces()
    X, V = np.array(w2.positions), np.array(w2.velocities)
    rho, p = np.array(w2.densities), np.array(w2.pressures)
    body = np.array(w2.boundary_body)
    dyn = body >= 0
    XB, VB, psi = np.array(w2.boundary_positions)[dyn], np.array(w2.boundary_velocities)[dyn], np.array(w2.boundary_psi)[dyn]
    h, m, c = w2.params.support, w2.mass, w2.params.speed_of_sound
    # the pressures extrapolated to the body particles (Adami et al. 2012), or the mirrored p_i of Eq. 10
    pb = ref.body_pressure(XB, X, rho, p, h, gravity=(0.0, -G, 0.0)) if extrapolated else None
    if extrapolated:
        assert pb.min() < 0 < pb.max()
        assert np.allclose(w2.boundary_pressures, pb, rtol=1e-12, atol=1e-12 * np.abs(pb).max())
    # fluid-on-boundary forces (Eq. 12) from the references of Eqs. 10 and 11: F_k = -sum_i m a_ik
    a_p = ref.pressure_acceleration(X, rho, p, XB, psi, m, h, adhesion=1.0, pb=pb) - \
        ref.pressure_acceleration(X, rho, p, XB[:0], psi[:0], m, h)
    a_f = ref.friction_acceleration(X, V, rho, XB, VB, psi, h, c, 0.5)
    on_fluid = m * (a_p + a_f)  # force of the body on each fluid particle
    F = np.array(w2.boundary_forces)
    # per boundary particle, Eq. 12 by brute force
    xik = X[:, None, :] - XB[None, :, :]
    grads = ref.kernel_grad_w(xik.reshape(-1, 3), h).reshape(xik.shape)
    vx = np.einsum("ikd,ikd->ik", V[:, None, :] - VB[None, :, :], xik)
    pi = -(0.5 * h * c / 2 / rho)[:, None] * np.minimum(vx, 0) / (np.einsum("ikd,ikd->ik", xik, xik) + 0.01 * h * h)
    kp = (np.where(pb >= 0, 2.0, 1.0) * pb)[None, :] / (rho**2)[:, None] if extrapolated else \
        (np.where(p >= 0, 2.0, 1.0) * p / rho**2)[:, None]
    coeff = m * kp + m * pi
    F_ref = np.einsum("ik,ikd->kd", coeff, grads) * psi[:, None]
    scale = np.abs(F_ref).max()
    assert scale > 0 and np.abs(F - F_ref).max() < 1e-10 * scale
    # Newton's third law: the fluid's total force on the body = - the body's total force on the fluid
    total = F.sum(axis=0)
    assert np.linalg.norm(total + on_fluid.sum(axis=0)) < 1e-10 * np.abs(F).sum()
    # and the engine's own fluid accelerations (fluid-fluid terms cancel, no walls near; less gravity)
    a_minus_g = np.array(w2.accelerations) - np.array([0.0, -G, 0.0])
    assert np.linalg.norm(total + m * a_minus_g.sum(axis=0)) < 1e-10 * np.abs(F).sum()
    # Eqs. 13-14 as handed to Bullet in the stepped world (same initial state)
    centre = np.array(sim2.bodies[0]["position"])
    torque_ref = np.cross(XB - centre, F).sum(axis=0)
    b = sim.bodies[0]
    assert np.allclose(b["fluid_force"], total, rtol=1e-12, atol=1e-14 * scale)
    assert np.allclose(b["fluid_torque"], torque_ref, rtol=1e-10, atol=1e-12 * scale)


def test_submerged_fraction_against_geometry():
    """The measure test_archimedes_draft reads (itsph.validation), against closed forms: an upright
    box (fraction = depth / edge), a cube turned 45 deg about z (a triangular prism, depth^2 / edge^2
    below its lowest edge; half below its centre), and the mass-conservation level solved by hand
    for an upright box. Catches a wrong row or sign of the rotation, the wrong axis taken as the
    one nearest to y, and a fixed point that does not solve level = (V_f + f V_box) / width^2."""
    s, w, depth = 0.08, 0.2, 0.1
    assert validation.submerged_fraction(0.12, (0.1, 0.14, 0.1), (1, 0, 0, 0), (s, s, s)) == pytest.approx(0.25, abs=1e-12)
    for turn in ((np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)), (np.cos(np.pi / 8), np.sin(np.pi / 8), 0, 0)):
        assert validation.tilt_deg(turn) == pytest.approx(45.0, abs=1e-9)
        assert validation.submerged_fraction(0.1, (0, 0.1, 0), turn, (s, s, s)) == pytest.approx(0.5, abs=1e-9)
        lowest = 0.1 - s / np.sqrt(2)
        assert validation.submerged_fraction(lowest + 0.02, (0, 0.1, 0), turn, (s, s, s)) == pytest.approx(
            0.02 ** 2 / s ** 2, rel=1e-3)
    bottom = 0.09  # level = (w^2 depth + draft s^2) / w^2, draft = level - bottom
    draft = (depth - bottom) / (1 - s ** 2 / w ** 2)
    assert validation.conserved_fraction(w * w * depth, w, (0.1, bottom + s / 2, 0.1), (1, 0, 0, 0), (s, s, s)) == \
        pytest.approx(draft / s, rel=1e-9)


@pytest.mark.slow  # 8.1-12.2 s a case, 61 s in all, on one core of a 2-core AMD EPYC VM
@pytest.mark.parametrize("scheme", ["global", "individual", "dfsph"])
@pytest.mark.parametrize("density, tilt", [(300.0, 45.0), (500.0, 0.0), (900.0, 0.0)])
def test_archimedes_draft(density, tilt, scheme, request):
    """Submerged fraction (of the box's volume, below the water level) against rho_b / rho0, averaged
    over 1.5-2 s, against two levels: (a) within 5%, that of 8 height probes (Shepard sum >= 1/2,
    the SPHERIC gauges' rule) half way between the box and the walls; (b) within CONSERVED_BOUND,
    the level mass conservation gives (the fluid's volume N_f d^3 plus the box's submerged volume,
    over the tank's area; issue 15), which no simulated surface enters. Measured (b): global
    -1.81% / -1.90% / -0.65% (300 / 500 / 900), individual -2.99% / -2.12% / -0.47%; the probe
    level -2.5% / -2.0% / -0.9% and -1.8% / -3.3% / -0.3%. The fraction is that of the box's volume
    (validation.submerged_fraction), so a tilted box is measured right. The highest-particle level
    is printed too: a single jittering particle lifts it (bench/rigid/REPORT.md). The boundary
    particles alone keep the fluid out of the box and in the tank: the non-penetration guard
    never acts. Catches a wrong buoyancy (Eqs. 12-14) and a layer the fluid passes through; (b)
    also catches what lifts or lowers the water with the box, which (a) hides: a fluid kept too far
    from (or let too close to) the walls' or the box's layer, or compressed on the whole."""
    # the box spans 8 spacings (d = 0.01 m) in a 0.2 m wide tank of water 0.1 m deep (bench/rigid/archimedes.py's)
    # 300 is released edge down (stable there); face down it tips over within the run (bench/rigid/REPORT.md)
    # "dfsph": the global scheme under pressure_solver = dfsph (both solves push the box, Eq. 12)
    if scheme == "dfsph" and density == 300.0:
        request.applymarker(pytest.mark.xfail(strict=True, reason=(
            "DFSPH: the cube released edge down sits 4.2% high against the mass level (probes: -1.2%; "
            "with plain Jacobi 5.7% and -2.6%)")))
    if scheme == "dfsph" and density == 500.0:
        # Face down is not its stable attitude: a cube floats face up only below 0.211 or above 0.789
        # of the fluid's density (its metacentric height). Under plain Jacobi it stayed level and
        # passed; Chebyshev's weights break the symmetry and it tips, as it should.
        request.applymarker(pytest.mark.xfail(strict=True, reason=(
            "DFSPH: the cube tips to 40 deg and then sits 2.1% high against the mass level (probes: -0.9%); "
            "released edge down, 3.4% (probes: -1.4%): tilted cubes float high under DFSPH (issue 28)")))
    settings = {"pressure_solver": "dfsph"} if scheme == "dfsph" else None
    scene, width, _ = validation.floating_box(8, density, "global" if scheme == "dfsph" else scheme, 2.5, 1.25,
                                              settings=settings, top=0.4, tilt=tilt)
    r, side = scene.params.particle_radius, validation.FLOATING_BOX_SIDE
    sim = itsph.Simulation(scene)
    fluid_volume = sim.world.fluid_count * (2 * r) ** 3
    fractions, probe_fractions, conserved_fractions, tilts = [], [], [], []
    while sim.time < 2.0 - 1e-9:
        sim.advance(sim.time + 0.05)
        if sim.time > 1.5:
            c, q = np.array(sim.bodies[0]["position"]), sim.bodies[0]["orientation"]
            level = metrics.water_level(sim.positions, r, tank=((0, 0), (width, width)), around=(c, (side,) * 3))
            fractions.append(validation.submerged_fraction(level, c, q, (side,) * 3))
            probe_level = np.mean(list(sim.sample_probes().values()))
            probe_fractions.append(validation.submerged_fraction(probe_level, c, q, (side,) * 3))
            conserved_fractions.append(validation.conserved_fraction(fluid_volume, width, c, q, (side,) * 3))
            tilts.append(validation.tilt_deg(q))
    frac, frac_probe, expected = float(np.mean(fractions)), float(np.mean(probe_fractions)), density / 1000
    frac_conserved = float(np.mean(conserved_fractions))
    print(f"Archimedes, {scheme}, rho_b = {density:g}: submerged fraction {frac_probe:.4f} "
          f"(expected {expected:.3f}, {100 * (frac_probe / expected - 1):+.1f}%), against the mass-conservation level "
          f"{frac_conserved:.4f} ({100 * (frac_conserved / expected - 1):+.2f}%), against the highest particles "
          f"{frac:.4f} ({100 * (frac / expected - 1):+.1f}%), tilt up to {max(tilts):.1f} deg, "
          f"{sim.world.fluid_count} fluid particles, active {sim.stats['avg_active_fraction']:.2f}, "
          f"corrections {sim.stats['boundary_corrections']}")
    assert abs(frac_probe / expected - 1) < PROBE_BOUND[scheme]
    assert abs(frac_conserved / expected - 1) < CONSERVED_BOUND[scheme]
    assert sim.stats["boundary_corrections"] == 0  # the wall and body layers alone held the fluid


def advance_counting_corrections(sim, until, side):
    """sim.advance(until), step by step (the same steps): returns the guard's corrections made
    while the (first) box's bottom was more than one spacing above the floor, and the most
    made in one step."""
    early = most = 0
    while until - sim.time > 1e-9 * sim.params.dt_fixed:
        sim.world.step(until - sim.time)
        n = sim.report["boundary_corrections"]
        most = max(most, n)
        if sim.bodies[0]["position"][1] - side / 2 > 2 * sim.params.particle_radius:
            early += n
    return early, most


def test_heavy_box_sinks_and_keeps_fluid_out():
    """2 rho0, released at the surface: on the floor at 1.2 s. While it sinks through the
    water the guard never acts (the body's layer pushes the fluid aside). Once its bottom is
    within one spacing of the floor it traps a film thinner than the two layers, which the
    guard puts back at every step it rests there (measured: 4208 corrections to 1.2 s, at most
    16 in a step). Bound: no more than the one lattice layer that fits under the bottom face,
    (side/d)^2 = 64 particles, in a step; a layer the fluid passes through puts back the fluid
    of the whole box. Catches a box that does not sink, and fluid passing through the box's
    layer (or the floor's)."""
    scene, _, _ = validation.floating_box(8, 2000.0, "global", 2.5, 1.25, top=0.4)
    side = validation.FLOATING_BOX_SIDE
    sim = itsph.Simulation(scene)
    early, most = advance_counting_corrections(sim, 1.2, side)
    b = sim.bodies[0]
    print(f"heavy box: centre at {b['position'][1]:.4f} m, {sim.stats['boundary_corrections']} guard corrections, "
          f"{early} before the landing, at most {most} in a step")
    assert b["position"][1] == pytest.approx(side / 2, abs=0.01)  # resting on the floor
    assert early == 0
    film = round(side / (2 * sim.params.particle_radius)) ** 2  # one lattice layer under the bottom face
    assert most <= film


@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_box_dropped_from_one_metre_splashes_and_fluid_stays_in_the_tank(scheme):
    """A box falls 1 m through air (Bullet alone), hits a pool at 4.4 m/s, splashes, and
    floats. The wall and body layers alone hold the splash: the guard acts only where the box
    plunges to within one spacing of the floor and squeezes the fluid under it (individual:
    measured 216 corrections, at most 1 a step; global: none), at most 4
    a step. Catches a free fall that is not free, an impact that does not throw water, a box
    that sinks or flies off, and fluid splashed through a wall or into the box."""
    width, depth, side, r = 0.4, 0.12, 0.12, 0.01
    scene = itsph.Scene.box_tank((0, 0, 0), (width, 1.6, width), particle_radius=r, scheme=scheme,
                                 speed_of_sound=45.0)  # c = 10 x the impact speed
    scene.add_fluid_block((0, 0, 0), (width, depth, width))
    scene.add_body((side, side, side), 600, (width / 2, depth + 1.0 + side / 2, width / 2))
    sim = itsph.Simulation(scene)
    v_impact, splash_height = 0.0, 0.0
    early = most = 0
    while sim.time < 1.0 - 1e-9:
        e, m = advance_counting_corrections(sim, sim.time + 0.01, side)
        early, most = early + e, max(most, m)
        b = sim.bodies[0]
        v_impact = min(v_impact, b["velocity"][1])
        splash_height = max(splash_height, float(np.max(sim.positions[:, 1])))
    assert v_impact == pytest.approx(-np.sqrt(2 * G * 1.0), rel=0.03)  # it fell the whole metre freely
    assert splash_height > depth + 0.1  # the impact threw water up
    b = sim.bodies[0]
    print(f"1 m drop, {scheme}: impact {v_impact:.2f} m/s, splash up to {splash_height:.2f} m, "
          f"box at {b['position'][1]:.3f} m after 1 s, {sim.world.fluid_count} fluid particles, "
          f"corrections {sim.stats['boundary_corrections']} ({early} with the box above one spacing, at most {most} "
          f"a step)")
    assert 0.01 < b["position"][1] - side / 2 < depth + 0.05  # not on the floor (still bobbing; afloat its draft is 0.07 m)
    assert early == 0 and most <= 4


@pytest.mark.parametrize("scheme", ["constant", "global", "individual"])
def test_sixteen_cubes_scene_runs(scheme):
    """The paper's Fig. 2 scene at a coarse resolution, into the splash: no blow-up, every cube
    fallen, and the wall and cube layers alone hold the fluid: the guard never acts (measured:
    0 in all three schemes). Catches a blow-up, cubes held up, and fluid splashed through a
    wall or a cube."""
    settings = {"dt_fixed": 2e-4} if scheme == "constant" else {}
    scene = itsph.Scene.builtin("sixteen-cubes", particles=6000, scheme=scheme, **settings)
    sim = itsph.Simulation(scene)
    assert len(sim.bodies) == 16 and sim.world.has_bullet_world
    sim.advance(0.3)
    ys = [b["position"][1] for b in sim.bodies]
    print(f"sixteen cubes, {scheme}: {sim.world.fluid_count} fluid particles, cube heights "
          f"{min(ys):.3f}-{max(ys):.3f} m at t = 0.3 s, active {sim.stats['avg_active_fraction']:.2f}, "
          f"corrections {sim.stats['boundary_corrections']}")
    assert max(ys) < 0.25  # every cube has fallen
    assert sim.stats["boundary_corrections"] == 0
