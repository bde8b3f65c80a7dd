// itsph — the cubic spline kernel (Monaghan 1992), normalised in 3D.
//
// Support radius h = 4r = 2d (r particle radius, d spacing). With q = |x|/h:
//   W(q) = σ (6q³ − 6q² + 1)   0 ≤ q ≤ 1/2
//   W(q) = σ 2(1 − q)³         1/2 < q ≤ 1
//   W(q) = 0                   q > 1,       σ = 8/(π h³)
// and ∇W(x) = W'(q) x / (|x| h) with W'(q) = 6σ q(3q − 2), resp. −6σ(1 − q)².
// The gradient at |x| = 0 is 0 (the kernel is flat there).
#pragma once

#include "core/types.hpp"

namespace itsph {

class CubicSplineKernel {
   public:
    explicit CubicSplineKernel(Real h) : m_h(h), m_inv_h(1 / h), m_h2(h * h) {
        const Real pi = 3.14159265358979323846;
        m_sigma = 8 / (pi * h * h * h);
        m_grad_sigma = 6 * m_sigma;
    }

    Real h() const { return m_h; }
    Real h2() const { return m_h2; }
    Real inv_h() const { return m_inv_h; }          ///< 1/h
    Real sigma() const { return m_sigma; }          ///< σ = 8/(π h³)
    Real grad_sigma() const { return m_grad_sigma; }  ///< 6σ

    /// W(r) for a distance r ≥ 0 [1/m³]
    Real w(Real r) const {
        const Real q = r * m_inv_h;
        if (q <= Real(0.5)) return m_sigma * (6 * q * q * (q - 1) + 1);
        if (q <= 1) {
            const Real s = 1 - q;
            return m_sigma * 2 * s * s * s;
        }
        return 0;
    }

    /// ∇W(x) for x = x_i − x_j [1/m⁴]
    Vec3 grad_w(const Vec3& x) const { return x * grad_factor(x.squaredNorm()); }

    /// f with ∇W(x) = f x, for r² = |x|² [1/m⁵]: W'(q)/(r h), 0 where r ≥ h or r = 0
    Real grad_factor(Real r2) const {
        if (r2 >= m_h2 || r2 == 0) return 0;
        const Real r = std::sqrt(r2);
        const Real q = r * m_inv_h;
        Real dwdq;
        if (q <= Real(0.5)) {
            dwdq = m_grad_sigma * q * (3 * q - 2);
        } else {
            const Real s = 1 - q;
            dwdq = -m_grad_sigma * s * s;
        }
        return dwdq / (r * m_h);
    }

   private:
    Real m_h, m_inv_h, m_h2, m_sigma, m_grad_sigma;
};

}  // namespace itsph
