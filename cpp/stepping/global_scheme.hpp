// itsph — the global schemes: every particle is updated every step (Algorithm 1 with
// all particles active), with one Δt for all of them.
//
// GlobalScheme chooses Δt adaptively (paper Eqs. 15–19):
//   Δt = min(λ_v h / v_max, λ_f √(h / a_max), λ_c h / c, dt_max, Eq. 15 for moving bodies);
// ConstantScheme takes Δt = dt_fixed (stepping/constant_scheme.hpp).
#pragma once

#include <vector>

#include "stepping/scheme.hpp"

namespace itsph {

class GlobalScheme : public SteppingScheme {
   public:
    Real step(World& world, Real max_dt) override;

   protected:
    /// The Δt rule (stage 5), at most max_dt; the extrema of the report are set before.
    virtual Real choose_dt(World& world, Real max_dt) const;

   private:
    std::vector<Real> m_drho;  ///< dρ/dt of the step (continuity model) [kg/m^3/s], (N,)
};

}  // namespace itsph
