// itsph — checkpoints: the complete dynamic state of a World, to continue a run later.
//
// A World is rebuilt from its settings and scene (the immutable part: boundary
// particles, Akinci volumes, grids, the Bullet world's static bodies), then given a
// WorldCheckpoint: every per-particle array of the fluid in its current row order
// (ids, the individual-stepping state and the DFSPH warm starts included), the clock and the run totals,
// the persistent neighbour lists of the individual scheme (inactive particles keep
// the lists of their last update, so results depend on them), the positions and
// velocities of the bodies' boundary particles, and each Bullet body as Bullet holds
// it (basis matrix, origin, velocities). The reorder schedule follows from the step
// count. With the same thread count the restored World continues bit for bit —
// except after a body has touched a wall or another body: Bullet's contact caches
// (persistent manifolds with warm-starting impulses) are not part of the checkpoint.
#pragma once

#include "core/fields.hpp"
#include "world/world.hpp"

namespace itsph {

struct WorldCheckpoint {
    /// The layout below; bumped on any change (2: escaped particles; 3: the pressure_solve stage,
    /// the DFSPH warm starts and iteration counts; 4: the DFSPH errors per particle, for the
    /// individual schemes' stopping rule).
    static constexpr int kVersion = 4;
    Real time = 0;                      ///< t [s]
    RunStats stats;                     ///< totals so far (stats.steps drives the reorder schedule)
    StepReport report;                  ///< the last step's report
    /// The named arrays: the fluid's fields (FluidState::for_each_field, in the World's current
    /// row order), the scheme's (SteppingScheme::save), body_particle_x and body_particle_v.
    /// With outflow = remove the fluid has created − stats.escaped rows, ids a subset of 0 .. created − 1.
    FieldSet fields;
    std::vector<BulletBodyState> bodies;  ///< (bodies,)
};

}  // namespace itsph
