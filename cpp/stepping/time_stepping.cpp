#include "stepping/time_stepping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "neighbors/persistent_lists.hpp"
#include "core/parallel.hpp"

namespace itsph {

Real condition_dt(const SimParams& p, Real v, Real a) {
    const Real h = p.support();
    Real dt = std::numeric_limits<Real>::infinity();
    if (v > 0) dt = std::min(dt, p.lambda_v * h / v);          // Eq. 15
    if (a > 0) dt = std::min(dt, p.lambda_f * std::sqrt(h / a));  // Eq. 18/20
    return dt;
}

Real viscous_dt(const SimParams& p, bool at_boundary) {
    const Real coefficient = at_boundary ? std::max(p.viscosity, p.boundary_friction) : p.viscosity;
    if (!(p.lambda_nu > 0) || !(coefficient > 0)) return std::numeric_limits<Real>::infinity();
    return p.lambda_nu * p.support() / (coefficient * p.speed_of_sound);
}

Real capped_condition_dt(const SimParams& p, Real v, Real a, bool at_boundary) {
    Real dt = std::min(condition_dt(p, v, a), p.dt_max);
    // The acoustic bound is the weakly compressible solver's: DFSPH's step is bound by the flow,
    // and by its explicit viscosity and wall friction, whose coefficients scale with c.
    if (p.pressure_solver == PressureSolver::Wcsph) {
        if (p.lambda_c > 0) dt = std::min(dt, p.lambda_c * p.support() / p.speed_of_sound);
    } else {
        dt = std::min(dt, viscous_dt(p, at_boundary));
    }
    return dt;
}

namespace {

/// Flag the particles for which due(i) holds (all of them with force_all) and list them in `rows`.
template <class Due>
std::size_t select_rows(IndividualState& s, bool force_all, std::vector<Index>& rows, const Due& due) {
    const std::size_t n = s.size();
    parallel_for(n, [&](std::size_t i) { s.active[i] = force_all || due(i); });
    rows.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (s.active[i]) rows.push_back(static_cast<Index>(i));
    return rows.size();
}

}  // namespace

std::size_t select_active(IndividualState& s, Real t, bool force_all, std::vector<Index>& rows, Real slack) {
    return select_rows(s, force_all, rows, [&](std::size_t i) { return s.t_last[i] + s.individual_dt[i] <= t + slack; });
}

void record_active(IndividualState& s, const FluidState& f, const std::vector<Index>& rows, Real t,
                   const SimParams& p, const NeighborList& boundary_nbrs) {
    parallel_for(rows.size(), [&](std::size_t r) {
        const Index i = rows[r];
        const bool at_boundary = boundary_nbrs.end(r) > boundary_nbrs.begin(r);
        s.condition_dt[i] = capped_condition_dt(p, f.v[i].norm(), f.a[i].norm(), at_boundary);  // line 12
        s.x_last[i] = f.x[i];                                                        // line 13
        s.v_last[i] = f.v[i];
        s.a_last[i] = f.a[i];
        s.rho_last[i] = f.rho[i];
        s.t_last[i] = t;
    });
}

void record_accelerations(IndividualState& s, const FluidState& f, const std::vector<Index>& rows) {
    parallel_for(rows.size(), [&](std::size_t r) { s.a_last[rows[r]] = f.a[rows[r]]; });
}

void limit_step_ratio(IndividualState& s, const PersistentLists& nbrs, const std::vector<Index>& active, Real ratio,
                      std::vector<Real>& limited) {
    if (!(ratio > 0)) return;
    limited.resize(s.size());
    parallel_for(s.size(), [&](std::size_t i) {  // over i's own list (from its last update)
        Real dt = s.individual_dt[i];
        for (const Index* j = nbrs.begin(i); j != nbrs.end(i); ++j) dt = std::min(dt, ratio * s.individual_dt[*j]);
        limited[i] = dt;
    });
    // Over the fresh lists of the active, onto the sleeping (an active particle's own fresh list
    // holds the same pairs: done above): found in parallel, applied serially — a min, the same
    // for any order and thread count.
    std::vector<Index> start(active.size() + 1, 0);
    parallel_for(active.size(), [&](std::size_t r) {
        Index c = 0;
        for (const Index* i = nbrs.begin(active[r]); i != nbrs.end(active[r]); ++i) c += !s.active[*i];
        start[r + 1] = c;
    });
    for (std::size_t r = 0; r < active.size(); ++r) start[r + 1] += start[r];
    std::vector<Index> target(start.back());
    parallel_for(active.size(), [&](std::size_t r) {
        Index k = start[r];
        for (const Index* i = nbrs.begin(active[r]); i != nbrs.end(active[r]); ++i)
            if (!s.active[*i]) target[k++] = *i;
    });
    for (std::size_t r = 0; r < active.size(); ++r) {
        const Real bound = ratio * s.individual_dt[active[r]];
        for (Index k = start[r]; k < start[r + 1]; ++k) limited[target[k]] = std::min(limited[target[k]], bound);
    }
    s.individual_dt.swap(limited);
}

void compute_individual_dt(IndividualState& s, const PersistentLists& nbrs, bool sleeping_shrink_only) {
    parallel_for(s.size(), [&](std::size_t i) {
        const Real dt = individual_dt_of(s, nbrs.begin(i), nbrs.end(i));
        s.individual_dt[i] = sleeping_shrink_only && !s.active[i] ? std::min(dt, s.individual_dt[i]) : dt;
    });
}

Real min_individual_dt(const IndividualState& s) {
    Real dt = std::numeric_limits<Real>::infinity();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(s.size());
#pragma omp parallel for schedule(static) reduction(min : dt)
    for (std::ptrdiff_t i = 0; i < n; ++i) dt = std::min(dt, s.individual_dt[i]);
    return dt;
}

std::size_t select_due(IndividualState& s, const BinState& b, std::uint64_t tick, bool force_all,
                       std::vector<Index>& rows) {
    return select_rows(s, force_all, rows, [&](std::size_t i) { return b.due_tick[i] <= tick; });
}

namespace {

/// The bin of the largest step dt_max / 2^b that is ≤ dt.
int bin_of(Real dt, Real dt_max) {
    int b = 0;
    while (b < kTickBits && std::ldexp(dt_max, -b) > dt) ++b;
    return b;
}

}  // namespace

void assign_bins(IndividualState& f, BinState& bins, const PersistentLists& nbrs, std::uint64_t tick, Real dt_max,
                 std::vector<std::uint8_t>& wanted) {
    const std::size_t n = f.size();
    wanted.resize(n);
    parallel_for(n, [&](std::size_t i) {
        const int old = bins.bin[i];
        int b = std::max(bin_of(f.individual_dt[i], dt_max), f.active[i] ? old - 1 : old);  // grow ≤ ×2, awake
        if (b < old && tick % bin_ticks(b) != 0) b = old;  // grow only at a synchronisation point
        wanted[i] = static_cast<std::uint8_t>(b);
    });
    parallel_for(n, [&](std::size_t i) {
        int b = wanted[i];
        for (const Index* j = nbrs.begin(i); j != nbrs.end(i); ++j) b = std::max(b, wanted[*j] - 2);  // ≤ 4×
        const std::uint64_t step = bin_ticks(b);
        const std::uint64_t next = (tick / step + 1) * step;  // the next synchronisation point of the bin
        bins.due_tick[i] = f.active[i] ? next : std::min(bins.due_tick[i], next);
        bins.bin[i] = static_cast<std::uint8_t>(b);
        f.individual_dt[i] = std::ldexp(dt_max, -b);
    });
}

std::uint64_t next_due_tick(const BinState& b) {
    std::uint64_t t = std::numeric_limits<std::uint64_t>::max();
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(b.due_tick.size());
#pragma omp parallel for schedule(static) reduction(min : t)
    for (std::ptrdiff_t i = 0; i < n; ++i) t = std::min(t, b.due_tick[i]);
    return t;
}

Real system_dt(const SimParams& p, const StateExtrema& e) {
    if (p.scheme == Scheme::Constant) return p.dt_fixed;
    return capped_condition_dt(p, e.v_max, e.a_max);  // Eq. 19
}

}  // namespace itsph
