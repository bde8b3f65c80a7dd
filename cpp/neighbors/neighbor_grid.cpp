#include "neighbors/neighbor_grid.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "core/format.hpp"
#include "core/parallel.hpp"

namespace itsph {

namespace {

/// Spread the low 21 bits of v to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

std::uint64_t morton(int x, int y, int z) {
    return spread_bits(static_cast<std::uint64_t>(x)) | spread_bits(static_cast<std::uint64_t>(y)) << 1 |
           spread_bits(static_cast<std::uint64_t>(z)) << 2;
}

}  // namespace

NeighborGrid::NeighborGrid(const Box& domain, Real cell_size, Real radius)
    : m_origin(domain.lo), m_cell_size(cell_size), m_inv_cell(1 / cell_size), m_radius(radius > 0 ? radius : cell_size) {

    if (!(cell_size > 0)) throw std::invalid_argument("cell_size = " + to_text(cell_size) + " must be > 0 [m]");
    if (!(m_radius <= cell_size))
        throw std::invalid_argument("radius = " + to_text(m_radius) + " m must not exceed the cell size " + to_text(cell_size) + " m");
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        const Real extent = domain.hi[a] - domain.lo[a];
        if (!(extent >= 0)) throw std::invalid_argument("domain " + to_text(domain) + " must have hi >= lo on every axis");
        m_dims[a] = std::max(1, static_cast<int>(std::ceil(extent * m_inv_cell)));
        if (m_dims[a] >= (1 << 21)) throw std::invalid_argument("domain " + to_text(domain) + " is too large for the grid of cell size " +
                                        to_text(cell_size) + " m: 2^21 cells per axis at most");
        cells *= static_cast<std::size_t>(m_dims[a]);
    }
    if (cells >= (std::size_t(1) << 32)) throw std::invalid_argument("domain " + to_text(domain) + " is too large for the grid of cell size " +
                                    to_text(cell_size) + " m: 2^32 cells at most");
    // Rank the cells by their Morton code, once: the counting sort then sorts by rank.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> codes(cells);
    parallel_for(cells, [&](std::size_t c) {
        const int x = static_cast<int>(c % m_dims[0]);
        const int y = static_cast<int>((c / m_dims[0]) % m_dims[1]);
        const int z = static_cast<int>(c / (static_cast<std::size_t>(m_dims[0]) * m_dims[1]));
        codes[c] = {morton(x, y, z), static_cast<std::uint32_t>(c)};
    });
    std::sort(codes.begin(), codes.end());
    m_zrank.resize(cells);
    for (std::size_t r = 0; r < cells; ++r) m_zrank[codes[r].second] = static_cast<std::uint32_t>(r);
    m_cell_start.assign(cells + 1, 0);
}

void NeighborGrid::build(const std::vector<Vec3>& x) {
    const std::size_t n = x.size();
    const std::size_t cells = m_zrank.size();
    m_cell_of.resize(n);
    m_order.resize(n);
    parallel_for(n, [&](std::size_t i) {
        const std::array<int, 3> c = cell_coords(x[i]);
        m_cell_of[i] = m_zrank[linear(c[0], c[1], c[2])];
    });
    // Stable parallel counting sort: chunk k counts its own particles per cell;
    // slots are handed out cell by cell, chunk by chunk, so the result is the
    // serial stable sort whatever the number of chunks.
    const int chunks = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(thread_count(), n / 4096 + 1)));
    m_histogram.assign(static_cast<std::size_t>(chunks) * cells, 0);
    parallel_chunks(n, chunks, [&](std::size_t b, std::size_t e, int k) {
        Index* h = m_histogram.data() + static_cast<std::size_t>(k) * cells;
        for (std::size_t i = b; i < e; ++i) ++h[m_cell_of[i]];
    });
    Index running = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        m_cell_start[c] = running;
        for (int k = 0; k < chunks; ++k) {
            Index& h = m_histogram[static_cast<std::size_t>(k) * cells + c];
            const Index count = h;
            h = running;  // becomes chunk k's next free slot in cell c
            running += count;
        }
    }
    m_cell_start[cells] = running;
    parallel_chunks(n, chunks, [&](std::size_t b, std::size_t e, int k) {
        Index* h = m_histogram.data() + static_cast<std::size_t>(k) * cells;
        for (std::size_t i = b; i < e; ++i) m_order[h[m_cell_of[i]]++] = static_cast<Index>(i);
    });
}

void NeighborGrid::set_sorted() { std::iota(m_order.begin(), m_order.end(), Index(0)); }

void NeighborGrid::find_neighbors(const std::vector<Vec3>& query, const std::vector<Vec3>& x,
                                  const std::vector<Index>* rows, NeighborList& out, Real radius) const {
    const std::size_t n_rows = rows ? rows->size() : query.size();
    if (radius <= 0) radius = m_radius;
    if (radius > m_cell_size)
        throw std::invalid_argument("radius = " + to_text(radius) + " m must not exceed the cell size " + to_text(m_cell_size) + " m");
    const Real h2 = radius * radius;
    // One pass: each chunk collects its rows' neighbours into its own buffer, then
    // the buffers are concatenated in chunk order (deterministic CSR).
    //
    // Consecutive rows mostly lie in the same cell (the arrays are kept in grid
    // order), so the candidates of the 27 cells around the current cell are
    // gathered once into a contiguous structure-of-arrays buffer and reused while
    // the cell stays the same. The candidates keep the order of for_each_candidate
    // (cell by cell, then by sorted position), so are the neighbours.
    // More chunks than threads, handed out dynamically, balance the load (rows near
    // walls cost more); the result does not depend on the chunks.
    const int chunks = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(8 * thread_count(), n_rows / 1024 + 1)));
    if (m_local.size() < static_cast<std::size_t>(chunks)) m_local.resize(chunks);
    out.offsets.resize(n_rows + 1);
    out.offsets[0] = 0;
    parallel_chunks_dynamic(n_rows, chunks, [&](std::size_t b, std::size_t e, int k) {
        Scratch& s = m_local[k];
        std::vector<Index>& buf = s.buf;
        if (buf.size() < (e - b) * 48) buf.resize((e - b) * 48);
        std::size_t size = 0;
        std::size_t cached = std::numeric_limits<std::size_t>::max();
        std::size_t n_cand = 0;
        for (std::size_t r = b; r < e; ++r) {
            const Vec3& p = query[rows ? (*rows)[r] : r];
            const std::array<int, 3> c = cell_coords(p);
            const std::size_t lin = linear(c[0], c[1], c[2]);
            if (lin != cached) {
                cached = lin;
                n_cand = 0;
                for_each_cell_range(c, [&](Index kb, Index ke) {
                    const std::size_t need = n_cand + (ke - kb) + 1;
                    if (s.cx.size() < need) {
                        const std::size_t cap = std::max<std::size_t>(2 * need, 256);
                        s.cx.resize(cap);
                        s.cy.resize(cap);
                        s.cz.resize(cap);
                        s.cj.resize(cap);
                    }
                    for (Index kk = kb; kk < ke; ++kk) {
                        const Index j = m_order[kk];
                        const Vec3& xj = x[j];
                        s.cx[n_cand] = xj[0];
                        s.cy[n_cand] = xj[1];
                        s.cz[n_cand] = xj[2];
                        s.cj[n_cand] = j;
                        ++n_cand;
                    }
                });
            }
            if (buf.size() < size + n_cand + 4) buf.resize(std::max(2 * buf.size(), size + n_cand + 4));
            Index* w = buf.data() + size;
            std::size_t cnt = 0;
            const Real* cx = s.cx.data();
            const Real* cy = s.cy.data();
            const Real* cz = s.cz.data();
            const Index* cj = s.cj.data();
            std::size_t t = 0;
#ifdef __SSE2__
            {
                const __m128d px = _mm_set1_pd(p[0]), py = _mm_set1_pd(p[1]), pz = _mm_set1_pd(p[2]);
                const __m128d vh2 = _mm_set1_pd(h2);
                // Four candidates per round; a round without a neighbour (the common case
                // far from the query) writes nothing.
                for (; t + 4 <= n_cand; t += 4) {
                    const __m128d dx0 = _mm_sub_pd(px, _mm_loadu_pd(cx + t));
                    const __m128d dy0 = _mm_sub_pd(py, _mm_loadu_pd(cy + t));
                    const __m128d dz0 = _mm_sub_pd(pz, _mm_loadu_pd(cz + t));
                    const __m128d dx1 = _mm_sub_pd(px, _mm_loadu_pd(cx + t + 2));
                    const __m128d dy1 = _mm_sub_pd(py, _mm_loadu_pd(cy + t + 2));
                    const __m128d dz1 = _mm_sub_pd(pz, _mm_loadu_pd(cz + t + 2));
                    // (dx² + dy²) + dz², the order of Vec3::squaredNorm
                    const __m128d r20 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx0, dx0), _mm_mul_pd(dy0, dy0)), _mm_mul_pd(dz0, dz0));
                    const __m128d r21 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx1, dx1), _mm_mul_pd(dy1, dy1)), _mm_mul_pd(dz1, dz1));
                    const int m = _mm_movemask_pd(_mm_cmplt_pd(r20, vh2)) | _mm_movemask_pd(_mm_cmplt_pd(r21, vh2)) << 2;
                    if (m == 0) continue;
                    w[cnt] = cj[t];
                    cnt += static_cast<std::size_t>(m & 1);
                    w[cnt] = cj[t + 1];
                    cnt += static_cast<std::size_t>((m >> 1) & 1);
                    w[cnt] = cj[t + 2];
                    cnt += static_cast<std::size_t>((m >> 2) & 1);
                    w[cnt] = cj[t + 3];
                    cnt += static_cast<std::size_t>(m >> 3);
                }
            }
#endif
            for (; t < n_cand; ++t) {
                const Real dx = p[0] - cx[t], dy = p[1] - cy[t], dz = p[2] - cz[t];
                const Real r2 = (dx * dx + dy * dy) + dz * dz;
                w[cnt] = cj[t];
                cnt += static_cast<std::size_t>(r2 < h2);
            }
            size += cnt;
            out.offsets[r + 1] = static_cast<Index>(size);  // local count, fixed below
        }
        s.size = size;
    });
    std::vector<std::size_t> base(chunks + 1, 0);
    for (int k = 0; k < chunks; ++k) base[k + 1] = base[k] + m_local[k].size;
    if (base[chunks] >= (std::size_t(1) << 32)) throw std::length_error("neighbour list exceeds 2^32 entries");
    out.indices.resize(base[chunks]);
    parallel_chunks_dynamic(n_rows, chunks, [&](std::size_t b, std::size_t e, int k) {
        for (std::size_t r = b; r < e; ++r) out.offsets[r + 1] += static_cast<Index>(base[k]);
        std::copy(m_local[k].buf.begin(), m_local[k].buf.begin() + static_cast<std::ptrdiff_t>(m_local[k].size),
                  out.indices.begin() + static_cast<std::ptrdiff_t>(base[k]));
    });
}

std::size_t merged_offsets(const NeighborList& old, const NeighborList& fresh, const std::vector<Index>& row_of,
                           std::vector<Index>& offsets) {
    const std::size_t n = row_of.size();
    offsets.resize(n + 1);
    offsets[0] = 0;
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Index r = row_of[i];
        total += r != kNoRow ? fresh.end(r) - fresh.begin(r) : old.end(i) - old.begin(i);
        if (total >= (std::size_t(1) << 32)) throw std::length_error("neighbour list exceeds 2^32 entries");
        offsets[i + 1] = static_cast<Index>(total);
    }
    return total;
}

void merge_neighbor_rows(const NeighborList& old, const NeighborList& fresh, const std::vector<Index>& row_of,
                         NeighborList& out) {
    merge_neighbor_rows(old, fresh, row_of, out, [](std::size_t, const Index*, const Index*) {});
}

}  // namespace itsph
