// itsph — the pressure of a boundary particle extrapolated from the fluid around it, as for a
// wall at rest (Adami et al. 2012, their Eq. 27 without the wall's own acceleration):
//   p_k = Σ_i (p_i + ρ_i g·(x_k − x_i)) W_ik / Σ_i W_ik      (0 without fluid neighbours)
// The boundary pressure policy (sph/akinci_boundary.hpp) puts p_k into the pair term (Eqs. 10
// and 12) instead of the mirrored p_i: for the particles of rigid bodies with
// SimParams::extrapolate_body_pressure (rigid/body_coupling.cpp), for the static walls with
// SimParams::wall_pressure = extrapolated (world/world.cpp).
#pragma once

#include "core/kernel.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "sph/fluid_state.hpp"

namespace itsph {

/// p_k of boundary particle k at xk, over its fluid neighbours (row `row` of `nbrs`).
inline Real extrapolated_pressure(const Vec3& xk, const FluidState& fluid, const NeighborList& nbrs, std::size_t row,
                                  const SmoothingKernel& W, const Vec3& gravity) {
    Real sum_pw = 0, sum_w = 0;
    for (Index n = nbrs.begin(row); n < nbrs.end(row); ++n) {
        const Index i = nbrs.indices[n];
        const Real w = W.w((fluid.x[i] - xk).norm());
        sum_pw += (fluid.p[i] + fluid.rho[i] * gravity.dot(xk - fluid.x[i])) * w;
        sum_w += w;
    }
    return sum_w > 0 ? sum_pw / sum_w : Real(0);
}

}  // namespace itsph
