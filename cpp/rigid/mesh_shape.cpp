#include "rigid/mesh_shape.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace itsph {

Real MeshShape::radius() const {
    Real r2 = 0;
    for (const Vec3& v : vertices) r2 = std::max(r2, v.squaredNorm());
    return std::sqrt(r2);
}

Real MeshShape::winding_number(const Vec3& p) const {
    // w(p) = Σ_f Ω_f / 4π, Ω_f the signed solid angle of triangle f seen from p
    // (van Oosterom & Strackee 1983): tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|).
    Real sum = 0;
    for (const std::array<Index, 3>& t : triangles) {
        const Vec3 a = vertices[t[0]] - p, b = vertices[t[1]] - p, c = vertices[t[2]] - p;
        const Real la = a.norm(), lb = b.norm(), lc = c.norm();
        const Real num = a.dot(b.cross(c));
        const Real den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        sum += 2 * std::atan2(num, den);
    }
    return sum / (4 * M_PI);
}

namespace {

/// Closest point to p on the triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3 bp = p - b;
    const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const Real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const Vec3 cp = p - c;
    const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const Real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const Real va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const Real denom = 1 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

Real MeshShape::distance(const Vec3& p) const {
    Real best = std::numeric_limits<Real>::infinity();
    for (const std::array<Index, 3>& t : triangles)
        best = std::min(best, (p - closest_on_triangle(p, vertices[t[0]], vertices[t[1]], vertices[t[2]])).squaredNorm());
    return std::sqrt(best);
}

bool MeshShape::contains(const Vec3& p, Real margin) const {
    if (p.norm() > radius() + margin) return false;
    return winding_number(p) > 0.5 || distance(p) < margin;
}

}  // namespace itsph
