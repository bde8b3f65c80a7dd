// itsph — the mutable state of the fluid particles, one contiguous array per field.
#pragma once

#include "types.hpp"

namespace itsph {

struct FluidState {
    std::vector<Vec3> x;    ///< position [m], (N,)
    std::vector<Vec3> v;    ///< velocity [m/s], (N,)
    std::vector<Vec3> a;    ///< acceleration of the last force evaluation [m/s^2], (N,)
    std::vector<Real> rho;  ///< density [kg/m^3], (N,)
    std::vector<Real> p;    ///< pressure [Pa], (N,)
    std::vector<Index> id;  ///< stable particle id, unchanged by reordering, (N,)

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n);
    /// Reorder every array: new slot s holds the particle that was at order[s].
    void permute(const std::vector<Index>& order);
};

}  // namespace itsph
