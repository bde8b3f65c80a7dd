// itsph — the mutable state of the fluid particles, one contiguous array per field.
#pragma once

#include "core/types.hpp"

namespace itsph {

struct FluidState {
    std::vector<Vec3> x;    ///< position [m], (N,)
    std::vector<Vec3> v;    ///< velocity [m/s], (N,)
    std::vector<Vec3> a;    ///< acceleration of the last force evaluation [m/s^2], (N,)
    std::vector<Real> rho;  ///< density [kg/m^3], (N,)
    std::vector<Real> p;    ///< pressure [Pa], (N,)
    std::vector<Index> id;  ///< stable particle id, unchanged by reordering, (N,)

    // Individual time stepping (paper Section V), allocated by enable_individual():
    // the state at each particle's last update, and its steps.
    std::vector<Vec3> x_last;        ///< x(t_last) [m], (N,)
    std::vector<Vec3> v_last;        ///< v(t_last) [m/s], (N,)
    std::vector<Vec3> a_last;        ///< dv/dt(t_last) [m/s^2], (N,)
    std::vector<Real> rho_last;      ///< ρ(t_last) [kg/m^3], (N,)
    std::vector<Real> drho_last;     ///< dρ/dt(t_last), Eq. 1 [kg/m^3/s], (N,)
    std::vector<Real> t_last;        ///< time of the last update t_i^last [s], (N,)
    std::vector<Real> condition_dt;  ///< Δt'_i, Eq. 20 terms of the particle itself [s], (N,)
    std::vector<Real> individual_dt; ///< Δt_i = min over neighbours j of Δt'_j, Eq. 20 [s], (N,)
    std::vector<std::uint8_t> active;  ///< 1 when updated in the current step, Eq. 22, (N,)
    // The binned variant only (enable_individual(true)): steps dt_max / 2^bin, times in ticks.
    std::vector<std::uint8_t> bin;        ///< step level: Δt_i = dt_max / 2^bin, (N,)
    std::vector<std::uint64_t> due_tick;  ///< the tick at which the particle is next updated, (N,)

    std::size_t size() const { return x.size(); }
    bool empty() const { return x.empty(); }
    void resize(std::size_t n);
    /// Allocate the individual-stepping state: last state = current, t_last = 0, Δt_i = 0
    /// (so that every particle is active in the first step).
    void enable_individual(bool binned = false);
    /// Reorder every array: new slot s holds the particle that was at order[s].
    void permute(const std::vector<Index>& order);
};

}  // namespace itsph
