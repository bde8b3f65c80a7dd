// itsph — Verlet lists (Verlet 1967): neighbour search amortised over steps.
//
// The candidates of every query point — the stored points within h + skin — are found
// on a grid once and kept while no point has moved half the skin since: then every pair
// now within h was within h + skin at the build, so it is a candidate. A step's lists
// are the candidates within h, filtered in the candidates' order: the pair loops see
// exactly the pairs within the support, as with a fresh grid search, and the cost of a
// step's lists follows the rows asked for (the individual schemes' active particles).
// The neighbour search decides when to rebuild (neighbors/neighbor_search.cpp) from the
// largest displacement since the build (max_displacement).
#pragma once

#include "neighbors/neighbor_grid.hpp"

namespace itsph {

class VerletLists {
   public:
    /// Lists of the pairs closer than `radius` [m], from candidates within radius + skin [m].
    VerletLists(Real radius = 0, Real skin = 0) : m_radius(radius), m_skin(skin) {}

    Real radius() const { return m_radius; }
    Real skin() const { return m_skin; }
    bool built() const { return m_built; }
    /// The candidates (rows: every query point at the build).
    const NeighborList& candidates() const { return m_candidates; }

    /// Candidates of every point of `query` among the stored points `x`, from `grid` (built
    /// on x, cell size ≥ radius + skin).
    void build(const NeighborGrid& grid, const std::vector<Vec3>& query, const std::vector<Vec3>& x);
    /// Forget the candidates (the points were renumbered).
    void clear() { m_built = false; }

    /// Neighbour lists of `rows` (all query points when null): the candidates j of each
    /// with |query_r − x_j|² < radius², in candidate order. Needs built().
    void find_neighbors(const std::vector<Vec3>& query, const std::vector<Vec3>& x, const std::vector<Index>* rows,
                        NeighborList& out) const;

    /// Bytes held (candidates and scratch).
    std::size_t bytes() const;

   private:
    Real m_radius, m_skin;
    NeighborList m_candidates;
    bool m_built = false;
    mutable std::vector<Index> m_slots;  ///< scratch: each row's neighbours at its candidates' capacity
    mutable std::vector<Index> m_first;  ///< scratch: first slot of each row (rows + 1,)
};

/// max_k |x[begin + k] − x_ref[k]| over the rows of x_ref [m].
Real max_displacement(const std::vector<Vec3>& x, const std::vector<Vec3>& x_ref, std::size_t begin = 0);

}  // namespace itsph
