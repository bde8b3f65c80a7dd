"""The density models (sph/density_model.hpp): the continuity equation with its boundary
terms and each density diffusion term against the NumPy references, the hydrostatic start,
and the continuity density integrated by every scheme."""
import numpy as np
import pytest

import reference as ref
from itsph import Box, _core, make_params
from test_wcsph import DOMAIN, R, cloud, rel_err

H, RHO0, C = 4 * R, 1000.0, 20.0


def stepped_cloud(seed, c=C, **settings):
    """A jittered cloud beside a boundary patch, one step of the global scheme under the
    continuity model (so that the densities differ), then fresh neighbour lists."""
    x, v, xb = cloud(seed)
    params = make_params(particle_radius=R, speed_of_sound=c, density_model="continuity",
                         initial_pressure="hydrostatic", **settings)
    w = _core.World(params, DOMAIN, x, v, xb)
    w.step()
    w.build_grid()
    w.find_neighbors()
    return w


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("kind,c", [("none", C), ("molteni", C), ("fourtakas", C), ("fourtakas", 12.0)])
def test_density_rate_and_diffusion_match_reference(seed, kind, c):
    """dρ/dt = Σ_j m v_ij·∇W_ij + Σ_k Ψ_k v_ik·∇W_ik + D_i against the references, to 1e-10,
    and D_i alone (velocities set to zero). Catches a wrong sign or factor of the diffusion
    (δ h c against δ (h/2) c), ρ_i where ρ_j belongs, the hydrostatic correction of the wrong
    sign or missing, diffusion from boundary particles, and a boundary term left out. The engine
    takes ρ^H_ji from its binomial series where |u| = |ρ0 g·x_ji / B| ≤ 1/64 and from std::pow
    beyond: c = 20 m/s keeps every pair within (u ≤ 0.0069, the series alone; a wrong or missing
    term of it is caught), c = 12 takes pairs on both sides (u up to 0.019)."""
    delta = 0.1
    w = stepped_cloud(seed, c=c, density_diffusion=kind, delta=delta)
    x, v, rho = np.array(w.positions), np.array(w.velocities), np.array(w.densities)
    xb = np.array(w.boundary_positions)
    psi = ref.boundary_psi(np.array(w.boundary_volumes), RHO0)
    m = ref.lattice_mass(RHO0, H, 2 * R)
    assert rho.std() > 1e-3 * RHO0  # the densities differ: the diffusion has something to act on
    diffusion = np.zeros(len(x)) if kind == "none" else ref.density_diffusion(x, rho, m, H, c, delta, kind)
    expected = ref.density_rate(x, v, xb, np.zeros_like(xb), psi, m, H) + diffusion
    assert rel_err(w.compute_density_rates(), expected) < 1e-10
    if kind != "none":
        assert np.abs(diffusion).max() > 1e-2 * np.abs(expected).max()
        w.velocities[:] = 0
        assert rel_err(w.compute_density_rates(), diffusion) < 1e-10


def test_fourtakas_term_vanishes_on_a_hydrostatic_column():
    """On a lattice column started hydrostatic, Fourtakas' term is small in the interior while
    Molteni's is not (it diffuses the hydrostatic density difference). ρ^H_ji is taken from
    p = 0 at the upper particle, so it cancels ρ_j − ρ_i to first order in p/B only: ≤ 0.04
    here, measured ratio 0.046. Catches a hydrostatic correction that does not cancel
    (wrong sign: ratio ≈ 2; wrong g or B)."""
    d = 2 * R
    g = np.arange(0.03, 0.03 + 6 * d, d)
    X, Y, Z = np.meshgrid(g, np.arange(0.01, 0.01 + 12 * d, d), g, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    rates = {}
    for kind in ("molteni", "fourtakas"):
        w = _core.World(make_params(particle_radius=R, speed_of_sound=C, density_model="continuity",
                                    initial_pressure="hydrostatic", density_diffusion=kind),
                        Box((-0.1, -0.1, -0.1), (0.4, 0.4, 0.4)), x, np.zeros_like(x), np.zeros((0, 3)))
        w.build_grid()
        w.find_neighbors()
        y = np.array(w.positions)[:, 1]
        xz = np.array(w.positions)[:, [0, 2]]
        inner = (y > 0.01 + 2.5 * d) & (y < 0.01 + 8.5 * d) & np.all((xz > 0.03 + 1.5 * d) & (xz < 0.03 + 3.5 * d), axis=1)
        rates[kind] = np.abs(w.compute_density_rates()[inner]).max()
    print(f"max |dρ/dt| inside a hydrostatic column at rest: {rates}")
    assert rates["fourtakas"] < 0.1 * rates["molteni"]


def test_hydrostatic_start_matches_reference():
    """ρ(t = 0) under initial_pressure = hydrostatic against the reference (columns, depth
    below the top particle + r, inverse Tait), p from Tait, and zero: ρ = ρ0. Catches a depth
    measured from the wrong end or without r, and the wrong inverse of the equation of state."""
    x, v, xb = cloud(3, jitter=0.0)
    for start in ("zero", "hydrostatic"):
        w = _core.World(make_params(particle_radius=R, speed_of_sound=C, density_model="continuity",
                                    initial_pressure=start), DOMAIN, x, v, xb)
        rho = np.array(w.densities)
        expected = ref.hydrostatic_density(np.array(w.positions), R, RHO0, C) if start == "hydrostatic" \
            else np.full(len(x), RHO0)
        assert rel_err(rho, expected) < 1e-12
        assert rel_err(w.pressures, ref.tait_pressure(rho, RHO0, C)) < 1e-10
    assert np.ptp(rho) > 1.0  # the columns are deep enough to matter


def test_unknown_density_model_names_field_and_value():
    """Catches a choice setting that accepts a misspelt value silently."""
    with pytest.raises(ValueError, match="density_diffusion must be 'none', 'molteni' or 'fourtakas', got 'fourtaka'"):
        make_params(density_diffusion="fourtaka")


@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_continuity_step_takes_the_rate_from_the_new_velocities(scheme):
    """One step under the continuity model: ρ(t + Δt) = ρ(t) + Δt dρ/dt with dρ/dt (Eq. 1 and
    Fourtakas' diffusion) at x(t) but with v(t + Δt) = v(t) + Δt a(t), against the references to
    1e-10 (the first step: every particle active, Δt' = Δt, under both schemes). Catches the
    forward-Euler order, dρ/dt from v(t), which amplifies every acoustic mode and made the tank
    ring (measured here: it misses the reference by 0.046-0.051 of the largest density change)."""
    x, v, xb = cloud(6)
    c, delta = 20.0, 0.1
    params = make_params(particle_radius=R, speed_of_sound=c, density_model="continuity", scheme=scheme,
                         density_diffusion="fourtakas", initial_pressure="hydrostatic", reorder_every=0)
    w = _core.World(params, DOMAIN, x, v, xb)
    rho0 = np.array(w.densities)
    w.build_grid()
    w.find_neighbors()
    w.compute_density_pressure()
    w.compute_accelerations()
    a = np.array(w.accelerations)
    w.step()
    dt = w.time
    psi = ref.boundary_psi(np.array(w.boundary_volumes), 1000.0)
    m = ref.lattice_mass(1000.0, H, 2 * R)
    xb_ = np.array(w.boundary_positions)
    diffusion = ref.density_diffusion(x, rho0, m, H, c, delta, "fourtakas")
    new = ref.density_rate(x, v + dt * a, xb_, np.zeros_like(xb_), psi, m, H) + diffusion
    old = ref.density_rate(x, v, xb_, np.zeros_like(xb_), psi, m, H) + diffusion
    change = np.array(w.densities) - rho0
    assert rel_err(change, dt * new) < 1e-10
    print(f"{scheme}: forward-Euler order off by {rel_err(dt * old, dt * new):.3g} of the change")
    assert rel_err(dt * old, dt * new) > 1e-3  # the two orders differ here


@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_continuity_density_of_a_particle_left_alone_stops_at_its_own_kernel(scheme):
    """A compressed block (spacing 0.8 d, started at ρ = ρ0) flies apart ballistically (v = k (x − x_c),
    no gravity, no walls: p stays clamped at 0 and no pair approaches, so there is no force).
    Eq. 1 is then the path integral of Σ_j m dW_ij: once every pair is beyond h, ρ_i = ρ0 − Σ_j m W_ij(0)
    (j ≠ i), the NumPy reference, which is negative inside the block (down to −0.63 ρ0 here). The engine
    must give that where it is above m W(0) and hold ρ_i at m W(0), its own share of Eq. 9, where
    it is not. Catches a continuity density without a floor (the particles of a thin sheet went
    to −58 kg/m³ at SPHERIC 110K and the run left at Mach 1), a floor at 0 or at ρ0 (both miss m W(0)
    on the 117 floored particles; a floor at ρ0 also moves the 8 above it), and a floor put in one
    scheme's Euler step only (both schemes run it)."""
    d = 2 * R
    g = np.arange(5) * 0.8 * d
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.c_[X.ravel(), Y.ravel(), Z.ravel()] + 0.3
    k = 2.0  # 1/s: every distance grows by (1 + k t); the closest pair (0.4 h) passes h at k t = 1.5
    v = k * (x - x.mean(axis=0))
    params = make_params(particle_radius=R, speed_of_sound=C, density_model="continuity", initial_pressure="zero",
                         gravity=(0.0, 0.0, 0.0), scheme=scheme, reorder_every=0)
    w = _core.World(params, Box((-0.5, -0.5, -0.5), (1.1, 1.1, 1.1)), x, v, np.zeros((0, 3)))
    m = ref.lattice_mass(RHO0, H, d)
    own = m * ref.kernel_w(0.0, H)
    x0 = np.array(w.positions)
    row_of_id = np.argsort(np.array(w.ids))  # the row of x0 that holds each id
    r0 = np.linalg.norm(x0[:, None] - x0[None], axis=2)
    left = RHO0 - (m * ref.kernel_w(r0, H)).sum(axis=1) + own  # ρ0 − Σ_{j≠i} m W_ij(0)
    assert left.min() < -0.5 * RHO0 and left.max() > own  # both cases are in the block
    while w.time < 0.8:
        w.step()
    x, rho, ids = np.array(w.positions), np.array(w.densities), np.array(w.ids)
    gaps = np.linalg.norm(x[:, None] - x[None], axis=2)
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() > H  # everyone is alone
    start = row_of_id[ids]  # each particle's row at t = 0
    assert np.allclose(np.linalg.norm(np.array(w.velocities), axis=1),
                       k * np.linalg.norm(x0 - x0.mean(axis=0), axis=1)[start])  # no force acted
    expected = np.maximum(left[start], own)
    above = expected > own
    print(f"{scheme}: {above.sum()} of {len(x)} above m W(0) = {own:.1f}; largest error there "
          f"{np.abs(rho - expected)[above].max():.2f} kg/m^3; lowest ρ {rho.min():.6f} ({own:.6f}); {w.step_count} steps")
    assert np.all(np.abs(rho - expected)[above] < 0.02 * RHO0)  # Euler's error on ∫ dW
    assert np.allclose(rho[~above], own, rtol=1e-12, atol=0)
    assert np.all(np.array(w.pressures) == 0.0)  # the setup: clamped at 0 throughout, so no pressure force
