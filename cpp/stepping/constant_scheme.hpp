// itsph — the constant scheme: the global step with Δt = dt_fixed.
#pragma once

#include "stepping/global_scheme.hpp"

namespace itsph {

class ConstantScheme : public GlobalScheme {
   protected:
    Real choose_dt(World& world, Real max_dt) const override;
};

}  // namespace itsph
