#include "sph/boundary.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

#include "core/format.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "core/parallel.hpp"

namespace itsph {

std::vector<Vec3> sample_box_surface(const Box& box, Real spacing, bool open_top) {
    if (!(spacing > 0)) throw std::invalid_argument("boundary spacing = " + to_text(spacing) + " must be > 0 [m]");
    const Vec3 size = box.size();
    std::array<int, 3> n;
    for (int a = 0; a < 3; ++a) {
        if (!(size[a] >= 0)) throw std::invalid_argument("box " + to_text(box) + " must have hi >= lo on every axis");
        n[a] = size[a] > 0 ? std::max(1, static_cast<int>(std::ceil(size[a] / spacing - 1e-9))) : 0;
    }
    std::vector<Vec3> out;
    for (int k = 0; k <= n[2]; ++k)
        for (int j = 0; j <= n[1]; ++j)
            for (int i = 0; i <= n[0]; ++i) {
                const bool side = i == 0 || i == n[0] || k == 0 || k == n[2];
                const bool bottom = j == 0;
                const bool top = j == n[1];
                if (!(side || bottom || (top && !open_top))) continue;
                out.emplace_back(box.lo[0] + (n[0] ? size[0] * i / n[0] : 0), box.lo[1] + (n[1] ? size[1] * j / n[1] : 0),
                                 box.lo[2] + (n[2] ? size[2] * k / n[2] : 0));
            }
    return out;
}

bool SolidGeometry::enforce(Vec3& x, Vec3& v) const {
    bool corrected = false;
    if (has_container) {
        for (int a = 0; a < 3; ++a) {
            if (x[a] < container.lo[a]) {
                x[a] = container.lo[a];
                v[a] = std::max<Real>(v[a], 0);
                corrected = true;
            }
            if (x[a] > container.hi[a] && !(a == 1 && open_top)) {
                x[a] = container.hi[a];
                v[a] = std::min<Real>(v[a], 0);
                corrected = true;
            }
        }
    }
    for (const Box& o : obstacles) {
        if (!((x.array() > o.lo.array()).all() && (x.array() < o.hi.array()).all())) continue;
        // Out through the nearest face.
        int axis = 0;
        bool upper = false;
        Real best = std::numeric_limits<Real>::infinity();
        for (int a = 0; a < 3; ++a) {
            if (x[a] - o.lo[a] < best) best = x[a] - o.lo[a], axis = a, upper = false;
            if (o.hi[a] - x[a] < best) best = o.hi[a] - x[a], axis = a, upper = true;
        }
        x[axis] = upper ? o.hi[axis] : o.lo[axis];
        v[axis] = upper ? std::max<Real>(v[axis], 0) : std::min<Real>(v[axis], 0);
        corrected = true;
    }
    return corrected;
}

namespace {
/// x moved onto a moving body's face with outward normal n: removes the velocity into the body
/// relative to the body's own motion at x.
void stop_inward(const Vec3& x, const Vec3& n, const Vec3& centre, const Vec3& velocity, const Vec3& angular_velocity,
                 Vec3& v) {
    const Real inward = (v - velocity - angular_velocity.cross(x - centre)).dot(n);
    if (inward < 0) v -= inward * n;
}
}  // namespace

bool MovingHull::enforce(Vec3& x, Vec3& v) const {
    const Vec3 arm = x - centre;
    if (arm.squaredNorm() >= radius * radius) return false;
    const Vec3 local = rotation.transpose() * arm;
    std::size_t nearest = 0;
    Real best = -std::numeric_limits<Real>::infinity();  // the largest n·x − d: the nearest plane
    for (std::size_t f = 0; f < planes->size(); ++f) {
        const Eigen::Vector4d& p = (*planes)[f];
        const Real s = p.head<3>().dot(local) - p[3];
        if (s >= 0) return false;  // outside this plane: outside the piece
        if (s > best) best = s, nearest = f;
    }
    const Vec3 n_local = (*planes)[nearest].head<3>();
    x = centre + rotation * (local - best * n_local);
    stop_inward(x, rotation * n_local, centre, velocity, angular_velocity, v);
    return true;
}

bool MovingBox::enforce(Vec3& x, Vec3& v) const {
    const Vec3 arm = x - centre;
    if (arm.squaredNorm() >= half.squaredNorm()) return false;  // outside the circumscribed sphere
    Vec3 local = rotation.transpose() * arm;
    if (!(local.cwiseAbs().array() < half.array()).all()) return false;
    int axis = 0;
    Real best = std::numeric_limits<Real>::infinity();
    for (int a = 0; a < 3; ++a)
        if (half[a] - std::abs(local[a]) < best) best = half[a] - std::abs(local[a]), axis = a;
    const Real side = local[axis] < 0 ? Real(-1) : Real(1);
    local[axis] = side * half[axis];
    x = centre + rotation * local;
    stop_inward(x, side * rotation.col(axis), centre, velocity, angular_velocity, v);  // outward normal of that face
    return true;
}

namespace {
/// f(b, k, d, r2) for every point b of x and every point k within h of it (b itself included),
/// d = x_b − x_k, r2 = |d|², in the order of the grid's candidates; in parallel over b.
template <class F>
void for_each_pair_within(const std::vector<Vec3>& x, const SmoothingKernel& kernel, F&& f) {
    if (x.empty()) return;
    Box bounds{x[0], x[0]};
    for (const Vec3& p : x) {
        bounds.lo = bounds.lo.cwiseMin(p);
        bounds.hi = bounds.hi.cwiseMax(p);
    }
    NeighborGrid grid(bounds, kernel.h());
    grid.build(x);
    const Real h2 = kernel.h2();
    parallel_for(x.size(), [&](std::size_t b) {
        grid.for_each_candidate(x[b], [&](Index k) {
            const Vec3 d = x[b] - x[k];
            const Real r2 = d.squaredNorm();
            if (r2 < h2) f(b, k, d, r2);
        });
    });
}
}  // namespace

std::vector<Real> akinci_volumes(const std::vector<Vec3>& x, const SmoothingKernel& kernel) {
    std::vector<Real> sum(x.size(), 0);
    for_each_pair_within(x, kernel, [&](std::size_t b, Index, const Vec3&, Real r2) { sum[b] += kernel.w(std::sqrt(r2)); });
    std::vector<Real> volume(x.size(), 0);
    for (std::size_t b = 0; b < x.size(); ++b) volume[b] = 1 / sum[b];
    return volume;
}

std::vector<Vec3> wall_normals(const std::vector<Vec3>& x, const std::vector<Real>& volume,
                               const SmoothingKernel& kernel) {
    std::vector<Eigen::Matrix<Real, 3, 3>> c(x.size(), Eigen::Matrix<Real, 3, 3>::Zero());  // C_k
    std::vector<Vec3> g(x.size(), Vec3::Zero());                                           // −Σ_l V_l ∇W_kl
    for_each_pair_within(x, kernel, [&](std::size_t b, Index k, const Vec3& d, Real r2) {
        if (r2 == 0) return;
        c[b] += kernel.w(std::sqrt(r2)) * (d * d.transpose());
        g[b] -= volume[k] * kernel.grad_w(d);
    });
    std::vector<Vec3> normal(x.size(), Vec3::Zero());
    parallel_for(x.size(), [&](std::size_t b) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Real, 3, 3>> eigen(c[b]);
        const Vec3 lambda = eigen.eigenvalues();  // ascending
        if (lambda[1] > 0 && lambda[0] <= lambda[1] / 2) normal[b] = eigen.eigenvectors().col(0);  // a plane
        else if (g[b].squaredNorm() > 0) normal[b] = g[b].normalized();                            // an edge, a corner
    });
    return normal;
}

std::vector<ParamInfo> boundary_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"boundary_friction", &P::boundary_friction, "-", R::at_least(0),
         "friction σ at solid boundaries (paper Eq. 11); below about 0.1 a tank at rest never settles"},
        {"boundary_friction_model", &P::boundary_friction_model, "", R::none(),
         "the velocity σ's Π_ik acts on at a static wall: eq11 (v_ik, the paper's: it damps the approach and the "
         "slip) or normal (v_ik's component along the wall's normal n_k: the approach only, a free-slip wall); "
         "body particles keep eq11"},
        {"boundary_volume_factor", &P::boundary_volume_factor, "-", R::above(0),
         "γ_b in Ψ_b = γ_b ρ0 V_b (paper Eq. 8); 0.7 puts the density at a wall within 1.5% of ρ0"},
        {"body_layer_depth", &P::body_layer_depth, "r", R::at_least(0),
         "depth of a rigid body's boundary-particle layer behind its surface, in particle radii"},
        {"extrapolate_body_pressure", &P::extrapolate_body_pressure, "", R::none(),
         "a body's boundary particle carries the pressure extrapolated from the fluid around it (Adami et al. "
         "2012); false: the fluid particle's own, mirrored (paper Eq. 10)"},
        {"wall_pressure", &P::wall_pressure, "", R::none(),
         "the pressure a static wall's boundary particle carries into Eq. 10: mirrored (the fluid particle's own "
         "p_i, the paper's) or extrapolated from the fluid around it (Adami et al. 2012)"},
        {"clamp_negative_pressure", &P::clamp_negative_pressure, "", R::none(), "set p < 0 to 0 (no tensile state)"},
        {"adhesion", &P::adhesion, "-", R::within(0, 2),
         "k of paper Eq. 10 for p < 0 at boundaries (with clamp_negative_pressure false)"},
    };
}

}  // namespace itsph
