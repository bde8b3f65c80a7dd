#include "neighbor_grid.hpp"

#include <algorithm>
#include <numeric>

#include "parallel.hpp"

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

NeighborGrid::NeighborGrid(const Box& domain, Real cell_size)
    : m_origin(domain.lo), m_cell_size(cell_size), m_inv_cell(1 / cell_size) {
    if (!(cell_size > 0)) throw std::invalid_argument("cell_size must be > 0, got " + std::to_string(cell_size));
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        const Real extent = domain.hi[a] - domain.lo[a];
        if (!(extent >= 0)) throw std::invalid_argument("domain must have hi >= lo on every axis");
        m_dims[a] = std::max(1, static_cast<int>(std::ceil(extent * m_inv_cell)));
        if (m_dims[a] >= (1 << 21)) throw std::invalid_argument("domain too large for the grid: 2^21 cells per axis at most");
        cells *= static_cast<std::size_t>(m_dims[a]);
    }
    if (cells >= (std::size_t(1) << 32)) throw std::invalid_argument("domain too large for the grid: more than 2^32 cells");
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

std::array<int, 3> NeighborGrid::cell_coords(const Vec3& p) const {
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a) {
        const Real f = std::floor((p[a] - m_origin[a]) * m_inv_cell);
        // Clamp (NaN goes to 0): out-of-domain points are caught by the World.
        c[a] = f >= 0 ? (f < m_dims[a] ? static_cast<int>(f) : m_dims[a] - 1) : 0;
    }
    return c;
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
                                  const std::vector<Index>* rows, NeighborList& out) const {
    const std::size_t n_rows = rows ? rows->size() : query.size();
    const Real h2 = m_cell_size * m_cell_size;
    // One pass: each chunk collects its rows' neighbours into its own buffer, then
    // the buffers are concatenated in chunk order (deterministic CSR).
    const int chunks = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(thread_count(), n_rows / 256 + 1)));
    std::vector<std::vector<Index>> local(chunks);
    out.offsets.resize(n_rows + 1);
    out.offsets[0] = 0;
    parallel_chunks(n_rows, chunks, [&](std::size_t b, std::size_t e, int k) {
        std::vector<Index>& buf = local[k];
        buf.clear();
        buf.reserve((e - b) * 40);
        for (std::size_t r = b; r < e; ++r) {
            const Vec3& p = query[rows ? (*rows)[r] : r];
            for_each_candidate(p, [&](Index j) {
                const Vec3 d = p - x[j];
                if (d.squaredNorm() < h2) buf.push_back(j);
            });
            out.offsets[r + 1] = static_cast<Index>(buf.size());  // local count, fixed below
        }
    });
    std::vector<std::size_t> base(chunks + 1, 0);
    for (int k = 0; k < chunks; ++k) base[k + 1] = base[k] + local[k].size();
    if (base[chunks] >= (std::size_t(1) << 32)) throw std::length_error("neighbour list exceeds 2^32 entries");
    out.indices.resize(base[chunks]);
    parallel_chunks(n_rows, chunks, [&](std::size_t b, std::size_t e, int k) {
        for (std::size_t r = b; r < e; ++r) out.offsets[r + 1] += static_cast<Index>(base[k]);
        std::copy(local[k].begin(), local[k].end(), out.indices.begin() + static_cast<std::ptrdiff_t>(base[k]));
    });
}

void merge_neighbor_rows(const NeighborList& old, const NeighborList& fresh, const std::vector<Index>& row_of,
                         NeighborList& out) {
    const std::size_t n = row_of.size();
    out.offsets.resize(n + 1);
    out.offsets[0] = 0;
    auto count = [&](std::size_t i) {
        const Index r = row_of[i];
        return r != kNoRow ? fresh.end(r) - fresh.begin(r) : old.end(i) - old.begin(i);
    };
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
        total += count(i);
        if (total >= (std::size_t(1) << 32)) throw std::length_error("neighbour list exceeds 2^32 entries");
        out.offsets[i + 1] = static_cast<Index>(total);
    }
    out.indices.resize(total);
    parallel_for(n, [&](std::size_t i) {
        const Index r = row_of[i];
        const NeighborList& src = r != kNoRow ? fresh : old;
        const std::size_t row = r != kNoRow ? r : i;
        std::copy(src.indices.begin() + src.begin(row), src.indices.begin() + src.end(row),
                  out.indices.begin() + out.offsets[i]);
    });
}

}  // namespace itsph
