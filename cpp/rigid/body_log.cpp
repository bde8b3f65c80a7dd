#include "rigid/body_log.hpp"

namespace itsph {

const char* const kBodyLogNames[kBodyLogColumns] = {
    "step", "time", "body", "x",  "y",  "z",  "qw", "qx", "qy", "qz", "vx",
    "vy",   "vz",   "wx",   "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz"};

void BodyLog::record(std::uint64_t step, Real t, const BulletWorld& bodies) {
    if (!m_recording) return;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
        const RigidBodyState& s = bodies.state(b);
        const Real row[kBodyLogColumns] = {
            static_cast<Real>(step), t, static_cast<Real>(b),
            s.position[0], s.position[1], s.position[2],
            s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z(),
            s.velocity[0], s.velocity[1], s.velocity[2],
            s.angular_velocity[0], s.angular_velocity[1], s.angular_velocity[2],
            s.fluid_force[0], s.fluid_force[1], s.fluid_force[2],
            s.fluid_torque[0], s.fluid_torque[1], s.fluid_torque[2]};
        m_rows.insert(m_rows.end(), row, row + kBodyLogColumns);
    }
}

std::vector<Real> BodyLog::take() {
    std::vector<Real> out;
    out.swap(m_rows);
    return out;
}

}  // namespace itsph
