#include "neighbors/distance_filter.hpp"

#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define ITSPH_X86 1
#endif

namespace itsph {

namespace {

std::size_t filter_scalar(const Vec3& p, Real r2, const CandidateRun& c, Index* out) {
    std::size_t cnt = 0;
    for (std::size_t k = 0; k < c.n; ++k) {
        const Real dx = p[0] - c.sx[k], dy = p[1] - c.sy[k], dz = p[2] - c.sz[k];
        out[cnt] = c.index[k];
        cnt += static_cast<std::size_t>((dx * dx + dy * dy) + dz * dz < r2);
    }
    return cnt;
}

/// out[cnt] = index[k], cnt += bit k of mask, for the `lanes` low bits: branch-free.
inline std::size_t compress(int mask, const Index* index, int lanes, Index* out) {
    std::size_t cnt = 0;
    for (int l = 0; l < lanes; ++l) {
        out[cnt] = index[l];
        cnt += static_cast<std::size_t>((mask >> l) & 1);
    }
    return cnt;
}

#ifdef ITSPH_X86
std::size_t filter_sse2(const Vec3& p, Real r2, const CandidateRun& c, Index* out) {
    const __m128d px = _mm_set1_pd(p[0]), py = _mm_set1_pd(p[1]), pz = _mm_set1_pd(p[2]), vr2 = _mm_set1_pd(r2);
    std::size_t cnt = 0;
    for (std::size_t k = 0; k < c.n; k += 4) {  // four per round, the lanes past n masked off
        const __m128d dx0 = _mm_sub_pd(px, _mm_loadu_pd(c.sx + k)), dx1 = _mm_sub_pd(px, _mm_loadu_pd(c.sx + k + 2));
        const __m128d dy0 = _mm_sub_pd(py, _mm_loadu_pd(c.sy + k)), dy1 = _mm_sub_pd(py, _mm_loadu_pd(c.sy + k + 2));
        const __m128d dz0 = _mm_sub_pd(pz, _mm_loadu_pd(c.sz + k)), dz1 = _mm_sub_pd(pz, _mm_loadu_pd(c.sz + k + 2));
        const __m128d d0 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx0, dx0), _mm_mul_pd(dy0, dy0)), _mm_mul_pd(dz0, dz0));
        const __m128d d1 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx1, dx1), _mm_mul_pd(dy1, dy1)), _mm_mul_pd(dz1, dz1));
        int m = _mm_movemask_pd(_mm_cmplt_pd(d0, vr2)) | _mm_movemask_pd(_mm_cmplt_pd(d1, vr2)) << 2;
        if (c.n - k < 4) m &= (1 << (c.n - k)) - 1;
        if (m) cnt += compress(m, c.index + k, 4, out + cnt);
    }
    return cnt;
}

__attribute__((target("avx2"))) std::size_t filter_avx2(const Vec3& p, Real r2, const CandidateRun& c, Index* out) {
    const __m256d px = _mm256_set1_pd(p[0]), py = _mm256_set1_pd(p[1]), pz = _mm256_set1_pd(p[2]);
    const __m256d vr2 = _mm256_set1_pd(r2);
    std::size_t cnt = 0;
    for (std::size_t k = 0; k < c.n; k += 8) {  // eight per round, the lanes past n masked off
        const __m256d dx0 = _mm256_sub_pd(px, _mm256_loadu_pd(c.sx + k)), dx1 = _mm256_sub_pd(px, _mm256_loadu_pd(c.sx + k + 4));
        const __m256d dy0 = _mm256_sub_pd(py, _mm256_loadu_pd(c.sy + k)), dy1 = _mm256_sub_pd(py, _mm256_loadu_pd(c.sy + k + 4));
        const __m256d dz0 = _mm256_sub_pd(pz, _mm256_loadu_pd(c.sz + k)), dz1 = _mm256_sub_pd(pz, _mm256_loadu_pd(c.sz + k + 4));
        const __m256d d0 =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx0, dx0), _mm256_mul_pd(dy0, dy0)), _mm256_mul_pd(dz0, dz0));
        const __m256d d1 =
            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx1, dx1), _mm256_mul_pd(dy1, dy1)), _mm256_mul_pd(dz1, dz1));
        int m = _mm256_movemask_pd(_mm256_cmp_pd(d0, vr2, _CMP_LT_OQ)) |
                _mm256_movemask_pd(_mm256_cmp_pd(d1, vr2, _CMP_LT_OQ)) << 4;
        if (c.n - k < 8) m &= (1 << (c.n - k)) - 1;
        if (m) cnt += compress(m, c.index + k, 8, out + cnt);
    }
    return cnt;
}
#endif

using Filter = std::size_t (*)(const Vec3&, Real, const CandidateRun&, Index*);

struct Level {
    const char* name;
    Filter filter;
};

Level best_level() {
#ifdef ITSPH_X86
    if (__builtin_cpu_supports("avx2")) return {"avx2", filter_avx2};
    return {"sse2", filter_sse2};  // every x86-64 CPU has SSE2
#else
    return {"scalar", filter_scalar};
#endif
}

Level& current() {
    static Level level = best_level();
    return level;
}

}  // namespace

std::size_t filter_within(const Vec3& p, Real r2, const CandidateRun& run, Index* out) {
    return current().filter(p, r2, run, out);
}

std::string simd_level() { return current().name; }

void set_simd_level(const std::string& level) {
    if (level == "auto") current() = best_level();
    else if (level == "scalar") current() = {"scalar", filter_scalar};
#ifdef ITSPH_X86
    else if (level == "sse2") current() = {"sse2", filter_sse2};
    else if (level == "avx2" && __builtin_cpu_supports("avx2")) current() = {"avx2", filter_avx2};
#endif
    else {
        std::string have = "auto, scalar";
#ifdef ITSPH_X86
        have += ", sse2";
        if (__builtin_cpu_supports("avx2")) have += ", avx2";
#endif
        throw std::invalid_argument("simd level = '" + level + "' is not available here (" + have + ")");
    }
}

}  // namespace itsph
