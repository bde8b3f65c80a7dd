#include "neighbors/verlet_lists.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"

namespace itsph {

void VerletLists::build(const NeighborGrid& grid, const std::vector<Vec3>& query, const std::vector<Vec3>& x) {
    grid.find_neighbors(query, x, nullptr, m_candidates, m_radius + m_skin);
    m_built = true;
}

void VerletLists::find_neighbors(const std::vector<Vec3>& query, const std::vector<Vec3>& x,
                                 const std::vector<Index>* rows, NeighborList& out) const {
    const std::size_t n_rows = rows ? rows->size() : query.size();
    auto row = [&](std::size_t r) -> std::size_t { return rows ? (*rows)[r] : r; };
    // Each row is filtered into slots at its candidates' capacity, then packed.
    m_first.resize(n_rows + 1);
    m_first[0] = 0;
    for (std::size_t r = 0; r < n_rows; ++r)
        m_first[r + 1] = m_first[r] + (m_candidates.end(row(r)) - m_candidates.begin(row(r)));
    if (m_slots.size() < m_first[n_rows]) m_slots.resize(m_first[n_rows]);
    out.offsets.resize(n_rows + 1);
    out.offsets[0] = 0;
    const Real r2_max = m_radius * m_radius;
    parallel_for(n_rows, [&](std::size_t r) {
        const std::size_t i = row(r);
        const Vec3& p = query[i];
        Index* w = m_slots.data() + m_first[r];
        Index cnt = 0;
        for (Index k = m_candidates.begin(i); k < m_candidates.end(i); ++k) {
            const Index j = m_candidates.indices[k];
            const Real dx = p[0] - x[j][0], dy = p[1] - x[j][1], dz = p[2] - x[j][2];
            w[cnt] = j;
            cnt += static_cast<Index>((dx * dx + dy * dy) + dz * dz < r2_max);  // the grid search's test
        }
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
