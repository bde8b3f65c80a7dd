// itsph — weakly compressible SPH (Becker & Teschner 2007) with Akinci boundaries.
//
// Density (Eq. 9), with the particle itself among its fluid neighbours:
//   ρ_i = Σ_j m W_ij + Σ_k Ψ_k W_ik,  Ψ_k = γ_b ρ0 V_k (γ_b: SimParams::boundary_volume_factor)
// Tait equation of state:  p_i = B((ρ_i/ρ0)^γ − 1), B = ρ0 c²/γ (p < 0 clamped to 0 by default).
// Acceleration of fluid particle i:
//   a_i = − Σ_j m (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij           pressure, Eq. 5
//         − Σ_j m Π_ij ∇W_ij                            artificial viscosity
//         + Σ_j m ν_ij v_ij                             laminar viscosity (viscosity_model laminar; sph/viscosity.hpp)
//         − Σ_k Ψ_k c_ik ∇W_ik                           boundary pressure and friction, Eqs. 10–11
//                                                         (the Akinci pair term, sph/akinci_boundary.hpp)
//         + g
// with Π_ij = −(2αhc/(ρ_i + ρ_j)) min(v_ij·x_ij, 0)/(|x_ij|² + εh²), ε = 0.01, and
// ν_ij = ν (ρ_i + ρ_j)/(ρ_i ρ_j) (x_ij·∇W_ij)/(|x_ij|² + εh²) (Morris et al. 1997).
//
// Both stages work on the rows of neighbour lists: row r is particle rows[r] (or r
// when rows is null), so the same code serves all particles or a subset.
#pragma once

#include <cmath>

#include "sph/akinci_boundary.hpp"
#include "sph/boundary.hpp"
#include "sph/density_model.hpp"
#include "sph/fluid_state.hpp"
#include "sph/viscosity.hpp"
#include "core/kernel.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "core/params.hpp"

namespace itsph {

/// The constants of the WCSPH formulas, derived once from SimParams.
struct WcsphConstants {
    explicit WcsphConstants(const SimParams& p);

    SmoothingKernel kernel;
    Real mass;          ///< fluid particle mass m = ρ0 / Σ W on the initial lattice [kg]
    Real min_density;   ///< m W(0), a particle's own share of Eq. 9: the continuity density's floor [kg/m^3]
    Real rest_density;  ///< ρ0 [kg/m^3]
    Real stiffness;     ///< B [Pa]
    Real gamma;         ///< γ [-]
    ViscosityTerms viscosity;  ///< Π_ij between fluid particles, artificial (α) or laminar (ν)
    Real sigma;         ///< σ [-]
    bool normal_friction;  ///< boundary_friction_model = normal: Π_ik at static walls on (v_ik·n_k) n_k
    Real sound_speed;   ///< c [m/s]
    bool clamp;         ///< clamp p < 0
    Real adhesion;      ///< k for p < 0
    bool extrapolate_body_pressure;  ///< body particles carry their own pressure p_k (BoundarySet::pressure), not the mirrored p_i
    bool extrapolate_wall_pressure;  ///< static particles carry their own p_k (BoundarySet::wall_pressure)
    Vec3 gravity;       ///< g [m/s^2]
    DensityModel density_model;        ///< summation (Eq. 9) or continuity (Eq. 1, ρ is state)
    DensityDiffusionTerms diffusion;   ///< D_i of dρ/dt (none under summation)

    bool density_is_state() const { return density_model == DensityModel::Continuity; }
    /// Tait equation [Pa]. Inline: it runs once per particle in the density pass and in the
    /// sleeping particles' extrapolation (a call there cost 3.8% of an individual step).
    Real pressure(Real rho) const {
        const Real ratio = rho / rest_density;
        const Real powered = gamma == 7 ? ratio * ratio * ratio * ratio * ratio * ratio * ratio : std::pow(ratio, gamma);
        const Real p = stiffness * (powered - 1);
        return clamp && p < 0 ? Real(0) : p;
    }
    Real density_of(Real p) const;  ///< its inverse without the clamp, ρ0 (1 + p/B)^(1/γ) [kg/m^3]
    AkinciTerms akinci_terms() const;  ///< the constants of the fluid–boundary pair term
    /// The pressure policy of the pair term for this boundary: p_k at body particles when
    /// extrapolate_body_pressure and the scene has bodies, at static particles when
    /// extrapolate_wall_pressure, the mirrored p_i elsewhere.
    BoundaryPressure boundary_pressure(const BoundarySet& boundary) const;
};

/// Σ_j W(|x_j|) over an infinite cubic lattice of spacing d with support h.
Real lattice_kernel_sum(const SmoothingKernel& kernel, Real spacing);

/// ρ and p of the particles in `rows` (all when null), Eq. 9 and Tait.
void compute_density_pressure(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                              const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                              const WcsphConstants& k);

/// a of the particles in `rows` (all when null), Eqs. 5, 10, 11, viscosity, gravity. With
/// `rate`, in the same pass, compute_density_rates' sums without diffusion from the same x,
/// v (the summation model's dρ/dt of individual stepping, which is taken from v(t)), row r
/// to (*rate)[r], bit for bit those of compute_density_rates. Without `with_pressure`, the
/// non-pressure accelerations alone (p = 0 in every pair: viscosity, friction, gravity), the
/// part DFSPH takes before it solves for the pressure (sph/dfsph.hpp).
void compute_accelerations(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                           const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                           const WcsphConstants& k, std::vector<Real>* rate = nullptr, bool with_pressure = true);

/// The continuity equation (Eq. 1) of the particles in `rows` (all when null), row r to drho[r]:
///   dρ_i/dt = Σ_j m (v_i − v_j)·∇W_ij + Σ_k Ψ_k (v_i − v_k)·∇W_ik + D_i
/// with the density diffusion D_i of sph/density_model.hpp (continuity model only), from the
/// current x, v and ρ. The schemes call it with the velocities of the step, after their
/// velocity update (sph/density_model.hpp says why); the continuity model integrates ρ with
/// it, individual stepping also extrapolates the densities of sleeping particles with it.
void compute_density_rates(const FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                           const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                           const WcsphConstants& k, std::vector<Real>& drho);

/// The rows of parameter_table() (world/settings.hpp) for the fluid and its Tait equation: r, ρ0,
/// c, γ, in table order.
std::vector<ParamInfo> fluid_parameters();

}  // namespace itsph
