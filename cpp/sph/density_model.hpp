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

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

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
    /// At most this many terms of the series, taken while |u| ≤ kSeriesLimit (else std::pow).
    static constexpr std::size_t kSeriesTerms = 10;
    static constexpr Real kSeriesLimit = 1.0 / 64;
    /// ρ0 C(1/γ, n), n = 1…terms: the binomial series of ρ0 ((1 + u)^(1/γ) − 1).
    std::array<Real, kSeriesTerms> series{};
    /// How many: the fewest whose first term left out, |C(1/γ, terms + 1)| u_max^(terms + 1), is below
    /// 1e-17 of the leading one ρ0 u_max/γ, far below a double's rounding; u_max = ρ0 |g| h / B =
    /// γ |g| h / c² is the largest |u| within a kernel support: 0.0062 for SPHERIC at 6K (8 terms),
    /// 0.0023 at 110K (7), 0.0068 for the dam break at 2.7K (8; c = 10 √(2 g H)). At most
    /// kSeriesTerms: at |u| = kSeriesLimit ten leave 5.1e-20.
    std::size_t terms = kSeriesTerms;

    bool active() const { return kind != DensityDiffusion::None; }

    /// The constants for `kind` with ρ0, ρ0 g / B, γ and the kernel support h.
    static DensityDiffusionTerms make(DensityDiffusion kind, Real scale, Real rest_density, const Vec3& g_over_b, Real gamma,
                                      Real h) {
        DensityDiffusionTerms t;
        t.kind = kind;
        t.scale = scale;
        t.rest_density = rest_density;
        t.g_over_b = g_over_b;
        t.inv_gamma = 1 / gamma;
        Real c = rest_density;  // ρ0 C(a, n) = ρ0 C(a, n − 1) (a − n + 1) / n, a = 1/γ
        for (std::size_t n = 1; n <= kSeriesTerms; ++n) {
            c *= (t.inv_gamma - static_cast<Real>(n - 1)) / static_cast<Real>(n);
            t.series[n - 1] = c;
        }
        const Real u_max = std::min(g_over_b.norm() * h, kSeriesLimit);
        // the first term left out over the leading one: series[terms] u^(terms+1) / (series[0] u)
        for (t.terms = 1; t.terms < kSeriesTerms; ++t.terms)
            if (std::abs(t.series[t.terms] / t.series[0]) * std::pow(u_max, static_cast<Real>(t.terms)) < 1e-17) break;
        return t;
    }

    /// ρ0 ((1 + u)^(1/γ) − 1). A std::pow per pair made the Fourtakas term cost 3× the rest of
    /// the dρ/dt pass (SPHERIC 15K: 20 ms of the step against Molteni's 5 ms); within
    /// kSeriesLimit the series by Horner's rule gives it to rounding, and more accurately than
    /// pow(1 + u) − 1, which loses the digits of u below 1e-16 in 1 + u.
    Real hydrostatic_of(Real u) const {
        if (!(std::abs(u) <= kSeriesLimit)) return rest_density * (std::pow(1 + u, inv_gamma) - 1);
        Real s = series[terms - 1];
        for (std::size_t n = terms - 1; n-- > 0;) s = s * u + series[n];
        return s * u;
    }

    /// ρ^H_ji for x_ij = x_i − x_j (Fourtakas et al. 2019); 0 for Molteni's form.
    Real hydrostatic(Real xx, Real xy, Real xz) const {
        if (kind != DensityDiffusion::Fourtakas) return 0;
        return hydrostatic_of(-(g_over_b[0] * xx + g_over_b[1] * xy + g_over_b[2] * xz));  // u = ρ0 g·x_ji / B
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
            // u = −(gx xx + gy xy + gz xz), in the scalar form's order
            const __m128d gu = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_set1_pd(g_over_b[0]), xx),
                                                     _mm_mul_pd(_mm_set1_pd(g_over_b[1]), xy)),
                                          _mm_mul_pd(_mm_set1_pd(g_over_b[2]), xz));
            const __m128d u = _mm_sub_pd(_mm_setzero_pd(), gu);
            const __m128d abs_u = _mm_andnot_pd(_mm_set1_pd(-0.0), u);
            __m128d h;
            if (_mm_movemask_pd(_mm_cmple_pd(abs_u, _mm_set1_pd(kSeriesLimit))) == 3) {
                h = _mm_set1_pd(series[terms - 1]);
                for (std::size_t n = terms - 1; n-- > 0;) h = _mm_add_pd(_mm_mul_pd(h, u), _mm_set1_pd(series[n]));
                h = _mm_mul_pd(h, u);
            } else {
                alignas(16) double uu[2];
                _mm_store_pd(uu, u);
                h = _mm_set_pd(hydrostatic_of(uu[1]), hydrostatic_of(uu[0]));
            }
            diff = _mm_sub_pd(diff, h);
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

/// The rows of parameter_table() (world/settings.hpp) for the density model: summation or
/// continuity, its diffusion and its start, in table order.
std::vector<ParamInfo> density_model_parameters();

}  // namespace itsph
