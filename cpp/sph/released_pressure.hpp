// itsph — the pressure of a fluid at the instant it is released (SimParams::initial_pressure = released).
//
// A column held by a gate and released at t = 0 is hydrostatic behind and at zero pressure on
// every free face: its first acceleration a = g − ∇p/ρ0 is that of an incompressible fluid
// started from rest, so ∇·a = 0 gives Laplace's equation for p,
//   ∇²p = 0 in the fluid,   p = 0 on a free surface,   ∂p/∂n = ρ0 g·n on a wall (a·n = 0),
// with n the normal into the wall. A fluid at rest in a container with one free surface gets
// the hydrostatic pressure; a dam-break column gets (Penney & Thornhill 1952, the 2D series
// that tests/test_released_pressure.py compares with)
//   p = ρ0 g [(H − y) − (2/H) Σ_n cosh(k_n x) cos(k_n y) / (k_n² cosh(k_n a))],  k_n = (2n + 1)π/(2H),
// x from the back wall, a the column's width, H its height.
//
// It is solved on the particles' initial lattice (spacing d) with the 7-point difference: a
// neighbour site holding a particle enters as p_j; a solid site (SolidTest) as the mirror
// p_i + d ρ0 g·n; a free site as −p_i (p = 0 half a spacing out, where the hydrostatic start
// puts the surface too). The system is symmetric positive definite once every connected piece
// of fluid has a free site, and is solved by conjugate gradients to 1e-12.
#pragma once

#include <functional>
#include <vector>

#include "core/types.hpp"

namespace itsph {

/// True where a lattice site next to the fluid is inside a solid (a wall, an obstacle, a body).
using SolidTest = std::function<bool(const Vec3&)>;

/// p_i [Pa] of every particle x_i (on one lattice of spacing d) at the instant of release under
/// gravity g. std::invalid_argument when a particle is off the lattice of x[0], two share a
/// site, or a piece of fluid has no free surface (nothing fixes its pressure).
std::vector<Real> released_pressure(const std::vector<Vec3>& x, Real spacing, const Vec3& gravity, Real rest_density,
                                    const SolidTest& solid);

}  // namespace itsph
