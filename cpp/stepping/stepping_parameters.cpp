#include "stepping/stepping_parameters.hpp"

namespace itsph {

std::vector<ParamInfo> time_step_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"scheme", &P::scheme, "", R::none(),
         "time stepping: constant (Δt = dt_fixed), global (adaptive, Eqs. 15–19), individual (Algorithm 1) or "
         "individual-binned (Algorithm 1 in power-of-two bins); setting it sets lambda_v, lambda_f and lambda_c "
         "to the scheme's defaults (lambda_c: under its density model)"},
        {"dt_fixed", &P::dt_fixed, "s", R::above(0), "Δt of the constant scheme"},
        {"dt_max", &P::dt_max, "s", R::above(0), "upper bound of the adaptive steps"},
        {"lambda_v", &P::lambda_v, "-", R::above(0),
         "CFL factor λ_v: Δt ≤ λ_v h/v_max (Eq. 15); its default depends on the scheme (and under dfsph: 0.2)"},
        {"lambda_f", &P::lambda_f, "-", R::above(0),
         "force factor λ_f: Δt ≤ λ_f √(h/a_max) (Eqs. 18, 20); its default depends on the scheme"},
        {"lambda_c", &P::lambda_c, "-", R::at_least(0, "0: off"),
         "acoustic factor λ_c: Δt ≤ λ_c h/c; its default depends on the scheme, and under the individual "
         "schemes on the density model (continuity: 0.2); setting density_model sets it to that default"},
        {"lambda_nu", &P::lambda_nu, "-", R::at_least(0, "0: off"),
         "dfsph: viscous factor λ_ν, Δt ≤ λ_ν h/(c max(viscosity, boundary_friction)): the explicit viscosity "
         "and wall friction scale with c, which no longer bounds the step; under the individual schemes the "
         "friction's bound holds only for the particles with boundary neighbours"},
        {"step_ratio", &P::step_ratio, "-", R::at_least(0, "0: off"),
         "individual schemes: no particle's step more than this times a neighbour's (Saitoh & Makino 2009), over "
         "its own list and the active particles' fresh lists, so that a sleeping particle whose neighbour's step "
         "dropped wakes at the next step; setting pressure_solver to dfsph sets it to 2"},
    };
}

std::vector<ParamInfo> activity_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"force_all_active", &P::force_all_active, "", R::none(),
         "individual schemes: update every particle every step (then equal to global bit for bit; a test of the "
         "scheme)"},
    };
}

}  // namespace itsph
