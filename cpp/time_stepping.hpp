// itsph — the time-step rules.
//
// Constant: Δt = dt_fixed.
// Globally adaptive (paper Eqs. 15–19, with the square root of Eq. 20):
//   Δt = min(λ_v h / v_max, λ_f √(h / a_max), λ_c h / c, dt_max)
// The acoustic term λ_c h/c (off when λ_c = 0) keeps an explicit Tait solver stable
// when the fluid is at rest and the first two terms grow without bound.
#pragma once

#include "params.hpp"

namespace itsph {

/// The largest speed and acceleration over the fluid, and its largest compression.
struct StateExtrema {
    Real v_max = 0;               ///< max |v_i| [m/s]
    Real a_max = 0;               ///< max |a_i| [m/s^2]
    Real max_density_error = 0;   ///< max (ρ_i − ρ0)/ρ0 [-], compression only
};

/// The condition step of one velocity/acceleration pair: min(λ_v h/|v|, λ_f √(h/|a|)), unbounded terms skipped.
Real condition_dt(const SimParams& p, Real v, Real a);

/// Δt of the scheme for the given extrema, capped by dt_max (and by the acoustic term).
Real system_dt(const SimParams& p, const StateExtrema& e);

}  // namespace itsph
