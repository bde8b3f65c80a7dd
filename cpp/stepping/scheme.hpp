// itsph — a stepping scheme: how one time step runs.
//
// World::step delegates to its scheme. Every scheme runs the same stages in the same
// order, each timed once under its Stage name (world/world.hpp):
//   1. Grid            grid rebuild (and reordering when due); which particles are active
//   2. NeighborLists   fluid–fluid, fluid–boundary and body–fluid lists of the active rows
//   3. DensityPressure ρ (Eq. 9), p (Tait); sleeping particles extrapolated; p_k of bodies
//   4. Accelerations   dv/dt (Eqs. 5, 10, 11) and, from the same ρ, p, v at t, the force of
//                      the fluid on the bodies (Eq. 12). Eq. 12 comes here, before Δt and
//                      before anything moves, so that each fluid–body pair acts on both sides
//                      with the same state (Newton's third law pair by pair).
//   5. TimeStep        Δt of the scheme (it reads the bodies' speeds, Eq. 15)
//   6. PressureSolve   pressure_solver = dfsph: the density solve, its a^p and the bodies' pressure forces
//   7. RigidBodies     Eqs. 13–14, Bullet by the same Δt as the fluid
//   8. Integrate       the fluid's Euler step, the non-penetration guard, the blow-up check
// Under dfsph stage 3 also takes the DFSPH factors and the divergence solve, and stage 4 the
// non-pressure accelerations only (sph/dfsph.hpp); every scheme runs it, the individual ones
// over their active particles (stepping/individual_scheme.hpp).
// A scheme owns its per-particle state (reordered with the fluid) and its part of
// the checkpoint.
#pragma once

#include <memory>

#include "core/fields.hpp"
#include "core/params.hpp"

namespace itsph {

class World;

class SteppingScheme {
   public:
    virtual ~SteppingScheme() = default;

    /// One step from world.time(); Δt at most max_dt. Returns Δt.
    virtual Real step(World& world, Real max_dt) = 0;
    /// The clock after the step just taken, of dt from t (the binned scheme counts exact ticks).
    virtual Real advance_clock(Real t, Real dt) { return t + dt; }
    /// The particle arrays were reordered: new slot s holds the particle that was at order[s].
    virtual void permute(const std::vector<Index>& /*order*/) {}
    /// Particles were taken out (outflow = remove): new slot s holds the particle that was at
    /// kept[s], kept ascending; the others are gone.
    virtual void keep(const std::vector<Index>& /*kept*/) {}

    /// Bytes of the neighbour lists the scheme keeps itself.
    virtual std::size_t neighbor_bytes() const { return 0; }

    /// The scheme's own state for a checkpoint, appended to `out` (nothing for the global schemes).
    virtual void save(FieldSet& /*out*/) const {}
    /// Check the scheme's fields of `in` (std::invalid_argument naming the field) without changing anything.
    virtual void check(const FieldSet& /*in*/, std::size_t /*particles*/) const {}
    /// Take the scheme's fields of `in` (checked before).
    virtual void restore(const FieldSet& /*in*/) {}
};

/// The scheme of params.scheme, for a fluid of n particles at positions x, velocities v.
std::unique_ptr<SteppingScheme> make_scheme(const SimParams& params, const std::vector<Vec3>& x,
                                            const std::vector<Vec3>& v);

}  // namespace itsph
