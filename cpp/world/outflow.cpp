#include "world/outflow.hpp"

#include <algorithm>
#include <sstream>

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

EnergyBound::EnergyBound(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Real mass, const Vec3& g)
    : m_mass(mass),
      m_gravity(g),
      m_energy0(mechanical_energy(x, v, mass, g)),
      m_energy_scale(potential_range(x, mass, g)) {}

std::string EnergyBound::check(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Real escaped_energy,
                               std::size_t& fastest) const {
    if (!(m_energy_scale > 0) || x.empty()) return {};
    const Real energy = mechanical_energy(x, v, m_mass, m_gravity) + escaped_energy;
    const Real gain = (energy - m_energy0) / m_energy_scale;
    if (!(gain > OutflowRule::kEnergyGainBound)) return {};
    fastest = 0;
    for (std::size_t i = 1; i < x.size(); ++i)
        if (v[i].squaredNorm() > v[fastest].squaredNorm()) fastest = i;
    std::ostringstream why;
    why.precision(6);
    why << ", the fastest; the fluid's mechanical energy, with the " << escaped_energy
        << " J its escaped particles carried out, has risen by " << gain
        << " of its initial potential range (" << m_energy_scale << " J) since t = 0, more than the bound "
        << OutflowRule::kEnergyGainBound << " of outflow = 'remove'";
    return why.str();
}

std::vector<ParamInfo> outflow_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"outflow", &P::outflow, "", R::none(),
         "a fluid particle that ends a step outside the domain: error (a BlowUpError) or remove (taken out of "
         "the simulation, counted in stats['escaped'], with its mass, when it left through the domain's top face "
         "over an open top; through another face, or at speed_of_sound or faster, or the fluid's mechanical "
         "energy up by half its initial potential range, a BlowUpError)"},
    };
}

}  // namespace itsph
