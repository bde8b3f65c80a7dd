#include "world/outflow.hpp"

#include <algorithm>

namespace itsph {

OutflowRule outflow_rule(const SimParams& p, const SolidGeometry& solids, const Box& domain) {
    OutflowRule r;
    r.remove = p.outflow == Outflow::Remove;
    if (!r.remove) return r;
    r.max_speed = p.speed_of_sound;
    if (!solids.has_container || solids.open_top) r.top = domain.hi[1];  // closed: nothing leaves
    return r;
}

Real mechanical_energy(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Real mass, const Vec3& g) {
    Real e = 0;
    for (std::size_t i = 0; i < x.size(); ++i) e += specific_energy(x[i], v[i], g);
    return mass * e;
}

Real potential_range(const std::vector<Vec3>& x, Real mass, const Vec3& g) {
    const Real gn = g.norm();
    if (!(gn > 0) || x.empty()) return 0;
    const Vec3 up = -g / gn;
    Real lowest = std::numeric_limits<Real>::infinity(), sum = 0;
    for (const Vec3& p : x) lowest = std::min(lowest, up.dot(p));
    for (const Vec3& p : x) sum += up.dot(p) - lowest;
    return mass * gn * sum;
}

}  // namespace itsph
