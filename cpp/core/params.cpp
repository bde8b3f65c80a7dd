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

namespace {

constexpr Real k_inf = std::numeric_limits<Real>::infinity();

/// finite and > lo
ParamRule above(Real lo, const char* note = nullptr) { return ParamRule{lo, k_inf, false, true, true, note}; }
/// finite and >= lo
ParamRule at_least(Real lo, const char* note = nullptr) { return ParamRule{lo, k_inf, true, true, true, note}; }
/// in [lo, hi]
ParamRule within(Real lo, Real hi) { return ParamRule{lo, hi, true, true, true, nullptr}; }
/// >= lo, for an int (always finite)
ParamRule count_from(Real lo, const char* note) { return ParamRule{lo, k_inf, true, true, false, note}; }
/// no bound but finiteness (Vec3 components), or none at all (bool, scheme)
ParamRule finite_only() { return ParamRule{}; }
ParamRule none() { return ParamRule{-k_inf, k_inf, true, true, false, nullptr}; }

[[noreturn]] void reject(const ParamInfo& info, const char* suffix, const std::string& value) {
    std::ostringstream msg;
    msg << info.name << suffix << " must be " << info.rule.text(info.unit) << ", got " << value;
    throw std::invalid_argument(msg.str());
}

std::string shown(Real v) {
    std::ostringstream t;
    t.precision(17);
    t << v;
    return t.str();
}

}  // namespace

const std::vector<ParamInfo>& parameter_table() {
    using P = SimParams;
    static const std::vector<ParamInfo> table = {
        {"particle_radius", &P::particle_radius, "m", above(0),
         "particle radius r; spacing d = 2r, kernel support h = support_factor d (a scene sets it from its particle "
         "count)"},
        {"rest_density", &P::rest_density, "kg/m^3", above(0), "rest density ρ0"},
        {"speed_of_sound", &P::speed_of_sound, "m/s", above(0),
         "c of the Tait equation p = B((ρ/ρ0)^γ − 1), B = ρ0 c²/γ; a scene with fluid sets it to 10 √(2gH), "
         "H the fluid's height"},
        {"gamma", &P::gamma, "-", at_least(1), "Tait exponent γ"},
        {"viscosity", &P::viscosity, "-", at_least(0),
         "artificial viscosity α between fluid particles (paper Eq. 11), under either viscosity_model"},
        {"viscosity_model", &P::viscosity_model, "", none(),
         "the viscosity between fluid particles: artificial (α alone, on approaching pairs) or laminar (ν ∇²v "
         "with kinematic_viscosity, Morris et al. 1997, on every pair, added to α's; viscosity 0 for it alone); "
         "σ at the boundaries either way"},
        {"kinematic_viscosity", &P::kinematic_viscosity, "m^2/s", at_least(0),
         "ν of the laminar viscosity; water's at 20 °C (1.0016 mPa s / 998.2 kg/m^3, IAPWS 2008)"},
        {"boundary_friction", &P::boundary_friction, "-", at_least(0),
         "friction σ at solid boundaries (paper Eq. 11); below about 0.1 a tank at rest never settles"},
        {"boundary_friction_model", &P::boundary_friction_model, "", none(),
         "the velocity σ's Π_ik acts on at a static wall: eq11 (v_ik, the paper's: it damps the approach and the "
         "slip) or normal (v_ik's component along the wall's normal n_k: the approach only, a free-slip wall); "
         "body particles keep eq11"},
        {"boundary_volume_factor", &P::boundary_volume_factor, "-", above(0),
         "γ_b in Ψ_b = γ_b ρ0 V_b (paper Eq. 8); 0.7 puts the density at a wall within 1.5% of ρ0"},
        {"body_layer_depth", &P::body_layer_depth, "r", at_least(0),
         "depth of a rigid body's boundary-particle layer behind its surface, in particle radii"},
        {"extrapolate_body_pressure", &P::extrapolate_body_pressure, "", none(),
         "a body's boundary particle carries the pressure extrapolated from the fluid around it (Adami et al. "
         "2012); false: the fluid particle's own, mirrored (paper Eq. 10)"},
        {"wall_pressure", &P::wall_pressure, "", none(),
         "the pressure a static wall's boundary particle carries into Eq. 10: mirrored (the fluid particle's own "
         "p_i, the paper's) or extrapolated from the fluid around it (Adami et al. 2012)"},
        {"clamp_negative_pressure", &P::clamp_negative_pressure, "", none(), "set p < 0 to 0 (no tensile state)"},
        {"adhesion", &P::adhesion, "-", within(0, 2),
         "k of paper Eq. 10 for p < 0 at boundaries (with clamp_negative_pressure false)"},
        {"gravity", &P::gravity, "m/s^2", finite_only(), "gravity g (y up)"},
        {"scheme", &P::scheme, "", none(),
         "time stepping: constant (Δt = dt_fixed), global (adaptive, Eqs. 15–19), individual (Algorithm 1) or "
         "individual-binned (Algorithm 1 in power-of-two bins); setting it sets lambda_v, lambda_f and lambda_c "
         "to the scheme's defaults (lambda_c: under its density model)"},
        {"dt_fixed", &P::dt_fixed, "s", above(0), "Δt of the constant scheme"},
        {"dt_max", &P::dt_max, "s", above(0), "upper bound of the adaptive steps"},
        {"lambda_v", &P::lambda_v, "-", above(0),
         "CFL factor λ_v: Δt ≤ λ_v h/v_max (Eq. 15); its default depends on the scheme (and under dfsph: 0.2)"},
        {"lambda_f", &P::lambda_f, "-", above(0),
         "force factor λ_f: Δt ≤ λ_f √(h/a_max) (Eqs. 18, 20); its default depends on the scheme"},
        {"lambda_c", &P::lambda_c, "-", at_least(0, "0: off"),
         "acoustic factor λ_c: Δt ≤ λ_c h/c; its default depends on the scheme, and under the individual "
         "schemes on the density model (continuity: 0.2); setting density_model sets it to that default"},
        {"lambda_nu", &P::lambda_nu, "-", at_least(0, "0: off"),
         "dfsph: viscous factor λ_ν, Δt ≤ λ_ν h/(c max(viscosity, boundary_friction)): the explicit viscosity "
         "and wall friction scale with c, which no longer bounds the step; under the individual schemes the "
         "friction's bound holds only for the particles with boundary neighbours"},
        {"step_ratio", &P::step_ratio, "-", at_least(0, "0: off"),
         "individual schemes: no particle's step more than this times a neighbour's (Saitoh & Makino 2009), over "
         "its own list and the active particles' fresh lists, so that a sleeping particle whose neighbour's step "
         "dropped wakes at the next step; setting pressure_solver to dfsph sets it to 2"},
        {"reorder_every", &P::reorder_every, "steps", count_from(0, "0: never"),
         "steps between Z-order reorderings of the particle arrays, for locality (with neighbor_skin > 0: at the "
         "first rebuild of the lists after that many steps)"},
        {"neighbor_skin", &P::neighbor_skin, "r", within(0, 4),
         "Verlet skin in particle radii: neighbour candidates within h + skin are found on the grid and reused "
         "until some fluid or body particle has moved half the skin; each step's lists are the candidates within "
         "h (0: a grid search every step)"},
        {"force_all_active", &P::force_all_active, "", none(),
         "individual schemes: update every particle every step (then equal to global bit for bit; a test of the "
         "scheme)"},
        {"density_model", &P::density_model, "", none(),
         "summation: ρ from the kernel sum every step (Eq. 9); continuity: ρ integrated from dρ/dt (Eq. 1) with "
         "the schemes' Euler step, from initial_pressure at t = 0; setting it sets lambda_c to the scheme's default "
         "under it"},
        {"density_diffusion", &P::density_diffusion, "", none(),
         "continuity only: density diffusion in dρ/dt, none, molteni (Molteni & Colagrossi 2009) or fourtakas "
         "(its hydrostatic part removed, Fourtakas et al. 2019)"},
        {"delta", &P::delta, "-", at_least(0), "δ of the density diffusion term, δ (h/2) c Σ_j ψ_ij·∇W_ij m/ρ_j"},
        {"initial_pressure", &P::initial_pressure, "", none(),
         "continuity only: the state at t = 0, zero (ρ = ρ0), hydrostatic (p = ρ0 |g| times the depth below the "
         "top particle of the column + r, ρ from Tait) or released (the pressure at the instant a column is "
         "released: Laplace's equation on the initial lattice, p = 0 on every free face, ∂p/∂n = ρ0 g·n at walls; "
         "hydrostatic behind a dam-break column, zero at its open face)"},
        {"kernel", &P::kernel, "", none(),
         "the smoothing kernel W: cubic (the cubic spline, Monaghan 1992) or wendland (Wendland C2)"},
        {"support_factor", &P::support_factor, "d", within(1.5, 4),
         "kernel support h in spacings d = 2r (2: h = 4r); the neighbour search, the time-step conditions "
         "(λ h) and the viscosity (α h c) follow h"},
        {"outflow", &P::outflow, "", none(),
         "a fluid particle that ends a step outside the domain: error (a BlowUpError) or remove (taken out of "
         "the simulation, counted in stats['escaped'], with its mass, when it left through the domain's top face "
         "over an open top; through another face, or at speed_of_sound or faster, or the fluid's mechanical "
         "energy up by half its initial potential range, a BlowUpError)"},
        {"pressure_solver", &P::pressure_solver, "", none(),
         "wcsph (p from ρ by the Tait equation, c bounds the step: lambda_c) or dfsph (divergence-free SPH, Bender "
         "& Koschier 2017: p solved by relaxed Jacobi iterations so that Dρ/Dt = 0 and ρ = ρ0; the step is bound "
         "by the flow alone, lambda_c unused; c only scales the viscosity and friction); dfsph needs summation "
         "density and mirrors p_i at every boundary; setting it to dfsph sets density_model, density_diffusion, "
         "initial_pressure and wall_pressure to their defaults, lambda_v to 0.2 and lambda_f to 0.25 under every "
         "scheme, and step_ratio to 2"},
        {"dfsph_max_error", &P::dfsph_max_error, "%", above(0),
         "dfsph: the density solve stops when the average compression is at most this percentage of ρ0"},
        {"dfsph_max_error_v", &P::dfsph_max_error_v, "%", above(0),
         "dfsph: the divergence solve stops when the average Dρ/Dt is at most this percentage of ρ0 per Δt"},
        {"dfsph_min_iterations", &P::dfsph_min_iterations, "", count_from(1, nullptr),
         "dfsph: density solve iterations at least"},
        {"dfsph_max_iterations", &P::dfsph_max_iterations, "", count_from(1, nullptr),
         "dfsph: density solve iterations at most"},
        {"dfsph_min_iterations_v", &P::dfsph_min_iterations_v, "", count_from(0, nullptr),
         "dfsph: divergence solve iterations at least"},
        {"dfsph_max_iterations_v", &P::dfsph_max_iterations_v, "", count_from(0, nullptr),
         "dfsph: divergence solve iterations at most (0: no divergence solve)"},
        {"dfsph_chebyshev", &P::dfsph_chebyshev, "-", ParamRule{0, 1, true, false, true, "0: off"},
         "dfsph: the spectral radius ρ the Chebyshev acceleration of the density solve's relaxed Jacobi "
         "iterations assumes (Wang 2015): from the third iteration on, π ← max(ω_k (π_Jacobi − π_prev) + "
         "π_prev, 0), ω_2 = 2/(2 − ρ²), ω_k+1 = 4/(4 − ρ² ω_k); 0: plain relaxed Jacobi (the divergence "
         "solve's, always)"},
    };
    return table;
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

void validate(const SimParams& p) {
    for (const ParamInfo& info : parameter_table()) {
        std::visit(Overloaded{[&](Real SimParams::*m) {
                                  if (!info.rule.admits(p.*m)) reject(info, "", shown(p.*m));
                              },
                              [&](int SimParams::*m) {
                                  if (!info.rule.admits(p.*m)) reject(info, "", std::to_string(p.*m));
                              },
                              [&](Vec3 SimParams::*m) {
                                  const char* suffix[] = {"[0]", "[1]", "[2]"};
                                  for (int a = 0; a < 3; ++a)
                                      if (!info.rule.admits((p.*m)[a])) reject(info, suffix[a], shown((p.*m)[a]));
                              },
                              [](bool SimParams::*) {}, [](auto) {}},
                   info.member);
    }
    if (p.pressure_solver != PressureSolver::Dfsph) return;
    const auto conflict = [](const std::string& field, const std::string& value, const std::string& rule) {
        throw std::invalid_argument(field + " = '" + value + "' must not be used with pressure_solver = 'dfsph': " + rule);
    };
    if (p.density_model != DensityModel::Summation)
        conflict("density_model", choice_name(p.density_model), "DFSPH solves for the summation density (Eq. 9)");
    if (p.wall_pressure != WallPressure::Mirrored)
        conflict("wall_pressure", choice_name(p.wall_pressure), "DFSPH mirrors p_i at the walls");
    if (p.dfsph_min_iterations > p.dfsph_max_iterations)
        throw std::invalid_argument("dfsph_min_iterations must be at most dfsph_max_iterations (" +
                                    std::to_string(p.dfsph_max_iterations) + "), got " +
                                    std::to_string(p.dfsph_min_iterations));
    if (p.dfsph_min_iterations_v > p.dfsph_max_iterations_v)
        throw std::invalid_argument("dfsph_min_iterations_v must be at most dfsph_max_iterations_v (" +
                                    std::to_string(p.dfsph_max_iterations_v) + "), got " +
                                    std::to_string(p.dfsph_min_iterations_v));
}

}  // namespace itsph
