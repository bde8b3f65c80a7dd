// itsph — a rigid body or static obstacle shaped as a closed triangle mesh.
//
// The mesh is read, checked and measured in Python (itsph/mesh.py: meshio, the
// divergence theorem for volume, centre of mass and inertia, CoACD for the convex
// pieces, Poisson-disk sampling of the surface) and handed over in the body's frame:
// the centre of mass at the origin and the principal axes as the coordinate axes, so
// that Bullet's diagonal inertia applies. The engine uses it three ways:
//   build       fluid particles inside the mesh or within r of it are not created
//               (generalised winding number, Jacobson et al. 2013, and the distance
//               to the nearest triangle)                                    contains
//   coupling    the boundary particles `surface`, body_layer_depth·r behind it,
//               with Akinci volumes per body as for boxes (rigid/body_coupling)
//   guard       fluid inside a convex piece's layer (its planes moved
//               body_layer_depth·r inwards) is put back out              MovingHull
//   Bullet      the convex hull of each piece; several pieces as a compound
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace itsph {

/// A closed, consistently oriented triangle mesh in its body frame. SI units.
struct MeshShape {
    std::string file;                              ///< where it was read from (messages)
    std::vector<Vec3> vertices;                    ///< body frame [m], (V,)
    std::vector<std::array<Index, 3>> triangles;   ///< vertex indices, counter-clockwise seen from outside, (F,)
    Real volume = 0;                               ///< enclosed volume [m^3]
    Vec3 inertia_per_density = Vec3::Zero();       ///< principal moments of inertia / density [m^5]
    std::vector<std::vector<Vec3>> pieces;         ///< vertices of each convex piece, body frame [m]
    std::vector<std::vector<Eigen::Vector4d>> planes;  ///< per piece: n·x ≤ d as (n, d), the layer's (moved inwards)
    std::vector<Vec3> surface;                     ///< boundary particles, body frame [m], (K,)

    /// Largest distance of a vertex from the centre of mass [m].
    Real radius() const;
    /// Generalised winding number of the body-frame point p: 1 inside, 0 outside.
    Real winding_number(const Vec3& p) const;
    /// Distance of the body-frame point p from the nearest triangle [m].
    Real distance(const Vec3& p) const;
    /// True when the body-frame point p is inside the mesh or within `margin` of it.
    bool contains(const Vec3& p, Real margin) const;
};

}  // namespace itsph
