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

}  // namespace itsph
