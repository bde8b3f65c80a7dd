// itsph — the neighbour search: which pairs a step's SPH sums run over, and when the grid
// and the lists behind them are rebuilt.
//
// Two policies, chosen by neighbor_skin:
//   - grid (neighbor_skin = 0): every step the fluid grid is rebuilt and the lists of the
//     rows asked for are searched on it (cells h wide);
//   - Verlet lists (neighbor_skin > 0, neighbors/verlet_lists.hpp): the candidates within
//     h + skin of every fluid particle are found on the grid (cells h + skin wide) when no
//     list exists yet or some fluid or body particle has moved half the skin since the build
//     (verlet_due: the largest displacement since the build, one pass over the positions per
//     step); each step's lists are the candidates within h of the rows asked for, so the pairs
//     are those of a fresh grid search. The grid is rebuilt only with the candidates (or,
//     with bodies, every step for the bodies' search), and the arrays reordered only then.
// A checkpoint keeps the positions of the last build and the step of the last reordering,
// from which restore() rebuilds the same candidates.
//
// The search sees positions only: the fluid's x (N,) and the boundary's xb, whose rows
// [0, static_count) are the static solids' and the rest the bodies' (moving). The World
// owns the particles and calls it at stages 1 and 2 (world/world.hpp).
#pragma once

#include <cstdint>
#include <memory>

#include "core/fields.hpp"
#include "core/params.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "neighbors/verlet_lists.hpp"

namespace itsph {

class NeighborSearch {
   public:
    NeighborSearch() = default;
    /// Grids over `domain` with cells h + skin (h = p.support(), skin = p.neighbor_skin r) whose
    /// other searches still find the points within h; reorders every p.reorder_every steps.
    NeighborSearch(const SimParams& p, const Box& domain);

    /// The static boundary particles xb sorted by cell, once: the boundary grid is built on
    /// them and renumbered to its locality order; returns xb in that order.
    std::vector<Vec3> sort_boundary(const std::vector<Vec3>& xb);
    /// The boundary grid rebuilt on xb (bodies move their particles).
    void build_boundary_grid(const std::vector<Vec3>& xb) { m_boundary_grid->build(xb); }
    /// The fluid grid rebuilt on x.
    void build_fluid_grid(const std::vector<Vec3>& x) { m_fluid_grid->build(x); }

    /// Stage 1: whether this step rebuilds the lists (every step without a skin), and the
    /// grids rebuilt that need it: the boundary grid when the lists are due and there are
    /// `bodies`, the fluid grid when the lists are due or bodies search it. Returns true when
    /// the fluid arrays are due to be put in locality order at this step `step` (then
    /// locality_order(), the permutation, renumber()).
    bool build_grids(const std::vector<Vec3>& x, const std::vector<Vec3>& xb, std::size_t static_count, bool bodies,
                     std::uint64_t step);
    /// The fluid grid's locality order (slot s takes the particle at order[s]).
    std::vector<Index> locality_order() const { return m_fluid_grid->locality_order(); }
    /// The fluid particles were permuted by `order`: the fluid grid follows.
    void renumber(const std::vector<Index>& order) { m_fluid_grid->renumber(order); }

    /// Stage 2: fluid–fluid and fluid–boundary lists of `rows` (all when null), the candidates
    /// built first when due.
    void find_neighbors(const std::vector<Vec3>& x, const std::vector<Vec3>& xb, std::size_t static_count,
                        const std::vector<Index>* rows);
    /// Fluid–fluid lists of `rows` (all when null) into `out`, as find_neighbors makes them.
    void find_fluid_neighbors(const std::vector<Vec3>& x, const std::vector<Index>* rows, NeighborList& out) const;

    /// Forget the candidates (the fluid particles were renumbered): rebuilt at the next step.
    void clear_candidates();
    /// Forget everything that holds fluid indices (particles were taken out): the candidates
    /// and this step's lists.
    void clear();

    Real skin() const { return m_fluid_verlet.skin(); }
    const NeighborGrid& fluid_grid() const { return *m_fluid_grid; }
    const NeighborList& fluid_neighbors() const { return m_fluid_nbrs; }
    const NeighborList& boundary_neighbors() const { return m_boundary_nbrs; }
    /// Lists built from the grid so far (every step without a skin, with it the candidates').
    std::uint64_t list_builds() const { return m_list_builds; }
    /// Bytes of the lists, candidates and reference positions (not the grids).
    std::size_t bytes() const;

    /// The search's part of a checkpoint, appended to `out`: the positions of the candidates'
    /// build (empty when none) and the step of the last reordering.
    void save(FieldSet& out) const;
    /// Check that part of `in` for n fluid and `dynamic` body particles (std::invalid_argument
    /// naming the field) without changing anything.
    void check(const FieldSet& in, std::size_t n, std::size_t dynamic) const;
    /// Take that part of `in` (checked before): the grids and candidates exactly as they were
    /// built from those positions (xb: the boundary now, its body rows replaced by theirs).
    void restore(const FieldSet& in, const std::vector<Vec3>& xb, std::size_t static_count, bool bodies);

   private:
    /// With a skin: no lists yet, or some particle moved half the skin since they were built.
    bool verlet_due(const std::vector<Vec3>& x, const std::vector<Vec3>& xb, std::size_t static_count) const;
    bool reorder_due(std::uint64_t step) const;
    /// With a skin: candidates of every fluid particle and the reference positions, now.
    void build_verlet_lists(const std::vector<Vec3>& x, const std::vector<Vec3>& xb, std::size_t static_count);

    static constexpr std::uint64_t kNever = ~std::uint64_t(0);
    int m_reorder_every = 0;                     ///< SimParams::reorder_every [steps]
    std::unique_ptr<NeighborGrid> m_fluid_grid;
    std::unique_ptr<NeighborGrid> m_boundary_grid;
    NeighborList m_fluid_nbrs, m_boundary_nbrs;  ///< rows: all particles (global) or the active ones (individual)
    /// Verlet candidates (neighbor_skin > 0): fluid–fluid and fluid–boundary.
    VerletLists m_fluid_verlet, m_boundary_verlet;
    std::vector<Vec3> m_x_ref;       ///< fluid positions at the lists' build [m], (N,) (empty: none)
    std::vector<Vec3> m_body_x_ref;  ///< body particles' positions at the build [m], (B − static,)
    bool m_lists_due = true;         ///< this step rebuilds the candidates
    std::uint64_t m_reordered_step = kNever;  ///< step of the last reordering under a skin
    std::uint64_t m_list_builds = 0;
};

/// The rows of parameter_table() (world/settings.hpp) for the neighbour search: the reorder
/// schedule and the Verlet skin, in table order.
std::vector<ParamInfo> neighbor_parameters();

}  // namespace itsph
