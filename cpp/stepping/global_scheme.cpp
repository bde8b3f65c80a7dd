#include "stepping/global_scheme.hpp"

#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "world/world.hpp"

namespace itsph {

Real GlobalScheme::step(World& w, Real max_dt) {
    Real dt = 0;
    w.timed(Stage::Grid, [&] { w.build_grid(); });                     // 1. grid, counting sort in Z-order
    w.timed(Stage::NeighborLists, [&] { w.find_neighbors(nullptr); });  // 2. fluid, boundary, body neighbours
    w.timed(Stage::DensityPressure, [&] {                              // 3. ρ (Eq. 9), p (Tait), p_k;
        w.compute_density_pressure(nullptr);                           //    DFSPH: α, the divergence solve
        w.compute_body_pressures();
        w.solve_divergence();
    });
    w.timed(Stage::Accelerations, [&] {                                // 4. dv/dt (Eqs. 5, 10, 11), Eq. 12
        w.compute_accelerations(nullptr);                              //    (DFSPH: the non-pressure part)
        w.compute_body_forces();
    });
    w.timed(Stage::TimeStep, [&] {                                     // 5. Δt (constant or Eq. 19)
        w.update_extrema();
        const bool fit = w.dfsph() && w.params().scheme == Scheme::Global;  // DFSPH's adaptive step
        dt = fit ? landing_dt(choose_dt(w, std::numeric_limits<Real>::infinity()), max_dt) : choose_dt(w, max_dt);
    });
    w.timed(Stage::PressureSolve, [&] { w.solve_pressure(dt); });      // 6. DFSPH: the density solve
    w.timed(Stage::RigidBodies, [&] { w.advance_bodies(dt); });         // 7. Eqs. 13–14, Bullet by Δt
    w.timed(Stage::Integrate, [&] {                                    // 8. v, ρ, x (Eqs. 23, 1, 24; Δt' = Δt)
        FluidState& f = w.fluid();
        parallel_for(f.size(), [&](std::size_t i) { f.v[i] += dt * f.a[i]; });  // Eq. 23
        const bool continuity = w.density_is_state();
        if (continuity) w.compute_density_rates(nullptr, m_drho);  // Eq. 1 with v(t + Δt): symplectic
        w.integrate(dt, [&](std::size_t i) {
            if (continuity) f.rho[i] += dt * m_drho[i];  // Eq. 1, continuity model
            f.x[i] += dt * f.v[i];                       // Eq. 24
        }, [](std::size_t) {});
    });
    w.set_active_count(w.fluid().size());
    return dt;
}

Real landing_dt(Real dt, Real max_dt) {
    if (max_dt <= dt) return max_dt;
    if (!std::isfinite(max_dt)) return dt;
    const Real steps = std::ceil(max_dt / dt - Real(0.25));  // n equal steps to the landing, each ≤ 1.25 dt
    return steps <= 1 ? max_dt : dt < max_dt / steps ? dt : max_dt / steps;
}

Real GlobalScheme::choose_dt(World& w, Real max_dt) const {
    const Real dt = std::min(system_dt(w.params(), w.last_report().extrema), w.body_cfl_dt());  // Eq. 19, Eq. 15
    return std::min(dt, max_dt);
}

}  // namespace itsph
