#include "sph/density_model.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

#include <Eigen/Geometry>

#include "core/parallel.hpp"
#include "sph/fluid_state.hpp"
#include "sph/released_pressure.hpp"
#include "sph/wcsph.hpp"

namespace itsph {

void initialize_density(FluidState& fluid, const SimParams& params, const WcsphConstants& k,
                        const std::function<bool(const Vec3&)>* solid) {
    const Real g = params.gravity.norm();
    if (params.initial_pressure == InitialPressure::Released && !solid)
        throw std::invalid_argument("initial_pressure = released needs a scene's walls (a container): this world was "
                                    "built from particles; use zero or hydrostatic");
    if (params.initial_pressure == InitialPressure::Zero || g == 0) {
        std::fill(fluid.rho.begin(), fluid.rho.end(), k.rest_density);
    } else if (params.initial_pressure == InitialPressure::Released) {
        const std::vector<Real> p = released_pressure(fluid.x, params.spacing(), params.gravity, k.rest_density, *solid);
        for (std::size_t i = 0; i < fluid.size(); ++i) fluid.rho[i] = k.density_of(p[i]);
    } else {
        // Columns along g, one spacing wide, keyed by the lattice cell of the two directions across g.
        const Vec3 up = -params.gravity / g;
        const Vec3 across1 = up.unitOrthogonal(), across2 = up.cross(across1);
        const Real d = params.spacing();
        auto column = [&](const Vec3& x) {
            return std::make_pair(static_cast<long long>(std::floor(across1.dot(x) / d)),
                                  static_cast<long long>(std::floor(across2.dot(x) / d)));
        };
        std::map<std::pair<long long, long long>, Real> top;  // the highest particle of each column, along up
        for (const Vec3& x : fluid.x) {
            auto [it, fresh] = top.emplace(column(x), up.dot(x));
            if (!fresh) it->second = std::max(it->second, up.dot(x));
        }
        for (std::size_t i = 0; i < fluid.size(); ++i) {
            const Real depth = top.at(column(fluid.x[i])) + params.particle_radius - up.dot(fluid.x[i]);
            fluid.rho[i] = k.density_of(k.rest_density * g * depth);
        }
    }
    update_pressures(fluid, k);
}

void update_pressures(FluidState& fluid, const WcsphConstants& k) {
    parallel_for(fluid.size(), [&](std::size_t i) {
        fluid.rho[i] = std::max(fluid.rho[i], k.min_density);  // the floor (density_model.hpp)
        fluid.p[i] = k.pressure(fluid.rho[i]);
    });
}

std::vector<ParamInfo> density_model_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"density_model", &P::density_model, "", R::none(),
         "summation: ρ from the kernel sum every step (Eq. 9); continuity: ρ integrated from dρ/dt (Eq. 1) with "
         "the schemes' Euler step, from initial_pressure at t = 0; setting it sets lambda_c to the scheme's default "
         "under it"},
        {"density_diffusion", &P::density_diffusion, "", R::none(),
         "continuity only: density diffusion in dρ/dt, none, molteni (Molteni & Colagrossi 2009) or fourtakas "
         "(its hydrostatic part removed, Fourtakas et al. 2019)"},
        {"delta", &P::delta, "-", R::at_least(0), "δ of the density diffusion term, δ (h/2) c Σ_j ψ_ij·∇W_ij m/ρ_j"},
        {"initial_pressure", &P::initial_pressure, "", R::none(),
         "continuity only: the state at t = 0, zero (ρ = ρ0), hydrostatic (p = ρ0 |g| times the depth below the "
         "top particle of the column + r, ρ from Tait) or released (the pressure at the instant a column is "
         "released: Laplace's equation on the initial lattice, p = 0 on every free face, ∂p/∂n = ρ0 g·n at walls; "
         "hydrostatic behind a dam-break column, zero at its open face)"},
    };
}

}  // namespace itsph
