// itsph — uniform-grid neighbour search.
//
// The domain box is cut into cubic cells of edge h (the kernel support), so the
// neighbours of a point lie in its own cell and the 26 around it. Particles are
// sorted by cell (row-major: x fastest) with a stable, parallel counting sort into
// slots, and each search first copies the stored points' positions into slot order
// (structure of arrays): the three cells along x of each of the 9 (y, z) rows around
// a query are then one contiguous run of slots, filtered at the SIMD width
// (neighbors/distance_filter) without gathering candidates. A search costs what its
// rows cost, whether it asks for all of them or for a scattered subset.
//
// The order the World periodically gives its arrays (World::reorder) is another one:
// the cells' Z-order (Morton order of their integer coordinates), so that particles
// close in space are close in memory and the pair loops stream it (locality_order).
//
// Neighbour lists are kept in CSR form (offsets + indices), for every particle or
// for a given subset of query points only: individual time stepping rebuilds the
// lists of its active particles alone (neighbors/persistent_lists keeps everyone's). Inside a list, neighbours come in a fixed
// order (cell by cell, then by sorted position), independent of the thread count.
#pragma once

#include <algorithm>
#include <array>

#include "core/parallel.hpp"
#include "core/types.hpp"
#include "neighbors/distance_filter.hpp"

namespace itsph {

/// Neighbour lists in compressed-sparse-row form: the neighbours of row r are
/// indices[offsets[r] .. offsets[r+1]).
struct NeighborList {
    std::vector<Index> offsets{0};  ///< (rows + 1,)
    std::vector<Index> indices;     ///< (total neighbours,)

    std::size_t rows() const { return offsets.size() - 1; }
    Index begin(std::size_t r) const { return offsets[r]; }
    Index end(std::size_t r) const { return offsets[r + 1]; }
};

class NeighborGrid {
   public:
    /// A grid over `domain` with cell edge `cell_size` [m] whose searches find the points
    /// within `radius` [m] (≤ cell_size; the cell size when 0). Points outside the
    /// domain are clamped into its border cells (the World reports them as a
    /// blow-up before they get here).
    NeighborGrid(const Box& domain, Real cell_size, Real radius = 0);

    /// Sort the points `x` (N,) by cell: stable counting sort, parallel.
    void build(const std::vector<Vec3>& x);

    /// The points of the last build sorted by the Z-order of their cells, stably (N,):
    /// the permutation World::reorder applies to its arrays.
    std::vector<Index> locality_order() const;
    /// The stored points were renumbered: point order[k] is now point k (a permutation
    /// of the last build's points, as from locality_order()). Keeps the grid valid.
    void renumber(const std::vector<Index>& order);

    /// Neighbour lists of the points `query` among the stored points `x`: every
    /// stored j with |query_r − x_j|² < radius², the point itself included when it is
    /// stored. `rows` selects the query points (all of them when null); the radius is
    /// the grid's when not given (at most the cell size).
    void find_neighbors(const std::vector<Vec3>& query, const std::vector<Vec3>& x,
                        const std::vector<Index>* rows, NeighborList& out, Real radius = 0) const;

    /// f(begin, end) for the slot ranges of the (up to) 27 cells around the cell with
    /// coordinates c: 9 ranges, one per (z, y) row, each the (up to) 3 cells along x,
    /// in a fixed order (z, then y, then x).
    template <class F>
    void for_each_cell_range(const std::array<int, 3>& c, F&& f) const {
        const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, m_dims[0] - 1);
        for (int dz = -1; dz <= 1; ++dz) {
            const int z = c[2] + dz;
            if (z < 0 || z >= m_dims[2]) continue;
            for (int dy = -1; dy <= 1; ++dy) {
                const int y = c[1] + dy;
                if (y < 0 || y >= m_dims[1]) continue;
                f(m_cell_start[linear(x0, y, z)], m_cell_start[linear(x1, y, z) + 1]);
            }
        }
    }

    /// f(j) for every stored point j in the 27 cells around p (a superset of the neighbours).
    template <class F>
    void for_each_candidate(const Vec3& p, F&& f) const {
        for_each_cell_range(cell_coords(p), [&](Index kb, Index ke) {
            for (Index k = kb; k < ke; ++k) f(m_order[k]);
        });
    }

    Real cell_size() const { return m_cell_size; }
    Real radius() const { return m_radius; }
    std::size_t cell_count() const { return m_zrank.size(); }

   private:
    std::array<int, 3> cell_coords(const Vec3& p) const {
        std::array<int, 3> c;
        for (int a = 0; a < 3; ++a) {
            const Real f = std::floor((p[a] - m_origin[a]) * m_inv_cell);
            // Clamp (NaN goes to 0): out-of-domain points are caught by the World.
            c[a] = f >= 0 ? (f < m_dims[a] ? static_cast<int>(f) : m_dims[a] - 1) : 0;
        }
        return c;
    }
    std::size_t linear(int x, int y, int z) const {
        return static_cast<std::size_t>(x) + static_cast<std::size_t>(m_dims[0]) *
                                                 (static_cast<std::size_t>(y) + static_cast<std::size_t>(m_dims[1]) * z);
    }

    /// Stable parallel counting sort of the points by key[i] < keys: order[slot] = point,
    /// start[key] = first slot of the key (keys + 1,).
    void counting_sort(const std::vector<std::uint32_t>& key, std::size_t keys, std::vector<Index>& order,
                       std::vector<Index>* start) const;

    Vec3 m_origin;
    Real m_cell_size, m_inv_cell, m_radius;
    std::array<int, 3> m_dims{};
    std::vector<std::uint32_t> m_zrank;       ///< linear cell index -> Z-order rank (cells,)
    std::vector<Index> m_cell_start;          ///< first slot of each cell, by linear index (cells + 1,)
    std::vector<Index> m_order;               ///< slot -> particle index (N + kFilterPadding,; the padding 0)
    std::vector<std::uint32_t> m_cell_of;     ///< particle -> linear index of its cell (N,)
    mutable std::vector<Index> m_histogram;   ///< per-chunk key counts (chunks × keys,), scratch
    /// The stored points' positions in slot order, copied at each search (N + kFilterPadding,).
    mutable std::vector<Real> m_sx, m_sy, m_sz;
    /// Per-chunk neighbour buffer of find_neighbors.
    struct Scratch {
        std::vector<Index> buf;
        std::size_t size = 0;
    };
    mutable std::vector<Scratch> m_local;
};

}  // namespace itsph
