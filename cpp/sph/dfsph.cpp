#include "sph/dfsph.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <stdexcept>

namespace itsph {

namespace {
constexpr Real kOmega = 0.5;            ///< Jacobi relaxation (SPlisHSPlasH's)
constexpr Index kMinNeighbors = 20;     ///< fewer fluid neighbours: no divergence source (SPlisHSPlasH's)
}  // namespace

DfsphSolver::DfsphSolver(const SimParams& params, const WcsphConstants& constants)
    : m_mass(constants.mass), m_rest_density(constants.rest_density), m_params(params), m_constants(constants) {}

void DfsphSolver::resize(std::size_t n) {
    m_p.resize(n, 0);
    m_pv.resize(n, 0);
}

void DfsphSolver::permute(const std::vector<Index>& order) {
    permute_array(m_p, order);
    permute_array(m_pv, order);
}

void DfsphSolver::save(FieldSet& out) const {
    out.push_back(NamedField{"dfsph_p", m_p});
    out.push_back(NamedField{"dfsph_pv", m_pv});
}

void DfsphSolver::check(const FieldSet& in, std::size_t particles) const {
    for (const char* name : {"dfsph_p", "dfsph_pv"}) {
        const auto& a = field_of<Real>(in, name);
        check_rows(a, particles, name);
        check_finite(a, name);
    }
}

void DfsphSolver::restore(const FieldSet& in) {
    m_p = field_of<Real>(in, "dfsph_p");
    m_pv = field_of<Real>(in, "dfsph_pv");
}

void DfsphSolver::compute_factors(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                                  const NeighborList& boundary_nbrs) {
    const std::size_t n = fluid.size();
    if (fluid_nbrs.rows() != n || boundary_nbrs.rows() != n)
        throw std::logic_error("DFSPH needs the lists of every fluid particle");
    resize(n);
    const SmoothingKernel& W = m_constants.kernel;
    m_grad.resize(fluid_nbrs.indices.size());
    m_bgrad.resize(boundary_nbrs.indices.size());
    m_d.resize(n), m_b.resize(n), m_diag.resize(n), m_rho2.resize(n);
    const Real m = m_mass;
    parallel_for_dynamic(n, 512, [&](std::size_t i) {
        const Vec3 xi = fluid.x[i];
        Vec3 sum_grad = Vec3::Zero();
        Real sum_sq = 0, sum_w = 0, boundary_w = 0;
        for (Index e = fluid_nbrs.begin(i); e < fluid_nbrs.end(i); ++e) {
            const Vec3 xij = xi - fluid.x[fluid_nbrs.indices[e]];
            const Real r2 = xij.squaredNorm();
            sum_w += W.w(std::sqrt(r2));
            const Vec3 g = xij * W.grad_factor(r2);
            m_grad[e] = g;
            sum_grad += g;
            sum_sq += g.squaredNorm();
        }
        Vec3 b = Vec3::Zero(), bk = Vec3::Zero();  // Σ_k Ψ_k ∇W_ik, and each term times its k_b
        for (Index e = boundary_nbrs.begin(i); e < boundary_nbrs.end(i); ++e) {
            const Index k = boundary_nbrs.indices[e];
            const Vec3 xik = xi - boundary.x[k];
            const Real r2 = xik.squaredNorm();
            boundary_w += boundary.psi[k] * W.w(std::sqrt(r2));
            const Vec3 g = boundary.psi[k] * (xik * W.grad_factor(r2));
            m_bgrad[e] = g;
            b += g;
            bk += (k < boundary.static_count ? kDfsphBoundaryFactor : kDfsphBodyFactor) * g;
        }
        // Eq. 9 in the same pass, with the sums in the order of compute_density_pressure (the same bits)
        fluid.rho[i] = m * sum_w + boundary_w;
        const Vec3 d = m * sum_grad + b;
        m_d[i] = d;
        m_b[i] = bk;
        m_diag[i] = (m * sum_grad + bk).dot(d) + m * m * sum_sq;  // −A_ii / τ
        m_rho2[i] = fluid.rho[i] * fluid.rho[i];
    });
}

void DfsphSolver::density_rates(const std::vector<Vec3>& v, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                                const NeighborList& boundary_nbrs, std::vector<Real>& rate) const {
    rate.resize(v.size());
    parallel_for_dynamic(v.size(), 512, [&](std::size_t i) {
        const Vec3 vi = v[i];
        Real fluid_sum = 0, boundary_sum = 0;
        for (Index e = fluid_nbrs.begin(i); e < fluid_nbrs.end(i); ++e)
            fluid_sum += (vi - v[fluid_nbrs.indices[e]]).dot(m_grad[e]);
        for (Index e = boundary_nbrs.begin(i); e < boundary_nbrs.end(i); ++e)
            boundary_sum += (vi - boundary.v[boundary_nbrs.indices[e]]).dot(m_bgrad[e]);
        rate[i] = m_mass * fluid_sum + boundary_sum;  // Eq. 1
    });
}

void DfsphSolver::pressure_accelerations(const NeighborList& fluid_nbrs) {
    m_ap.resize(m_pi.size());
    parallel_for_dynamic(m_pi.size(), 512, [&](std::size_t i) {
        const Real pi = m_pi[i];
        Vec3 sum = Vec3::Zero();
        for (Index e = fluid_nbrs.begin(i); e < fluid_nbrs.end(i); ++e)
            sum += (pi + m_pi[fluid_nbrs.indices[e]]) * m_grad[e];
        m_ap[i] = -m_mass * sum - pi * m_b[i];  // Eqs. 5 and 10, each boundary term with its k_b
    });
}

SolveReport DfsphSolver::iterate(const NeighborList& fluid_nbrs, Real tau, Real tolerance, int min_iterations,
                                 int max_iterations, const std::vector<std::uint8_t>* fixed) {
    const std::size_t n = m_pi.size();
    m_error.resize(n);
    SolveReport report;
    Real average = 0;
    while (static_cast<int>(report.iterations) < max_iterations) {
        pressure_accelerations(fluid_nbrs);
        parallel_for_dynamic(n, 512, [&](std::size_t i) {
            Real sum = 0;
            for (Index e = fluid_nbrs.begin(i); e < fluid_nbrs.end(i); ++e)
                sum += m_ap[fluid_nbrs.indices[e]].dot(m_grad[e]);
            const Real a_pi = tau * (m_ap[i].dot(m_d[i]) - m_mass * sum);  // (A π)_i
            const Real residual = m_source[i] - a_pi;                    // > 0: expansion predicted
            // The error of the complementarity the solve asks for: a particle under pressure
            // must end at its target (|residual|), one without may end expanded (compression only).
            // A warm start that pushes too hard shows as expansion under pressure: counting
            // compression alone, as SPlisHSPlasH does, would stop on it and inject energy.
            if (fixed && (*fixed)[i]) {  // held at π = 0
                m_error[i] = 0;
                return;
            }
            m_error[i] = m_pi[i] > 0 ? std::abs(residual) : std::max(-residual, Real(0));
            const Real diag = tau * m_diag[i];
            m_pi[i] = diag > 0 ? std::max(m_pi[i] - kOmega * residual / diag, Real(0)) : Real(0);  // A_ii = −diag
        });
        ++report.iterations;
        average = n ? ordered_sum(n, [&](std::size_t i) { return m_error[i]; }) / static_cast<Real>(n) : 0;
        if (static_cast<int>(report.iterations) >= min_iterations && average <= tolerance) break;
    }
    pressure_accelerations(fluid_nbrs);  // of the final π
    report.error = 100 * average / m_rest_density;
    return report;
}

SolveReport DfsphSolver::solve_divergence(FluidState& fluid, const BoundarySet& boundary,
                                          const NeighborList& fluid_nbrs, const NeighborList& boundary_nbrs, Real dt) {
    const std::size_t n = fluid.size();
    if (m_params.dfsph_max_iterations_v == 0) return {};
    density_rates(fluid.v, boundary, fluid_nbrs, boundary_nbrs, m_rate);
    m_source.resize(n), m_pi.resize(n), m_sparse.resize(n);
    parallel_for(n, [&](std::size_t i) {
        // A particle with few neighbours (spray, a drop meeting the surface) takes no part: its
        // row is weakly coupled, and a drop falling onto the surface at 3.9 m/s got P/Δt = 8 MPa
        // from one iteration and left at 38 m/s (SPHERIC 15K, 1.296 s) when it did.
        m_sparse[i] = fluid_nbrs.end(i) - fluid_nbrs.begin(i) - 1 < kMinNeighbors;  // itself excluded
        m_source[i] = m_sparse[i] ? Real(0) : -m_rate[i];
        m_pi[i] = m_sparse[i] ? Real(0) : m_pv[i] / m_rho2[i];  // warm start
    });
    const Real tolerance = m_params.dfsph_max_error_v / 100 * m_rest_density / dt;
    SolveReport r = iterate(fluid_nbrs, 1, tolerance, m_params.dfsph_min_iterations_v, m_params.dfsph_max_iterations_v,
                            &m_sparse);
    r.error *= dt;  // per Δt
    parallel_for(n, [&](std::size_t i) {
        fluid.v[i] += m_ap[i];  // Δt a^p with P = p Δt
        m_pv[i] = m_pi[i] * m_rho2[i];
    });
    return r;
}

SolveReport DfsphSolver::solve_density(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                                       const NeighborList& boundary_nbrs, Real dt) {
    const std::size_t n = fluid.size();
    m_vstar.resize(n);
    parallel_for(n, [&](std::size_t i) { m_vstar[i] = fluid.v[i] + dt * fluid.a[i]; });
    density_rates(m_vstar, boundary, fluid_nbrs, boundary_nbrs, m_rate);
    m_source.resize(n), m_pi.resize(n);
    parallel_for(n, [&](std::size_t i) {
        const Real rho_star = fluid.rho[i] + dt * m_rate[i];
        m_source[i] = m_rest_density - rho_star;
        m_pi[i] = m_p[i] / m_rho2[i];  // warm start
    });
    const Real tolerance = m_params.dfsph_max_error / 100 * m_rest_density;
    const SolveReport r = iterate(fluid_nbrs, dt * dt, tolerance, m_params.dfsph_min_iterations, m_params.dfsph_max_iterations);
    parallel_for(n, [&](std::size_t i) {
        fluid.a[i] += m_ap[i];
        m_p[i] = m_pi[i] * m_rho2[i];
        fluid.p[i] = m_p[i] + m_pv[i] / dt;  // the pressure that acts over the step: both solves'
    });
    return r;
}

const std::vector<Real>& DfsphSolver::body_pressure(Real dt) {
    m_body_p.resize(m_p.size());
    parallel_for(m_p.size(), [&](std::size_t i) { m_body_p[i] = m_p[i] + m_pv[i] / dt; });
    return m_body_p;
}

}  // namespace itsph
