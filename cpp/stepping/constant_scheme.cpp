#include "stepping/constant_scheme.hpp"

#include <algorithm>

#include "world/world.hpp"

namespace itsph {

Real ConstantScheme::choose_dt(World& w, Real max_dt) const { return std::min(w.params().dt_fixed, max_dt); }

}  // namespace itsph
