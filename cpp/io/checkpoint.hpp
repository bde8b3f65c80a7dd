// itsph — checkpoints: the complete dynamic state of a World, to continue a run later.
//
// A World is rebuilt from its settings and scene (the immutable part: boundary
// particles, Akinci volumes, grids, the Bullet world's static bodies), then given a
// WorldCheckpoint: every per-particle array of the fluid in its current row order
// (ids and the individual-stepping state included), the clock and the run totals,
// the persistent neighbour lists of the individual scheme (inactive particles keep
// the lists of their last update, so results depend on them), the positions and
// velocities of the bodies' boundary particles, and each Bullet body as Bullet holds
// it (basis matrix, origin, velocities). The reorder schedule follows from the step
// count. With the same thread count the restored World continues bit for bit —
// except after a body has touched a wall or another body: Bullet's contact caches
// (persistent manifolds with warm-starting impulses) are not part of the checkpoint.
#pragma once

#include "world/world.hpp"

namespace itsph {

struct WorldCheckpoint {
    static constexpr int kVersion = 1;  ///< the layout below; bumped on any change
    Real time = 0;                      ///< t [s]
    RunStats stats;                     ///< totals so far (stats.steps drives the reorder schedule)
    StepReport report;                  ///< the last step's report
    FluidState fluid;                   ///< every per-particle array, in the World's current row order
    NeighborList all_fluid_nbrs;        ///< individual: every particle's fluid neighbours from its last update
    bool all_lists_valid = false;       ///< individual: all_fluid_nbrs matches the rows
    std::uint64_t tick = 0;             ///< individual-binned: the clock in ticks (bins and due ticks are in `fluid`)
    std::vector<Vec3> body_particle_x;  ///< dynamic boundary particles [m], (D,)
    std::vector<Vec3> body_particle_v;  ///< [m/s], (D,)
    std::vector<BulletBodyState> bodies;  ///< (bodies,)
};

}  // namespace itsph
