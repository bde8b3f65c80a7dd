// itsph — the time-step rules.
//
// Constant: Δt = dt_fixed.
// Globally adaptive (paper Eqs. 15–19, with the square root of Eq. 20):
//   Δt = min(λ_v h / v_max, λ_f √(h / a_max), λ_c h / c, dt_max)
// The acoustic term λ_c h/c (off when λ_c = 0) keeps an explicit Tait solver stable
// when the fluid is at rest and the first two terms grow without bound.
#pragma once

#include <algorithm>
#include <limits>

#include "core/parallel.hpp"
#include "core/params.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "sph/fluid_state.hpp"
#include "stepping/individual_state.hpp"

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

/// The explicit viscosity's and wall friction's step under DFSPH: λ_ν h / (c max(α, σ)) (their
/// damping rates grow as c max(α, σ) / h: SPHERIC at 110K, σ 0.1, blew up in its first steps at
/// dt_max without it); infinite with λ_ν = 0 or no viscosity and friction. The friction acts
/// only on a particle with boundary neighbours: away from them (`at_boundary` false) the bound is
/// the viscosity's alone, λ_ν h / (c α) (the individual schemes' per-particle steps).
Real viscous_dt(const SimParams& p, bool at_boundary = true);

/// The capped condition step of one particle: min(condition_dt, dt_max, λ_c h/c) (WCSPH),
/// min(condition_dt, dt_max, viscous_dt) (DFSPH).
/// With all particles, min_i of it equals system_dt of the global scheme bit for bit (under
/// DFSPH when a particle is at a boundary: the global step takes the friction's bound always).
Real capped_condition_dt(const SimParams& p, Real v, Real a, bool at_boundary = true);

// ---- Individual time stepping (paper Section V, Algorithm 1) -------------------
class PersistentLists;

/// Line 2, Eq. 22: particle i is active when its step has run out, t_last + Δt_i ≤ t
/// (or always, with force_all_active). Fills `rows` with the active indices; returns their count.
/// With slack > 0, t_last + Δt_i ≤ t + slack: DFSPH's, half the last step, so that a particle is
/// updated at the system time nearest its due time, not at the first after it (sph/dfsph.hpp).
std::size_t select_active(IndividualState& s, Real t, bool force_all, std::vector<Index>& rows, Real slack = 0);

/// Line 9: ρ_i(t) = ρ_last + (t − t_last) dρ/dt_last and p_i(t) of the inactive particles.
template <class Pressure>
void interpolate_inactive_density(FluidState& f, const IndividualState& s, Real t, const Pressure& pressure) {
    parallel_for(f.size(), [&](std::size_t i) {
        if (s.active[i]) return;
        f.rho[i] = s.rho_last[i] + (t - s.t_last[i]) * s.drho_last[i];
        f.p[i] = pressure(f.rho[i]);
    });
}

/// Lines 12–13 for the active rows: Δt'_i, and the current state becomes the last one.
/// (dρ/dt_last is recorded by the Euler step, from the velocities it computes.)
/// `boundary_nbrs`: the rows' boundary lists (a row with none has no wall friction, viscous_dt).
void record_active(IndividualState& s, const FluidState& f, const std::vector<Index>& rows, Real t,
                   const SimParams& p, const NeighborList& boundary_nbrs);
/// Line 13 again for the acceleration of the active rows, once DFSPH's density solve added a^p.
void record_accelerations(IndividualState& s, const FluidState& f, const std::vector<Index>& rows);

/// Line 17: Δt_i = min over i's fluid neighbours j (itself included) of Δt'_j, for every particle.
/// With sleeping_shrink_only (DFSPH) a sleeping particle's Δt_i may shrink, not grow: it was
/// given the acceleration for the step it was updated with.
void compute_individual_dt(IndividualState& s, const PersistentLists& all_neighbors, bool sleeping_shrink_only = false);
/// Eq. 20, Δt_i = min over the neighbours [first, last) of Δt'_j (infinite without any).
inline Real individual_dt_of(const IndividualState& s, const Index* first, const Index* last) {
    Real dt = std::numeric_limits<Real>::infinity();
    for (const Index* j = first; j != last; ++j) dt = std::min(dt, s.condition_dt[*j]);
    return dt;
}

/// Line 17's limiter (Saitoh & Makino 2009): no particle's step more than `ratio` times a
/// neighbour's, over its own list and over the fresh lists of the active — which hold the
/// particles that entered a sleeping particle's support since its last update, so that one
/// whose neighbour's step dropped is woken at the next step. No-op with ratio 0.
void limit_step_ratio(IndividualState& s, const PersistentLists& all_neighbors, const std::vector<Index>& active,
                      Real ratio, std::vector<Real>& scratch);

/// Line 18: Δt = min_i Δt_i.
Real min_individual_dt(const IndividualState& s);

// ---- The binned variant (Scheme::IndividualBinned) -------------------------------
// Time is counted in ticks of dt_max / 2^kTickBits, so that activity is decided in
// exact integer arithmetic; bin b holds the steps dt_max / 2^b, and a particle of bin b
// is updated only at ticks that are multiples of its step (its synchronisation points).
constexpr int kTickBits = 40;  ///< the finest bin: dt_max / 2^40 (5e-3 s / 2^40 ≈ 4.5e-15 s)
inline std::uint64_t bin_ticks(int bin) { return std::uint64_t{1} << (kTickBits - bin); }

/// Line 2 with bins: particle i is active when its due tick has come (due_tick ≤ tick).
std::size_t select_due(IndividualState& s, const BinState& b, std::uint64_t tick, bool force_all,
                       std::vector<Index>& rows);

/// Line 17 with bins, after Δt_i is known for every particle (min over neighbours and
/// moving bodies). Each particle's bin is the largest step dt_max / 2^b ≤ Δt_i, except:
/// an active particle's step grows at most ×2, and only when `tick` is a multiple of the
/// grown step; a sleeping particle's step never grows; and no step exceeds 4× the
/// smallest step of the particle's neighbours. A particle whose bin shrank while asleep
/// is woken at the next multiple of its new step. Δt_i becomes the step of its bin.
void assign_bins(IndividualState& s, BinState& b, const PersistentLists& all_neighbors, std::uint64_t tick, Real dt_max,
                 std::vector<std::uint8_t>& scratch);

/// Line 18 with bins: the earliest due tick (UINT64_MAX without particles).
std::uint64_t next_due_tick(const BinState& b);

}  // namespace itsph
