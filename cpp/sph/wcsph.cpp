#include "sph/wcsph.hpp"

#include "core/parallel.hpp"
#include "sph/akinci_boundary.hpp"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace itsph {


Real lattice_kernel_sum(const SmoothingKernel& kernel, Real spacing) {
    const int n = static_cast<int>(std::ceil(kernel.h() / spacing)) + 1;
    Real sum = 0;
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j)
            for (int l = -n; l <= n; ++l) sum += kernel.w(spacing * std::sqrt(Real(i * i + j * j + l * l)));
    return sum;
}

WcsphConstants::WcsphConstants(const SimParams& p)
    : kernel(p.support(), p.kernel),
      mass(p.rest_density / lattice_kernel_sum(kernel, p.spacing())),
      min_density(mass * kernel.w(0)),
      rest_density(p.rest_density),
      stiffness(p.tait_stiffness()),
      gamma(p.gamma),
      viscosity(p),
      sigma(p.boundary_friction),
      normal_friction(p.boundary_friction_model == BoundaryFrictionModel::Normal),
      sound_speed(p.speed_of_sound),
      clamp(p.clamp_negative_pressure),
      adhesion(p.adhesion),
      extrapolate_body_pressure(p.extrapolate_body_pressure),
      extrapolate_wall_pressure(p.wall_pressure == WallPressure::Extrapolated),
      gravity(p.gravity),
      density_model(p.density_model) {
    if (density_is_state() && p.density_diffusion != DensityDiffusion::None && p.delta > 0) {
        diffusion = DensityDiffusionTerms::make(p.density_diffusion,
                                                -p.delta * kernel.h() * sound_speed * mass,  // −δ h c m = −2 δ ℓ c m
                                                rest_density, gravity * (rest_density / stiffness), gamma, kernel.h());
    }
}

Real WcsphConstants::density_of(Real p) const { return rest_density * std::pow(1 + p / stiffness, 1 / gamma); }

AkinciTerms WcsphConstants::akinci_terms() const {
    return AkinciTerms{sigma * kernel.h() * sound_speed / 2, kViscosityEpsilon * kernel.h() * kernel.h(), adhesion};
}

BoundaryPressure WcsphConstants::boundary_pressure(const BoundarySet& boundary) const {
    const bool body = extrapolate_body_pressure && boundary.static_count < boundary.size();
    const bool wall = extrapolate_wall_pressure && boundary.static_count > 0;
    return BoundaryPressure(wall ? boundary.wall_pressure.data() : nullptr, body ? boundary.pressure.data() : nullptr,
                            boundary.static_count);
}


namespace {

#ifdef __SSE2__
/// Lanes of a register, in order.
inline double lane0(__m128d v) { return _mm_cvtsd_f64(v); }
inline double lane1(__m128d v) { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }
/// (a[j0][c], a[j1][c]) for c = 0, 1, 2.
inline void gather3(const Vec3* a, Index j0, Index j1, __m128d& x, __m128d& y, __m128d& z) {
    const double* p0 = a[j0].data();
    const double* p1 = a[j1].data();
    const __m128d a01 = _mm_loadu_pd(p0), b01 = _mm_loadu_pd(p1);
    x = _mm_unpacklo_pd(a01, b01);
    y = _mm_unpackhi_pd(a01, b01);
    z = _mm_loadh_pd(_mm_load_sd(p0 + 2), p1 + 2);
}
inline __m128d gather1(const Real* a, Index j0, Index j1) { return _mm_loadh_pd(_mm_load_sd(a + j0), a + j1); }
inline __m128d select(__m128d mask, __m128d a, __m128d b) {  // mask ? a : b
    return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
}
#endif

/// The kernel constants, spelled out so that the vector code below evaluates
/// SmoothingKernel::w and ::grad_w operation for operation (same results, bit for bit).
struct KernelTerms {
    explicit KernelTerms(const SmoothingKernel& W)
        : wendland(W.wendland()), h(W.h()), inv_h(W.inv_h()), h2(W.h2()), sigma(W.sigma()), sigma2(sigma * 2),
          grad_sigma(W.grad_sigma()), neg_grad_sigma(-grad_sigma) {}
    bool wendland;
    Real h, inv_h, h2, sigma, sigma2, grad_sigma, neg_grad_sigma;

#ifdef __SSE2__
    /// W(sqrt(r2)) on both lanes.
    __m128d w(__m128d r2) const {
        const __m128d q = _mm_mul_pd(_mm_sqrt_pd(r2), _mm_set1_pd(inv_h));
        const __m128d one = _mm_set1_pd(1);
        if (wendland) {  // σ (s2·s2·(1 + 4q)), s = 1 − q, s2 = s·s
            const __m128d s = _mm_sub_pd(one, q), s2 = _mm_mul_pd(s, s);
            const __m128d wq = _mm_mul_pd(_mm_set1_pd(sigma),
                                          _mm_mul_pd(_mm_mul_pd(s2, s2), _mm_add_pd(one, _mm_mul_pd(_mm_set1_pd(4), q))));
            return _mm_and_pd(_mm_cmple_pd(q, one), wq);
        }
        // σ (6q·q·(q − 1) + 1)
        const __m128d wa = _mm_mul_pd(_mm_set1_pd(sigma),
                                      _mm_add_pd(_mm_mul_pd(_mm_mul_pd(_mm_mul_pd(_mm_set1_pd(6), q), q), _mm_sub_pd(q, one)), one));
        // σ·2·s·s·s, s = 1 − q
        const __m128d sq = _mm_sub_pd(one, q);
        const __m128d wb = _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(_mm_set1_pd(sigma2), sq), sq), sq);
        const __m128d inner = _mm_cmple_pd(q, _mm_set1_pd(0.5));
        const __m128d inside = _mm_cmple_pd(q, one);
        return _mm_and_pd(inside, select(inner, wa, wb));
    }
    /// dW/dq / (r h) on both lanes, +0 where r2 ≥ h² or r2 = 0 (grad_w is 0 there).
    __m128d grad_factor(__m128d r2) const {
        const __m128d r = _mm_sqrt_pd(r2);
        const __m128d q = _mm_mul_pd(r, _mm_set1_pd(inv_h));
        const __m128d sq = _mm_sub_pd(_mm_set1_pd(1), q);
        __m128d dwdq;
        if (wendland) {  // −20σ·q·(s·s·s)
            dwdq = _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(neg_grad_sigma), q), _mm_mul_pd(_mm_mul_pd(sq, sq), sq));
        } else {
            const __m128d da =
                _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(grad_sigma), q), _mm_sub_pd(_mm_mul_pd(_mm_set1_pd(3), q), _mm_set1_pd(2)));
            const __m128d db = _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(neg_grad_sigma), sq), sq);
            dwdq = select(_mm_cmple_pd(q, _mm_set1_pd(0.5)), da, db);
        }
        const __m128d factor = _mm_div_pd(dwdq, _mm_mul_pd(r, _mm_set1_pd(h)));
        const __m128d ok = _mm_and_pd(_mm_cmplt_pd(r2, _mm_set1_pd(h2)), _mm_cmpneq_pd(r2, _mm_setzero_pd()));
        return _mm_and_pd(ok, factor);
    }
#endif
};

#ifdef __SSE2__
/// (a0 + a1) + a2 on both lanes: the order of Vec3::squaredNorm and Vec3::dot.
inline __m128d dot3(__m128d ax, __m128d ay, __m128d az, __m128d bx, __m128d by, __m128d bz) {
    return _mm_add_pd(_mm_add_pd(_mm_mul_pd(ax, bx), _mm_mul_pd(ay, by)), _mm_mul_pd(az, bz));
}

#endif

/// The terms of one pair (i, j) shared by the scalar loops: ∇W_ij, v_ij, v_ij·x_ij and |x_ij|².
struct ScalarPair {
    ScalarPair(const Vec3& xi, const Vec3& vi, const Vec3& xj, const Vec3& vj, const SmoothingKernel& W)
        : xij(xi - xj), vij(vi - vj), r2(xij.squaredNorm()), f(W.grad_factor(r2)), grad(xij * f), vdx(vij.dot(xij)) {}
    Real rate() const { return vij.dot(grad); }  ///< v_ij·∇W_ij, the pair's term of Eq. 1
    Vec3 xij, vij;
    Real r2, f;  ///< |x_ij|², f_ij with ∇W_ij = f_ij x_ij
    Vec3 grad;
    Real vdx;
};

#ifdef __SSE2__
/// sum += lane 0, then lane 1 of q: the order of the scalar loop.
inline void add_lanes(__m128d q, Real& sum) {
    sum += lane0(q);
    sum += lane1(q);
}

/// (Σx, Σy) and Σz += c ∇W for the two pairs, lane 0 first, as the scalar loop adds them.
inline void add_lanes(__m128d c, __m128d gx, __m128d gy, __m128d gz, __m128d& acc_xy, Real& acc_z) {
    const __m128d tx = _mm_mul_pd(c, gx), ty = _mm_mul_pd(c, gy);
    acc_xy = _mm_add_pd(acc_xy, _mm_unpacklo_pd(tx, ty));
    acc_xy = _mm_add_pd(acc_xy, _mm_unpackhi_pd(tx, ty));
    add_lanes(_mm_mul_pd(c, gz), acc_z);
}

/// The terms of two pairs (i, j0) and (i, j1) shared by the force loops: x_ij, v_ij, |x_ij|²,
/// ∇W_ij = f x_ij and v_ij·x_ij, for particle i at (px, py, pz) with velocity (ux, uy, uz).
struct PairTerms {
    __m128d xx, xy, xz, vx, vy, vz, r2, f, gx, gy, gz, vdx;
    __m128d rate() const { return _mm_mul_pd(f, vdx); }  ///< v_ij·∇W_ij = f v_ij·x_ij, Eq. 1 (ScalarPair::rate)
};

template <class Kernel>
inline PairTerms pair_terms(const Vec3* xs, const Vec3* vs, Index j0, Index j1, __m128d px, __m128d py, __m128d pz,
                            __m128d ux, __m128d uy, __m128d uz, const Kernel& K) {
    PairTerms t;
    gather3(xs, j0, j1, t.xx, t.xy, t.xz);
    gather3(vs, j0, j1, t.vx, t.vy, t.vz);
    t.xx = _mm_sub_pd(px, t.xx);
    t.xy = _mm_sub_pd(py, t.xy);
    t.xz = _mm_sub_pd(pz, t.xz);
    t.vx = _mm_sub_pd(ux, t.vx);
    t.vy = _mm_sub_pd(uy, t.vy);
    t.vz = _mm_sub_pd(uz, t.vz);
    t.r2 = dot3(t.xx, t.xy, t.xz, t.xx, t.xy, t.xz);
    t.f = K.grad_factor(t.r2);
    t.gx = _mm_mul_pd(t.xx, t.f);
    t.gy = _mm_mul_pd(t.xy, t.f);
    t.gz = _mm_mul_pd(t.xz, t.f);
    t.vdx = dot3(t.vx, t.vy, t.vz, t.xx, t.xy, t.xz);
    return t;
}

/// v_ik·x_ik of Eq. 11 under the free-slip friction for the pairs (i, b0), (i, b1): the
/// normal_approach (v_ik·n_k)(x_ik·n_k) on the lanes of static particles, v_ik·x_ik (t.vdx) on
/// those of body particles; the same operations as the scalar loop.
inline __m128d wall_approach(const BoundarySet& bs, Index b0, Index b1, const PairTerms& t) {
    const std::size_t sc = bs.static_count;
    if (b0 < sc && b1 < sc) {
        __m128d nx, ny, nz;
        gather3(bs.normal.data(), b0, b1, nx, ny, nz);
        return _mm_mul_pd(dot3(t.vx, t.vy, t.vz, nx, ny, nz), dot3(t.xx, t.xy, t.xz, nx, ny, nz));
    }
    const auto lane = [&](Index b, double (*at)(__m128d)) {
        return b < sc ? normal_approach(Vec3(at(t.vx), at(t.vy), at(t.vz)), Vec3(at(t.xx), at(t.xy), at(t.xz)), bs.normal[b])
                      : at(t.vdx);
    };
    return _mm_set_pd(lane(b1, lane1), lane(b0, lane0));
}
#endif

}  // namespace

void compute_density_pressure(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                              const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                              const WcsphConstants& k) {
    const SmoothingKernel& W = k.kernel;
    const KernelTerms K(W);
    (void)K;
    parallel_for_dynamic(fluid_nbrs.rows(), 512, [&](std::size_t r) {
        const Index i = rows ? (*rows)[r] : static_cast<Index>(r);
        const Vec3 xi = fluid.x[i];
        Real fluid_sum = 0;
        Index n = fluid_nbrs.begin(r);
        const Index fe = fluid_nbrs.end(r);
        const Index* fidx = fluid_nbrs.indices.data();
#ifdef __SSE2__
        const __m128d px = _mm_set1_pd(xi[0]), py = _mm_set1_pd(xi[1]), pz = _mm_set1_pd(xi[2]);
        for (; n + 2 <= fe; n += 2) {
            __m128d xx, xy, xz;
            gather3(fluid.x.data(), fidx[n], fidx[n + 1], xx, xy, xz);
            xx = _mm_sub_pd(px, xx);
            xy = _mm_sub_pd(py, xy);
            xz = _mm_sub_pd(pz, xz);
            const __m128d w = K.w(dot3(xx, xy, xz, xx, xy, xz));
            fluid_sum += lane0(w);
            fluid_sum += lane1(w);
        }
#endif
        for (; n < fe; ++n) fluid_sum += W.w((xi - fluid.x[fidx[n]]).norm());
        Real boundary_sum = 0;
        n = boundary_nbrs.begin(r);
        const Index be = boundary_nbrs.end(r);
        const Index* bidx = boundary_nbrs.indices.data();
#ifdef __SSE2__
        for (; n + 2 <= be; n += 2) {
            const Index b0 = bidx[n], b1 = bidx[n + 1];
            __m128d xx, xy, xz;
            gather3(boundary.x.data(), b0, b1, xx, xy, xz);
            xx = _mm_sub_pd(px, xx);
            xy = _mm_sub_pd(py, xy);
            xz = _mm_sub_pd(pz, xz);
            const __m128d t = _mm_mul_pd(gather1(boundary.psi.data(), b0, b1), K.w(dot3(xx, xy, xz, xx, xy, xz)));
            boundary_sum += lane0(t);
            boundary_sum += lane1(t);
        }
#endif
        for (; n < be; ++n) {
            const Index b = bidx[n];
            boundary_sum += boundary.psi[b] * W.w((xi - boundary.x[b]).norm());
        }
        const Real rho = k.mass * fluid_sum + boundary_sum;
        fluid.rho[i] = rho;
        fluid.p[i] = k.pressure(rho);
    });
}

namespace {

/// Row r of a neighbour list: its particle i, x_i, v_i, ρ_i, the range of its neighbours and
/// (with SSE2) x_i, v_i broadcast to both lanes.
struct RowStart {
    RowStart(const FluidState& fluid, const NeighborList& nbrs, const std::vector<Index>* rows, std::size_t r)
        : i(rows ? (*rows)[r] : static_cast<Index>(r)), xi(fluid.x[i]), vi(fluid.v[i]), rhoi(fluid.rho[i]),
          begin(nbrs.begin(r)), end(nbrs.end(r)) {
#ifdef __SSE2__
        px = _mm_set1_pd(xi[0]), py = _mm_set1_pd(xi[1]), pz = _mm_set1_pd(xi[2]);
        ux = _mm_set1_pd(vi[0]), uy = _mm_set1_pd(vi[1]), uz = _mm_set1_pd(vi[2]);
#endif
    }
    Index i;
    Vec3 xi, vi;
    Real rhoi;
    Index begin, end;
#ifdef __SSE2__
    __m128d px, py, pz, ux, uy, uz;
#endif
};

/// The acceleration loop; pr2(j) gives p_j / ρ_j². With `rate`, also Eq. 1's sums from the
/// same pair terms (v(t)), row r to rate[r], in the order of compute_density_rates.
template <class PRho2>
void accelerations_impl(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                        const NeighborList& boundary_nbrs, const std::vector<Index>* rows, const WcsphConstants& k,
                        PRho2&& pr2, Real* rate, bool with_pressure) {
    const SmoothingKernel& W = k.kernel;
    const KernelTerms K(W);
    (void)K;
    const ViscosityTerms& viscosity = k.viscosity;
    const AkinciTerms akinci = k.akinci_terms();
    // Without the pressure every pair carries p̃ = 0: the mirror of p_i = 0.
    const BoundaryPressure boundary_pressure =
        with_pressure ? k.boundary_pressure(boundary) : BoundaryPressure(nullptr, nullptr, boundary.static_count);
    const bool normal_friction = k.normal_friction;  // Π_ik on (v_ik·n_k) n_k at the static particles
    if (normal_friction && boundary.normal.size() != boundary.static_count)
        throw std::logic_error("boundary_friction_model = normal needs a normal per static boundary particle");
    parallel_for_dynamic(fluid_nbrs.rows(), 512, [&](std::size_t r) {
        const RowStart row(fluid, fluid_nbrs, rows, r);
        const Index i = row.i;
        const Vec3 xi = row.xi, vi = row.vi;
        const Real rhoi = row.rhoi;
        const Real pi_rho2 = with_pressure ? fluid.p[i] / (rhoi * rhoi) : Real(0);
        Vec3 a_fluid = Vec3::Zero();  // Σ_j (...) ∇W_ij, times −m below
        Vec3 a_laminar = Vec3::Zero();  // laminar model: Σ_j (...) v_ij, times m below (sph/viscosity.hpp)
        Real rate_fluid = 0, rate_boundary = 0;  // with rate: Σ_j v_ij·∇W_ij, Σ_k Ψ_k v_ik·∇W_ik
        Index n = row.begin;
        const Index fe = row.end;
        const Index* fidx = fluid_nbrs.indices.data();
#ifdef __SSE2__
        const __m128d px = row.px, py = row.py, pz = row.pz, ux = row.ux, uy = row.uy, uz = row.uz;
        __m128d acc_xy = _mm_setzero_pd();  // (Σx, Σy), the same additions as a_fluid[0], a_fluid[1]
        Real acc_z = 0;
        __m128d lam_xy = _mm_setzero_pd();  // the same for a_laminar
        Real lam_z = 0;
        {
            const __m128d vpi = _mm_set1_pd(pi_rho2), vrhoi = _mm_set1_pd(rhoi);
            for (; n + 2 <= fe; n += 2) {
                const Index j0 = fidx[n], j1 = fidx[n + 1];
                const PairTerms t = pair_terms(fluid.x.data(), fluid.v.data(), j0, j1, px, py, pz, ux, uy, uz, K);
                const __m128d rhoj = gather1(fluid.rho.data(), j0, j1);
                const __m128d coeff = viscosity.add_artificial(_mm_add_pd(vpi, _mm_set_pd(pr2(j1), pr2(j0))), vrhoi,
                                                               rhoj, t.vdx, t.r2);  // + Π_ij
                add_lanes(coeff, t.gx, t.gy, t.gz, acc_xy, acc_z);
                if (viscosity.laminar)
                    add_lanes(viscosity.laminar_factor(vrhoi, rhoj, t.f, t.r2), t.vx, t.vy, t.vz, lam_xy, lam_z);
                if (rate) add_lanes(t.rate(), rate_fluid);
            }
        }
        a_fluid = Vec3(lane0(acc_xy), lane1(acc_xy), acc_z);
        a_laminar = Vec3(lane0(lam_xy), lane1(lam_xy), lam_z);
#endif
        for (; n < fe; ++n) {
            const Index j = fidx[n];
            const ScalarPair t(xi, vi, fluid.x[j], fluid.v[j], W);
            const Real coeff = viscosity.add_artificial(pi_rho2 + pr2(j), rhoi, fluid.rho[j], t.vdx, t.r2);  // + Π_ij
            a_fluid += coeff * t.grad;
            if (viscosity.laminar) a_laminar += viscosity.laminar_factor(rhoi, fluid.rho[j], t.f, t.r2) * t.vij;
            if (rate) rate_fluid += t.rate();
        }
        // Eqs. 10–11 with every boundary neighbour k: −Ψ_k c_ik ∇W_ik (sph/akinci_boundary.hpp)
        Vec3 a_boundary = Vec3::Zero();  // Σ_k Ψ_k c_ik ∇W_ik, times −1 below
        n = boundary_nbrs.begin(r);
        const Index be = boundary_nbrs.end(r);
        const Index* bidx = boundary_nbrs.indices.data();
#ifdef __SSE2__
        {
            const __m128d vrhoi = _mm_set1_pd(rhoi), mirror = _mm_set1_pd(pi_rho2);
            const bool mirrored = boundary_pressure.mirrored_everywhere();
            __m128d bacc_xy = _mm_setzero_pd();
            Real bacc_z = 0;
            for (; n + 2 <= be; n += 2) {
                const Index b0 = bidx[n], b1 = bidx[n + 1];
                const PairTerms t = pair_terms(boundary.x.data(), boundary.v.data(), b0, b1, px, py, pz, ux, uy, uz, K);
                const __m128d pr2 = mirrored ? mirror
                                             : _mm_set_pd(boundary_pressure.pr2(b1, pi_rho2, rhoi),
                                                          boundary_pressure.pr2(b0, pi_rho2, rhoi));
                const __m128d vdx = normal_friction ? wall_approach(boundary, b0, b1, t) : t.vdx;
                const __m128d coeff = akinci_pair_coefficient(pr2, vrhoi, vdx, t.r2, akinci);
                const __m128d psi = gather1(boundary.psi.data(), b0, b1);
                add_lanes(_mm_mul_pd(psi, coeff), t.gx, t.gy, t.gz, bacc_xy, bacc_z);
                if (rate) add_lanes(_mm_mul_pd(psi, t.rate()), rate_boundary);
            }
            a_boundary = Vec3(lane0(bacc_xy), lane1(bacc_xy), bacc_z);
        }
#endif
        for (; n < be; ++n) {
            const Index b = bidx[n];
            const ScalarPair t(xi, vi, boundary.x[b], boundary.v[b], W);
            const Real vdx = normal_friction && b < boundary.static_count
                                 ? normal_approach(t.vij, t.xij, boundary.normal[b])
                                 : t.vdx;
            const Real coeff = akinci_pair_coefficient(boundary_pressure.pr2(b, pi_rho2, rhoi), rhoi, vdx, t.r2, akinci);
            a_boundary += (boundary.psi[b] * coeff) * t.grad;
            if (rate) rate_boundary += boundary.psi[b] * t.rate();
        }
        fluid.a[i] = k.gravity - k.mass * a_fluid - a_boundary;
        if (viscosity.laminar) fluid.a[i] += k.mass * a_laminar;
        if (rate) rate[r] = k.mass * rate_fluid + rate_boundary;
    });
}

}  // namespace

void compute_accelerations(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                           const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                           const WcsphConstants& k, std::vector<Real>* rate, bool with_pressure) {
    if (rate) rate->resize(fluid_nbrs.rows());
    if (!with_pressure) {
        accelerations_impl(fluid, boundary, fluid_nbrs, boundary_nbrs, rows, k, [](Index) { return Real(0); },
                           rate ? rate->data() : nullptr, false);
        return;
    }
    // p_j / ρ_j² once per particle instead of once per pair (the same value); O(N)
    // divisions, against some 40 per evaluated row.
    std::vector<Real> p_rho2(fluid.size());
    parallel_for(fluid.size(), [&](std::size_t j) { p_rho2[j] = fluid.p[j] / (fluid.rho[j] * fluid.rho[j]); });
    accelerations_impl(fluid, boundary, fluid_nbrs, boundary_nbrs, rows, k, [&](Index j) { return p_rho2[j]; },
                       rate ? rate->data() : nullptr, true);
}

void compute_density_rates(const FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                           const NeighborList& boundary_nbrs, const std::vector<Index>* rows,
                           const WcsphConstants& k, std::vector<Real>& drho) {
    const SmoothingKernel& W = k.kernel;
    const KernelTerms K(W);
    (void)K;
    const DensityDiffusionTerms& diffusion = k.diffusion;
    const bool diffuse = diffusion.active();
    drho.resize(fluid_nbrs.rows());
    parallel_for_dynamic(fluid_nbrs.rows(), 512, [&](std::size_t r) {
        const RowStart row(fluid, fluid_nbrs, rows, r);
        const Vec3 xi = row.xi, vi = row.vi;
        const Real rhoi = row.rhoi;
        Real rate_fluid = 0, rate_boundary = 0;  // Σ_j v_ij·∇W_ij, Σ_k Ψ_k v_ik·∇W_ik
        Real diffusion_sum = 0;                  // Σ_j (ρ_j − ρ_i − ρ^H_ji) f_ij / ρ_j (D_i / scale)
        Index n = row.begin;
        const Index fe = row.end;
        const Index* fidx = fluid_nbrs.indices.data();
#ifdef __SSE2__
        const __m128d px = row.px, py = row.py, pz = row.pz, ux = row.ux, uy = row.uy, uz = row.uz;
        const __m128d vrhoi = _mm_set1_pd(rhoi);
        for (; n + 2 <= fe; n += 2) {
            const Index j0 = fidx[n], j1 = fidx[n + 1];
            const PairTerms t = pair_terms(fluid.x.data(), fluid.v.data(), j0, j1, px, py, pz, ux, uy, uz, K);
            add_lanes(t.rate(), rate_fluid);
            if (diffuse)
                add_lanes(diffusion.pair(vrhoi, gather1(fluid.rho.data(), j0, j1), t.f, t.xx, t.xy, t.xz), diffusion_sum);
        }
#endif
        for (; n < fe; ++n) {
            const Index j = fidx[n];
            const ScalarPair t(xi, vi, fluid.x[j], fluid.v[j], W);
            rate_fluid += t.rate();
            if (diffuse) diffusion_sum += diffusion.pair(rhoi, fluid.rho[j], t.f, t.xij);
        }
        n = boundary_nbrs.begin(r);
        const Index be = boundary_nbrs.end(r);
        const Index* bidx = boundary_nbrs.indices.data();
#ifdef __SSE2__
        for (; n + 2 <= be; n += 2) {
            const Index b0 = bidx[n], b1 = bidx[n + 1];
            const PairTerms t = pair_terms(boundary.x.data(), boundary.v.data(), b0, b1, px, py, pz, ux, uy, uz, K);
            add_lanes(_mm_mul_pd(gather1(boundary.psi.data(), b0, b1), t.rate()), rate_boundary);
        }
#endif
        for (; n < be; ++n) {
            const Index b = bidx[n];
            rate_boundary += boundary.psi[b] * ScalarPair(xi, vi, boundary.x[b], boundary.v[b], W).rate();
        }
        drho[r] = k.mass * rate_fluid + rate_boundary;
        if (diffuse) drho[r] += diffusion.scale * diffusion_sum;
    });
}

std::vector<ParamInfo> fluid_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"particle_radius", &P::particle_radius, "m", R::above(0),
         "particle radius r; spacing d = 2r, kernel support h = support_factor d (a scene sets it from its particle "
         "count)"},
        {"rest_density", &P::rest_density, "kg/m^3", R::above(0), "rest density ρ0"},
        {"speed_of_sound", &P::speed_of_sound, "m/s", R::above(0),
         "c of the Tait equation p = B((ρ/ρ0)^γ − 1), B = ρ0 c²/γ; a scene with fluid sets it to 10 √(2gH), "
         "H the fluid's height"},
        {"gamma", &P::gamma, "-", R::at_least(1), "Tait exponent γ"},
    };
}

}  // namespace itsph
