// itsph — the body log: a per-body time series of the rigid bodies, one row per body per
// step, kept until taken (World::take_body_log; recording on by default, only with bodies).
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "rigid/bullet_world.hpp"

namespace itsph {

/// Columns of the per-body time series (World::take_body_log), one row per body per step:
/// the state after the step `step` (1-based count of steps taken) at time `time`, and the
/// fluid force and torque applied during it (Eqs. 13–14). SI units, quaternion (w, x, y, z).
constexpr int kBodyLogColumns = 22;
extern const char* const kBodyLogNames[kBodyLogColumns];

class BodyLog {
   public:
    /// With recording on, one row per body of `bodies` after step `step` at time t [s].
    void record(std::uint64_t step, Real t, const BulletWorld& bodies);
    /// The rows recorded since the last take (row-major, kBodyLogColumns per row).
    std::vector<Real> take();
    /// Forget the rows not taken (a checkpoint was restored).
    void clear() { m_rows.clear(); }
    bool recording() const { return m_recording; }
    void set_recording(bool on) { m_recording = on; }

   private:
    std::vector<Real> m_rows;  ///< rows of kBodyLogColumns not yet taken
    bool m_recording = true;
};

}  // namespace itsph
