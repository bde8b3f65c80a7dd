"""The free-slip wall friction (boundary_friction_model = normal, issue 15): the wall normals,
the pair term against the NumPy reference, and what it does to a particle at a wall.

Under eq11 (the paper's Eq. 11) Π_ik acts on v_ik·x_ik, so the boundary particles ahead of a
particle sliding along a wall brake it as well as those below it; under normal it acts on
(v_ik·n_k)(x_ik·n_k), the approach along the wall's normal n_k only.
"""
import numpy as np
import pytest

import itsph
import reference as ref
from itsph import Box, _core, make_params

R = 0.01
H = 4 * R


def projector_error(n, n_ref):
    """max |n nᵀ − n_ref n_refᵀ| (a normal's sign is arbitrary)."""
    return np.abs(np.einsum("bi,bj->bij", n, n) - np.einsum("bi,bj->bij", n_ref, n_ref)).max()


def test_wall_normals_on_a_box_faces_edges_corners_and_the_spheric_obstacle():
    """Flat faces give the face's axis, edges the bisector (1, 1, 0)/√2, corners (1, 1, 1)/√3, and
    everything agrees with the NumPy reference. Catches normals taken as −Σ V ∇W alone (zero
    on a flat one-layer wall), a PCA that picks the largest axis, or an edge left undefined."""
    d = 2 * R
    lo, hi = np.zeros(3), np.full(3, 0.2)
    pts = np.asarray(_core.sample_box_surface(Box(tuple(lo), tuple(hi)), d, True))
    n = np.asarray(_core.wall_normals(pts, H))
    assert np.allclose(np.linalg.norm(n, axis=1), 1, atol=1e-12)
    assert projector_error(n, ref.wall_normals(pts, H)) < 1e-10
    on = np.isclose(pts, lo) | (np.isclose(pts, hi) & np.array([True, False, True]))  # the faces each point is on
    faces = on.sum(axis=1)
    # more than h = 2d from every edge and from the open top along the axes it is not on
    # (the row next to an edge tilts by 4.8°, next to a corner 6.8°, with h = 2d)
    clear = np.all(on | (np.minimum(np.abs(pts - lo), np.abs(pts - hi)) >= 3 * d - 1e-12), axis=1)
    interior = (faces == 1) & clear
    assert interior.sum() > 100
    assert np.allclose(np.abs(n[interior]), on[interior].astype(float), atol=1e-12)
    edges = (faces == 2) & clear
    assert edges.sum() > 12
    assert np.allclose(np.abs(n[edges]), on[edges] / np.sqrt(2), atol=1e-12)
    below_rim = pts[:, 1] < hi[1] - 2 * d
    corners = faces == 3
    assert corners.sum() == 4  # the floor's
    assert np.allclose(np.abs(n[corners]), 1 / np.sqrt(3), atol=1e-12)
    tilt = np.degrees(np.arccos(np.abs(n[(faces == 1) & ~interior & below_rim]).max(axis=1)))
    assert 4 < np.median(tilt[tilt > 0]) < 5 and tilt.max() < 7  # next to the edges, corners (wall_normals)
    # SPHERIC Test 2's obstacle as the scene samples it (0.161 m high, 0.024 m thin here)
    ob = np.asarray(_core.sample_box_surface(Box((0.01, 0.01, 0.01), (0.034, 0.151, 0.393)), d, False))
    assert projector_error(np.asarray(_core.wall_normals(ob, H)), ref.wall_normals(ob, H)) < 1e-10


def tank_with_body(model):
    """Fluid in a tank's corner around a small body at the floor: static (face, edge, corner)
    and body particles share the fluid's boundary neighbours, pairs of both kinds in a lane pair."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.16, 0.16, 0.16), particle_radius=R, speed_of_sound=20.0,
                                 viscosity=0.0, boundary_friction=0.5, boundary_friction_model=model,
                                 extrapolate_body_pressure=False, reorder_every=0)
    scene.add_fluid_block((0, 0, 0), (0.1, 0.08, 0.1))
    scene.add_body((0.03, 0.03, 0.03), 700, (0.05, 0.03, 0.05), velocity=(0.2, -0.1, 0.3))
    sim = itsph.Simulation(scene)
    rng = np.random.default_rng(7)
    sim.velocities[:] = rng.normal(0, 0.4, sim.velocities.shape)
    sim.positions[:] += rng.uniform(-0.3, 0.3, sim.positions.shape) * R
    w = sim.world
    w.build_grid()
    w.find_neighbors()
    w.compute_density_pressure()
    w.compute_accelerations()
    return w


@pytest.mark.parametrize("model", ["eq11", "normal"])
def test_boundary_friction_against_reference(model):
    """a_i = g − Σ_j pressure − Σ_k Ψ_k (2 p_i/ρ_i² + Π_ik) ∇W_ik against NumPy to 1e-10, with Π_ik on
    v_ik·x_ik (eq11) or on (v_ik·n_k)(x_ik·n_k) at the static particles (normal; body particles keep
    Eq. 11). Catches a vector (SSE2) lane that differs from the scalar form, normals applied to a
    body's particles, the wrong lane's normal, or a normal form that leaks into eq11."""
    w = tank_with_body(model)
    X, V = np.array(w.positions), np.array(w.velocities)
    XB, VB, psi = np.array(w.boundary_positions), np.array(w.boundary_velocities), np.array(w.boundary_psi)
    rho, p = np.array(w.densities), np.array(w.pressures)
    static = np.array(w.boundary_body) < 0
    h, m, c = w.params.support, w.mass, w.params.speed_of_sound
    normals = np.full_like(XB, np.nan)
    normals[static] = ref.wall_normals(XB[static], h)
    a_p = ref.pressure_acceleration(X, rho, p, XB, psi, m, h)
    a_normal = ref.friction_acceleration(X, V, rho, XB, VB, psi, h, c, 0.5, normals=normals)
    a_eq11 = ref.friction_acceleration(X, V, rho, XB, VB, psi, h, c, 0.5)
    assert np.abs(a_normal - a_eq11).max() > 0.05 * np.abs(a_eq11).max()  # the two forms differ here
    a_f = a_normal if model == "normal" else a_eq11
    expected = a_p + a_f + np.array([0, -9.81, 0])
    err = np.abs(np.array(w.accelerations) - expected).max() / np.abs(expected).max()
    assert err < 1e-10


def floor_world(model, sigma, v0):
    """One fluid particle 3r above a one-layer floor (spacing 2r, 0.4 m square), no gravity: alone,
    its density is below ρ0, so p = 0 and σ's Π_ik is its only force."""
    d = 2 * R
    g = np.arange(0.0, 0.4 + 1e-9, d)
    X, Z = np.meshgrid(g, g, indexing="ij")
    xb = np.c_[X.ravel(), np.zeros(X.size), Z.ravel()]
    x = np.array([[0.1 + R / 2, 3 * R, 0.2 + R / 3]])
    params = make_params(particle_radius=R, gravity=(0, 0, 0), viscosity=0.0, boundary_friction=sigma,
                         boundary_friction_model=model, scheme="constant", dt_fixed=2e-5)
    return _core.World(params, Box((-0.05, -0.05, -0.05), (0.45, 0.2, 0.45)), x, np.array([v0]), xb)


def run_until(w, t):
    while w.time < t - 1e-12:
        w.step(1.0)
    return np.array(w.velocities)[0], np.array(w.positions)[0]


def test_free_slip_keeps_the_slip_and_damps_the_approach():
    """A particle thrown at a flat floor at 1 m/s along it and 0.1 m/s into it, σ = 0.3, for 0.1 s
    (it slides 5 h over the floor). Under normal it keeps its slip (≥ 99.5%: free slip, the
    oracle), under eq11 it loses more than 5% of it (8.5% measured); its approach is damped under both
    (below 90% of the 0.1 m/s it keeps at σ = 0, where nothing acts on it). Catches a free-slip
    form that still brakes the slip (normals tilted, or v_ik not projected), and one that lost
    the approach's damping (a tangent taken for the normal)."""
    v0 = (1.0, -0.1, 0.0)
    T = 0.1
    free, _ = run_until(floor_world("eq11", 0.0, v0), T)
    assert np.allclose(free, v0, atol=1e-14)  # the oracle's premise: with σ = 0 nothing acts on it
    v_normal, x_normal = run_until(floor_world("normal", 0.3, v0), T)
    v_eq11, _ = run_until(floor_world("eq11", 0.3, v0), T)
    print(f"after {T} s: normal v = {v_normal}, eq11 v = {v_eq11}, y = {x_normal[1]}")
    assert x_normal[1] > 0  # still above the floor's layer
    assert v_normal[0] > 0.995 * v0[0]
    assert v_eq11[0] < 0.95 * v0[0]
    assert -v_normal[1] < 0.9 * -v0[1] and -v_eq11[1] < 0.9 * -v0[1]
