#include "neighbors/verlet_lists.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "neighbors/distance_filter.hpp"

namespace itsph {

void VerletLists::build(const NeighborGrid& grid, const std::vector<Vec3>& query, const std::vector<Vec3>& x) {
    if (x.size() >= (std::size_t(1) << 31) / 3)  // filter_indexed's gathers address 3 j as a 32-bit integer
        throw std::length_error("Verlet lists hold at most 715,827,882 points, got " + std::to_string(x.size()));
    grid.find_neighbors(query, x, nullptr, m_candidates, m_radius + m_skin);
    m_built = true;
}

void VerletLists::find_neighbors(const std::vector<Vec3>& query, const std::vector<Vec3>& x,
                                 const std::vector<Index>* rows, NeighborList& out) const {
    const std::size_t n_rows = rows ? rows->size() : query.size();
    auto row = [&](std::size_t r) -> std::size_t { return rows ? (*rows)[r] : r; };
    // Each row is filtered into slots at its candidates' capacity (filter_indexed writes
    // only within them), then packed.
    m_first.resize(n_rows + 1);
    m_first[0] = 0;
    for (std::size_t r = 0; r < n_rows; ++r)
        m_first[r + 1] = m_first[r] + (m_candidates.end(row(r)) - m_candidates.begin(row(r)));
    if (m_slots.size() < m_first[n_rows] + kFilterPadding) m_slots.resize(m_first[n_rows] + kFilterPadding);
    out.offsets.resize(n_rows + 1);
    out.offsets[0] = 0;
    const Real r2_max = m_radius * m_radius;
    parallel_for(n_rows, [&](std::size_t r) {
        const std::size_t i = row(r);
        const Vec3& p = query[i];
        const Index* first = m_candidates.indices.data() + m_candidates.begin(i);
        const Index cnt = static_cast<Index>(
            filter_indexed(p, r2_max, x.data(), first, m_candidates.end(i) - m_candidates.begin(i), m_slots.data() + m_first[r]));
        out.offsets[r + 1] = cnt;
    });
    for (std::size_t r = 0; r < n_rows; ++r) out.offsets[r + 1] += out.offsets[r];
    out.indices.resize(out.offsets[n_rows]);
    parallel_for(n_rows, [&](std::size_t r) {
        std::copy(m_slots.begin() + m_first[r], m_slots.begin() + m_first[r] + (out.offsets[r + 1] - out.offsets[r]),
                  out.indices.begin() + out.offsets[r]);
    });
}

std::size_t VerletLists::bytes() const {
    return sizeof(Index) * (m_candidates.offsets.capacity() + m_candidates.indices.capacity() + m_slots.capacity() +
                            m_first.capacity());
}

Real max_displacement(const std::vector<Vec3>& x, const std::vector<Vec3>& x_ref, std::size_t begin) {
    Real d2 = 0;
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x_ref.size());
    const Vec3* xb = x.data() + begin;
#pragma omp parallel for schedule(static) reduction(max : d2)
    for (std::ptrdiff_t k = 0; k < n; ++k) d2 = std::max(d2, (xb[k] - x_ref[k]).squaredNorm());
    return std::sqrt(d2);
}

}  // namespace itsph
