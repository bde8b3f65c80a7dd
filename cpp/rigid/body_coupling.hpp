// itsph — two-way rigid–fluid coupling (paper Section IV, Eqs. 12–14).
//
// Each dynamic box (or mesh body, rigid/mesh_shape.hpp) is sampled with one layer of boundary particles body_layer_depth·r
// behind its surface, with Akinci volumes of its own, appended to the BoundarySet
// after the static solids. Per step, in the stage order every scheme runs:
//   neighbour lists   the fluid neighbours of every body particle            find_fluid_neighbors
//   density/pressure  p_k of the body particles (Adami et al. 2012)         extrapolate_pressures
//   accelerations     Eq. 12, the counterpart of the fluid's Eqs. 10–11     compute_forces
//                     (one pair term, sph/akinci_boundary.hpp)
//   time step         Eq. 15 for the bodies' particles; under individual     cfl_dt, wake
//                     stepping, line 17 with moving boundary neighbours
//   rigid bodies      Eqs. 13–14 summed per body in a fixed order, Bullet    advance
//                     by Δt, then x = R x_local + c, v = v_c + ω × (x − c)
//   integrate         the non-penetration guard at the bodies' layer boxes  enforce
// A scene without dynamic bodies has no BodyCoupling and no Bullet world.
#pragma once

#include <memory>

#include "core/params.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "rigid/bullet_world.hpp"
#include "sph/boundary.hpp"
#include "sph/fluid_state.hpp"
#include "sph/wcsph.hpp"

namespace itsph {

class BodyCoupling {
   public:
    /// Sample `bodies` (orientations normalised) into `boundary` (after its static particles)
    /// and build the Bullet world with the static solids of `solids`.
    BodyCoupling(const std::vector<RigidBodySettings>& bodies, const SolidGeometry& solids, const SimParams& params,
                 const WcsphConstants& constants, BoundarySet& boundary);

    const BulletWorld& bullet() const { return *m_bullet; }
    std::size_t size() const { return m_bullet->size(); }

    /// The fluid neighbours of every body particle (CSR, row r = body particle static_count + r).
    void find_fluid_neighbors(const NeighborGrid& fluid_grid, const FluidState& fluid, const BoundarySet& boundary);
    /// p_k = Σ_i (p_i + ρ_i g·(x_k − x_i)) W_ik / Σ_i W_ik (Adami et al. 2012, a wall at rest);
    /// only with SimParams::extrapolate_body_pressure.
    void extrapolate_pressures(const FluidState& fluid, BoundarySet& boundary) const;
    /// Eq. 12 on every body particle: F_k = m Ψ_k Σ_i c_ik ∇W_ik; without `with_pressure` the
    /// friction of Eq. 11 alone (DFSPH adds the pressure part after its solves).
    void compute_forces(const FluidState& fluid, BoundarySet& boundary, bool with_pressure = true) const;
    /// Eq. 12's pressure part with the mirrored pressure `pressure` (N,) and the boundary factor
    /// k_b (`factor`): F_k += m Ψ_k Σ_i k_b p_i/ρ_i² ∇W_ik, the counterpart of the fluid's term.
    void add_pressure_forces(const FluidState& fluid, BoundarySet& boundary, const std::vector<Real>& pressure,
                             Real factor) const;
    /// Eq. 15 for the bodies' particles: Δt ≤ λ_v h / max_k |v_k| (infinite when all rest).
    Real cfl_dt(const BoundarySet& boundary) const;
    /// Line 17 with moving boundary neighbours: Δt_i ≤ λ_v h / |v_i − v_k|.
    void wake(const FluidState& fluid, const BoundarySet& boundary, std::vector<Real>& individual_dt) const;
    /// Eqs. 13–14, Bullet by dt; the body particles and layer boxes follow.
    void advance(Real dt, BoundarySet& boundary);
    /// The guard at the bodies' layer boxes; true when it moved x.
    bool enforce(Vec3& x, Vec3& v) const {
        bool corrected = false;
        for (const MovingBox& b : m_boxes) corrected = b.enforce(x, v) || corrected;
        for (const MovingHull& h : m_hulls) corrected = h.enforce(x, v) || corrected;
        return corrected;
    }

    /// Checkpoints: the Bullet bodies, then the body particles' x and v are put back by the caller.
    std::vector<BulletBodyState> save() const { return m_bullet->save(); }
    void restore(const std::vector<BulletBodyState>& states);

   private:
    void place_particles(BoundarySet& boundary) const;
    void place_boxes();
    Vec3 layer_half(const Vec3& size) const;  ///< half extents of a layer box: size/2 − body_layer_depth·r

    SimParams m_params;
    const WcsphConstants& m_constants;
    std::unique_ptr<BulletWorld> m_bullet;
    std::size_t m_static_count;
    std::vector<Index> m_rows;          ///< boundary indices of the body particles
    NeighborList m_fluid_nbrs;          ///< fluid neighbours of each body particle
    std::vector<MovingBox> m_boxes;     ///< the bodies' layer boxes after they moved
    std::vector<MovingHull> m_hulls;    ///< the mesh bodies' convex layer pieces after they moved
};

}  // namespace itsph
