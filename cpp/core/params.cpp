#include "core/params.hpp"

#include <sstream>

namespace itsph {

template <>
const std::vector<std::string>& choice_names<Scheme>() {
    static const std::vector<std::string> names = {"constant", "global", "individual", "individual-binned"};
    return names;
}
template <>
const std::vector<std::string>& choice_names<DensityModel>() {
    static const std::vector<std::string> names = {"summation", "continuity"};
    return names;
}
template <>
const std::vector<std::string>& choice_names<DensityDiffusion>() {
    static const std::vector<std::string> names = {"none", "molteni", "fourtakas"};
    return names;
}
template <>
const std::vector<std::string>& choice_names<InitialPressure>() {
    static const std::vector<std::string> names = {"zero", "hydrostatic", "released"};
    return names;
}

template <>
const std::vector<std::string>& choice_names<WallPressure>() {
    static const std::vector<std::string> names = {"mirrored", "extrapolated"};
    return names;
}

template <>
const std::vector<std::string>& choice_names<BoundaryFrictionModel>() {
    static const std::vector<std::string> names = {"eq11", "normal"};
    return names;
}

template <>
const std::vector<std::string>& choice_names<KernelKind>() {
    static const std::vector<std::string> names = {"cubic", "wendland"};
    return names;
}

template <>
const std::vector<std::string>& choice_names<ViscosityModel>() {
    static const std::vector<std::string> names = {"artificial", "laminar"};
    return names;
}

template <>
const std::vector<std::string>& choice_names<Outflow>() {
    static const std::vector<std::string> names = {"error", "remove"};
    return names;
}

template <>
const std::vector<std::string>& choice_names<PressureSolver>() {
    static const std::vector<std::string> names = {"wcsph", "dfsph"};
    return names;
}

std::string choice_list(const std::vector<std::string>& names) {
    std::string t;
    for (std::size_t k = 0; k < names.size(); ++k)
        t += (k == 0 ? "'" : k + 1 == names.size() ? " or '" : ", '") + names[k] + "'";
    return t;
}

const std::vector<Scheme>& all_schemes() {
    static const std::vector<Scheme> schemes = {Scheme::Constant, Scheme::Global, Scheme::Individual,
                                                Scheme::IndividualBinned};
    return schemes;
}

bool ParamRule::admits(Real v) const {
    if (finite && !std::isfinite(v)) return false;
    const bool above = min_inclusive ? v >= min : v > min;  // false for NaN
    const bool below = max_inclusive ? v <= max : v < max;
    return above && below;
}

std::string ParamRule::text(const char* unit) const {
    std::ostringstream t;
    const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
    if (has_min && has_max) {
        t << "in " << (min_inclusive ? "[" : "(") << min << ", " << max << (max_inclusive ? "]" : ")");
    } else if (has_min || has_max) {
        if (finite) t << "finite and ";
        if (has_min) t << (min_inclusive ? ">= " : "> ") << min;
        else t << (max_inclusive ? "<= " : "< ") << max;
    } else {
        t << (finite ? "finite" : "any value");
    }
    if (unit && *unit && std::string(unit) != "-") t << " [" << unit << "]";
    if (note) t << " (" << note << ")";
    return t.str();
}

const char* ParamInfo::type() const {
    return std::visit(Overloaded{[](Real SimParams::*) { return "float"; }, [](int SimParams::*) { return "int"; },
                                 [](bool SimParams::*) { return "bool"; }, [](Vec3 SimParams::*) { return "vec3"; },
                                 [](auto) { return "choice"; }},
                      member);
}

std::vector<std::string> ParamInfo::choices() const {
    return std::visit(
        [](auto m) {
            if constexpr (is_choice_member<decltype(m)>) return choice_names<typename MemberType<decltype(m)>::type>();
            else return std::vector<std::string>{};
        },
        member);
}

std::string ParamInfo::rule_text() const {
    return std::visit(Overloaded{[&](Real SimParams::*) { return rule.text(); },
                                 [&](int SimParams::*) { return rule.text(); },
                                 [](bool SimParams::*) { return std::string("true or false"); },
                                 [&](Vec3 SimParams::*) { return rule.text(); },  // of each component
                                 [&](auto) { return choice_list(choices()); }},
                      member);
}

void apply_scheme_defaults(SimParams& p, Scheme s) {
    p.scheme = s;
    const SimParams defaults;  // the global scheme's
    // Under dfsph every scheme takes the peer's CFL factor: the paper's individual factors are WCSPH's
    const bool dfsph = p.pressure_solver == PressureSolver::Dfsph;
    p.lambda_v = dfsph ? kDfsphLambdaV : is_individual(s) ? 0.05 : defaults.lambda_v;
    p.lambda_f = is_individual(s) && !dfsph ? 0.025 : defaults.lambda_f;
    apply_density_model_defaults(p);
}

void apply_density_model_defaults(SimParams& p) {
    const bool sleeps = is_individual(p.scheme) && p.density_model == DensityModel::Summation;
    p.lambda_c = sleeps ? 0 : SimParams().lambda_c;
}

void apply_pressure_solver_defaults(SimParams& p, PressureSolver s) {
    p.pressure_solver = s;
    if (s != PressureSolver::Dfsph) return;
    const SimParams defaults;
    p.density_model = defaults.density_model;
    p.density_diffusion = defaults.density_diffusion;
    p.initial_pressure = defaults.initial_pressure;
    p.wall_pressure = defaults.wall_pressure;
    p.lambda_v = kDfsphLambdaV;
    p.lambda_f = defaults.lambda_f;
    p.step_ratio = kDfsphStepRatio;
}

}  // namespace itsph
