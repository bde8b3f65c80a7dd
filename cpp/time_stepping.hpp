// itsph — the time-step rules.
//
// Constant: Δt = dt_fixed.
// Globally adaptive (paper Eqs. 15–19, with the square root of Eq. 20):
//   Δt = min(λ_v h / v_max, λ_f √(h / a_max), λ_c h / c, dt_max)
// The acoustic term λ_c h/c (off when λ_c = 0) keeps an explicit Tait solver stable
// when the fluid is at rest and the first two terms grow without bound.
#pragma once

#include "params.hpp"
#include "fluid_state.hpp"
#include "parallel.hpp"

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

/// The capped condition step of one particle: min(condition_dt, dt_max, λ_c h/c).
/// With all particles, min_i of it equals system_dt of the global scheme bit for bit.
Real capped_condition_dt(const SimParams& p, Real v, Real a);

// ---- Individual time stepping (paper Section V, Algorithm 1) -------------------
struct NeighborList;

/// Line 2, Eq. 22: particle i is active when its step has run out, t_last + Δt_i ≤ t
/// (or always, with force_all_active). Fills `rows` with the active indices; returns their count.
std::size_t select_active(FluidState& f, Real t, bool force_all, std::vector<Index>& rows);

/// Line 9: ρ_i(t) = ρ_last + (t − t_last) dρ/dt_last and p_i(t) of the inactive particles.
template <class Pressure>
void interpolate_inactive_density(FluidState& f, Real t, const Pressure& pressure);

template <class Pressure>
void interpolate_inactive_density(FluidState& f, Real t, const Pressure& pressure) {
    parallel_for(f.size(), [&](std::size_t i) {
        if (f.active[i]) return;
        f.rho[i] = f.rho_last[i] + (t - f.t_last[i]) * f.drho_last[i];
        f.p[i] = pressure(f.rho[i]);
    });
}

/// Lines 12–13 for the active rows: Δt'_i, and the current state becomes the last one.
void record_active(FluidState& f, const std::vector<Index>& rows, const std::vector<Real>& drho, Real t,
                   const SimParams& p);

/// Line 17: Δt_i = min over i's fluid neighbours j (itself included) of Δt'_j, for every particle.
void compute_individual_dt(FluidState& f, const NeighborList& all_neighbors);

/// Line 18: Δt = min_i Δt_i.
Real min_individual_dt(const FluidState& f);

}  // namespace itsph
