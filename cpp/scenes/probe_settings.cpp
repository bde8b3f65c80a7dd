#include "scenes/probe_settings.hpp"

#include <stdexcept>

namespace itsph {

ProbeKind parse_probe_kind(const std::string& name) {
    if (name == "height") return ProbeKind::Height;
    if (name == "pressure") return ProbeKind::Pressure;
    if (name == "front") return ProbeKind::Front;
    throw std::invalid_argument("probe kind must be one of height, pressure, front, got '" + name + "'");
}

std::string probe_kind_name(ProbeKind k) {
    switch (k) {
        case ProbeKind::Height: return "height";
        case ProbeKind::Pressure: return "pressure";
        case ProbeKind::Front: return "front";
    }
    return "?";
}

}  // namespace itsph
