// itsph — the smoothing kernel W (paper Eqs. 2–4), normalised in 3D, of support h
// (SimParams::support(): h = support_factor · d, d the spacing; 2d = 4r by default).
// With q = |x|/h:
//
// Cubic spline (Monaghan 1992), SimParams::kernel = cubic:
//   W(q) = σ (6q³ − 6q² + 1)   0 ≤ q ≤ 1/2
//   W(q) = σ 2(1 − q)³         1/2 < q ≤ 1,      σ = 8/(π h³)
//   W'(q) = 6σ q(3q − 2), resp. −6σ(1 − q)²
// Wendland C2 (Wendland 1995; Dehnen & Aly 2012), SimParams::kernel = wendland:
//   W(q) = σ (1 − q)⁴ (1 + 4q)  0 ≤ q ≤ 1,       σ = 21/(2π h³)
//   W'(q) = −20σ q (1 − q)³
// and W = 0 for q > 1; ∇W(x) = W'(q) x / (|x| h). The gradient at |x| = 0 is 0 (both kernels
// are flat there). The Wendland kernel has no pairing instability and a positive Fourier
// transform (Dehnen & Aly 2012), so its support may be widened (support_factor > 2) to take
// more neighbours; the cubic spline's is kept at 2d.
#pragma once

#include <cmath>
#include <utility>

#include "core/params.hpp"
#include "core/types.hpp"

namespace itsph {

class SmoothingKernel {
   public:
    explicit SmoothingKernel(Real h, KernelKind kind = KernelKind::Cubic)
        : m_kind(kind), m_h(h), m_inv_h(1 / h), m_h2(h * h) {
        const Real pi = 3.14159265358979323846;
        if (kind == KernelKind::Wendland) {
            m_sigma = 21 / (2 * pi * h * h * h);
            m_grad_sigma = 20 * m_sigma;
        } else {
            m_sigma = 8 / (pi * h * h * h);
            m_grad_sigma = 6 * m_sigma;
        }
    }

    KernelKind kind() const { return m_kind; }
    bool wendland() const { return m_kind == KernelKind::Wendland; }
    Real h() const { return m_h; }
    Real h2() const { return m_h2; }
    Real inv_h() const { return m_inv_h; }          ///< 1/h
    Real sigma() const { return m_sigma; }          ///< σ: 8/(π h³) (cubic), 21/(2π h³) (Wendland)
    Real grad_sigma() const { return m_grad_sigma; }  ///< 6σ (cubic), 20σ (Wendland)

    /// W(r) for a distance r ≥ 0 [1/m³]
    Real w(Real r) const {
        const Real q = r * m_inv_h;
        return q > 1 ? Real(0) : value(q);
    }

    /// ∇W(x) for x = x_i − x_j [1/m⁴]
    Vec3 grad_w(const Vec3& x) const { return x * grad_factor(x.squaredNorm()); }

    /// f with ∇W(x) = f x, for r² = |x|² [1/m⁵]: W'(q)/(r h), 0 where r ≥ h or r = 0
    Real grad_factor(Real r2) const {
        if (r2 >= m_h2 || r2 == 0) return 0;
        const Real r = std::sqrt(r2);
        return dwdq(r * m_inv_h) / (r * m_h);
    }

    /// W(√r2) and grad_factor(r2) from one square root, bit for bit the two calls' values.
    std::pair<Real, Real> w_and_grad_factor(Real r2) const {
        const Real r = std::sqrt(r2);
        const Real q = r * m_inv_h;
        const Real w = q > 1 ? Real(0) : value(q);
        if (r2 >= m_h2 || r2 == 0) return {w, Real(0)};
        return {w, dwdq(q) / (r * m_h)};
    }

   private:
    /// W(q) for q ≤ 1.
    Real value(Real q) const {
        if (wendland()) {
            const Real s = 1 - q, s2 = s * s;
            return m_sigma * (s2 * s2 * (1 + 4 * q));
        }
        if (q <= Real(0.5)) return m_sigma * (6 * q * q * (q - 1) + 1);
        const Real s = 1 - q;
        return m_sigma * 2 * s * s * s;
    }
    /// W'(q) for 0 < q < 1.
    Real dwdq(Real q) const {
        if (wendland()) {
            const Real s = 1 - q;
            return -m_grad_sigma * q * (s * s * s);
        }
        if (q <= Real(0.5)) return m_grad_sigma * q * (3 * q - 2);
        const Real s = 1 - q;
        return -m_grad_sigma * s * s;
    }

    KernelKind m_kind;
    Real m_h, m_inv_h, m_h2, m_sigma, m_grad_sigma;
};

/// The rows of parameter_table() (world/settings.hpp) for the smoothing kernel and its support, in
/// table order.
inline std::vector<ParamInfo> kernel_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"kernel", &P::kernel, "", R::none(),
         "the smoothing kernel W: cubic (the cubic spline, Monaghan 1992) or wendland (Wendland C2)"},
        {"support_factor", &P::support_factor, "d", R::within(1.5, 4),
         "kernel support h in spacings d = 2r (2: h = 4r); the neighbour search, the time-step conditions "
         "(λ h) and the viscosity (α h c) follow h"},
    };
}

}  // namespace itsph
