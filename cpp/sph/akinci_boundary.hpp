// itsph — the Akinci fluid–boundary pair term (Akinci et al. 2012; paper Eqs. 10–12), written once.
//
// For a fluid particle i and a boundary particle k (static wall or rigid body), with
// x_ik = x_i − x_k, v_ik = v_i − v_k and Ψ_k = γ_b ρ0 V_k:
//   fluid:     a_i  −=    Ψ_k c_ik ∇W_ik                       (Eqs. 10 and 11)
//   boundary:  F_k  += m  Ψ_k c_ik ∇W_ik                       (Eq. 12: the exact counterpart)
//   c_ik = k_b p̃_ik / ρ_i²  +  Π_ik,  k_b = 2 for p̃ ≥ 0, the adhesion k for p̃ < 0,
//   Π_ik = −(σ h c / (2 ρ_i)) min(v_ik·x_ik, 0) / (|x_ik|² + ε h²)
// so every pair obeys Newton's third law. With SimParams::boundary_friction_model = normal, Π_ik at
// a static wall particle k acts on v_ik's component along the wall's normal n_k (BoundarySet::normal,
// sph/boundary.hpp's wall_normals) instead of on v_ik:
//   v_ik·x_ik  →  (v_ik·n_k)(x_ik·n_k)                          (normal_approach)
// so that it damps a particle's approach to the wall and leaves its slip along it free (a
// free-slip wall). The static particles carry no force, so Eq. 12 is untouched. p̃_ik is the pressure the pair carries, chosen
// by a BoundaryPressure policy: the fluid particle's own p_i mirrored onto the wall (the
// paper's Eq. 10), or the boundary particle's own p_k extrapolated from the fluid (Adami et
// al. 2012; sph/extrapolated_pressure.hpp): for the particles of a rigid body with
// SimParams::extrapolate_body_pressure, for the static walls with SimParams::wall_pressure. The fluid's acceleration loop
// (sph/wcsph.cpp) and the Eq. 12 gather (rigid/body_coupling.cpp) both call
// akinci_pair_coefficient with the same policy.
#pragma once

#include "core/types.hpp"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace itsph {

constexpr Real kViscosityEpsilon = 0.01;  ///< ε of the viscosity denominator, |x|² + εh²

/// The constants of the pair term.
struct AkinciTerms {
    Real friction;  ///< σ h c / 2 = ν ρ_i at a boundary (Eq. 11) [m^2/s · kg/m^3]
    Real eps_h2;    ///< ε h² [m^2]
    Real adhesion;  ///< k of Eq. 10 for p̃ < 0 [-]
};

/// c_ik for one pair, from p̃_ik/ρ_i² (`pr2`), ρ_i, v_ik·x_ik and |x_ik|².
inline Real akinci_pair_coefficient(Real pr2, Real rho_i, Real vdx, Real r2, const AkinciTerms& t) {
    const Real kb = pr2 >= 0 ? Real(2) : t.adhesion;       // Eq. 10
    Real coeff = kb * pr2;
    if (vdx < 0) coeff += -(t.friction / rho_i) * vdx / (r2 + t.eps_h2);  // Eq. 11
    return coeff;
}

#ifdef __SSE2__
/// The same on two lanes, operation for operation (the same bits as the scalar form).
inline __m128d akinci_pair_coefficient(__m128d pr2, __m128d rho_i, __m128d vdx, __m128d r2, const AkinciTerms& t) {
    const __m128d zero = _mm_setzero_pd();
    const __m128d positive = _mm_cmpge_pd(pr2, zero);
    const __m128d kb = _mm_or_pd(_mm_and_pd(positive, _mm_set1_pd(2)), _mm_andnot_pd(positive, _mm_set1_pd(t.adhesion)));
    const __m128d coeff = _mm_mul_pd(kb, pr2);
    const __m128d nu = _mm_xor_pd(_mm_set1_pd(-0.0), _mm_div_pd(_mm_set1_pd(t.friction), rho_i));
    const __m128d pi = _mm_div_pd(_mm_mul_pd(nu, vdx), _mm_add_pd(r2, _mm_set1_pd(t.eps_h2)));
    const __m128d moving_in = _mm_cmplt_pd(vdx, zero);
    return _mm_or_pd(_mm_and_pd(moving_in, _mm_add_pd(coeff, pi)), _mm_andnot_pd(moving_in, coeff));
}
#endif

/// v_ik·x_ik of Eq. 11 with v_ik replaced by its component along the wall's normal n:
/// (v_ik·n)(x_ik·n) (boundary_friction_model = normal).
inline Real normal_approach(const Vec3& vik, const Vec3& xik, const Vec3& n) { return vik.dot(n) * xik.dot(n); }

/// The pressure a pair carries into Eqs. 10 and 12, as p̃/ρ_i², for fluid particle i
/// (pressure p_i, density ρ_i) and boundary particle k.
class BoundaryPressure {
   public:
    /// p_k for the static particles k < static_count from wall_pressure[k] and for the body
    /// particles k ≥ static_count from body_pressure[k − static_count]; a null array: mirrored there.
    BoundaryPressure(const Real* wall_pressure, const Real* body_pressure, std::size_t static_count)
        : m_wall_pressure(wall_pressure), m_body_pressure(body_pressure), m_static_count(static_count) {}

    bool mirrored_everywhere() const { return m_wall_pressure == nullptr && m_body_pressure == nullptr; }

    /// p̃_ik / ρ_i², given p_i / ρ_i² (the mirror) and ρ_i.
    Real pr2(Index k, Real pi_rho2, Real rho_i) const {
        const Real* own = k < m_static_count ? (m_wall_pressure ? m_wall_pressure + k : nullptr)
                                             : (m_body_pressure ? m_body_pressure + (k - m_static_count) : nullptr);
        return own ? *own / (rho_i * rho_i) : pi_rho2;  // p̃ = p_k, or Eq. 10's p̃ = p_i
    }

   private:
    const Real* m_wall_pressure;
    const Real* m_body_pressure;
    std::size_t m_static_count;
};

}  // namespace itsph
