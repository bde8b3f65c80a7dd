#include "scenes/scene_setup.hpp"

#include <array>
#include <sstream>

#include "core/format.hpp"

namespace itsph {

void check_box(const Box& b, const std::string& field) {
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(b.lo[a]) || !std::isfinite(b.hi[a]) || !(b.hi[a] > b.lo[a])) {
            std::ostringstream msg;
            msg.precision(17);
            msg << field << " must have finite lo < hi on every axis, got lo = (" << b.lo.transpose() << "), hi = ("
                << b.hi.transpose() << ")";
            throw std::invalid_argument(msg.str());
        }
    }
}

namespace {

/// The region particles may occupy: the container grown by h (and, with an open
/// top, by its own height upwards, room for splashes).
Box domain_of(const SceneSetup& s, Real h) {
    Box d{s.container.lo - Vec3::Constant(h), s.container.hi + Vec3::Constant(h)};
    if (s.open_top) d.hi[1] += s.container.size()[1];
    return d;
}

/// Lattice points of spacing d inside `block`, at least r = d/2 from its faces,
/// kept only where they are inside the container and not within r of an obstacle.
void fill_block(const Box& block, const SceneSetup& s, Real d, std::vector<Vec3>& out) {
    const Real r = d / 2;
    const Real tol = 1e-9 * d;
    std::array<long, 3> n;
    for (int a = 0; a < 3; ++a) n[a] = static_cast<long>(std::floor((block.size()[a] - d) / d + 1e-6)) + 1;
    for (long k = 0; k < n[2]; ++k)
        for (long j = 0; j < n[1]; ++j)
            for (long i = 0; i < n[0]; ++i) {
                const Vec3 p = block.lo + Vec3(r + d * i, r + d * j, r + d * k);
                if (!s.container.contains(p, -(r - tol))) continue;
                bool in_solid = false;
                for (const Box& o : s.obstacles) in_solid = in_solid || o.contains(p, r - tol);
                for (const RigidBodySettings& b : s.bodies) in_solid = in_solid || b.contains(p, r - tol);
                if (!in_solid) out.push_back(p);
            }
}

void check_body(const RigidBodySettings& s, std::size_t index, const Box& container) {
    const std::string field = "bodies[" + std::to_string(index) + "]";
    auto bad = [&](const std::string& name, const std::string& value, const std::string& rule) {
        throw std::invalid_argument(field + "." + name + " = " + value + " must be " + rule);
    };
    if (!s.size.allFinite() || !(s.size.minCoeff() > 0)) bad("size", to_text(s.size), "finite and > 0 on every axis [m]");
    if (!std::isfinite(s.density) || !(s.density > 0)) bad("density", to_text(s.density), "finite and > 0 [kg/m^3]");
    if (!s.position.allFinite()) bad("position", to_text(s.position), "finite [m]");
    const Eigen::Vector4d q(s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z());
    if (!q.allFinite() || !(q.norm() > 0))
        bad("orientation", "(" + to_text(q[0]) + ", " + to_text(q[1]) + ", " + to_text(q[2]) + ", " + to_text(q[3]) + ")",
            "a finite, non-zero quaternion (w, x, y, z)");
    if (!s.velocity.allFinite()) bad("velocity", to_text(s.velocity), "finite [m/s]");
    if (!s.angular_velocity.allFinite()) bad("angular_velocity", to_text(s.angular_velocity), "finite [rad/s]");
    if (!container.contains(s.position))
        bad("position", to_text(s.position), "inside the container " + to_text(container));
}

}  // namespace

SceneParticles build_scene(const SimParams& params, const SceneSetup& setup) {
    check_box(setup.container, "container");
    for (std::size_t b = 0; b < setup.fluid_blocks.size(); ++b)
        check_box(setup.fluid_blocks[b], "fluid_blocks[" + std::to_string(b) + "]");
    for (std::size_t b = 0; b < setup.obstacles.size(); ++b)
        check_box(setup.obstacles[b], "obstacles[" + std::to_string(b) + "]");
    for (std::size_t b = 0; b < setup.bodies.size(); ++b) check_body(setup.bodies[b], b, setup.container);

    SceneParticles out;
    const Real d = params.spacing();
    out.domain = domain_of(setup, params.support());
    out.solids = SolidGeometry{true, setup.container, setup.open_top, setup.obstacles};
    // Boundary particles sit r behind each solid surface and the first fluid layer
    // r in front of it: the two layers are one spacing apart, as in a lattice.
    const Vec3 behind = Vec3::Constant(params.particle_radius);
    out.boundary_x = sample_box_surface(Box{setup.container.lo - behind, setup.container.hi + behind}, d, setup.open_top);
    for (const Box& o : setup.obstacles) {
        // (an obstacle thinner than 2r gets a single mid-plane layer on that axis)
        const Vec3 centre = (o.lo + o.hi) / 2;
        const Box inner{(o.lo + behind).cwiseMin(centre), (o.hi - behind).cwiseMax(centre)};
        const std::vector<Vec3> ob = sample_box_surface(inner, d, false);
        out.boundary_x.insert(out.boundary_x.end(), ob.begin(), ob.end());
    }
    for (std::size_t b = 0; b < setup.fluid_blocks.size(); ++b) {
        const std::size_t before = out.fluid_x.size();
        fill_block(setup.fluid_blocks[b], setup, d, out.fluid_x);
        if (out.fluid_x.size() == before) {
            std::ostringstream msg;
            msg.precision(9);
            msg << "fluid_blocks[" << b << "] = [(" << setup.fluid_blocks[b].lo.transpose() << "), ("
                << setup.fluid_blocks[b].hi.transpose() << ")] holds no fluid particle: it must be at least one spacing d = "
                << d << " m thick on every axis, inside the container and outside the obstacles";
            throw std::invalid_argument(msg.str());
        }
    }
    out.bodies = setup.bodies;
    for (RigidBodySettings& s : out.bodies) s.orientation.normalize();
    return out;
}

}  // namespace itsph
