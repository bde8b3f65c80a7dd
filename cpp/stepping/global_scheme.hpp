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

/// The step dt of the rule fitted to land on a time max_dt ahead (an output or a probe sample)
/// without a sliver: max_dt/n with n = ⌈max_dt/dt − 1/4⌉ when that is at most 1.25 dt (the
/// steps to the landing equal, none stretched more than 25% nor shrunk below 0.6 dt: a probe
/// every 2 ms with dt = 1.95 ms gives one 2 ms step, not 1.95 + 0.05 nor 2 × 1), dt when the
/// landing is farther, max_dt when it is nearer than dt. Used under DFSPH,
/// whose density solve corrects the density error left over within one step: ρ0 − ρ* over a
/// sliver of 0.01 ms took p to 62 MPa and SPHERIC at 110K to Mach 1 at 0.2528 s (probes every
/// 2 ms). WCSPH keeps min(dt, max_dt) (its runs stay bit-identical).
Real landing_dt(Real dt, Real max_dt);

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
