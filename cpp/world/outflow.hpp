// itsph — the outflow rule: what becomes of a fluid particle that ends a step outside the
// domain, and the explosion detector that replaces the domain's top when particles may leave.
//
// outflow = error (the default): any particle outside the domain, or with a non-finite
// state, is a blow-up; the domain's faces catch every runaway.
//
// outflow = remove: a particle that left through the domain's top face over an open
// container (the domain reaches the container's height above its top, scenes/scene_setup.cpp)
// has escaped, and the World takes it out of the simulation and counts it (DualSPHysics keeps
// such "excluded" particles apart and counts them too). Only there: the non-penetration guard
// holds the container's side walls up to any height, so a particle out through another face
// went through a wall, which the guard makes impossible for a healthy step; it is still a
// blow-up, as is a non-finite state, and so is anything leaving a closed container. A world
// built from raw particles has no walls known: its top face lets particles out as a scene's.
//
// Once the top lets particles go, it no longer catches an explosion, so with remove two
// detectors stand in for it:
//   - per particle: |v| ≥ c, the speed of sound of the Tait equation. At Mach 1 the weakly
//     compressible model no longer holds (it assumes |v| ≪ c, c = 10 v_max by design).
//   - for the fluid as a whole: its mechanical energy, plus the energy the escaped particles
//     carried out when they left, above its value at t = 0 by more than kEnergyGainBound of
//     the initial potential range (Σ m |g| height above the lowest particle). Gravity-driven
//     flow between walls only loses mechanical energy; an explosion whose particles leave
//     below the speed of sound (measured, bench/validation/REPORT.md) gains it.
// Both are off with error, so that setting behaves bit for bit as before the rule existed.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "core/params.hpp"
#include "core/types.hpp"
#include "sph/boundary.hpp"

namespace itsph {

enum class Fate : std::uint8_t {
    Inside,   ///< in the domain, finite, below the speed of sound (when checked)
    Escaped,  ///< left through the domain's top face over an open top (outflow = remove only)
    BlownUp,  ///< non-finite, out through a wall, or at or above the speed of sound (remove)
};

struct OutflowRule {
    static constexpr Real kEnergyGainBound = 0.5;  ///< of the initial potential range [-]

    bool remove = false;                                     ///< outflow = remove
    Real top = std::numeric_limits<Real>::infinity();        ///< y of the face particles may leave by [m]
    Real max_speed = std::numeric_limits<Real>::infinity();  ///< c [m/s]: at or above, a blow-up (remove)

    Fate fate(const Vec3& x, const Vec3& v, const Box& domain) const {
        if (!x.allFinite() || !v.allFinite()) return Fate::BlownUp;
        if (remove && v.squaredNorm() >= max_speed * max_speed) return Fate::BlownUp;
        if (domain.contains(x)) return Fate::Inside;
        return remove && x[1] > top ? Fate::Escaped : Fate::BlownUp;
    }
};

/// The rule of p.outflow for a world of these solids (solids.has_container false: raw particles) and domain.
OutflowRule outflow_rule(const SimParams& p, const SolidGeometry& solids, const Box& domain);

/// outflow = remove: the detector for the fluid as a whole, its reference taken at t = 0.
class EnergyBound {
   public:
    EnergyBound() = default;  ///< off: check() never fires
    /// The reference of a fluid at x, v of particles of `mass` [kg] under gravity g [m/s^2].
    EnergyBound(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Real mass, const Vec3& g);
    /// Empty while the fluid at x, v, with the `escaped_energy` [J] its escaped particles
    /// carried out, has gained at most kEnergyGainBound of the initial potential range since
    /// t = 0; otherwise the broken rule, for the blow-up report, and `fastest` the fastest particle.
    std::string check(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Real escaped_energy,
                      std::size_t& fastest) const;

   private:
    Real m_mass = 0;
    Vec3 m_gravity = Vec3::Zero();
    Real m_energy0 = 0;       ///< mechanical energy of the fluid at t = 0 [J]
    Real m_energy_scale = 0;  ///< its potential range at t = 0 [J]
};

/// ½ |v|² − g·x: the mechanical energy of a particle per unit mass [J/kg].
inline Real specific_energy(const Vec3& x, const Vec3& v, const Vec3& g) { return Real(0.5) * v.squaredNorm() - g.dot(x); }
/// Σ_i ½ m |v_i|² − m g·x_i over rows [0, n) of x and v, in row order [J].
Real mechanical_energy(const std::vector<Vec3>& x, const std::vector<Vec3>& v, Real mass, const Vec3& g);
/// Σ_i m |g| (height_i − lowest height), height along −g [J]: the normalisation of the energy bound.
Real potential_range(const std::vector<Vec3>& x, Real mass, const Vec3& g);

/// The rows of parameter_table() (world/settings.hpp) for the outflow rule, in table order.
std::vector<ParamInfo> outflow_parameters();

}  // namespace itsph
