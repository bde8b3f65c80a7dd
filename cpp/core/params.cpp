#include "core/params.hpp"

#include <sstream>

namespace itsph {

Scheme parse_scheme(const std::string& name) {
    if (name == "constant") return Scheme::Constant;
    if (name == "global") return Scheme::Global;
    if (name == "individual") return Scheme::Individual;
    if (name == "individual-binned") return Scheme::IndividualBinned;
    throw std::invalid_argument("scheme must be 'constant', 'global', 'individual' or 'individual-binned', got '" +
                                name + "'");
}

std::string scheme_name(Scheme s) {
    switch (s) {
        case Scheme::Constant: return "constant";
        case Scheme::Global: return "global";
        case Scheme::Individual: return "individual";
        case Scheme::IndividualBinned: return "individual-binned";
    }
    return "?";
}

namespace {

void require(bool ok, const char* field, Real value, const char* rule) {
    if (ok) return;
    std::ostringstream msg;
    msg.precision(17);
    msg << field << " must be " << rule << ", got " << value;
    throw std::invalid_argument(msg.str());
}

}  // namespace

void apply_scheme_defaults(SimParams& p, Scheme s) {
    p.scheme = s;
    if (is_individual(s)) {
        p.lambda_v = 0.05;
        p.lambda_f = 0.025;
        p.lambda_c = 0;
    } else {  // the SimParams defaults are the global scheme's
        const SimParams defaults;
        p.lambda_v = defaults.lambda_v;
        p.lambda_f = defaults.lambda_f;
        p.lambda_c = defaults.lambda_c;
    }
}

void validate(const SimParams& p) {
    require(std::isfinite(p.particle_radius) && p.particle_radius > 0, "particle_radius", p.particle_radius, "finite and > 0 [m]");
    require(std::isfinite(p.rest_density) && p.rest_density > 0, "rest_density", p.rest_density, "finite and > 0 [kg/m^3]");
    require(std::isfinite(p.speed_of_sound) && p.speed_of_sound > 0, "speed_of_sound", p.speed_of_sound, "finite and > 0 [m/s]");
    require(std::isfinite(p.gamma) && p.gamma >= 1, "gamma", p.gamma, "finite and >= 1");
    require(std::isfinite(p.viscosity) && p.viscosity >= 0, "viscosity", p.viscosity, "finite and >= 0");
    require(std::isfinite(p.boundary_friction) && p.boundary_friction >= 0, "boundary_friction", p.boundary_friction, "finite and >= 0");
    require(std::isfinite(p.boundary_volume_factor) && p.boundary_volume_factor > 0, "boundary_volume_factor",
            p.boundary_volume_factor, "finite and > 0");
    require(std::isfinite(p.body_layer_depth) && p.body_layer_depth >= 0, "body_layer_depth", p.body_layer_depth,
            "finite and >= 0");
    require(std::isfinite(p.adhesion) && p.adhesion >= 0 && p.adhesion <= 2, "adhesion", p.adhesion, "in [0, 2]");
    for (int a = 0; a < 3; ++a) require(std::isfinite(p.gravity[a]), "gravity", p.gravity[a], "finite [m/s^2]");
    require(std::isfinite(p.dt_fixed) && p.dt_fixed > 0, "dt_fixed", p.dt_fixed, "finite and > 0 [s]");
    require(std::isfinite(p.dt_max) && p.dt_max > 0, "dt_max", p.dt_max, "finite and > 0 [s]");
    require(std::isfinite(p.lambda_v) && p.lambda_v > 0, "lambda_v", p.lambda_v, "finite and > 0");
    require(std::isfinite(p.lambda_f) && p.lambda_f > 0, "lambda_f", p.lambda_f, "finite and > 0");
    require(std::isfinite(p.lambda_c) && p.lambda_c >= 0, "lambda_c", p.lambda_c, "finite and >= 0 (0: off)");
    require(p.reorder_every >= 0, "reorder_every", p.reorder_every, ">= 0 (0: never)");
}

}  // namespace itsph
