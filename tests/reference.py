"""Brute-force NumPy references of the engine's formulas, O(N^2), written from the
paper and the design notes, independently of the C++ code.

Conventions: support h (4r unless a test says otherwise); x_ij = x_i - x_j; neighbours are the points with
|x_ij|^2 < h^2 (the particle itself included among fluid neighbours).
"""
import numpy as np

EPSILON = 0.01  # viscosity denominator |x|^2 + eps h^2


# The kernel of every sum below: "cubic" or "wendland" (a test of a Wendland world sets it,
# e.g. with monkeypatch.setattr(reference, "KERNEL", "wendland")).
KERNEL = "cubic"


def kernel_w(r, h, kind=None):
    """W(r), support h, normalised in 3D: the cubic spline (Monaghan 1992) or Wendland C2,
    sigma (1 - q)^4 (1 + 4q) with sigma = 21 / (2 pi h^3)."""
    q = np.asarray(r, dtype=float) / h
    if (kind or KERNEL) == "wendland":
        s = np.clip(1.0 - q, 0.0, None)
        return 21.0 / (2.0 * np.pi * h**3) * s**4 * (1.0 + 4.0 * q)
    sigma = 8.0 / (np.pi * h**3)
    w = np.where(q <= 0.5, 6.0 * q**3 - 6.0 * q**2 + 1.0, 2.0 * np.clip(1.0 - q, 0.0, None) ** 3)
    return sigma * np.where(q <= 1.0, w, 0.0)


def kernel_grad_w(x, h, kind=None):
    """Gradient of W at offsets x (N, 3)."""
    x = np.asarray(x, dtype=float).reshape(-1, 3)
    r = np.sqrt(np.sum(x * x, axis=1))
    q = r / h
    if (kind or KERNEL) == "wendland":
        dwdq = -20.0 * 21.0 / (2.0 * np.pi * h**3) * q * np.clip(1.0 - q, 0.0, None) ** 3
    else:
        sigma = 8.0 / (np.pi * h**3)
        dwdq = np.where(q <= 0.5, 6.0 * sigma * q * (3.0 * q - 2.0), -6.0 * sigma * (1.0 - q) ** 2)
    ok = (r > 0) & (q < 1.0)
    factor = np.zeros_like(r)
    factor[ok] = dwdq[ok] / (r[ok] * h)
    return x * factor[:, None]


def neighbor_sets(query, points, h):
    """For every query point the set of indices j with |q - x_j|^2 < h^2."""
    query = np.asarray(query, float).reshape(-1, 3)
    points = np.asarray(points, float).reshape(-1, 3)
    out = []
    for q in query:
        d = q - points
        r2 = d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2]
        out.append(set(np.nonzero(r2 < h * h)[0].tolist()))
    return out


def within_support(query, points, h):
    """(Q, P) bool: |q - x_j|^2 < h^2, summed as (dx² + dy²) + dz² (the engine's order)."""
    d = np.asarray(query, float)[:, None, :] - np.asarray(points, float)[None, :, :]
    return (d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1]) + d[..., 2] * d[..., 2] < h * h


def pair_offsets(a, b):
    """x_a - x_b for all pairs, shape (len(a), len(b), 3)."""
    return np.asarray(a, float)[:, None, :] - np.asarray(b, float)[None, :, :]


def akinci_volumes(xb, h):
    """V_b = 1 / sum_k W(|x_b - x_k|) over all boundary points."""
    r = np.linalg.norm(pair_offsets(xb, xb), axis=2)
    return 1.0 / kernel_w(r, h).sum(axis=1)


def lattice_mass(rho0, h, d):
    """m = rho0 / sum W over a full cubic lattice of spacing d."""
    n = int(np.ceil(h / d)) + 1
    g = np.arange(-n, n + 1) * d
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    return rho0 / kernel_w(np.sqrt(X**2 + Y**2 + Z**2), h).sum()


def boundary_psi(volume, rho0, gamma_b=0.7):
    """Eq. 8 with the boundary volume factor: Psi_b = gamma_b rho0 V_b."""
    return gamma_b * rho0 * np.asarray(volume, float)


def density(x, xb, psi, mass, h):
    """Eq. 9: rho_i = sum_j m W_ij + sum_k Psi_k W_ik."""
    rho = mass * kernel_w(np.linalg.norm(pair_offsets(x, x), axis=2), h).sum(axis=1)
    if len(xb):
        rho = rho + (kernel_w(np.linalg.norm(pair_offsets(x, xb), axis=2), h) * psi[None, :]).sum(axis=1)
    return rho


def tait_pressure(rho, rho0, c, gamma=7.0, clamp=True):
    """p = B((rho/rho0)^gamma - 1), B = rho0 c^2 / gamma; p < 0 -> 0 when clamped."""
    p = rho0 * c * c / gamma * ((np.asarray(rho) / rho0) ** gamma - 1.0)
    return np.maximum(p, 0.0) if clamp else p


def _grads(xij, h):
    n, m, _ = xij.shape
    return kernel_grad_w(xij.reshape(-1, 3), h).reshape(n, m, 3)


def pressure_acceleration(x, rho, p, xb, psi, mass, h, adhesion=0.0, pb=None):
    """Eq. 5 plus Eq. 10 (k = 2 for p >= 0, k = adhesion for p < 0). With pb, the boundary
    particles' own pressures (B,) replace the mirrored p_i: -sum_k k(p_k) p_k / rho_i^2 Psi_k grad W_ik."""
    g = _grads(pair_offsets(x, x), h)
    coeff = (p / rho**2)[:, None] + (p / rho**2)[None, :]
    a = -mass * np.einsum("ij,ijk->ik", coeff, g)
    if len(xb):
        gb = _grads(pair_offsets(x, xb), h)
        if pb is None:
            k = np.where(p >= 0, 2.0, adhesion)
            a -= (k * p / rho**2)[:, None] * np.einsum("j,ijk->ik", psi, gb)
        else:
            kb = np.where(pb >= 0, 2.0, adhesion) * pb * psi
            a -= np.einsum("j,ijk->ik", kb, gb) / (rho**2)[:, None]
    return a


def body_pressure(xb, x, rho, p, h, gravity):
    """The pressure extrapolated to boundary particle k from the fluid around it (Adami et al. 2012,
    a wall at rest): p_k = sum_i (p_i + rho_i g.(x_k - x_i)) W_ik / sum_i W_ik (0 with no fluid near)."""
    xki = pair_offsets(xb, x)
    w = kernel_w(np.linalg.norm(xki, axis=2), h)
    s = w.sum(axis=1)
    value = p[None, :] + rho[None, :] * (xki @ np.asarray(gravity, float))
    return np.where(s > 0, (w * value).sum(axis=1) / np.where(s > 0, s, 1.0), 0.0)


def viscosity_acceleration(x, v, rho, mass, h, c, alpha):
    """-sum_j m Pi_ij grad W_ij, Pi_ij = -nu min(v_ij.x_ij, 0)/(|x_ij|^2 + eps h^2), nu = 2 alpha h c/(rho_i + rho_j)."""
    xij = pair_offsets(x, x)
    vij = pair_offsets(v, v)
    vx = np.einsum("ijk,ijk->ij", vij, xij)
    nu = 2.0 * alpha * h * c / (rho[:, None] + rho[None, :])
    pi = -nu * np.minimum(vx, 0.0) / (np.einsum("ijk,ijk->ij", xij, xij) + EPSILON * h * h)
    return -mass * np.einsum("ij,ijk->ik", pi, _grads(xij, h))


def laminar_viscosity_acceleration(x, v, rho, mass, h, nu):
    """The laminar viscosity of Morris et al. 1997 with mu = rho nu, every pair:
    a_i = sum_j m (mu_i + mu_j) / (rho_i rho_j) (x_ij . grad W_ij) / (|x_ij|^2 + eps h^2) v_ij."""
    xij = pair_offsets(x, x)
    mu = nu * np.asarray(rho, float)
    xdg = np.einsum("ijk,ijk->ij", xij, _grads(xij, h))
    term = mass * (mu[:, None] + mu[None, :]) / (rho[:, None] * rho[None, :]) * xdg \
        / (np.einsum("ijk,ijk->ij", xij, xij) + EPSILON * h * h)
    return np.einsum("ij,ijk->ik", term, pair_offsets(v, v))


def wall_normals(xb, h):
    """The normal line of a one-layer wall at each point (sign arbitrary): with the neighbours l
    within h (itself excluded), C = sum_l W_kl x_kl x_kl^T; its smallest principal axis where the
    smallest eigenvalue is at most half the middle one (a plane), else the bisector
    g / |g|, g = -sum_l V_l grad W_kl (an edge, a corner); 0 without neighbours."""
    xb = np.asarray(xb, float)
    volume = akinci_volumes(xb, h)
    out = np.zeros_like(xb)
    for k in range(len(xb)):
        d = xb[k] - xb
        r = np.linalg.norm(d, axis=1)
        near = (r < h) & (r > 0)
        if not near.any():
            continue
        w = kernel_w(r[near], h)
        c = np.einsum("l,li,lj->ij", w, d[near], d[near])
        lam, e = np.linalg.eigh(c)
        g = -(volume[near][:, None] * kernel_grad_w(d[near], h)).sum(axis=0)
        if lam[1] > 0 and lam[0] <= lam[1] / 2:
            out[k] = e[:, 0]
        elif np.any(g != 0):
            out[k] = g / np.linalg.norm(g)
    return out


def friction_acceleration(x, v, rho, xb, vb, psi, h, c, sigma, normals=None):
    """Eq. 11: -sum_k Psi_k Pi_ik grad W_ik with nu = sigma h c / (2 rho_i). With `normals`
    (B, 3), the free-slip form: v_ik.x_ik replaced by (v_ik.n_k)(x_ik.n_k) where a row of
    `normals` is finite (static particles), kept where it is NaN (body particles)."""
    if not len(xb):
        return np.zeros_like(np.asarray(x, float))
    xik = pair_offsets(x, xb)
    vik = pair_offsets(v, vb)
    vx = np.einsum("ijk,ijk->ij", vik, xik)
    if normals is not None:
        n = np.asarray(normals, float)
        wall = np.isfinite(n[:, 0])
        vn = np.einsum("ijk,jk->ij", vik[:, wall], n[wall])
        xn = np.einsum("ijk,jk->ij", xik[:, wall], n[wall])
        vx[:, wall] = vn * xn
    nu = (sigma * h * c / (2.0 * rho))[:, None]
    pi = -nu * np.minimum(vx, 0.0) / (np.einsum("ijk,ijk->ij", xik, xik) + EPSILON * h * h)
    return -np.einsum("ij,ijk->ik", pi * psi[None, :], _grads(xik, h))


def stored(g):
    """A kernel gradient as DFSPH's solves keep it per pair: rounded to single precision
    (sph/dfsph.hpp, Grad3), every sum over it taken in double."""
    return np.asarray(g, np.float32).astype(np.float64)


def _boundary_grads(x, xb, psi, h, rounded=False):
    """Psi_k grad W_ik (N, B, 3); rounded per pair as DFSPH stores it."""
    gb = psi[None, :, None] * _grads(pair_offsets(x, xb), h)
    return stored(gb) if rounded else gb


def density_rate(x, v, xb, vb, psi, mass, h, rounded=False):
    """Eq. 1 in SPH form: sum_j m (v_i - v_j).grad W_ij + sum_k Psi_k (v_i - v_k).grad W_ik;
    rounded: with DFSPH's stored gradients."""
    g = _grads(pair_offsets(x, x), h)
    rate = mass * np.einsum("ijk,ijk->i", pair_offsets(v, v), stored(g) if rounded else g)
    if len(xb):
        rate = rate + np.einsum("ijk,ijk->i", pair_offsets(v, vb), _boundary_grads(x, xb, psi, h, rounded))
    return rate


def density_diffusion(x, rho, mass, h, c, delta, kind, rho0=1000.0, gravity=(0.0, -9.81, 0.0), gamma=7.0):
    """The density diffusion of the continuity equation, over fluid neighbours:
    D_i = delta (h/2) c sum_j psi_ij . grad W_ij m / rho_j (h/2: the smoothing length), with
    psi_ij = 2 (rho_j - rho_i) x_ji / |x_ij|^2 (Molteni & Colagrossi 2009) or
    psi_ij = 2 (rho_j - rho_i - rho^H_ji) x_ji / |x_ij|^2,
    rho^H_ji = rho0 ((1 + rho0 g.x_ji / B)^(1/gamma) - 1), B = rho0 c^2 / gamma (Fourtakas et al. 2019)."""
    rho = np.asarray(rho, float)
    xji = -pair_offsets(x, x)
    r2 = np.einsum("ijk,ijk->ij", xji, xji)
    diff = rho[None, :] - rho[:, None]
    if kind == "fourtakas":
        b = rho0 * c * c / gamma
        diff = diff - rho0 * ((1.0 + rho0 * (xji @ np.asarray(gravity, float)) / b) ** (1.0 / gamma) - 1.0)
    inv_r2 = np.divide(1.0, r2, out=np.zeros_like(r2), where=r2 > 0)
    psi = 2.0 * (diff * inv_r2)[:, :, None] * xji
    return delta * (h / 2) * c * np.einsum("ijk,ijk,j->i", psi, _grads(-xji, h), mass / rho)


def hydrostatic_density(x, r, rho0, c, gravity=(0.0, -9.81, 0.0), gamma=7.0):
    """The continuity model's hydrostatic start: p = rho0 |g| (y_top + r - y_i), y_top the highest
    particle of the same (x, z) lattice column (spacing 2r), rho = rho0 (1 + p/B)^(1/gamma)."""
    x = np.asarray(x, float)
    g = np.linalg.norm(gravity)
    col = np.floor(x[:, [0, 2]] / (2 * r)).astype(np.int64)
    same = np.all(col[:, None, :] == col[None, :, :], axis=2)
    top = np.where(same, x[None, :, 1], -np.inf).max(axis=1)
    p = rho0 * g * (top + r - x[:, 1])
    return rho0 * (1.0 + p * gamma / (rho0 * c * c)) ** (1.0 / gamma)


def released_pressure(x, d, rho0, gravity, solid):
    """The pressure at the instant of release on the particles' lattice (spacing d), by a dense
    solve: for each particle, sum over its six lattice neighbour sites of (p_site - p_i) = 0,
    with p_site = p_j at a particle, p_i + d rho0 g.n at a solid site (n the unit step towards
    it) and -p_i at a free site. solid(point) -> bool says which sites are solid."""
    x = np.asarray(x, float)
    g = np.asarray(gravity, float)
    sites = np.rint((x - x[0]) / d).astype(np.int64)
    index = {tuple(k): i for i, k in enumerate(sites)}
    n = len(x)
    a, b = np.zeros((n, n)), np.zeros(n)
    for i, k in enumerate(sites):
        for axis in range(3):
            for s in (-1, 1):
                nb = k.copy()
                nb[axis] += s
                j = index.get(tuple(nb))
                if j is not None:
                    a[i, i] += 1.0
                    a[i, j] -= 1.0
                elif solid(x[0] + d * nb):
                    b[i] += d * rho0 * g[axis] * s
                else:
                    a[i, i] += 2.0
    return np.linalg.solve(a, b)


def penney_thornhill_pressure(x, y, width, height, rho0=1000.0, g=9.81, terms=200):
    """The 2D pressure of a rectangular column of fluid (width a, height H, at rest against a
    back wall at x = 0 on a floor at y = 0) at the instant its front face x = a is released:
    p = rho0 g [(H - y) - (2/H) sum_n cosh(k_n x) cos(k_n y) / (k_n^2 cosh(k_n a))],
    k_n = (2n + 1) pi / (2H): Laplace's equation with p = 0 on the top and the front face and
    dp/dn = rho0 g.n on the back wall and the floor."""
    x, y = np.asarray(x, float)[:, None], np.asarray(y, float)[:, None]
    k = (2 * np.arange(terms) + 1) * np.pi / (2 * height)
    # cosh(k x) / cosh(k a) without overflow
    ratio = np.exp(k * (x - width)) * (1 + np.exp(-2 * k * x)) / (1 + np.exp(-2 * k * width))
    series = np.sum(ratio * np.cos(k * y) / k**2, axis=1)
    return rho0 * g * ((height - y[:, 0]) - 2 / height * series)


def fluid_inside_body(sim, body):
    """How many fluid particles have crossed a box body's layer of boundary particles: their
    centre lies inside the box spanned by that layer (body_layer_depth r behind its faces)."""
    q = np.array(body["orientation"])  # (w, x, y, z), body to world
    w, u = q[0], q[1:]
    rel = np.array(sim.positions) - np.array(body["position"])
    local = rel + 2 * np.cross(-u, np.cross(-u, rel) + w * rel)  # rotate by q^-1
    half = np.array(body["size"]) / 2 - sim.params.body_layer_depth * sim.params.particle_radius
    return int(np.sum(np.all(np.abs(local) < half, axis=1)))


# --- probes (cpp/io/probes.hpp), brute force over all particles ---------------------------

def shepard_sum(q, x, rho, mass, h):
    """S(q) = sum_j (m / rho_j) W(|q - x_j|) at the points q (M, 3)."""
    r = np.linalg.norm(pair_offsets(np.asarray(q, float).reshape(-1, 3), x), axis=2)
    return (kernel_w(r, h) * (mass / np.asarray(rho, float))[None, :]).sum(axis=1)


def probe_height(x, rho, mass, h, r, px, pz, y_lo, y_hi):
    """The highest of n + 1 equally spaced samples (spacing <= r) on the line (px, y, pz),
    y in [y_lo, y_hi], with S >= 1/2, refined linearly to the sample above; minus y_lo."""
    n = max(1, int(np.ceil((y_hi - y_lo) / r - 1e-9)))
    y = y_lo + (y_hi - y_lo) * np.arange(n + 1) / n
    S = shepard_sum(np.column_stack([np.full_like(y, px), y, np.full_like(y, pz)]), x, rho, mass, h)
    wet = np.nonzero(S >= 0.5)[0]
    if not len(wet):
        return 0.0
    k = wet[-1]
    if k == n:
        return y_hi - y_lo
    return y[k] + (y[k + 1] - y[k]) * (S[k] - 0.5) / (S[k] - S[k + 1]) - y_lo


def probe_pressure(x, rho, p, mass, h, q):
    """sum_j p_j V_j W / sum_j V_j W at q, V_j = m / rho_j; 0 without fluid within h."""
    r = np.linalg.norm(np.asarray(x, float) - np.asarray(q, float)[None, :], axis=1)
    vw = mass / np.asarray(rho, float) * kernel_w(r, h)
    return float((np.asarray(p) * vw).sum() / vw.sum()) if vw.sum() > 0 else 0.0


def probe_front(x, h, r, axis, direction, min_neighbors):
    """direction * max(direction * x[:, axis]) over particles with >= min_neighbors points within h
    (itself included), plus direction * r."""
    x = np.asarray(x, float)
    d2 = np.sum(pair_offsets(x, x) ** 2, axis=2)
    ok = (d2 < h * h).sum(axis=1) >= min_neighbors
    if not ok.any():
        return float("nan")
    return float(direction * np.max(direction * x[ok, axis]) + direction * r)


def winding_numbers(points, vertices, triangles):
    """Generalised winding number of each point: sum of the triangles' signed solid angles / 4 pi,
    each from the determinant of (a, b, c) and the edge lengths (the tan(Omega/2) formula)."""
    p = np.asarray(points, float)[:, None, None, :]
    t = np.asarray(vertices, float)[np.asarray(triangles)][None] - p  # (P, F, 3, 3)
    a, b, c = t[..., 0, :], t[..., 1, :], t[..., 2, :]
    la, lb, lc = (np.linalg.norm(q, axis=-1) for q in (a, b, c))
    det = np.linalg.det(t)
    den = la * lb * lc + (a * b).sum(-1) * lc + (b * c).sum(-1) * la + (c * a).sum(-1) * lb
    return (2 * np.arctan2(det, den)).sum(-1) / (4 * np.pi)


def _segment_distance(p, a, b):
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0, 1)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def mesh_distances(points, vertices, triangles):
    """Distance of each point from the nearest triangle: the plane's distance where the point's
    projection falls inside the triangle, else the nearest of its three edges."""
    p = np.asarray(points, float)[:, None, :]
    t = np.asarray(vertices, float)[np.asarray(triangles)][None]
    a, b, c = t[..., 0, :], t[..., 1, :], t[..., 2, :]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=-1)[..., None]
    s = ((p - a) * n).sum(-1)
    q = p - s[..., None] * n
    inside = np.ones(s.shape, bool)
    for u, v in ((a, b), (b, c), (c, a)):
        inside &= (np.cross(v - u, q - u) * n).sum(-1) >= 0
    edges = np.minimum(np.minimum(_segment_distance(p, a, b), _segment_distance(p, b, c)), _segment_distance(p, c, a))
    return np.where(inside, np.abs(s), edges).min(axis=1)


def submerged_volume(v, f, level, axis=1):
    """Volume of a closed mesh below the plane x[axis] = level, one triangle at a time: each
    clipped to the half-space below (Sutherland-Hodgman on one plane), its polygon's cone from a
    point on the plane summed as a fan of tetrahedra."""
    origin = np.zeros(3)
    origin[axis] = level
    total = 0.0
    for tri in np.asarray(v, float)[np.asarray(f)] - origin:
        poly = []
        for k in range(3):
            p, q = tri[k], tri[(k + 1) % 3]
            if p[axis] < 0:
                poly.append(p)
            if (p[axis] < 0) != (q[axis] < 0):
                poly.append(p + p[axis] / (p[axis] - q[axis]) * (q - p))
        for k in range(1, len(poly) - 1):
            total += np.dot(poly[0], np.cross(poly[k], poly[k + 1])) / 6
    return total


def compressible_column(mass_per_area, rest_density, speed_of_sound, gamma, g, steps=20000):
    """A Tait fluid column at rest, integrated numerically from its free surface down: dp/dz = g ρ,
    dM/dz = ρ, ρ = ρ0 (1 + p/B)^(1/γ), B = ρ0 c²/γ, by classical Runge-Kutta in z until the mass
    above, M, reaches mass_per_area (the last step cut to land on it, the same RK4 in M). Returns
    the height and the depths and pressures of the steps."""
    b = rest_density * speed_of_sound ** 2 / gamma

    def rate(p):
        return rest_density * (1 + p / b) ** (1 / gamma)  # ρ(p): dM/dz, and dp/dz over g

    def rk4(f, y, h):
        k1 = f(y)
        k2 = f(y + h / 2 * k1)
        k3 = f(y + h / 2 * k2)
        k4 = f(y + h * k3)
        return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)

    dz = mass_per_area / rest_density / steps
    z, state, depths, pressures = 0.0, np.zeros(2), [0.0], [0.0]  # state: p, M

    def f(y):
        rho = rate(y[0])
        return np.array([g * rho, rho])

    while True:
        nxt = rk4(f, state, dz)
        if nxt[1] >= mass_per_area:
            break
        state, z = nxt, z + dz
        depths.append(z)
        pressures.append(state[0])
    # the rest in M: dz/dM = 1/ρ, dp/dM = g
    rest = rk4(lambda y: np.array([1 / rate(y[1]), g]), np.array([z, state[0]]), mass_per_area - state[1])
    depths.append(rest[0])
    pressures.append(rest[1])
    return rest[0], np.array(depths), np.array(pressures)


def dfsph_operator(x, xb, psi, mass, h, kb=2.0, rounded=False):
    """DFSPH's linear operator as dense matrices, from the pressure acceleration and Eq. 1:
    a^p = -M pi (3N x N) with a^p_i = -sum_j m (pi_i + pi_j) grad W_ij - kb pi_i sum_k Psi_k grad W_ik,
    and the density change the accelerations cause, K a (N x 3N), with
    (K a)_i = a_i . D_i - sum_j m a_j . grad W_ij, D_i = sum_j m grad W_ij + sum_k Psi_k grad W_ik.
    A = -tau K M is the matrix both solves invert (tau = dt^2, or 1 for the divergence solve); with
    kb = 1, K = M^T (the engine takes kb = 2, the paper's). rounded: from the gradients as the
    engine stores them (stored)."""
    n = len(x)
    g = _grads(pair_offsets(x, x), h)  # (N, N, 3), g[i, j] = grad_i W_ij
    g = stored(g) if rounded else g
    b = _boundary_grads(x, xb, psi, h, rounded).sum(axis=1) if len(xb) else np.zeros((n, 3))
    d = mass * g.sum(axis=1) + b
    M = np.zeros((n, 3, n))
    for i in range(n):
        M[i, :, i] += mass * g[i].sum(axis=0) + kb * b[i]
        M[i, :, :] += mass * g[i].T
    K = np.zeros((n, n, 3))
    for i in range(n):
        K[i, i, :] += d[i]
        K[i, :, :] -= mass * g[i]
    return M.reshape(3 * n, n), K.reshape(n, 3 * n)


def dfsph_jacobi(A, source, pi, tolerance, min_iterations, max_iterations, omega=0.5, fixed=None, others=None,
                 chebyshev=0.0):
    """Projected, relaxed Jacobi on A pi = source with pi >= 0: pi_i <- max(pi_i + omega r_i / A_ii, 0),
    r = source - A pi; with chebyshev = rho > 0, from the third iteration on (k >= 2, counted from 0) the
    Jacobi value J is weighted with the iterate one back, pi <- max(w_k (J - pi_prev) + pi_prev, 0),
    w_2 = 2 / (2 - rho^2), w_k+1 = 4 / (4 - rho^2 w_k) (Wang 2015). The error of an iteration is the average over the particles of |r_i| where
    pi_i > 0 and max(-r_i, 0) where pi_i = 0 (before its update); it stops when that is at most
    `tolerance` after at least min_iterations, or after max_iterations. Rows in `fixed` (bool) stay
    at pi = 0 with no error. With others = (sum, count) the average is (sum of the rows' errors +
    sum) / count, and the rows' errors of the last iteration are returned too (the individual
    schemes: the sleeping particles' last errors). Returns (pi, iterations, error[, row errors])."""
    fixed = np.zeros(len(source), bool) if fixed is None else np.asarray(fixed, bool)
    pi = np.where(fixed, 0.0, np.array(pi, float))
    diag = np.where(fixed, 0.0, np.diag(A))
    it, err, rows = 0, 0.0, np.zeros(len(source))
    weight, previous = 1.0, pi
    while it < max_iterations:
        r = source - A @ pi
        rows = np.where(fixed, 0.0, np.where(pi > 0, np.abs(r), np.maximum(-r, 0.0)))
        err = np.mean(rows) if others is None else (rows.sum() + others[0]) / others[1]
        jacobi = np.where(diag < 0, np.maximum(pi + omega * r / np.where(diag < 0, diag, 1.0), 0.0), 0.0)
        if chebyshev > 0 and it >= 2:
            weight = 2 / (2 - chebyshev**2) if it == 2 else 4 / (4 - chebyshev**2 * weight)
            jacobi = np.where(fixed, 0.0, np.maximum(weight * (jacobi - previous) + previous, 0.0))
        previous, pi = pi, jacobi
        it += 1
        if it >= min_iterations and err <= tolerance:
            break
    return (pi, it, err) if others is None else (pi, it, err, rows)


def dfsph_step(x, v, xb, psi, mass, h, dt, a_np, p_warm, pv_warm, rho0=1000.0, max_error=0.05, max_error_v=0.1,
               iterations=(2, 100), iterations_v=(1, 100), dt_tolerance=None, chebyshev=0.0):
    """One DFSPH step (Bender & Koschier 2017) with static boundaries, for fluid at x, v:
    the divergence solve on v (P = p dt, tau = 1, source -Drho/Dt; particles with fewer than 20
    fluid neighbours besides themselves held at P = 0), v* = v + dt a_np, the density solve (tau = dt^2,
    source rho0 - rho*, rho* = rho + dt Drho/Dt(v*)), v' = v* + dt a^p, x' = x + dt v'.
    pi = p / rho^2 throughout; a_np may be a function of the velocities after the divergence
    solve (the viscosity's). The divergence tolerance is max_error_v % of rho0 per dt_tolerance.
    chebyshev: the density solve's rho (dfsph_jacobi; the divergence solve is plain Jacobi).
    Returns dict(x, v, p, pv, rho, iterations_v, iterations)."""
    vb = np.zeros_like(xb)
    rho = density(x, xb, psi, mass, h)
    M, K = dfsph_operator(x, xb, psi, mass, h, rounded=True)
    rho2 = rho**2
    out = {"rho": rho}
    # divergence solve
    rate = density_rate(x, v, xb, vb, psi, mass, h, rounded=True)
    count = within_support(x, x, h).sum(axis=1) - 1
    source = np.where(count < 20, 0.0, -rate)
    tol_v = max_error_v / 100 * rho0 / (dt_tolerance or dt)
    if iterations_v[1] > 0:
        pi_v, out["iterations_v"], _ = dfsph_jacobi(-(K @ M), source, pv_warm / rho2, tol_v, *iterations_v,
                                                    fixed=count < 20)
        v = v - (M @ pi_v).reshape(-1, 3)
        out["pv"] = pi_v * rho2
    else:
        out["iterations_v"], out["pv"] = 0, np.array(pv_warm, float)
    # density solve
    vstar = v + dt * (a_np(v) if callable(a_np) else a_np)
    rho_star = rho + dt * density_rate(x, vstar, xb, vb, psi, mass, h, rounded=True)
    pi, out["iterations"], _ = dfsph_jacobi(-dt * dt * (K @ M), rho0 - rho_star, p_warm / rho2,
                                            max_error / 100 * rho0, *iterations, chebyshev=chebyshev)
    out["v"] = vstar - dt * (M @ pi).reshape(-1, 3)
    out["x"] = x + dt * out["v"]
    out["p"] = pi * rho2
    return out


def dfsph_active_step(x, v, a_held, active, horizon, remaining, rho_held, xb, psi, mass, h, dt, a_np, p_warm,
                      pv_warm, error, error_v, rho0=1000.0, max_error=0.05, max_error_v=0.1, iterations=(2, 100),
                      iterations_v=(1, 100), dt_tolerance=None, chebyshev=0.0):
    """One step of an individual scheme under DFSPH (sph/dfsph.hpp, SolveRows), densely: the
    particles in `active` (bool, N) are solved, each row i over its horizon[i]; the others sleep
    with their held acceleration a_held and density rho_held, each for remaining[j] more.
    A sleeping particle keeps its last pressure p_warm in the density solve (none in the
    divergence solve) and answers the active ones' by impulses: in the divergence solve
    m pi_i grad W_ij (once), in the density solve T_j m (pi_i - pi0_i) grad W_ij (the change of
    the push it holds, pi0 the warm start, over the T_j it still sleeps), which row i sees over
    its step as dv_j / h_i. v: every particle's velocity at t, a_np: the active rows'
    non-pressure acceleration (N, 3; rows of sleeping particles unused). The system step dt
    integrates: active v' = v + dv_div + dt (a_np + a^p), sleeping v' = v + dv_div + dv_dens + dt a_held.
    Each solve stops on the average error over every particle, a sleeping one counted with its
    error of its last solve (error, error_v: (N,), updated here for the active).
    Returns dict(rho, p, pv (active rows), v (every particle after the step), iterations, iterations_v,
    error, error_v)."""
    n = len(x)
    act = np.asarray(active, bool)
    A, S = np.flatnonzero(act), np.flatnonzero(~act)
    vb = np.zeros_like(xb)
    rho = density(x, xb, psi, mass, h)[A]
    M, K = dfsph_operator(x, xb, psi, mass, h, rounded=True)
    M3 = M.reshape(n, 3, n)
    K3 = K.reshape(n, n, 3)
    MA = M3[:, :, A].reshape(3 * n, len(A))  # every row's response to the active pi
    KA = K[A]
    out = {"rho": rho}
    rho2 = rho**2
    # divergence solve: the sleeping hold no P and take the reaction once
    rate = density_rate(x, v, xb, vb, psi, mass, h, rounded=True)[A]
    count = within_support(x, x, h).sum(axis=1)[A] - 1
    sparse = count < 20
    tol_v = max_error_v / 100 * rho0 / (dt_tolerance or dt)
    pi_v, out["iterations_v"], _, rows_v = dfsph_jacobi(-(KA @ MA), np.where(sparse, 0.0, -rate), pv_warm[A] / rho2,
                                                        tol_v, *iterations_v, fixed=sparse,
                                                        others=(np.sum(error_v[S]), n))
    out["error_v"] = np.array(error_v, float)
    out["error_v"][A] = rows_v
    v1 = v - (MA @ pi_v).reshape(n, 3)  # the active's correction and the sleeping's impulse
    out["pv"] = pi_v * rho2
    # density solve: row i sees v*_j = v_j + h_i a_j, a_j the active's a_np or the sleeping's held a
    acc = np.where(act[:, None], a_np, a_held)
    hA = horizon[A]
    rate = np.array([density_rate(x, v1 + horizon[i] * acc, xb, vb, psi, mass, h, rounded=True)[i] for i in A])
    tau = hA**2
    pi_s = p_warm[S] / np.asarray(rho_held)[S] ** 2
    pi0 = p_warm[A] / rho2
    K_AA = K3[A][:, A, :]
    M_AA = M3[A][:, :, A]
    TM_SA = np.asarray(remaining)[S][:, None, None] * M3[S][:, :, A]  # the sleeping's impulse per unit pi
    held = -np.einsum("jkl,l->jk", M3[A][:, :, S], pi_s)  # the active rows feel the sleeping's held pressure
    # row i reads a sleeping j's impulse through grad W_ij / h_i, stored rounded as a gradient is
    K_ASh = -mass * stored(stored(_grads(pair_offsets(x, x), h))[A][:, S] / hA[:, None, None])
    KM = np.einsum("ijk,jkl->il", K_AA, M_AA) + np.einsum("ijk,jkl->il", K_ASh, TM_SA)
    const = np.einsum("ijk,jk->i", K_AA, held) + np.einsum("ijk,jk->i", K_ASh, np.einsum("jkl,l->jk", TM_SA, pi0))
    source = rho0 - (rho + hA * rate) - tau * const
    pi, out["iterations"], _, rows = dfsph_jacobi(-tau[:, None] * KM, source, pi0, max_error / 100 * rho0,
                                                  *iterations, others=(np.sum(error[S]), n), chebyshev=chebyshev)
    out["error"] = np.array(error, float)
    out["error"][A] = rows
    v2 = v1.copy()
    v2[A] += dt * (a_np[A] + held - np.einsum("jkl,l->jk", M_AA, pi))
    v2[S] += -np.einsum("jkl,l->jk", TM_SA, pi - pi0) + dt * a_held[S]
    out["v"] = v2
    out["p"] = pi * rho2
    return out
