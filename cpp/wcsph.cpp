#include "wcsph.hpp"

#include "parallel.hpp"

namespace itsph {

namespace {
constexpr Real kEpsilon = 0.01;  ///< ε of the viscosity denominator, |x|² + εh²
}

Real lattice_kernel_sum(const CubicSplineKernel& kernel, Real spacing) {
    const int n = static_cast<int>(std::ceil(kernel.h() / spacing)) + 1;
    Real sum = 0;
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
            for (int l = -n; l <= n; ++l) sum += kernel.w(spacing * std::sqrt(Real(i * i + j * j + l * l)));
    return sum;
}

WcsphConstants::WcsphConstants(const SimParams& p)
    : kernel(p.support()),
      mass(p.rest_density / lattice_kernel_sum(kernel, p.spacing())),
      rest_density(p.rest_density),
      stiffness(p.tait_stiffness()),
      gamma(p.gamma),
      alpha(p.viscosity),
      sigma(p.boundary_friction),
      sound_speed(p.speed_of_sound),
      clamp(p.clamp_negative_pressure),
      adhesion(p.adhesion),
      gravity(p.gravity) {}

Real WcsphConstants::pressure(Real rho) const {
    const Real ratio = rho / rest_density;
    const Real powered = gamma == 7 ? ratio * ratio * ratio * ratio * ratio * ratio * ratio : std::pow(ratio, gamma);
    const Real p = stiffness * (powered - 1);
    return clamp && p < 0 ? Real(0) : p;
}

void compute_density_pressure(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                              const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                              const WcsphConstants& k) {
    const CubicSplineKernel& W = k.kernel;
    parallel_for(fluid_nbrs.rows(), [&](std::size_t r) {
        const Index i = rows ? (*rows)[r] : static_cast<Index>(r);
        const Vec3 xi = fluid.x[i];
        Real fluid_sum = 0;
        for (Index n = fluid_nbrs.begin(r); n < fluid_nbrs.end(r); ++n)
            fluid_sum += W.w((xi - fluid.x[fluid_nbrs.indices[n]]).norm());
        Real boundary_sum = 0;
        for (Index n = boundary_nbrs.begin(r); n < boundary_nbrs.end(r); ++n) {
            const Index b = boundary_nbrs.indices[n];
            boundary_sum += boundary.psi[b] * W.w((xi - boundary.x[b]).norm());
        }
        const Real rho = k.mass * fluid_sum + boundary_sum;
        fluid.rho[i] = rho;
        fluid.p[i] = k.pressure(rho);
    });
}

void compute_accelerations(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                           const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                           const WcsphConstants& k) {
    const CubicSplineKernel& W = k.kernel;
    const Real h = W.h();
    const Real eps_h2 = kEpsilon * h * h;
    const Real visc = 2 * k.alpha * h * k.sound_speed;   // ν (ρ_i + ρ_j)
    const Real fric = k.sigma * h * k.sound_speed / 2;   // ν ρ_i at a boundary
    parallel_for(fluid_nbrs.rows(), [&](std::size_t r) {
        const Index i = rows ? (*rows)[r] : static_cast<Index>(r);
        const Vec3 xi = fluid.x[i];
        const Vec3 vi = fluid.v[i];
        const Real rhoi = fluid.rho[i];
        const Real pi_rho2 = fluid.p[i] / (rhoi * rhoi);
        Vec3 a_fluid = Vec3::Zero();  // Σ_j (...) ∇W_ij, times −m below
        for (Index n = fluid_nbrs.begin(r); n < fluid_nbrs.end(r); ++n) {
            const Index j = fluid_nbrs.indices[n];
            const Vec3 xij = xi - fluid.x[j];
            const Vec3 grad = W.grad_w(xij);
            Real coeff = pi_rho2 + fluid.p[j] / (fluid.rho[j] * fluid.rho[j]);
            const Real vx = (vi - fluid.v[j]).dot(xij);
            if (vx < 0) coeff += -(visc / (rhoi + fluid.rho[j])) * vx / (xij.squaredNorm() + eps_h2);
            a_fluid += coeff * grad;
        }
        const Real kb = fluid.p[i] >= 0 ? Real(2) : k.adhesion;
        Vec3 a_boundary = Vec3::Zero();  // Σ_k Ψ_k (...) ∇W_ik, times −1 below
        for (Index n = boundary_nbrs.begin(r); n < boundary_nbrs.end(r); ++n) {
            const Index b = boundary_nbrs.indices[n];
            const Vec3 xib = xi - boundary.x[b];
            const Vec3 grad = W.grad_w(xib);
            Real coeff = kb * pi_rho2;
            const Real vx = (vi - boundary.v[b]).dot(xib);
            if (vx < 0) coeff += -(fric / rhoi) * vx / (xib.squaredNorm() + eps_h2);
            a_boundary += (boundary.psi[b] * coeff) * grad;
        }
        fluid.a[i] = k.gravity - k.mass * a_fluid - a_boundary;
    });
}

void compute_density_rate(const FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                          const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                          const WcsphConstants& k, std::vector<Real>& out) {
    const CubicSplineKernel& W = k.kernel;
    out.resize(fluid_nbrs.rows());
    parallel_for(fluid_nbrs.rows(), [&](std::size_t r) {
        const Index i = rows ? (*rows)[r] : static_cast<Index>(r);
        const Vec3 xi = fluid.x[i];
        const Vec3 vi = fluid.v[i];
        Real fluid_sum = 0;
        for (Index n = fluid_nbrs.begin(r); n < fluid_nbrs.end(r); ++n) {
            const Index j = fluid_nbrs.indices[n];
            fluid_sum += (vi - fluid.v[j]).dot(W.grad_w(xi - fluid.x[j]));
        }
        Real boundary_sum = 0;
        for (Index n = boundary_nbrs.begin(r); n < boundary_nbrs.end(r); ++n) {
            const Index b = boundary_nbrs.indices[n];
            boundary_sum += boundary.psi[b] * (vi - boundary.v[b]).dot(W.grad_w(xi - boundary.x[b]));
        }
        out[r] = k.mass * fluid_sum + boundary_sum;
    });
}

}  // namespace itsph
