// itsph — a scene's geometry, checked and turned into particles.
//
// A SceneSetup says where the fluid is and which solids bound it. build_scene()
// checks it field by field (every error names the field, its value and the rule),
// and turns it into what a World starts from: the fluid lattice (with the
// particles that would overlap a solid dropped), the static boundary particles r
// behind every solid surface, the region particles may occupy, and the bodies with
// normalised orientations. Nothing here depends on the time-stepping scheme.
#pragma once

#include "core/params.hpp"
#include "rigid/bullet_world.hpp"
#include "sph/boundary.hpp"

namespace itsph {

/// The geometry of a scene: where the fluid is and which static solids bound it.
struct SceneSetup {
    Box container;                  ///< the tank; the fluid lives inside it [m]
    bool open_top = true;           ///< no wall at y = container.hi.y
    std::vector<Box> fluid_blocks;  ///< boxes filled with fluid particles on a lattice of spacing d [m]
    std::vector<Box> obstacles;     ///< static solid boxes [m]
    std::vector<RigidBodySettings> bodies;  ///< dynamic boxes, coupled through Bullet
};

/// What a World is built from.
struct SceneParticles {
    Box domain;                     ///< the region particles may occupy [m]
    SolidGeometry solids;           ///< container and obstacles, for the non-penetration guard
    std::vector<Vec3> fluid_x;      ///< fluid particles on the lattice [m], (N,)
    std::vector<Vec3> boundary_x;   ///< static boundary particles [m], (B,)
    std::vector<RigidBodySettings> bodies;  ///< as given, orientations normalised
};

/// Check every field of `setup` and that no solids overlap (bodies in their orientation);
/// std::invalid_argument naming the field, or both objects. Nothing is sampled.
void check_scene(const SceneSetup& setup);

/// Check `setup` (check_scene) and sample it at the spacing of `params`. Throws std::invalid_argument
/// naming the first bad field, or both objects of the first overlap: solids (obstacles,
/// bodies in their orientation) overlapping each other or poking out of the container
/// (but above an open top), and fluid blocks overlapping each other. Solids may touch
/// (to within 1e-9 of the container's largest edge); fluid blocks may overlap solids.
SceneParticles build_scene(const SimParams& params, const SceneSetup& setup);

/// True where a lattice point p is inside the scene's solids, as the fluid fill sees them: less
/// than r inside a container wall (not above an open top), or within r of an obstacle or a body.
bool lattice_site_is_solid(const SceneSetup& s, const Vec3& p, Real r);

/// Throws std::invalid_argument unless b has finite lo < hi on every axis.
void check_box(const Box& b, const std::string& field);

}  // namespace itsph
