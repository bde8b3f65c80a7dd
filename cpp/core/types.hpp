// itsph — basic types shared by every part of the engine.
//
// `Real` is the floating-point type of the whole engine. Bullet is linked in the
// matching precision (its `-float64` libraries); bullet_world.cpp checks
// `sizeof(btScalar) == sizeof(Real)` at compile time.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace itsph {

using Real = double;
using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Index = std::uint32_t;  ///< particle index; 4 G particles is far beyond one node

/// Axis-aligned box [lo, hi] in metres.
struct Box {
    Vec3 lo = Vec3::Zero();  ///< lower corner [m]
    Vec3 hi = Vec3::Zero();  ///< upper corner [m]

    Vec3 size() const { return hi - lo; }
    bool contains(const Vec3& p, Real margin = 0) const {
        return (p.array() >= lo.array() - margin).all() && (p.array() <= hi.array() + margin).all();
    }
};

/// Raised when the simulated state becomes invalid (non-finite value, particle
/// outside the domain). The message names step, time and particle id.
class BlowUpError : public std::runtime_error {
   public:
    using std::runtime_error::runtime_error;
};

}  // namespace itsph
