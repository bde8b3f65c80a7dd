#include "sph/dfsph_parameters.hpp"

namespace itsph {

std::vector<ParamInfo> dfsph_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"pressure_solver", &P::pressure_solver, "", R::none(),
         "wcsph (p from ρ by the Tait equation, c bounds the step: lambda_c) or dfsph (divergence-free SPH, Bender "
         "& Koschier 2017: p solved by relaxed Jacobi iterations so that Dρ/Dt = 0 and ρ = ρ0; the step is bound "
         "by the flow alone, lambda_c unused; c only scales the viscosity and friction); dfsph needs summation "
         "density and mirrors p_i at every boundary; setting it to dfsph sets density_model, density_diffusion, "
         "initial_pressure and wall_pressure to their defaults, lambda_v to 0.2 and lambda_f to 0.25 under every "
         "scheme, and step_ratio to 2"},
        {"dfsph_max_error", &P::dfsph_max_error, "%", R::above(0),
         "dfsph: the density solve stops when the average compression is at most this percentage of ρ0"},
        {"dfsph_max_error_v", &P::dfsph_max_error_v, "%", R::above(0),
         "dfsph: the divergence solve stops when the average Dρ/Dt is at most this percentage of ρ0 per Δt"},
        {"dfsph_min_iterations", &P::dfsph_min_iterations, "", R::count_from(1, nullptr),
         "dfsph: density solve iterations at least"},
        {"dfsph_max_iterations", &P::dfsph_max_iterations, "", R::count_from(1, nullptr),
         "dfsph: density solve iterations at most"},
        {"dfsph_min_iterations_v", &P::dfsph_min_iterations_v, "", R::count_from(0, nullptr),
         "dfsph: divergence solve iterations at least"},
        {"dfsph_max_iterations_v", &P::dfsph_max_iterations_v, "", R::count_from(0, nullptr),
         "dfsph: divergence solve iterations at most (0: no divergence solve)"},
        {"dfsph_chebyshev", &P::dfsph_chebyshev, "-", ParamRule{0, 1, true, false, true, "0: off"},
         "dfsph: the spectral radius ρ the Chebyshev acceleration of the density solve's relaxed Jacobi "
         "iterations assumes (Wang 2015): from the third iteration on, π ← max(ω_k (π_Jacobi − π_prev) + "
         "π_prev, 0), ω_2 = 2/(2 − ρ²), ω_k+1 = 4/(4 − ρ² ω_k); 0: plain relaxed Jacobi (the divergence "
         "solve's, always)"},
    };
}

void check_dfsph_parameters(const SimParams& p) {
    if (p.pressure_solver != PressureSolver::Dfsph) return;
    const auto conflict = [](const std::string& field, const std::string& value, const std::string& rule) {
        throw std::invalid_argument(field + " = '" + value + "' must not be used with pressure_solver = 'dfsph': " +
                                    rule);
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
