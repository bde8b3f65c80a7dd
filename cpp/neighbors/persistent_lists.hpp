// itsph — every particle's neighbour list from its last update, rows replaced in place.
//
// Individual time stepping keeps the list of each sleeping particle from its last
// update (Algorithm 1 line 16) and searches again for the active ones only. Each row
// has room for a few more neighbours than it had when laid out, so a step writes the
// active rows over their old ones and leaves the others untouched; only a row that
// outgrows its room makes the whole structure be laid out again.
#pragma once

#include "neighbors/neighbor_grid.hpp"

namespace itsph {

class PersistentLists {
   public:
    std::size_t rows() const { return m_count.size(); }
    const Index* begin(std::size_t i) const { return m_indices.data() + m_start[i]; }
    const Index* end(std::size_t i) const { return begin(i) + m_count[i]; }
    std::size_t size(std::size_t i) const { return m_count[i]; }

    /// Every row from the CSR lists `all` (row i of all is particle i's list).
    void assign(const NeighborList& all);
    /// Row rows[r] becomes row r of `fresh`, for every r (the rows distinct).
    void replace_rows(const std::vector<Index>& rows, const NeighborList& fresh);
    /// Particles were taken out: row kept[s] becomes row s (kept ascending), and every entry
    /// naming a particle not kept is dropped, the others renumbered in their order.
    void keep(const std::vector<Index>& kept);
    /// The rows as compact CSR lists.
    NeighborList to_csr() const;
    /// Bytes held.
    std::size_t bytes() const;

   private:
    /// Lay the rows out again, each with room for its size() + slack(size()); row i's
    /// entries come from source(i) → (first, count).
    template <class Source>
    void lay_out(Source&& source);
    static Index slack(Index n) { return n / 4 + 4; }

    std::vector<Index> m_start{0};  ///< first slot of each row (rows + 1,): its room ends at the next start
    std::vector<Index> m_count;     ///< entries of each row (rows,)
    std::vector<Index> m_indices;   ///< the slots
    std::vector<Index> m_scratch;   ///< the slots of the previous layout, scratch
    std::vector<Index> m_overflow;  ///< rows of replace_rows that did not fit, scratch
    std::vector<std::uint8_t> m_fits;  ///< per row of replace_rows: it fits its room, scratch
};

}  // namespace itsph
