// itsph — the viscosity between fluid particles (SimParams::viscosity_model), written once.
//
// For fluid particles i, j with x_ij = x_i − x_j, v_ij = v_i − v_j, ∇W_ij = f_ij x_ij:
//   artificial (paper Eq. 11, Monaghan 1992; always): a_i −= m Σ_j Π_ij ∇W_ij,
//     Π_ij = −(2αhc / (ρ_i + ρ_j)) v_ij·x_ij / (|x_ij|² + εh²)  where v_ij·x_ij < 0, else 0;
//   laminar (Morris et al. 1997, μ = ρν; viscosity_model laminar):  a_i += m Σ_j (μ_i + μ_j)/(ρ_i ρ_j) (x_ij·∇W_ij)/(|x_ij|² + εh²) v_ij
//     = m ν Σ_j ((ρ_i + ρ_j)/(ρ_i ρ_j)) f_ij |x_ij|²/(|x_ij|² + εh²) v_ij,
// which approximates ν∇²v, the viscous term of the Navier–Stokes equations.
//
// Why Morris' form and not Monaghan's (2005) 2(d + 2)ν Σ_j (m/ρ_j) (v_ij·x_ij)/(|x_ij|² + εh²) ∇W_ij
// (the artificial term with 4(d + 2)ν for 2αhc on every pair, which conserves angular momentum
// pair by pair): Monaghan's form reaches ν∇²v through the kernel's fourth moments, Morris'
// through its second. On the cubic lattice of the initial state the second moments are
// isotropic and the fourth are not: at our support h = 2d, Σ_j V_j f_ij x_ij,x² |x_ij|²/(|x_ij|² + εh²)
// is −0.992 (−1 in the continuum), so Morris' form gives 0.99ν for any flow, while Monaghan's
// gives 0.70ν for a shear along a lattice axis and 1.43ν for the Taylor–Green vortex of
// tests/test_viscosity.py (the fourth moments Σ x⁴ against 3 Σ x²y² are 1.70 : 1; measured
// 1.427 in the engine). The Wendland kernel at 2d gives 0.92ν with Morris' form. These lattice
// sums: bench/validation/taylor_green.py --moments.
//
// The laminar term is added to the artificial one (viscosity = 0 for the laminar term alone):
// at water's ν it is no stabiliser, and without α a tank at rest under summation density does
// not settle (3.2K particles: kinetic energy up to 1 J/kg and the pressures 52–107% high with
// σ 0.3, a blow-up at 0.45 s with σ 0; bench/validation/REPORT.md), while with continuity and
// Fourtakas' diffusion it holds with σ 0.3 (+4.2%), not with σ 0. The boundary pair keeps its friction σ (Eq. 11,
// sph/akinci_boundary.hpp), σ = 0 being a free-slip wall. The two terms meet at ν ≈ αhc/10
// (Monaghan's equivalence with our h): α = 0.05, h = 0.04 m, c = 20 m/s is some 4e-3 m²/s, 4000
// times water's.
#pragma once

#include "core/params.hpp"
#include "core/types.hpp"
#include "sph/akinci_boundary.hpp"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace itsph {

/// The constants of the viscosity between fluid particles, for one pair at a time.
struct ViscosityTerms {
    explicit ViscosityTerms(const SimParams& p)
        : laminar(p.viscosity_model == ViscosityModel::Laminar),
          artificial(2 * p.viscosity * p.support() * p.speed_of_sound),
          nu(p.kinematic_viscosity),
          eps_h2(kViscosityEpsilon * p.support() * p.support()) {}

    bool laminar;     ///< the laminar term (Morris et al. 1997) too; false: the artificial one alone
    Real artificial;  ///< 2αhc = ν_ij (ρ_i + ρ_j) of Π_ij [m^2/s · kg/m^3 · m^3/kg]
    Real nu;          ///< ν [m^2/s]
    Real eps_h2;      ///< ε h² [m^2]

    /// c + Π_ij, from c, ρ_i, ρ_j, v_ij·x_ij and |x_ij|² (under either model).
    Real add_artificial(Real coeff, Real rho_i, Real rho_j, Real vdx, Real r2) const {
        if (vdx < 0) coeff += -(artificial / (rho_i + rho_j)) * vdx / (r2 + eps_h2);
        return coeff;
    }
    /// The laminar term's factor of v_ij (times m): ν ((ρ_i + ρ_j)/(ρ_i ρ_j)) f_ij |x_ij|²/(|x_ij|² + εh²).
    Real laminar_factor(Real rho_i, Real rho_j, Real f, Real r2) const {
        return nu * ((rho_i + rho_j) / (rho_i * rho_j)) * (f * r2) / (r2 + eps_h2);
    }

#ifdef __SSE2__
    /// The same on two lanes, operation for operation (the same bits as the scalar forms).
    __m128d add_artificial(__m128d coeff, __m128d rho_i, __m128d rho_j, __m128d vdx, __m128d r2) const {
        const __m128d nu_ij = _mm_xor_pd(_mm_set1_pd(-0.0), _mm_div_pd(_mm_set1_pd(artificial), _mm_add_pd(rho_i, rho_j)));
        const __m128d with = _mm_add_pd(coeff, _mm_div_pd(_mm_mul_pd(nu_ij, vdx), _mm_add_pd(r2, _mm_set1_pd(eps_h2))));
        const __m128d approaching = _mm_cmplt_pd(vdx, _mm_setzero_pd());
        return _mm_or_pd(_mm_and_pd(approaching, with), _mm_andnot_pd(approaching, coeff));
    }
    __m128d laminar_factor(__m128d rho_i, __m128d rho_j, __m128d f, __m128d r2) const {
        const __m128d mu = _mm_mul_pd(_mm_set1_pd(nu), _mm_div_pd(_mm_add_pd(rho_i, rho_j), _mm_mul_pd(rho_i, rho_j)));
        return _mm_div_pd(_mm_mul_pd(mu, _mm_mul_pd(f, r2)), _mm_add_pd(r2, _mm_set1_pd(eps_h2)));
    }
#endif
};

/// The rows of parameter_table() (world/settings.hpp) for the viscosity between fluid particles, in
/// table order.
inline std::vector<ParamInfo> viscosity_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"viscosity", &P::viscosity, "-", R::at_least(0),
         "artificial viscosity α between fluid particles (paper Eq. 11), under either viscosity_model"},
        {"viscosity_model", &P::viscosity_model, "", R::none(),
         "the viscosity between fluid particles: artificial (α alone, on approaching pairs) or laminar (ν ∇²v "
         "with kinematic_viscosity, Morris et al. 1997, on every pair, added to α's; viscosity 0 for it alone); "
         "σ at the boundaries either way"},
        {"kinematic_viscosity", &P::kinematic_viscosity, "m^2/s", R::at_least(0),
         "ν of the laminar viscosity; water's at 20 °C (1.0016 mPa s / 998.2 kg/m^3, IAPWS 2008)"},
    };
}

}  // namespace itsph
