#include "stepping/individual_binned_scheme.hpp"

#include <algorithm>

#include "stepping/time_stepping.hpp"
#include "world/world.hpp"

namespace itsph {

IndividualBinnedScheme::IndividualBinnedScheme(const SimParams& params, const std::vector<Vec3>& x,
                                               const std::vector<Vec3>& v)
    : IndividualScheme(params, x, v), m_dt_max(params.dt_max) {
    m_bins.reset(x.size());
}

void IndividualBinnedScheme::select_active_rows(World&) {
    select_due(m_state, m_bins, m_tick, m_force_all, m_active);
}

Real IndividualBinnedScheme::system_step(World& w, Real max_dt) {
    w.wake_near_bodies(m_state.individual_dt);                                  // line 17, moving neighbours
    assign_bins(m_state, m_bins, m_all_nbrs, m_tick, m_dt_max, m_bin_scratch);  // line 17, bins
    max_dt = std::min(max_dt, w.body_cfl_dt());
    // Line 18: up to the earliest due tick (at most one dt_max), or to max_dt, to the nearest tick.
    std::uint64_t next = std::min(next_due_tick(m_bins), m_tick + bin_ticks(0));
    const Real tau = tick_seconds();
    if (max_dt < static_cast<Real>(next - m_tick) * tau)
        next = m_tick + std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(max_dt / tau)));
    m_next_tick = next;
    return static_cast<Real>(next - m_tick) * tau;
}

Real IndividualBinnedScheme::commit_horizon(Index i, Real dt) {
    return m_force_all ? dt : static_cast<Real>(m_bins.due_tick[i] - m_tick) * tick_seconds();  // to its next update
}

Real IndividualBinnedScheme::time_to_update(Index j, Real, Real) const {
    return static_cast<Real>(m_bins.due_tick[j] - m_tick) * tick_seconds();
}

Real IndividualBinnedScheme::advance_clock(Real, Real) {
    m_tick = m_next_tick;  // time counts ticks: no rounding drift, exact activity
    return static_cast<Real>(m_tick) * tick_seconds();
}

void IndividualBinnedScheme::restart(std::size_t i, Real t_next) {
    IndividualScheme::restart(i, t_next);
    m_bins.due_tick[i] = 0;
}

void IndividualBinnedScheme::permute(const std::vector<Index>& order) {
    IndividualScheme::permute(order);
    BinState::for_each_field(m_bins, [&](const FieldInfo&, auto& array) { permute_array(array, order); });
}

void IndividualBinnedScheme::keep(const std::vector<Index>& kept) {
    IndividualScheme::keep(kept);
    BinState::for_each_field(m_bins, [&](const FieldInfo&, auto& array) { permute_array(array, kept); });
}

void IndividualBinnedScheme::save(FieldSet& out) const {
    IndividualScheme::save(out);
    save_fields(m_bins, out);
    out.push_back(NamedField{"tick", std::vector<std::uint64_t>{m_tick}, true});
}

void IndividualBinnedScheme::check(const FieldSet& in, std::size_t n) const {
    IndividualScheme::check(in, n);
    check_fields(m_bins, in, n);
    const auto& bin = field_of<std::uint8_t>(in, "bin");
    for (std::size_t i = 0; i < bin.size(); ++i)
        if (bin[i] > kTickBits)
            bad_field("bin", "must be <= " + std::to_string(kTickBits) + ", row " + std::to_string(i) + " is " +
                                 std::to_string(bin[i]));
    check_rows(field_of<std::uint64_t>(in, "tick"), 1, "tick");
}

void IndividualBinnedScheme::restore(const FieldSet& in) {
    IndividualScheme::restore(in);
    restore_fields(m_bins, in);
    m_tick = m_next_tick = field_of<std::uint64_t>(in, "tick")[0];
}

}  // namespace itsph
