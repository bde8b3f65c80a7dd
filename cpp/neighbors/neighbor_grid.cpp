#include "neighbors/neighbor_grid.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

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

void NeighborGrid::counting_sort(const std::vector<std::uint32_t>& key, std::size_t keys, std::vector<Index>& order,
                                 std::vector<Index>* start) const {
    const std::size_t n = key.size();
    // Stable parallel counting sort: chunk k counts its own points per key; slots are
    // handed out key by key, chunk by chunk, so the result is the serial stable sort
    // whatever the number of chunks.
    const int chunks = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(thread_count(), n / 4096 + 1)));
    m_histogram.assign(static_cast<std::size_t>(chunks) * keys, 0);
    parallel_chunks(n, chunks, [&](std::size_t b, std::size_t e, int k) {
        Index* h = m_histogram.data() + static_cast<std::size_t>(k) * keys;
        for (std::size_t i = b; i < e; ++i) ++h[key[i]];
    });
    Index running = 0;
    for (std::size_t c = 0; c < keys; ++c) {
        if (start) (*start)[c] = running;
        for (int k = 0; k < chunks; ++k) {
            Index& h = m_histogram[static_cast<std::size_t>(k) * keys + c];
            const Index count = h;
            h = running;  // becomes chunk k's next free slot of key c
            running += count;
        }
    }
    if (start) (*start)[keys] = running;
    parallel_chunks(n, chunks, [&](std::size_t b, std::size_t e, int k) {
        Index* h = m_histogram.data() + static_cast<std::size_t>(k) * keys;
        for (std::size_t i = b; i < e; ++i) order[h[key[i]]++] = static_cast<Index>(i);
    });
}

void NeighborGrid::build(const std::vector<Vec3>& x) {
    const std::size_t n = x.size();
    m_cell_of.resize(n);
    parallel_for(n, [&](std::size_t i) {
        const std::array<int, 3> c = cell_coords(x[i]);
        m_cell_of[i] = static_cast<std::uint32_t>(linear(c[0], c[1], c[2]));
    });
    m_order.assign(n + kFilterPadding, 0);
    counting_sort(m_cell_of, m_zrank.size(), m_order, &m_cell_start);
}

std::vector<Index> NeighborGrid::locality_order() const {
    std::vector<std::uint32_t> rank(m_cell_of.size());
    parallel_for(rank.size(), [&](std::size_t i) { rank[i] = m_zrank[m_cell_of[i]]; });
    std::vector<Index> order(rank.size());
    counting_sort(rank, m_zrank.size(), order, nullptr);
    return order;
}

void NeighborGrid::renumber(const std::vector<Index>& order) {
    const std::size_t n = m_cell_of.size();
    if (order.size() != n)
        throw std::invalid_argument("renumber: order has " + std::to_string(order.size()) + " rows, the grid holds " +
                                    std::to_string(n) + " points");
    std::vector<Index> new_index(n);
    std::vector<std::uint32_t> cell_of(n);
    parallel_for(n, [&](std::size_t k) {
        new_index[order[k]] = static_cast<Index>(k);
        cell_of[k] = m_cell_of[order[k]];
    });
    // Within a cell the slots stay in increasing index: the new numbering keeps each
    // cell's points in their old relative order (a stable sort by cell, as from
    // locality_order), so the grid equals a fresh build on the renumbered points.
    parallel_for(n, [&](std::size_t s) { m_order[s] = new_index[m_order[s]]; });
    m_cell_of = std::move(cell_of);
}

void NeighborGrid::find_neighbors(const std::vector<Vec3>& query, const std::vector<Vec3>& x,
                                  const std::vector<Index>* rows, NeighborList& out, Real radius) const {
    const std::size_t n_rows = rows ? rows->size() : query.size();
    if (radius <= 0) radius = m_radius;
    if (radius > m_cell_size)
        throw std::invalid_argument("radius = " + to_text(radius) + " m must not exceed the cell size " + to_text(m_cell_size) + " m");
    const std::size_t n = m_cell_of.size();
    if (x.size() != n)
        throw std::invalid_argument("find_neighbors: " + std::to_string(x.size()) + " points given, the grid was built on " +
                                    std::to_string(n));
    const Real r2 = radius * radius;
    // The stored points' current positions in slot order (they may have moved since the
    // build: within a Verlet skin, the cells are wide enough).
    for (std::vector<Real>* a : {&m_sx, &m_sy, &m_sz}) a->resize(n + kFilterPadding, 0);
    parallel_for(n, [&](std::size_t s) {
        const Vec3& xj = x[m_order[s]];
        m_sx[s] = xj[0];
        m_sy[s] = xj[1];
        m_sz[s] = xj[2];
    });
    // One pass: each chunk collects its rows' neighbours into its own buffer, then the
    // buffers are concatenated in chunk order (deterministic CSR). Each row tests the 9
    // runs of slots around its cell; the candidates come cell by cell (z, then y, then x),
    // then by index within a cell, and so do the neighbours. More chunks than threads,
    // handed out dynamically, balance the load (rows near walls cost more); the result
    // does not depend on the chunks.
    const int chunks = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(8 * thread_count(), n_rows / 1024 + 1)));
    if (m_local.size() < static_cast<std::size_t>(chunks)) m_local.resize(chunks);
    out.offsets.resize(n_rows + 1);
    out.offsets[0] = 0;
    parallel_chunks_dynamic(n_rows, chunks, [&](std::size_t b, std::size_t e, int k) {
        Scratch& s = m_local[k];
        std::vector<Index>& buf = s.buf;
        std::size_t size = 0;
        // Consecutive rows mostly lie in the same cell (the arrays are kept in locality
        // order): the non-empty runs around a cell are looked up once for all of them.
        std::size_t cached = std::numeric_limits<std::size_t>::max();
        std::array<std::pair<Index, Index>, 9> runs;
        int n_runs = 0;
        std::size_t need = 0;
        for (std::size_t r = b; r < e; ++r) {
            const Vec3& p = query[rows ? (*rows)[r] : r];
            const std::array<int, 3> c = cell_coords(p);
            const std::size_t lin = linear(c[0], c[1], c[2]);
            if (lin != cached) {
                cached = lin;
                n_runs = 0;
                need = 0;
                for_each_cell_range(c, [&](Index kb, Index ke) {
                    if (kb == ke) return;
                    runs[n_runs++] = {kb, ke};
                    need += ke - kb;
                });
            }
            if (buf.size() < size + need + kFilterPadding) buf.resize(std::max(2 * buf.size(), size + need + kFilterPadding));
            for (int q = 0; q < n_runs; ++q) {
                const Index kb = runs[q].first;
                const CandidateRun run{m_sx.data() + kb, m_sy.data() + kb, m_sz.data() + kb, m_order.data() + kb,
                                       runs[q].second - kb};
                size += filter_within(p, r2, run, buf.data() + size);
            }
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

}  // namespace itsph
