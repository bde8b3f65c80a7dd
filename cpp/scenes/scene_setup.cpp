#include "scenes/scene_setup.hpp"

#include <array>
#include <limits>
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

bool lattice_site_is_solid(const SceneSetup& s, const Vec3& p, Real r) {
    const Real tol = 1e-9 * 2 * r;
    Box walls = s.container;
    if (s.open_top) walls.hi[1] = std::numeric_limits<Real>::infinity();
    if (!walls.contains(p, -(r - tol))) return true;
    for (const Box& o : s.obstacles)
        if (o.contains(p, r - tol)) return true;
    for (const RigidBodySettings& b : s.bodies)
        if (b.contains(p, r - tol)) return true;
    return false;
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
                if (s.container.contains(p, -(r - tol)) && !lattice_site_is_solid(s, p, r)) out.push_back(p);
            }
}

void check_body(const RigidBodySettings& s, std::size_t index, const Box& container) {
    const std::string field = "bodies[" + std::to_string(index) + "]";
    auto bad = [&](const std::string& name, const std::string& value, const std::string& rule) {
        throw std::invalid_argument(field + "." + name + " = " + value + " must be " + rule);
    };
    if (!s.size.allFinite() || !(s.size.minCoeff() > 0)) bad("size", to_text(s.size), "finite and > 0 on every axis [m]");
    if (!std::isfinite(s.density) || !(s.density > 0 || s.is_static()))
        bad("density", to_text(s.density), s.mesh ? "finite and >= 0 (0: a static obstacle) [kg/m^3]" : "finite and > 0 [kg/m^3]");
    if (s.mesh && (s.mesh->surface.empty() || s.mesh->pieces.empty() || s.mesh->pieces.size() != s.mesh->planes.size()))
        bad("mesh", s.mesh->file, "sampled (boundary particles) and decomposed (convex pieces with their planes)");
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

// ---- Overlaps of solids -------------------------------------------------------
//
// Solids are boxes: the obstacles axis-aligned, the bodies oriented (a mesh body by its
// bounding box in its body frame, so a concave one is checked conservatively). Two solids overlap
// when no separating axis parts them (the separating-axis theorem for two boxes: their 3 + 3
// face normals and the 9 cross products of their edges), and the overlap depth reported is
// the smallest overlap of their projections over those axes. Solids that only touch are
// accepted: an overlap, or a protrusion through a wall, of up to 1e-9 of the container's
// largest edge counts as touching. That is far above the rounding of a pose written as
// "on top of" (a body at y = obstacle.hi.y + size.y/2, a rotated body's corner on a floor),
// about 1e-16 of the coordinates, and far below any particle spacing.

/// A box in any orientation: centre, axes (the columns, body → world) and half extents.
struct OrientedBox {
    Vec3 centre;
    Eigen::Matrix<Real, 3, 3> axes;
    Vec3 half;
};

OrientedBox oriented(const Box& b) { return {(b.lo + b.hi) / 2, Eigen::Matrix<Real, 3, 3>::Identity(), b.size() / 2}; }
OrientedBox oriented(const RigidBodySettings& b) {
    const Eigen::Matrix<Real, 3, 3> axes = b.orientation.normalized().toRotationMatrix();
    return {b.position + axes * b.box_centre, axes, b.size / 2};
}

/// How far two boxes overlap [m]: the smallest overlap of their projections on the 15
/// separating axes; ≤ 0 when one of them separates the boxes.
Real overlap_depth(const OrientedBox& a, const OrientedBox& b) {
    const Vec3 t = b.centre - a.centre;
    Real depth = std::numeric_limits<Real>::infinity();
    auto project = [&](const Vec3& axis) {
        const Real norm = axis.norm();
        if (!(norm > 1e-12)) return;  // parallel edges: the face normals decide
        const Vec3 l = axis / norm;
        const Real ra = (a.axes.transpose() * l).cwiseAbs().dot(a.half);
        const Real rb = (b.axes.transpose() * l).cwiseAbs().dot(b.half);
        depth = std::min(depth, ra + rb - std::abs(t.dot(l)));
    };
    for (int i = 0; i < 3; ++i) {
        project(a.axes.col(i));
        project(b.axes.col(i));
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) project(a.axes.col(i).cross(b.axes.col(j)));
    return depth;
}

/// The axis-aligned bounding box of an oriented box (exact: a box's extreme point along a
/// world axis is one of its corners).
Box bounds(const OrientedBox& o) {
    const Vec3 reach = o.axes.cwiseAbs() * o.half;
    return Box{o.centre - reach, o.centre + reach};
}

/// A solid (or fluid block) as the overlap checks see it: its box, its field name and a
/// description of it for the messages.
struct Shape {
    OrientedBox box;
    std::string name;  ///< "bodies[1]"
    std::string text;  ///< "bodies[1] = box of size ... at ..."
};

Shape shape(const Box& b, const std::string& name) { return {oriented(b), name, name + " = " + to_text(b)}; }
Shape shape(const RigidBodySettings& b, const std::string& name) {
    const Eigen::Quaternion<Real> q = b.orientation.normalized();
    return {oriented(b), name,
            name + " = " + (b.mesh ? "mesh " + b.mesh->file + " (bounding box " : "box of size ") + to_text(b.size) +
                (b.mesh ? ")" : "") + " at "+ to_text(b.position) + ", orientation (w, x, y, z) = (" +
                to_text(q.w()) + ", " + to_text(q.x()) + ", " + to_text(q.y()) + ", " + to_text(q.z()) + ")"};
}

/// Throws unless the solid lies inside the container, but for the open top: nothing stops
/// a solid from sticking out above it. An obstacle poking through a wall would let the
/// non-penetration guard push fluid out of it through its face beyond the wall (out of the
/// tank); a body poking through one starts inside Bullet's wall slab and is shot out.
void check_inside(const Shape& solid, const SceneSetup& s, Real tol) {
    const Box b = bounds(solid.box);
    static const char* const axis_name[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        const Real below = s.container.lo[a] - b.lo[a];
        const Real above = (a == 1 && s.open_top) ? 0 : b.hi[a] - s.container.hi[a];
        if (!(below > tol || above > tol)) continue;
        const bool low = below > tol;
        throw std::invalid_argument(solid.text + " pokes " + to_text(low ? below : above) + " m out of the container " +
                                    to_text(s.container) + " through its face " + axis_name[a] + " = " +
                                    to_text(low ? s.container.lo[a] : s.container.hi[a]) + " (it reaches " + to_text(b) +
                                    "): solids must lie inside the container" +
                                    (s.open_top ? " (they may stick out above its open top)" : ""));
    }
}

/// Throws when a and b overlap by more than tol.
void check_apart(const Shape& a, const Shape& b, Real tol, const std::string& rule) {
    const Real depth = overlap_depth(a.box, b.box);
    if (depth > tol)
        throw std::invalid_argument(a.name + " overlaps " + b.name + " by " + to_text(depth) + " m: " + a.text + ", " +
                                    b.text + "; " + rule);
}

/// Every overlap of solids is an error (fluid blocks overlapping a solid are not: the
/// fluid particles there are dropped). Overlapping obstacles are one too: the guard pushes
/// a particle out of one of them possibly into the other (compose solids of boxes that
/// touch). So are overlapping fluid blocks, whose particles would (nearly) coincide.
void check_overlaps(const SceneSetup& s) {
    const Real tol = 1e-9 * s.container.size().maxCoeff();
    const std::string solids_rule = "solids must not overlap (they may touch)";
    std::vector<Shape> obstacles, bodies, blocks;
    for (std::size_t k = 0; k < s.obstacles.size(); ++k)
        obstacles.push_back(shape(s.obstacles[k], "obstacles[" + std::to_string(k) + "]"));
    for (std::size_t k = 0; k < s.bodies.size(); ++k) bodies.push_back(shape(s.bodies[k], "bodies[" + std::to_string(k) + "]"));
    for (std::size_t k = 0; k < s.fluid_blocks.size(); ++k)
        blocks.push_back(shape(s.fluid_blocks[k], "fluid_blocks[" + std::to_string(k) + "]"));
    for (const Shape& o : obstacles) check_inside(o, s, tol);
    for (const Shape& b : bodies) check_inside(b, s, tol);
    for (std::size_t i = 0; i < obstacles.size(); ++i)
        for (std::size_t j = 0; j < i; ++j) check_apart(obstacles[i], obstacles[j], tol, solids_rule);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        for (const Shape& o : obstacles) check_apart(bodies[i], o, tol, solids_rule);
        for (std::size_t j = 0; j < i; ++j) check_apart(bodies[i], bodies[j], tol, solids_rule);
    }
    for (std::size_t i = 0; i < blocks.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            check_apart(blocks[i], blocks[j], tol, "fluid blocks must not overlap (their particles would coincide; they may touch)");
}

}  // namespace

void check_scene(const SceneSetup& setup) {
    check_box(setup.container, "container");
    for (std::size_t b = 0; b < setup.fluid_blocks.size(); ++b)
        check_box(setup.fluid_blocks[b], "fluid_blocks[" + std::to_string(b) + "]");
    for (std::size_t b = 0; b < setup.obstacles.size(); ++b)
        check_box(setup.obstacles[b], "obstacles[" + std::to_string(b) + "]");
    for (std::size_t b = 0; b < setup.bodies.size(); ++b) check_body(setup.bodies[b], b, setup.container);
    check_overlaps(setup);
}

SceneParticles build_scene(const SimParams& params, const SceneSetup& setup) {
    check_scene(setup);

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
