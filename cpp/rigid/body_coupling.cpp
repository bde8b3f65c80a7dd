#include "rigid/body_coupling.hpp"

#include <algorithm>
#include <limits>

#include "core/parallel.hpp"
#include "sph/akinci_boundary.hpp"
#include "sph/extrapolated_pressure.hpp"

namespace itsph {

BodyCoupling::BodyCoupling(const std::vector<RigidBodySettings>& bodies, const SolidGeometry& solids,
                           const SimParams& params, const WcsphConstants& constants, BoundarySet& bs)
    : m_params(params),
      m_constants(constants),
      m_bullet(std::make_unique<BulletWorld>(bodies, solids.container, solids.open_top, solids.obstacles, params.gravity)),
      m_static_count(bs.size()) {
    const Real d = params.spacing();
    bs.static_count = bs.size();
    for (std::size_t b = 0; b < bodies.size(); ++b) {
        const Vec3 half = layer_half(bodies[b].size);
        if (bodies[b].mesh && bodies[b].mesh->surface.empty())
            throw std::invalid_argument("bodies[" + std::to_string(b) + "] (mesh " + bodies[b].mesh->file +
                                        ") has no boundary particles: sample its surface first (itsph.Scene.setup)");
        const std::vector<Vec3> local =
            bodies[b].mesh ? bodies[b].mesh->surface : sample_box_surface(Box{-half, half}, d, false);
        const std::vector<Real> volume = akinci_volumes(local, constants.kernel);
        for (std::size_t k = 0; k < local.size(); ++k) {
            bs.x_local.push_back(local[k]);
            bs.body.push_back(static_cast<std::uint32_t>(b));
            bs.volume.push_back(volume[k]);
            bs.psi.push_back(params.boundary_volume_factor * params.rest_density * volume[k]);
        }
    }
    const std::size_t dynamic = bs.x_local.size();
    bs.x.resize(bs.static_count + dynamic);
    bs.v.resize(bs.static_count + dynamic);
    bs.force.assign(dynamic, Vec3::Zero());
    bs.pressure.assign(dynamic, 0);
    m_rows.resize(dynamic);
    for (std::size_t k = 0; k < dynamic; ++k) m_rows[k] = static_cast<Index>(bs.static_count + k);
    place_particles(bs);
    place_boxes();
}

Vec3 BodyCoupling::layer_half(const Vec3& size) const {
    const Real depth = m_params.body_layer_depth * m_params.particle_radius;
    return (size / 2 - Vec3::Constant(depth)).cwiseMax(Vec3::Zero());
}

void BodyCoupling::place_particles(BoundarySet& bs) const {
    parallel_for(bs.x_local.size(), [&](std::size_t k) {
        const RigidBodyState& s = m_bullet->state(bs.body[k]);
        const Vec3 arm = s.orientation * bs.x_local[k];
        bs.x[bs.static_count + k] = s.position + arm;                            // x = R x_local + c
        bs.v[bs.static_count + k] = s.velocity + s.angular_velocity.cross(arm);  // v = v_c + ω × (x − c)
    });
}

void BodyCoupling::place_boxes() {
    m_boxes.clear();
    m_hulls.clear();
    for (std::size_t b = 0; b < m_bullet->size(); ++b) {
        const RigidBodyState& s = m_bullet->state(b);
        if (const MeshShape* mesh = m_bullet->settings(b).mesh.get()) {
            const Real radius = mesh->radius();
            for (const std::vector<Eigen::Vector4d>& planes : mesh->planes)
                m_hulls.push_back(MovingHull{s.position, s.orientation.toRotationMatrix(), s.velocity, s.angular_velocity,
                                             &planes, radius});
            continue;
        }
        m_boxes.push_back(MovingBox{s.position, s.orientation.toRotationMatrix(), s.velocity, s.angular_velocity,
                                    layer_half(m_bullet->settings(b).size)});
    }
}

void BodyCoupling::find_fluid_neighbors(const NeighborGrid& fluid_grid, const FluidState& fluid, const BoundarySet& bs) {
    fluid_grid.find_neighbors(bs.x, fluid.x, &m_rows, m_fluid_nbrs);
}

void BodyCoupling::extrapolate_pressures(const FluidState& fluid, BoundarySet& bs) const {
    if (!m_constants.extrapolate_body_pressure) return;
    // (The body's own acceleration is left out of Adami's form: it matters only while a
    // body accelerates, when the fluid's dynamic pressure dwarfs ρ g h.)
    parallel_for(m_rows.size(), [&](std::size_t r) {
        bs.pressure[r] = extrapolated_pressure(bs.x[m_rows[r]], fluid, m_fluid_nbrs, r, m_constants.kernel, m_params.gravity);
    });
}

namespace {

/// F_k = Ψ_k Σ_i m c_ik ∇W_ik over the fluid neighbours i of every body particle k (row r of
/// `nbrs` is boundary particle rows[r]), c_ik = coefficient(i, k, x_ik); set, or added to the force.
template <class Coefficient>
void gather_body_forces(const FluidState& fluid, BoundarySet& bs, const std::vector<Index>& rows,
                        const NeighborList& nbrs, Real m, const SmoothingKernel& W, bool add, Coefficient&& coefficient) {
    parallel_for(rows.size(), [&](std::size_t r) {
        const Index k = rows[r];
        Vec3 f = Vec3::Zero();
        for (Index n = nbrs.begin(r); n < nbrs.end(r); ++n) {
            const Index i = nbrs.indices[n];
            const Vec3 xik = fluid.x[i] - bs.x[k];
            f += (m * coefficient(i, k, xik)) * W.grad_w(xik);
        }
        if (add) bs.force[r] += bs.psi[k] * f;
        else bs.force[r] = bs.psi[k] * f;
    });
}

}  // namespace

void BodyCoupling::compute_forces(const FluidState& fluid, BoundarySet& bs, bool with_pressure) const {
    const AkinciTerms akinci = m_constants.akinci_terms();
    // Without the pressure every pair carries p̃ = 0: the mirror of p_i = 0.
    const BoundaryPressure pressure =
        with_pressure ? m_constants.boundary_pressure(bs) : BoundaryPressure(nullptr, nullptr, bs.static_count);
    gather_body_forces(fluid, bs, m_rows, m_fluid_nbrs, m_constants.mass, m_constants.kernel, false,
                       [&](Index i, Index k, const Vec3& xik) {
                           const Real rhoi = fluid.rho[i];
                           const Real vx = (fluid.v[i] - bs.v[k]).dot(xik);
                           const Real pi_rho2 = with_pressure ? fluid.p[i] / (rhoi * rhoi) : Real(0);
                           return akinci_pair_coefficient(pressure.pr2(k, pi_rho2, rhoi), rhoi, vx, xik.squaredNorm(),
                                                          akinci);
                       });
}

void BodyCoupling::add_pressure_forces(const FluidState& fluid, BoundarySet& bs, const std::vector<Real>& p,
                                       Real factor) const {
    gather_body_forces(fluid, bs, m_rows, m_fluid_nbrs, m_constants.mass, m_constants.kernel, true,
                       [&](Index i, Index, const Vec3&) {  // the pressure part of the pair term
                           const Real rhoi = fluid.rho[i];
                           return factor * p[i] / (rhoi * rhoi);
                       });
}

Real BodyCoupling::cfl_dt(const BoundarySet& b) const {
    // No body may move more than λ_v h in one step: a fast body would otherwise jump into
    // fluid that had no chance to push back (at dt_max = 5 ms a body at 20 m/s moves 10 cm).
    Real v2 = 0;
    for (std::size_t k = b.static_count; k < b.size(); ++k) v2 = std::max(v2, b.v[k].squaredNorm());
    return v2 > 0 ? m_params.lambda_v * m_params.support() / std::sqrt(v2) : std::numeric_limits<Real>::infinity();
}

void BodyCoupling::wake(const FluidState& fluid, const BoundarySet& bs, std::vector<Real>& individual_dt) const {
    // Serial: a min per fluid particle over the bodies' particles, the same for any thread count.
    const Real lh = m_params.lambda_v * m_params.support();
    for (std::size_t r = 0; r < m_rows.size(); ++r) {
        const Index k = m_rows[r];
        for (Index n = m_fluid_nbrs.begin(r); n < m_fluid_nbrs.end(r); ++n) {
            const Index i = m_fluid_nbrs.indices[n];
            const Real rel = (fluid.v[i] - bs.v[k]).norm();
            if (rel > 0) individual_dt[i] = std::min(individual_dt[i], lh / rel);
        }
    }
}

void BodyCoupling::advance(Real dt, BoundarySet& bs) {
    std::vector<Vec3> force(size(), Vec3::Zero()), torque(size(), Vec3::Zero());
    for (std::size_t r = 0; r < bs.force.size(); ++r) {  // a fixed order: deterministic sums
        const std::uint32_t b = bs.body[r];
        force[b] += bs.force[r];                                                                    // Eq. 13
        torque[b] += (bs.x[bs.static_count + r] - m_bullet->state(b).position).cross(bs.force[r]);  // Eq. 14
    }
    m_bullet->step(force, torque, dt);
    place_particles(bs);
    place_boxes();
}

void BodyCoupling::restore(const std::vector<BulletBodyState>& states) {
    m_bullet->restore(states);
    place_boxes();
}

}  // namespace itsph
