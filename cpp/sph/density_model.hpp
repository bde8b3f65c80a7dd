// itsph — the density model: how ρ is obtained (SimParams::density_model).
//
// Summation (Eq. 9): ρ_i = Σ_j m W_ij + Σ_k Ψ_k W_ik, evaluated every step; the density
// deficit of the outer ~2d of the fluid leaves it without pressure (p < 0 is clamped).
// Continuity (Eq. 1): ρ is state like x and v, advanced by each scheme's Euler step,
//   ρ_i(t + Δt) = ρ_i(t) + Δt dρ_i/dt,
//   dρ_i/dt = Σ_j m v_ij·∇W_ij + Σ_k Ψ_k v_ik·∇W_ik + D_i     (v_ik with the body's velocity)
// taken with the velocities v(t + Δt) of the step, the ones that move x (sph/wcsph.cpp's
// compute_density_rates, called by the schemes after their velocity update). The order matters:
// ρ and v form an oscillator (p from ρ accelerates v, v compresses ρ); with dρ/dt from v(t),
// as the acceleration pass would give it, the pair is stepped by forward Euler, whose every
// acoustic mode grows by (1 + ω²Δt²) per step — the tank rang at +10…+47% of ρ0 g d with a
// kinetic energy that never decayed (bench/validation/REPORT.md). From v(t + Δt) it is the
// symplectic Euler that x and v already use, and (as under summation, where ρ follows x) the
// acoustic energy stays bounded and the viscosity damps it. The same holds per particle under
// individual stepping (the rate recorded for the coming interval). With the density diffusion
// D_i = δ ℓ c Σ_j ψ_ij·∇W_ij m/ρ_j,  ℓ = h/2 the smoothing length (h our support),
//   Molteni & Colagrossi 2009:  ψ_ij = 2 (ρ_j − ρ_i) x_ji / |x_ij|²
//   Fourtakas et al. 2019:      ψ_ij = 2 (ρ_j − ρ_i − ρ^H_ji) x_ji / |x_ij|²,
//                               ρ^H_ji = ρ0 ((1 + ρ0 g·x_ji / B)^(1/γ) − 1)
// over fluid neighbours only (a boundary particle has no density of its own). With
// ∇W_ij = f_ij x_ij, ψ_ij·∇W_ij = −2 (ρ_j − ρ_i − ρ^H_ji) f_ij, so
//   D_i = −δ h c m Σ_j (ρ_j − ρ_i − ρ^H_ji) f_ij / ρ_j.
// Fourtakas' ρ^H_ji removes the hydrostatic density difference, which Molteni's term
// would otherwise diffuse (at rest it lifts the bottom layers' density, a pressure bias).
//
// The floor. Nothing in dρ/dt keeps ρ positive: a particle whose neighbours all leave it ends
// at ρ(0) + Σ_j m (W_ij(end) − W_ij(0)), which for a particle that started at its summation
// density is m W(0), its own share of Eq. 9 (ρ0/π for the cubic spline at h = 2d); but the
// diffusion D_i, the boundary terms and the guard's displacements (which move x without
// changing ρ) add up along the way, and in a thin sheet sliding along a wall the densities
// of its particles were measured falling together from 790 to −58 kg/m³ in 20 ms (SPHERIC at
// 110K, t ≈ 0.72 s; bench/validation/REPORT.md). A negative ρ makes the volume m/ρ of every
// sum negative, and the run left at Mach 1 within 50 ms. So the density stage holds
// ρ_i ≥ m W(0) (WcsphConstants::min_density), the lowest density any particle-based estimate
// gives. It binds only in splashes and sheets (where, under the default clamp, p is 0 from ρ0 down).
//
// Under individual stepping the continuity density is the natural state of a sleeping
// particle: Algorithm 1 already extrapolates ρ_i = ρ_last + (t − t_last) dρ/dt_last for it
// (line 9). With continuity that extrapolation *is* the model: every particle's ρ is
// advanced in the Euler step from its last state (ρ_last + Δt'_i dρ/dt_last, beside
// Eqs. 23–24), the active ones record dρ/dt in it, and nothing is summed.
#pragma once

#include <functional>

#include <cmath>

#include "core/params.hpp"
#include "core/types.hpp"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace itsph {

/// The constants of the diffusion term D_i, for one pair at a time.
struct DensityDiffusionTerms {
    DensityDiffusion kind = DensityDiffusion::None;  ///< None also under the summation model
    Real scale = 0;          ///< −δ h c m [kg m^2/s]: D_i = scale Σ_j (ρ_j − ρ_i − ρ^H_ji) f_ij / ρ_j
    Real rest_density = 0;   ///< ρ0 [kg/m^3]
    Vec3 g_over_b = Vec3::Zero();  ///< ρ0 g / B [1/m]
    Real inv_gamma = 1;      ///< 1/γ

    bool active() const { return kind != DensityDiffusion::None; }

    /// ρ^H_ji for x_ij = x_i − x_j (Fourtakas et al. 2019); 0 for Molteni's form.
    Real hydrostatic(Real xx, Real xy, Real xz) const {
        if (kind != DensityDiffusion::Fourtakas) return 0;
        const Real gx = -(g_over_b[0] * xx + g_over_b[1] * xy + g_over_b[2] * xz);  // ρ0 g·x_ji / B
        return rest_density * (std::pow(1 + gx, inv_gamma) - 1);
    }

    /// The pair's term of the sum: (ρ_j − ρ_i − ρ^H_ji) f_ij / ρ_j.
    Real pair(Real rho_i, Real rho_j, Real f, const Vec3& xij) const {
        return (rho_j - rho_i - hydrostatic(xij[0], xij[1], xij[2])) * f / rho_j;
    }

#ifdef __SSE2__
    /// The same for two pairs, lane by lane, operation for operation.
    __m128d pair(__m128d rho_i, __m128d rho_j, __m128d f, __m128d xx, __m128d xy, __m128d xz) const {
        __m128d diff = _mm_sub_pd(rho_j, rho_i);
        if (kind == DensityDiffusion::Fourtakas) {
            alignas(16) double x[2], y[2], z[2];
            _mm_store_pd(x, xx);
            _mm_store_pd(y, xy);
            _mm_store_pd(z, xz);
            diff = _mm_sub_pd(diff, _mm_set_pd(hydrostatic(x[1], y[1], z[1]), hydrostatic(x[0], y[0], z[0])));
        }
        return _mm_div_pd(_mm_mul_pd(diff, f), rho_j);
    }
#endif
};

struct FluidState;
struct WcsphConstants;

/// The continuity model's state at t = 0 (SimParams::initial_pressure): ρ = ρ0, or p = ρ0 |g| s
/// with s the depth below the top particle of the particle's column (lattice columns along g,
/// one spacing wide) plus r, or p at the instant of release (sph/released_pressure.hpp; it needs
/// `solid`, the scene's walls, else std::invalid_argument), and ρ = ρ0 (1 + p/B)^(1/γ). Sets ρ and
/// p of every particle.
void initialize_density(FluidState& fluid, const SimParams& params, const WcsphConstants& k,
                        const std::function<bool(const Vec3&)>* solid = nullptr);

/// ρ_i held at or above m W(0), then p_i from ρ_i (Tait), for every particle: the continuity model's density stage.
void update_pressures(FluidState& fluid, const WcsphConstants& k);

}  // namespace itsph
