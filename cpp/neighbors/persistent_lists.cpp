#include "neighbors/persistent_lists.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/parallel.hpp"

namespace itsph {

namespace {
constexpr Index kNoRow = ~Index(0);
}  // namespace

template <class Source>
void PersistentLists::lay_out(Source&& source) {
    const std::size_t n = m_count.size();
    std::vector<Index> start(n + 1);
    start[0] = 0;
    std::size_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
        total += m_count[i] + slack(m_count[i]);
        if (total >= (std::size_t(1) << 32)) throw std::length_error("neighbour lists exceed 2^32 entries");
        start[i + 1] = static_cast<Index>(total);
    }
    m_scratch.swap(m_indices);  // the source may read the previous slots (m_start is still theirs)
    m_indices.resize(total);
    parallel_for(n, [&](std::size_t i) {
        const std::pair<const Index*, Index> row = source(i);
        std::copy(row.first, row.first + row.second, m_indices.data() + start[i]);
    });
    m_start.swap(start);
}

void PersistentLists::assign(const NeighborList& all) {
    const std::size_t n = all.rows();
    m_count.resize(n);
    parallel_for(n, [&](std::size_t i) { m_count[i] = all.end(i) - all.begin(i); });
    lay_out([&](std::size_t i) { return std::make_pair(all.indices.data() + all.begin(i), m_count[i]); });
}

void PersistentLists::replace_rows(const std::vector<Index>& rows, const NeighborList& fresh) {
    if (fresh.rows() != rows.size())
        throw std::invalid_argument("replace_rows: " + std::to_string(fresh.rows()) + " fresh rows for " +
                                    std::to_string(rows.size()) + " particles");
    // In place where the row fits its room; the others are collected (in row order).
    std::vector<std::uint8_t>& fits = m_fits;
    fits.resize(rows.size());
    parallel_for(rows.size(), [&](std::size_t r) {
        const Index i = rows[r];
        const Index n = fresh.end(r) - fresh.begin(r);
        fits[r] = n <= m_start[i + 1] - m_start[i];
        if (!fits[r]) return;
        std::copy(fresh.indices.data() + fresh.begin(r), fresh.indices.data() + fresh.end(r), m_indices.data() + m_start[i]);
        m_count[i] = n;
    });
    m_overflow.clear();
    for (std::size_t r = 0; r < rows.size(); ++r)
        if (!fits[r]) m_overflow.push_back(static_cast<Index>(r));
    if (m_overflow.empty()) return;
    std::vector<Index> fresh_row(m_count.size(), kNoRow);
    for (Index r : m_overflow) {
        fresh_row[rows[r]] = r;
        m_count[rows[r]] = fresh.end(r) - fresh.begin(r);
    }
    lay_out([&](std::size_t i) {
        const Index r = fresh_row[i];
        if (r != kNoRow) return std::make_pair(static_cast<const Index*>(fresh.indices.data() + fresh.begin(r)), m_count[i]);
        return std::make_pair(static_cast<const Index*>(m_scratch.data() + m_start[i]), m_count[i]);
    });
}

void PersistentLists::keep(const std::vector<Index>& kept) {
    std::vector<Index> renumbered(rows(), kNoRow);
    for (std::size_t s = 0; s < kept.size(); ++s) renumbered[kept[s]] = static_cast<Index>(s);
    NeighborList out;
    out.offsets.assign(1, 0);
    for (Index i : kept) {
        for (const Index* j = begin(i); j != end(i); ++j)
            if (renumbered[*j] != kNoRow) out.indices.push_back(renumbered[*j]);
        out.offsets.push_back(static_cast<Index>(out.indices.size()));
    }
    assign(out);
}

NeighborList PersistentLists::to_csr() const {
    NeighborList out;
    const std::size_t n = rows();
    out.offsets.resize(n + 1);
    out.offsets[0] = 0;
    for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] = out.offsets[i] + m_count[i];
    out.indices.resize(out.offsets[n]);
    parallel_for(n, [&](std::size_t i) { std::copy(begin(i), end(i), out.indices.data() + out.offsets[i]); });
    return out;
}

std::size_t PersistentLists::bytes() const {
    return sizeof(Index) * (m_start.capacity() + m_count.capacity() + m_indices.capacity() + m_scratch.capacity() +
                            m_overflow.capacity()) + m_fits.capacity();
}

}  // namespace itsph
