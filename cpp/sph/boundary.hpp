// itsph — solids as boundary particles (Akinci et al. 2012, paper Section IV).
//
// A solid is represented by one layer of particles on its surface. Each boundary
// particle b carries the volume V_b = 1 / Σ_k W_bk, the sum running over the
// boundary particles k of its set (itself included), so that an unevenly sampled
// surface still contributes the right amount: Ψ_b = ρ0 V_b (Eq. 8) replaces the
// mass in the density (Eq. 9), the pressure force (Eq. 10) and friction (Eq. 11).
//
// All static solids (container walls and obstacles) form one set, so an obstacle
// standing on the floor, whose bottom face coincides with floor particles, is not
// counted twice.
#pragma once

#include "core/kernel.hpp"
#include "core/types.hpp"

namespace itsph {

/// Boundary particles of the static solids; structure of arrays.
struct BoundarySet {
    std::vector<Vec3> x;       ///< positions [m], (B,)
    std::vector<Real> volume;  ///< Akinci volume V_b [m^3], (B,)
    std::vector<Real> psi;     ///< Ψ_b = γ_b ρ0 V_b [kg], (B,)
    std::vector<Vec3> v;       ///< velocity [m/s], (B,); zero for static solids
    std::vector<Real> wall_pressure;   ///< p_k extrapolated from the fluid (wall_pressure = extrapolated) [Pa], (static_count,)
    std::vector<Vec3> normal;          ///< the wall's unit normal n_k (boundary_friction_model = normal; wall_normals) [-], (static_count,)
    // Particles [static_count, B) belong to dynamic bodies:
    std::size_t static_count = 0;      ///< particles of the static solids, first in the arrays
    std::vector<std::uint32_t> body;   ///< body of each dynamic particle, (B − static_count,)
    std::vector<Vec3> x_local;         ///< position in its body's frame [m], (B − static_count,)
    std::vector<Vec3> force;           ///< force of the fluid on it, Eq. 12 [N], (B − static_count,)
    std::vector<Real> pressure;        ///< p_k extrapolated from the fluid around it [Pa], (B − static_count,)

    std::size_t size() const { return x.size(); }
};

/// The surfaces of the static solids, for the non-penetration guard (Ihmsen et al.
/// 2010, the paper's ref. [19]): a fluid particle that an explicit step carried
/// through a wall is put back onto the wall and loses its velocity into it.
/// Particles bounce off the boundary particles long before in any resolved flow;
/// the guard catches the rest (a droplet whose density is below ρ0 feels no
/// boundary pressure at all), and every correction is counted.
struct SolidGeometry {
    bool has_container = false;  ///< false for worlds built from raw particles
    Box container;               ///< the fluid stays inside [m]
    bool open_top = true;        ///< no wall at y = container.hi.y
    std::vector<Box> obstacles;  ///< the fluid stays outside [m]

    /// Move x back into the fluid region and remove the velocity component into
    /// the solid; returns true when it corrected anything.
    bool enforce(Vec3& x, Vec3& v) const;
};

/// The layer of a moving rigid box, for the same guard: fluid that a step carried
/// inside the box spanned by the body's boundary particles (a fluid particle squeezed
/// between a landing body and the floor, say) is put back onto that box's nearest face
/// and loses its velocity into the body, relative to the body's own motion there.
struct MovingBox {
    Vec3 centre;                        ///< c [m]
    Eigen::Matrix<Real, 3, 3> rotation;  ///< body → world
    Vec3 velocity, angular_velocity;    ///< v_c [m/s], ω [rad/s]
    Vec3 half;                          ///< half extents of the layer box [m]

    /// Move x out and remove the inward relative velocity; true when it corrected anything.
    bool enforce(Vec3& x, Vec3& v) const;
};

/// The layer of a moving convex piece of a mesh body, for the same guard: its planes
/// n·x ≤ d (body frame) moved inwards to the body's boundary particles. A fluid particle
/// inside all of them is put back onto the plane it is nearest to, and loses its velocity
/// into the body relative to the body's own motion there.
struct MovingHull {
    Vec3 centre;                        ///< c [m]
    Eigen::Matrix<Real, 3, 3> rotation;  ///< body → world
    Vec3 velocity, angular_velocity;    ///< v_c [m/s], ω [rad/s]
    const std::vector<Eigen::Vector4d>* planes;  ///< (n, d) in the body frame, |n| = 1
    Real radius;                        ///< no point of the piece is farther from c [m]

    /// Move x out and remove the inward relative velocity; true when it corrected anything.
    bool enforce(Vec3& x, Vec3& v) const;
};

/// Points on the surface of `box`, on a lattice of spacing ≤ `spacing` per axis
/// (a zero extent on an axis gives a single plane)
/// (corners and edges included once). With `open_top` the face y = hi.y is left out
/// (its rim, which belongs to the side walls, stays).
std::vector<Vec3> sample_box_surface(const Box& box, Real spacing, bool open_top);

/// Akinci volumes V_b = 1 / Σ_k W(|x_b − x_k|) over all the points `x` (B,).
std::vector<Real> akinci_volumes(const std::vector<Vec3>& x, const SmoothingKernel& kernel);

/// The unit normal line n_k of a one-layer wall at each point of `x` (B,), from the points
/// around it, with their Akinci volumes `volume`; its sign is arbitrary (the free-slip
/// friction uses n_k n_kᵀ only). Over the neighbours l within h,
///   C_k = Σ_l W_kl x_kl x_klᵀ,  eigenvalues λ0 ≤ λ1 ≤ λ2, eigenvectors e0, e1, e2:
/// where the neighbours lie near a plane (λ0 ≤ λ1 / 2: a face, or a gently curved surface)
/// n_k = e0; where they spread over two or three planes (an edge, a corner: λ0 ≈ λ1) the
/// plane is undefined, and n_k = g/|g| with g = −Σ_l V_l ∇W_kl, the bisector of the faces
/// (for a box edge (1, 1, 0)/√2, a corner (1, 1, 1)/√3). A point with no neighbour gets 0
/// (no friction). On a lattice of spacing h/2 the row next to an edge tilts by 4.8° (6.8°
/// beside a corner)
/// (measured, tests/test_wall_friction.py).
std::vector<Vec3> wall_normals(const std::vector<Vec3>& x, const std::vector<Real>& volume,
                               const SmoothingKernel& kernel);

/// The rows of parameter_table() (world/settings.hpp) for the boundary model (Akinci et al. 2012,
/// paper Eqs. 8–12): friction, volumes, the bodies' layer and pressure, the walls' pressure,
/// negative pressure and adhesion, in table order.
std::vector<ParamInfo> boundary_parameters();

}  // namespace itsph
