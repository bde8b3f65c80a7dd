#include "sph/dfsph.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace itsph {

namespace {
constexpr Real kOmega = 0.5;            ///< Jacobi relaxation (SPlisHSPlasH's)
constexpr Index kMinNeighbors = 20;     ///< fewer fluid neighbours: no divergence source (SPlisHSPlasH's)
/// The first iteration (counted from 0) Chebyshev's weights act on: the first two are plain, so
/// that a solve the warm start leaves nearly converged (2 iterations, the minimum) is not pushed
/// past its solution. Measured on dam-break-obstacle at 15K to 2 s (density / divergence
/// iterations a step): from the second, 4.17 / 1.40; from the third, 3.89 / 1.16; from the
/// fourth, 4.17 / 1.04; plain, 5.48 / 1.06. At 32K to 0.5 s from the third 5.67 / 1.02 against
/// 10.33 / 1.03 plain.
constexpr std::uint32_t kChebyshevStart = 2;
constexpr Index kNone = std::numeric_limits<Index>::max();
}  // namespace

DfsphSolver::DfsphSolver(const SimParams& params, const WcsphConstants& constants)
    : m_mass(constants.mass), m_rest_density(constants.rest_density), m_params(params), m_constants(constants) {}

void DfsphSolver::resize(std::size_t n) {
    for_each_state(*this, [&](const char*, std::vector<Real>& a) { a.resize(n, 0); });
}

void DfsphSolver::permute(const std::vector<Index>& order) {
    for_each_state(*this, [&](const char*, std::vector<Real>& a) { permute_array(a, order); });
}

void DfsphSolver::save(FieldSet& out) const {
    for_each_state(*this, [&](const char* name, const std::vector<Real>& a) { out.push_back(NamedField{name, a}); });
}

void DfsphSolver::check(const FieldSet& in, std::size_t particles) const {
    for_each_state(*this, [&](const char* name, const std::vector<Real>&) {
        const auto& a = field_of<Real>(in, name);
        check_rows(a, particles, name);
        check_finite(a, name);
    });
}

void DfsphSolver::restore(const FieldSet& in) {
    for_each_state(*this, [&](const char* name, std::vector<Real>& a) { a = field_of<Real>(in, name); });
}

void DfsphSolver::compute_factors(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                                  const NeighborList& boundary_nbrs, const SolveRows& rows) {
    const std::size_t n = fluid.size();
    m_rows = rows;
    m_count = rows.rows ? rows.rows->size() : n;
    if (fluid_nbrs.rows() != m_count || boundary_nbrs.rows() != m_count)
        throw std::logic_error("DFSPH needs the lists of every row it solves");
    resize(n);
    const SmoothingKernel& W = m_constants.kernel;
    m_grad.resize(fluid_nbrs.indices.size());
    m_bgrad.resize(boundary_nbrs.indices.size());
    m_d.resize(m_count), m_b.resize(m_count), m_diag.resize(m_count), m_rho2.resize(m_count), m_rate.resize(m_count);
    const Real m = m_mass;
    parallel_for_dynamic(m_count, 512, [&](std::size_t r) {
        const Index i = particle(r);
        const Vec3 xi = fluid.x[i];
        Real sum_w = 0, boundary_w = 0;
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e) {
            const Vec3 xij = xi - fluid.x[fluid_nbrs.indices[e]];
            const auto [w, f] = W.w_and_grad_factor(xij.squaredNorm());
            sum_w += w;
            m_grad[e] = stored(xij * f);
        }
        for (Index e = boundary_nbrs.begin(r); e < boundary_nbrs.end(r); ++e) {
            const Index k = boundary_nbrs.indices[e];
            const Vec3 xik = xi - boundary.x[k];
            const auto [w, f] = W.w_and_grad_factor(xik.squaredNorm());
            boundary_w += boundary.psi[k] * w;
            m_bgrad[e] = stored(boundary.psi[k] * (xik * f));
        }
        // The sums over the stored gradients, read back (GCC 12 carried the unrounded doubles of
        // a packed pair into sums beside the store), so that D, B, the diagonal and the pair terms
        // are one operator's; and Dρ/Dt of the velocities now, the divergence solve's source
        // (density_rates' sums, in its order: the same bits, one pass over the pairs fewer)
        Vec3 sum_grad = Vec3::Zero();
        Real sum_sq = 0, fluid_rate = 0, boundary_rate = 0;
        const Vec3 vi = fluid.v[i];
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e) {
            const Vec3 g = widened(m_grad[e]);
            sum_grad += g;
            sum_sq += g.squaredNorm();
            fluid_rate += (vi - fluid.v[fluid_nbrs.indices[e]]).dot(g);
        }
        Vec3 b = Vec3::Zero(), bk = Vec3::Zero();  // Σ_k Ψ_k ∇W_ik, and each term times its k_b
        for (Index e = boundary_nbrs.begin(r); e < boundary_nbrs.end(r); ++e) {
            const Index k = boundary_nbrs.indices[e];
            const Vec3 g = widened(m_bgrad[e]);
            b += g;
            bk += (k < boundary.static_count ? kDfsphBoundaryFactor : kDfsphBodyFactor) * g;
            boundary_rate += (vi - boundary.v[k]).dot(g);
        }
        m_rate[r] = m * fluid_rate + boundary_rate;  // Eq. 1
        // Eq. 9 in the same pass, with the sums in the order of compute_density_pressure (the same bits)
        fluid.rho[i] = m * sum_w + boundary_w;
        const Vec3 d = m * sum_grad + b;
        m_d[r] = d;
        m_b[r] = bk;
        m_diag[r] = (m * sum_grad + bk).dot(d) + m * m * sum_sq;  // −A_ii / τ
        m_rho2[r] = fluid.rho[i] * fluid.rho[i];
    });
    find_touched(fluid_nbrs, n);
}

void DfsphSolver::find_touched(const NeighborList& fluid_nbrs, std::size_t n) {
    m_touched.clear(), m_touch_row.clear(), m_touch_entry.clear();
    m_touch_offsets.assign(1, 0);
    if (!m_rows.rows) return;
    const std::vector<std::uint8_t>& active = *m_rows.active;
    // The rows' entries of sleeping neighbours, in row order: counted and listed in parallel ...
    std::vector<Index> start(m_count + 1, 0);
    parallel_for(m_count, [&](std::size_t r) {
        Index c = 0;
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e) c += !active[fluid_nbrs.indices[e]];
        start[r + 1] = c;
    });
    for (std::size_t r = 0; r < m_count; ++r) start[r + 1] += start[r];
    std::vector<Index> pair_row(start[m_count]), pair_entry(start[m_count]);
    parallel_for(m_count, [&](std::size_t r) {
        Index k = start[r];
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e)
            if (!active[fluid_nbrs.indices[e]]) pair_row[k] = static_cast<Index>(r), pair_entry[k++] = e;
    });
    // ... then grouped by sleeping particle, serially over those pairs only (the same for any
    // thread count; each group in row order)
    m_touch_slot.assign(n, kNone);
    std::vector<Index> count;
    for (const Index e : pair_entry) {
        const Index j = fluid_nbrs.indices[e];
        if (m_touch_slot[j] == kNone) {
            m_touch_slot[j] = static_cast<Index>(m_touched.size());
            m_touched.push_back(j);
            count.push_back(0);
        }
        ++count[m_touch_slot[j]];
    }
    for (const Index c : count) m_touch_offsets.push_back(m_touch_offsets.back() + c);
    m_touch_row.resize(pair_entry.size()), m_touch_entry.resize(pair_entry.size());
    std::vector<Index> fill(m_touch_offsets.begin(), m_touch_offsets.end() - 1);
    for (std::size_t k = 0; k < pair_entry.size(); ++k) {
        const Index slot = fill[m_touch_slot[fluid_nbrs.indices[pair_entry[k]]]]++;
        m_touch_row[slot] = pair_row[k];
        m_touch_entry[slot] = pair_entry[k];
    }
}

Vec3 DfsphSolver::response(std::size_t t) const {
    Vec3 sum = Vec3::Zero();
    for (Index k = m_touch_offsets[t]; k < m_touch_offsets[t + 1]; ++k) {
        const Index i = particle(m_touch_row[k]);
        sum += (m_pi[i] - m_pi0[i]) * widened(m_grad[m_touch_entry[k]]);  // −Δπ_i ∇W_ji = Δπ_i ∇W_ij
    }
    return (m_remaining ? (*m_remaining)[m_touched[t]] : Real(1)) * (m_mass * sum);
}

template <class Velocity>
void DfsphSolver::density_rates(const Velocity& velocity, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                                const NeighborList& boundary_nbrs) {
    m_rate.resize(m_count);
    parallel_for_dynamic(m_count, 512, [&](std::size_t r) {
        const Vec3 vi = velocity(r, particle(r));
        Real fluid_sum = 0, boundary_sum = 0;
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e)
            fluid_sum += (vi - velocity(r, fluid_nbrs.indices[e])).dot(widened(m_grad[e]));
        for (Index e = boundary_nbrs.begin(r); e < boundary_nbrs.end(r); ++e)
            boundary_sum += (vi - boundary.v[boundary_nbrs.indices[e]]).dot(widened(m_bgrad[e]));
        m_rate[r] = m_mass * fluid_sum + boundary_sum;  // Eq. 1
    });
}

void DfsphSolver::pressure_accelerations(const NeighborList& fluid_nbrs) {
    parallel_for_dynamic(m_count, 512, [&](std::size_t r) {
        const Index i = particle(r);
        const Real pi = m_pi[i];
        Vec3 sum = Vec3::Zero();
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e)
            sum += (pi + m_pi[fluid_nbrs.indices[e]]) * widened(m_grad[e]);
        m_ap[i] = -m_mass * sum - pi * m_b[r];  // Eqs. 5 and 10, each boundary term with its k_b
    });
    // The sleeping neighbours' answer to the active particles' π (their own π is held): an impulse
    parallel_for(m_touched.size(), [&](std::size_t t) { m_ap[m_touched[t]] = response(t); });
}

void DfsphSolver::start_solve(std::size_t n) {
    m_pi.resize(n);
    if (m_rows.rows) std::fill(m_ap.begin(), m_ap.end(), Vec3::Zero());
    m_ap.resize(n, Vec3::Zero());
    m_source.resize(m_count), m_tau.resize(m_count), m_step.resize(m_count), m_error.resize(m_count);
    m_pi0.resize(n);
    m_diag_sleeping.assign(m_count, 0);
}

void DfsphSolver::sleeping_diagonal(const NeighborList& fluid_nbrs) {
    if (!m_rows.rows) return;
    const std::vector<std::uint8_t>& active = *m_rows.active;
    // A sleeping j answers π_i by the impulse T_j m π_i ∇W_ij, Δv_j / h_i over row i's step:
    // the iterations read its m_ap through ĝ = ∇W_ij / h_i, stored as a gradient is (row_grad: no
    // branch in their pair loop), and its part of the diagonal is m² T_j ĝ·∇W_ij (1 · |∇W_ij|² in
    // compute_factors' sum). ĝ is read back for that (as in compute_factors: GCC 12 kept the
    // unrounded doubles beside a store), so the diagonal is the operator's.
    m_row_grad.resize(m_grad.size());
    parallel_for(m_count, [&](std::size_t r) {
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e)
            m_row_grad[e] = active[fluid_nbrs.indices[e]] ? m_grad[e] : stored(widened(m_grad[e]) / m_step[r]);
        Real extra = 0;
        for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e) {
            const Index j = fluid_nbrs.indices[e];
            if (active[j]) continue;
            const Vec3 g = widened(m_grad[e]);
            const Real remaining = m_remaining ? (*m_remaining)[j] : Real(1);
            extra += remaining * widened(m_row_grad[e]).dot(g) - g.squaredNorm();
        }
        m_diag_sleeping[r] = m_mass * m_mass * extra;
    });
}

SolveReport DfsphSolver::iterate(const NeighborList& fluid_nbrs, Real tolerance, int min_iterations,
                                 int max_iterations, Real chebyshev, std::vector<Real>& last_error,
                                 const std::vector<Grad3>& row_grad, const std::vector<std::uint8_t>* fixed) {
    SolveReport report;
    Real average = 0;
    // The stopping rule averages over the fluid, as under the global schemes: a sleeping particle
    // counts with the error its last solve left it at (counting it as 0 would loosen the
    // tolerance by the sleeping fraction, leaving it out tighten it). For consistency with the
    // global scheme, not for speed: SPHERIC at 15K took 4.36 density iterations a step with it,
    // 4.24 averaging over the active rows only, 2.12 under global.
    const std::size_t n = last_error.size();
    const std::vector<std::uint8_t>* active = m_rows.active;
    const Real sleeping = m_rows.rows ? ordered_sum(n, [&](std::size_t j) { return (*active)[j] ? Real(0) : last_error[j]; })
                                      : Real(0);
    // Chebyshev's weight ω_k of iteration k (1: plain Jacobi, before kChebyshevStart)
    const Real rho2 = chebyshev * chebyshev;
    Real weight = 1;
    m_pi_prev.resize(m_count);
    while (static_cast<int>(report.iterations) < max_iterations) {
        if (rho2 > 0 && report.iterations >= kChebyshevStart)
            weight = report.iterations == kChebyshevStart ? 2 / (2 - rho2) : 4 / (4 - rho2 * weight);
        pressure_accelerations(fluid_nbrs);
        parallel_for_dynamic(m_count, 512, [&](std::size_t r) {
            const Index i = particle(r);
            Real sum = 0;  // a sleeping j's m_ap is an impulse, Δv_j / h_r over row r's step: in row_grad
            for (Index e = fluid_nbrs.begin(r); e < fluid_nbrs.end(r); ++e)
                sum += m_ap[fluid_nbrs.indices[e]].dot(widened(row_grad[e]));
            const Real a_pi = m_tau[r] * (m_ap[i].dot(m_d[r]) - m_mass * sum);  // (A π)_i
            const Real residual = m_source[r] - a_pi;                          // > 0: expansion predicted
            // The error of the complementarity the solve asks for: a particle under pressure
            // must end at its target (|residual|), one without may end expanded (compression only).
            // A warm start that pushes too hard shows as expansion under pressure: counting
            // compression alone, as SPlisHSPlasH does, would stop on it and inject energy.
            if (fixed && (*fixed)[r]) {  // held at π = 0
                m_error[r] = 0;
                return;
            }
            m_error[r] = m_pi[i] > 0 ? std::abs(residual) : std::max(-residual, Real(0));
            const Real diag = m_tau[r] * (m_diag[r] + m_diag_sleeping[r]);
            const Real jacobi = diag > 0 ? std::max(m_pi[i] - kOmega * residual / diag, Real(0)) : Real(0);  // A_ii = −diag
            const Real previous = m_pi_prev[r];
            m_pi_prev[r] = m_pi[i];
            m_pi[i] = weight == 1 ? jacobi : std::max(weight * (jacobi - previous) + previous, Real(0));
        });
        ++report.iterations;
        average = n ? (ordered_sum(m_count, [&](std::size_t r) { return m_error[r]; }) + sleeping) / static_cast<Real>(n) : 0;
        if (static_cast<int>(report.iterations) >= min_iterations && average <= tolerance) break;
    }
    pressure_accelerations(fluid_nbrs);  // of the final π
    parallel_for(m_count, [&](std::size_t r) { last_error[particle(r)] = m_error[r]; });
    report.error = 100 * average / m_rest_density;
    return report;
}

SolveReport DfsphSolver::solve_divergence(FluidState& fluid, const NeighborList& fluid_nbrs, Real dt) {
    const std::size_t n = fluid.size();
    if (m_params.dfsph_max_iterations_v == 0) return {};
    start_solve(n);  // the source, Dρ/Dt of v, came with the factors (m_rate)
    m_sparse.resize(m_count);
    if (m_rows.rows) std::fill(m_pi.begin(), m_pi.end(), Real(0));  // the sleeping: no impulse
    parallel_for(m_count, [&](std::size_t r) {
        const Index i = particle(r);
        // A particle with few neighbours (spray, a drop meeting the surface) takes no part: its
        // row is weakly coupled, and a drop falling onto the surface at 3.9 m/s got P/Δt = 8 MPa
        // from one iteration and left at 38 m/s (SPHERIC 15K, 1.296 s) when it did.
        m_sparse[r] = fluid_nbrs.end(r) - fluid_nbrs.begin(r) - 1 < kMinNeighbors;  // itself excluded
        m_source[r] = m_sparse[r] ? Real(0) : -m_rate[r];
        m_tau[r] = 1, m_step[r] = 1;
        m_pi0[i] = 0;
        m_pi[i] = m_sparse[r] ? Real(0) : m_pv[i] / m_rho2[r];  // warm start
    });
    m_remaining = nullptr;  // an impulse that acts once, in full: T = h = 1, no change to the diagonal
    const Real tolerance = m_params.dfsph_max_error_v / 100 * m_rest_density / dt;
    SolveReport report = iterate(fluid_nbrs, tolerance, m_params.dfsph_min_iterations_v,
                                 m_params.dfsph_max_iterations_v, /*chebyshev=*/0, m_error_v, m_grad, &m_sparse);
    report.error *= dt;  // per Δt
    parallel_for(m_count, [&](std::size_t r) {
        const Index i = particle(r);
        fluid.v[i] += m_ap[i];  // Δt a^p with P = p Δt
        m_pv[i] = m_pi[i] * m_rho2[r];
    });
    return report;
}

SolveReport DfsphSolver::solve_density(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                                       const NeighborList& boundary_nbrs, Real dt, const std::vector<Real>* horizons,
                                       const std::vector<Real>* remaining) {
    const std::size_t n = fluid.size();
    m_horizon = horizons;
    m_remaining = remaining;
    // v* of neighbour j over row r's horizon: v_j + Δt_r a_j (a_j held by a sleeping j)
    density_rates([&](std::size_t r, Index j) { return Vec3(fluid.v[j] + horizon(r, dt) * fluid.a[j]); }, boundary,
                  fluid_nbrs, boundary_nbrs);
    start_solve(n);
    if (m_rows.rows)  // the sleeping keep their last pressure
        parallel_for(n, [&](std::size_t j) { m_pi[j] = m_p[j] / (fluid.rho[j] * fluid.rho[j]); });
    parallel_for(m_count, [&](std::size_t r) {
        const Index i = particle(r);
        const Real h = horizon(r, dt);
        const Real rho_star = fluid.rho[i] + h * m_rate[r];
        m_source[r] = m_rest_density - rho_star;
        m_tau[r] = h * h, m_step[r] = h;
        m_pi[i] = m_pi0[i] = m_p[i] / m_rho2[r];  // warm start, and what the sleeping neighbours hold
    });
    sleeping_diagonal(fluid_nbrs);
    const Real tolerance = m_params.dfsph_max_error / 100 * m_rest_density;
    const SolveReport report =
        iterate(fluid_nbrs, tolerance, m_params.dfsph_min_iterations, m_params.dfsph_max_iterations,
                m_params.dfsph_chebyshev, m_error_p, m_rows.rows ? m_row_grad : m_grad);
    parallel_for(m_count, [&](std::size_t r) {
        const Index i = particle(r);
        fluid.a[i] += m_ap[i];
        m_p[i] = m_pi[i] * m_rho2[r];
        fluid.p[i] = m_p[i] + m_pv[i] / horizon(r, dt);  // the pressure that acts over the horizon: both solves'
    });
    m_horizon = nullptr, m_remaining = nullptr;
    return report;
}

}  // namespace itsph
