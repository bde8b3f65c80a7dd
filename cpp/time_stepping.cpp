#include "time_stepping.hpp"

#include <algorithm>
#include <limits>

namespace itsph {

Real condition_dt(const SimParams& p, Real v, Real a) {
    const Real h = p.support();
    Real dt = std::numeric_limits<Real>::infinity();
    if (v > 0) dt = std::min(dt, p.lambda_v * h / v);          // Eq. 15
    if (a > 0) dt = std::min(dt, p.lambda_f * std::sqrt(h / a));  // Eq. 18/20
    return dt;
}

Real system_dt(const SimParams& p, const StateExtrema& e) {
    if (p.scheme == Scheme::Constant) return p.dt_fixed;
    Real dt = std::min(condition_dt(p, e.v_max, e.a_max), p.dt_max);  // Eq. 19
    if (p.lambda_c > 0) dt = std::min(dt, p.lambda_c * p.support() / p.speed_of_sound);
    return dt;
}

}  // namespace itsph
