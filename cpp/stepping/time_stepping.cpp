#include "stepping/time_stepping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/fluid_state.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "core/parallel.hpp"

namespace itsph {

Real condition_dt(const SimParams& p, Real v, Real a) {
    const Real h = p.support();
    Real dt = std::numeric_limits<Real>::infinity();
    if (v > 0) dt = std::min(dt, p.lambda_v * h / v);          // Eq. 15
    if (a > 0) dt = std::min(dt, p.lambda_f * std::sqrt(h / a));  // Eq. 18/20
    return dt;
}

Real capped_condition_dt(const SimParams& p, Real v, Real a) {
    Real dt = std::min(condition_dt(p, v, a), p.dt_max);
    if (p.lambda_c > 0) dt = std::min(dt, p.lambda_c * p.support() / p.speed_of_sound);
    return dt;
}

namespace {

/// Flag the particles for which due(i) holds (all of them with force_all) and list them in `rows`.
template <class Due>
std::size_t select_rows(FluidState& f, bool force_all, std::vector<Index>& rows, const Due& due) {
    const std::size_t n = f.size();
    parallel_for(n, [&](std::size_t i) { f.active[i] = force_all || due(i); });
    rows.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (f.active[i]) rows.push_back(static_cast<Index>(i));
    return rows.size();
}

}  // namespace

std::size_t select_active(FluidState& f, Real t, bool force_all, std::vector<Index>& rows) {
    return select_rows(f, force_all, rows, [&](std::size_t i) { return f.t_last[i] + f.individual_dt[i] <= t; });
}

void record_active(FluidState& f, const std::vector<Index>& rows, const std::vector<Real>& drho, Real t,
                   const SimParams& p) {
    parallel_for(rows.size(), [&](std::size_t r) {
        const Index i = rows[r];
        f.condition_dt[i] = capped_condition_dt(p, f.v[i].norm(), f.a[i].norm());  // line 12
        f.x_last[i] = f.x[i];                                                        // line 13
        f.v_last[i] = f.v[i];
        f.a_last[i] = f.a[i];
        f.rho_last[i] = f.rho[i];
        f.drho_last[i] = drho[r];
        f.t_last[i] = t;
    });
}

void compute_individual_dt(FluidState& f, const NeighborList& nbrs) {
    parallel_for(f.size(), [&](std::size_t i) {
        Real dt = std::numeric_limits<Real>::infinity();
        for (Index n = nbrs.begin(i); n < nbrs.end(i); ++n) dt = std::min(dt, f.condition_dt[nbrs.indices[n]]);
        f.individual_dt[i] = dt;
    });
}

Real min_individual_dt(const FluidState& f) {
    Real dt = std::numeric_limits<Real>::infinity();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(f.size());
#pragma omp parallel for schedule(static) reduction(min : dt)
    for (std::ptrdiff_t i = 0; i < n; ++i) dt = std::min(dt, f.individual_dt[i]);
    return dt;
}

std::size_t select_due(FluidState& f, std::uint64_t tick, bool force_all, std::vector<Index>& rows) {
    return select_rows(f, force_all, rows, [&](std::size_t i) { return f.due_tick[i] <= tick; });
}

namespace {

/// The bin of the largest step dt_max / 2^b that is ≤ dt.
int bin_of(Real dt, Real dt_max) {
    int b = 0;
    while (b < kTickBits && std::ldexp(dt_max, -b) > dt) ++b;
    return b;
}

}  // namespace

void assign_bins(FluidState& f, const NeighborList& nbrs, std::uint64_t tick, Real dt_max,
                 std::vector<std::uint8_t>& wanted) {
    const std::size_t n = f.size();
    wanted.resize(n);
    parallel_for(n, [&](std::size_t i) {
        const int old = f.bin[i];
        int b = std::max(bin_of(f.individual_dt[i], dt_max), f.active[i] ? old - 1 : old);  // grow ≤ ×2, awake
        if (b < old && tick % bin_ticks(b) != 0) b = old;  // grow only at a synchronisation point
        wanted[i] = static_cast<std::uint8_t>(b);
    });
    parallel_for(n, [&](std::size_t i) {
        int b = wanted[i];
        for (Index k = nbrs.begin(i); k < nbrs.end(i); ++k) b = std::max(b, wanted[nbrs.indices[k]] - 2);  // ≤ 4×
        const std::uint64_t step = bin_ticks(b);
        const std::uint64_t next = (tick / step + 1) * step;  // the next synchronisation point of the bin
        f.due_tick[i] = f.active[i] ? next : std::min(f.due_tick[i], next);
        f.bin[i] = static_cast<std::uint8_t>(b);
        f.individual_dt[i] = std::ldexp(dt_max, -b);
    });
}

std::uint64_t next_due_tick(const FluidState& f) {
    std::uint64_t t = std::numeric_limits<std::uint64_t>::max();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(f.size());
#pragma omp parallel for schedule(static) reduction(min : t)
    for (std::ptrdiff_t i = 0; i < n; ++i) t = std::min(t, f.due_tick[i]);
    return t;
}

Real system_dt(const SimParams& p, const StateExtrema& e) {
    if (p.scheme == Scheme::Constant) return p.dt_fixed;
    return capped_condition_dt(p, e.v_max, e.a_max);  // Eq. 19
}

}  // namespace itsph
