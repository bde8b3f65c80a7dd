#include "stepping/individual_scheme.hpp"

#include <algorithm>
#include <cmath>

#include "stepping/global_scheme.hpp"
#include "stepping/time_stepping.hpp"
#include "world/world.hpp"

namespace itsph {

IndividualScheme::IndividualScheme(const SimParams& params, const std::vector<Vec3>& x, const std::vector<Vec3>& v)
    : m_force_all(params.force_all_active) {
    m_state.reset(x, v);
}

Real IndividualScheme::step(World& w, Real max_dt) {
    FluidState& f = w.fluid();
    const Real t = w.time();
    const bool dfsph = w.dfsph() != nullptr;
    const bool rates = !w.density_is_state() && !dfsph;  // line 11: WCSPH's summation density sleeps on dρ/dt
    Real dt = 0;
    w.timed(Stage::Grid, [&] {
        w.build_grid();                                                     //    (reorders m_state when due)
        select_active_rows(w);                                              // 2. select active (Eq. 22)
    });
    w.timed(Stage::NeighborLists, [&] { w.find_neighbors(&m_active); });   // 3–4. lists of the active
    w.timed(Stage::DensityPressure, [&] {
        w.compute_density_pressure(&m_active);                              // 5–7. ρ_i(t), p_i(t) of the active
        // 8–9: the sleeping ones' ρ_last + (t − t_last) dρ/dt_last. Under the continuity model
        // stage 7 already advanced every particle's ρ so (its Euler step, like x and v).
        if (rates)
            interpolate_inactive_density(f, m_state, t, [&](Real rho) { return w.constants().pressure(rho); });
        w.compute_body_pressures();                                         //    p_k from the fluid at t
        w.solve_divergence({&m_active, &m_state.active});                   //    DFSPH: ρ, α of the active, and
        if (dfsph) take_impulses(w);                                        //    their divergence solve
    });
    w.timed(Stage::Accelerations, [&] {
        w.compute_accelerations(&m_active, rates ? &m_drho : nullptr);      // 10. dv_i/dt, 11. dρ_i/dt
        if (rates) store_density_rates();                                   //     (continuity: in 25)
        record_active(m_state, f, m_active, t, w.params(), w.boundary_neighbors());  // 12–13. Δt'_i, t_last = t
        w.compute_body_forces();                                            // 14–15. Eq. 12
    });
    w.timed(Stage::TimeStep, [&] {
        update_lists_and_dt(w);                                             // 16. every particle's neighbours,
                                                                            // 17. Δt_i = min_j Δt'_j, limited
        dt = system_step(w, max_dt);                                        // 17–18. bodies; Δt = min_i Δt_i
        w.update_extrema();
    });
    if (dfsph) w.timed(Stage::PressureSolve, [&] {                          //     DFSPH: the density solve of the
        m_horizon.resize(m_active.size());                                  //     active, each over its Δt_i
        for (std::size_t r = 0; r < m_active.size(); ++r) m_horizon[r] = commit_horizon(m_active[r], dt);
        m_remaining.resize(f.size());
        parallel_for(f.size(), [&](std::size_t j) { m_remaining[j] = m_state.active[j] ? Real(0) : time_to_update(j, t, dt); });
        w.solve_pressure(dt, &m_horizon, &m_remaining);
        record_accelerations(m_state, f, m_active);                         // 13. dv_i/dt with a^p
        take_impulses(w);
    });
    w.timed(Stage::RigidBodies, [&] { w.advance_bodies(dt); });            // 19–22. Eqs. 13–14, Bullet
    w.timed(Stage::Integrate, [&] { integrate(w, dt); });                  // 23–26. v, x from the last state
    w.set_active_count(m_active.size());
    return dt;                                                              // 27. t = t + Δt (World::step)
}

Real IndividualScheme::time_to_update(Index j, Real t, Real dt) const {
    return std::max(m_state.t_last[j] + m_state.individual_dt[j] - t, dt);
}

Real IndividualScheme::commit_horizon(Index i, Real dt) {
    if (m_force_all) return dt;
    // A whole number of system steps, no more than Δt_i: with the nearest-time rule of
    // select_active_rows the particle is next updated after exactly that many at this Δt.
    const Real steps = std::max(Real(1), std::floor(m_state.individual_dt[i] / dt));
    return m_state.individual_dt[i] = steps * dt;
}

void IndividualScheme::take_impulses(World& w) {
    const DfsphSolver& solver = *w.dfsph();
    const std::vector<Index>& touched = solver.sleeping_touched();

    FluidState& f = w.fluid();
    const Real t = w.time();
    // An impulse at t on a sleeping particle, in its held motion: v_last + Δv, and x_last moved
    // back by (t − t_last) Δv, so that lines 25–26 give v + Δv and x + (t' − t) Δv from here on.
    parallel_for(touched.size(), [&](std::size_t k) {
        const Index j = touched[k];
        const Vec3 dv = solver.sleeping_impulse(j);
        f.v[j] += dv;
        m_state.v_last[j] += dv;
        m_state.x_last[j] -= (t - m_state.t_last[j]) * dv;
    });
}

void IndividualScheme::select_active_rows(World& w) {
    const Real slack = w.dfsph() ? w.last_report().dt / 2 : 0;  // DFSPH: the nearest system time
    select_active(m_state, w.time(), m_force_all, m_active, slack);
}

Real IndividualScheme::system_step(World& w, Real max_dt) {
    w.wake_near_bodies(m_state.individual_dt);  // line 17 with moving boundary neighbours
    const Real dt = std::min({min_individual_dt(m_state), w.params().dt_max, w.body_cfl_dt()});  // line 18 (Eq. 21)
    // DFSPH, as the global scheme: no sliver step before an output or probe time (sph/dfsph.hpp)
    return w.dfsph() ? landing_dt(dt, max_dt) : std::min(dt, max_dt);
}

void IndividualScheme::update_lists_and_dt(World& w) {
    if (m_all_lists_valid) {
        m_all_nbrs.replace_rows(m_active, w.fluid_neighbors());  // the active rows, in place
    } else {
        NeighborList all;
        w.find_fluid_neighbors(nullptr, all);
        m_all_nbrs.assign(all);
        m_all_lists_valid = true;
    }
    compute_individual_dt(m_state, m_all_nbrs, /*sleeping_shrink_only=*/w.dfsph() != nullptr);
    limit_step_ratio(m_state, m_all_nbrs, m_active, w.params().step_ratio, m_scratch);
}

void IndividualScheme::integrate(World& w, Real dt) {
    FluidState& f = w.fluid();
    IndividualState& s = m_state;
    const Real t = w.time();
    const bool continuity = w.density_is_state();
    auto dt_of = [&](std::size_t i) { return (t - s.t_last[i]) + dt; };  // line 24: Δt' = t + Δt − t_last (Δt when active)
    parallel_for(f.size(), [&](std::size_t i) { f.v[i] = s.v_last[i] + dt_of(i) * s.a_last[i]; });  // line 25, Eq. 23
    // Under the continuity model line 11's dρ_i/dt of the active comes here, from the velocities
    // just updated (the symplectic order, sph/density_model.hpp): the rate of the coming interval.
    if (continuity) record_density_rates(w);
    w.integrate(dt, [&](std::size_t i) {
        const Real dt_i = dt_of(i);
        f.x[i] = s.x_last[i] + dt_i * f.v[i];        // line 26, Eq. 24
        if (continuity) f.rho[i] = s.rho_last[i] + dt_i * s.drho_last[i];  // Eq. 1 (line 9's extrapolation)
    }, [&](std::size_t i) {  // put back on a wall by the guard: restart from there
        s.x_last[i] = f.x[i];
        s.v_last[i] = f.v[i];
        s.rho_last[i] = f.rho[i];
        restart(i, t + dt);
    });
}

void IndividualScheme::record_density_rates(World& w) {
    w.compute_density_rates(&m_active, m_drho);
    store_density_rates();
}

void IndividualScheme::store_density_rates() {
    parallel_for(m_active.size(), [&](std::size_t r) { m_state.drho_last[m_active[r]] = m_drho[r]; });
}

void IndividualScheme::restart(std::size_t i, Real t_next) {
    m_state.t_last[i] = t_next;
    m_state.individual_dt[i] = 0;
}

void IndividualScheme::permute(const std::vector<Index>& order) {
    IndividualState::for_each_field(m_state, [&](const FieldInfo&, auto& array) { permute_array(array, order); });
    m_all_lists_valid = false;  // the lists hold the old indices: every particle is searched again
}

void IndividualScheme::keep(const std::vector<Index>& kept) {
    IndividualState::for_each_field(m_state, [&](const FieldInfo&, auto& array) { permute_array(array, kept); });
    // The sleeping particles keep the lists of their last update (line 16), less the ones taken out.
    if (m_all_lists_valid) m_all_nbrs.keep(kept);
}

std::size_t IndividualScheme::neighbor_bytes() const { return m_all_nbrs.bytes(); }

void IndividualScheme::save(FieldSet& out) const {
    save_fields(m_state, out);
    NeighborList csr;
    if (m_all_lists_valid) csr = m_all_nbrs.to_csr();
    out.push_back(NamedField{"lists_valid", std::vector<std::uint8_t>{m_all_lists_valid}, true});
    out.push_back(NamedField{"nbr_offsets", m_all_lists_valid ? std::move(csr.offsets) : std::vector<Index>{}});
    out.push_back(NamedField{"nbr_indices", m_all_lists_valid ? std::move(csr.indices) : std::vector<Index>{}});
}

void IndividualScheme::check(const FieldSet& in, std::size_t n) const {
    check_fields(m_state, in, n);
    const auto& valid = field_of<std::uint8_t>(in, "lists_valid");
    check_rows(valid, 1, "lists_valid");
    if (!valid[0]) return;
    const auto& offsets = field_of<Index>(in, "nbr_offsets");
    const auto& indices = field_of<Index>(in, "nbr_indices");
    check_rows(offsets, n + 1, "nbr_offsets");
    if (offsets[0] != 0 || offsets[n] != indices.size())
        bad_field("nbr_offsets", "must start at 0 and end at the length of nbr_indices (" + std::to_string(indices.size()) + ")");
    for (std::size_t r = 0; r < n; ++r)
        if (offsets[r + 1] < offsets[r]) bad_field("nbr_offsets", "must not decrease, row " + std::to_string(r + 1) + " does");
    for (std::size_t k = 0; k < indices.size(); ++k)
        if (indices[k] >= n)
            bad_field("nbr_indices", "must be < " + std::to_string(n) + ", entry " + std::to_string(k) + " is " +
                                         std::to_string(indices[k]));
}

void IndividualScheme::restore(const FieldSet& in) {
    restore_fields(m_state, in);
    m_all_lists_valid = field_of<std::uint8_t>(in, "lists_valid")[0] != 0;
    m_all_nbrs = PersistentLists{};
    if (m_all_lists_valid) {
        NeighborList csr;
        csr.offsets = field_of<Index>(in, "nbr_offsets");
        csr.indices = field_of<Index>(in, "nbr_indices");
        m_all_nbrs.assign(csr);
    }
}

}  // namespace itsph
