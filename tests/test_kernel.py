"""The smoothing kernels (cubic spline, Wendland C2) against their NumPy references and their
defining properties."""
import numpy as np
import pytest

import reference as ref
from itsph import _core

H = 0.04


def rel_err(a, b):
    return np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300)


KINDS = ["cubic", "wendland"]


@pytest.mark.parametrize("kind", KINDS)
def test_kernel_matches_reference_on_random_distances(kind):
    """Catches a wrong constant or polynomial of either kernel (the Wendland one: σ, (1 − q)^4 (1 + 4q))."""
    rng = np.random.default_rng(0)
    r = np.concatenate([rng.uniform(0, 1.2 * H, 5000), [0.0, H / 2, H, 1.5 * H]])
    assert rel_err(_core.kernel_w(r, H, kind), ref.kernel_w(r, H, kind)) < 1e-12


@pytest.mark.parametrize("kind", KINDS)
def test_gradient_matches_reference_and_finite_differences(kind):
    """Catches a gradient that is not the derivative of W (wrong W'(q), a missing 1/(r h))."""
    rng = np.random.default_rng(1)
    x = rng.uniform(-1.1 * H, 1.1 * H, (3000, 3))
    x[0] = 0.0  # coincident points: zero gradient
    g = _core.kernel_grad_w(x, H, kind)
    assert rel_err(g, ref.kernel_grad_w(x, H, kind)) < 1e-12
    assert np.all(g[0] == 0)
    # independent oracle: central differences of W
    eps = 1e-7 * H
    for k in range(3):
        e = np.zeros(3)
        e[k] = eps
        fd = (ref.kernel_w(np.linalg.norm(x + e, axis=1), H, kind) -
              ref.kernel_w(np.linalg.norm(x - e, axis=1), H, kind)) / (2 * eps)
        far = np.linalg.norm(x, axis=1) > 1e-3 * H
        assert np.max(np.abs(g[far, k] - fd[far])) < 1e-5 * np.max(np.abs(fd))


@pytest.mark.parametrize("spacing_ratio", [10, 16])
def test_partition_of_unity_on_fine_lattice(spacing_ratio):
    d = H / spacing_ratio
    n = spacing_ratio + 1
    g = np.arange(-n, n + 1) * d
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    pts = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    for centre in (np.zeros(3), np.array([0.3, 0.1, 0.7]) * d):
        r = np.linalg.norm(pts - centre, axis=1)
        assert abs(d**3 * _core.kernel_w(r, H).sum() - 1) < 1e-3
        # sum V grad W = integral of grad W = 0, against the scale sum V |grad W| ~ 1/h
        grads = d**3 * _core.kernel_grad_w(centre - pts, H)
        assert np.linalg.norm(grads.sum(axis=0)) < 1e-3 * np.linalg.norm(grads, axis=1).sum()


def test_gradient_sum_vanishes_in_the_bulk_of_the_simulation_lattice():
    d = H / 2  # the engine's spacing: h = 2d
    g = np.arange(-3, 4) * d
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    pts = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    grads = _core.kernel_grad_w(-pts, H)
    assert np.linalg.norm(grads.sum(axis=0)) < 1e-12 * np.abs(grads).sum()


def test_lattice_mass_matches_reference():
    d = H / 2
    m = 1000.0 / _core.lattice_kernel_sum(H, d)
    assert m == pytest.approx(ref.lattice_mass(1000.0, H, d), rel=1e-13)


@pytest.mark.parametrize("kind", KINDS)
def test_kernel_integrates_to_one(kind):
    """∫ W dV = 4π ∫_0^h W(r) r² dr = 1, by Gauss–Legendre quadrature on the pieces where W is a
    polynomial (exact there: the analytic integral). Catches a wrong normalisation σ (the 2D or 1D
    constant of either kernel, 7/(4π h²) or 5/(8 h) for Wendland, is off by a factor)."""
    t, wt = np.polynomial.legendre.leggauss(20)
    pieces = [(0.0, H / 2), (H / 2, H)] if kind == "cubic" else [(0.0, H)]
    total = 0.0
    for a, b in pieces:
        r = 0.5 * (b - a) * t + 0.5 * (a + b)
        total += 0.5 * (b - a) * np.sum(wt * 4 * np.pi * r**2 * _core.kernel_w(r, H, kind))
    assert abs(total - 1) < 1e-12


@pytest.mark.parametrize("support_factor", [2, 3])
def test_wendland_lattice_sums(support_factor):
    """On the engine's lattice (spacing d, support h = factor d) the Wendland Σ W d³ is near 1
    (measured 1.0338 at 2d, 1.0031 at 3d) and Σ ∇W vanishes; the lattice mass matches its reference.
    Catches a lattice sum that ignores the kind of kernel or its wider support."""
    d = H / support_factor
    m = 1000.0 / _core.lattice_kernel_sum(H, d, "wendland")
    reference = 1000.0 / ref.kernel_w(np.linalg.norm(lattice(d, support_factor + 1), axis=1), H, "wendland").sum()
    assert m == pytest.approx(reference, rel=1e-13)
    assert abs(1000.0 / m * d**3 - 1) < (0.04 if support_factor == 2 else 0.004)
    grads = _core.kernel_grad_w(-lattice(d, support_factor + 1), H, "wendland")
    assert np.linalg.norm(grads.sum(axis=0)) < 1e-12 * np.abs(grads).sum()


def lattice(d, n):
    g = np.arange(-n, n + 1) * d
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    return np.c_[X.ravel(), Y.ravel(), Z.ravel()]
