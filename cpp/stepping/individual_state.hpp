// itsph — the per-particle state of individual time stepping (paper Section V).
//
// Owned by the individual schemes (stepping/individual_scheme.hpp), not by the fluid:
// the state of each particle at its last update, and its steps. Fields are listed
// once, in for_each_field (reordering and checkpoints iterate it).
#pragma once

#include "core/fields.hpp"

namespace itsph {

struct IndividualState {
    std::vector<Vec3> x_last;        ///< x(t_last) [m], (N,)
    std::vector<Vec3> v_last;        ///< v(t_last) [m/s], (N,)
    std::vector<Vec3> a_last;        ///< dv/dt(t_last) [m/s^2], (N,)
    std::vector<Real> rho_last;      ///< ρ(t_last) [kg/m^3], (N,)
    std::vector<Real> drho_last;     ///< dρ/dt(t_last), Eq. 1 [kg/m^3/s], (N,)
    std::vector<Real> t_last;        ///< time of the last update t_i^last [s], (N,)
    std::vector<Real> condition_dt;  ///< Δt'_i, Eq. 20 terms of the particle itself [s], (N,)
    std::vector<Real> individual_dt; ///< Δt_i = min over neighbours j of Δt'_j, Eq. 20 [s], (N,)
    std::vector<std::uint8_t> active;  ///< 1 when updated in the current step, Eq. 22, (N,)

    template <class Self, class F>
    static void for_each_field(Self& s, F&& f) {
        f(FieldInfo{"x_last", nullptr}, s.x_last), f(FieldInfo{"v_last", nullptr}, s.v_last);
        f(FieldInfo{"a_last", nullptr}, s.a_last), f(FieldInfo{"rho_last", nullptr}, s.rho_last);
        f(FieldInfo{"drho_last", nullptr}, s.drho_last), f(FieldInfo{"t_last", nullptr}, s.t_last);
        f(FieldInfo{"condition_dt", nullptr}, s.condition_dt);
        f(FieldInfo{"individual_dt", "individual_dt"}, s.individual_dt), f(FieldInfo{"active", "active"}, s.active);
    }

    std::size_t size() const { return t_last.size(); }
    /// Last state = current (x, v), t_last = 0, Δt_i = 0: every particle is active in the first step.
    void reset(const std::vector<Vec3>& x, const std::vector<Vec3>& v) {
        const std::size_t n = x.size();
        x_last = x;
        v_last = v;
        a_last.assign(n, Vec3::Zero());
        rho_last.assign(n, 0);
        drho_last.assign(n, 0);
        t_last.assign(n, 0);
        condition_dt.assign(n, 0);
        individual_dt.assign(n, 0);
        active.assign(n, 1);
    }
};

/// The binned variant's addition: steps dt_max / 2^bin, times in ticks.
struct BinState {
    std::vector<std::uint8_t> bin;        ///< step level: Δt_i = dt_max / 2^bin, (N,)
    std::vector<std::uint64_t> due_tick;  ///< the tick at which the particle is next updated, (N,)

    template <class Self, class F>
    static void for_each_field(Self& s, F&& f) {
        f(FieldInfo{"bin", nullptr}, s.bin), f(FieldInfo{"due_tick", nullptr}, s.due_tick);
    }
    void reset(std::size_t n) {
        bin.assign(n, 0);
        due_tick.assign(n, 0);
    }
};

}  // namespace itsph
