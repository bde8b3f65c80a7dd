#include "sph/fluid_state.hpp"

namespace itsph {

void FluidState::resize(std::size_t n) {
    x.resize(n, Vec3::Zero());
    v.resize(n, Vec3::Zero());
    a.resize(n, Vec3::Zero());
    rho.resize(n, 0);
    p.resize(n, 0);
    id.resize(n, 0);
}

void FluidState::permute(const std::vector<Index>& order) {
    for_each_field(*this, [&](const FieldInfo&, auto& array) { permute_array(array, order); });
}

}  // namespace itsph
