// itsph — a probe's settings: what one gauge of an experiment measures and where, a plain
// value that a scene carries (scenes/scenes.hpp) and a ProbeSet evaluates (io/probes.hpp,
// which describes the three kinds).
#pragma once

#include <limits>
#include <string>

#include "core/types.hpp"

namespace itsph {

enum class ProbeKind { Height, Pressure, Front };

ProbeKind parse_probe_kind(const std::string& name);  ///< "height" | "pressure" | "front"
std::string probe_kind_name(ProbeKind k);

/// One probe: what it measures and where. Fields unused by a kind are ignored.
struct ProbeSettings {
    std::string name;                 ///< column name in probes.csv: non-empty, no ',', unique in a set
    ProbeKind kind = ProbeKind::Height;
    /// height: (x, ·, z) of the vertical line; pressure: the sensor point on the surface [m]
    Vec3 position = Vec3::Zero();
    /// height: lower and upper end of the line [m]; NaN: the domain's floor / top
    Real y_lo = std::numeric_limits<Real>::quiet_NaN();
    Real y_hi = std::numeric_limits<Real>::quiet_NaN();
    Vec3 normal = Vec3(1, 0, 0);      ///< pressure: outward normal of the solid surface (into the fluid) [-]
    Real offset = std::numeric_limits<Real>::quiet_NaN();  ///< pressure: distance into the fluid [m]; NaN: r
    int axis = 0;                     ///< front: 0 (x), 1 (y) or 2 (z)
    int direction = 1;                ///< front: +1 largest coordinate, −1 smallest
    int min_neighbors = 5;            ///< front: fluid neighbours within h (itself included) to count [-]
};

}  // namespace itsph
