#include "neighbors/neighbor_search.hpp"

#include <algorithm>

namespace itsph {

NeighborSearch::NeighborSearch(const SimParams& p, const Box& domain) : m_reorder_every(p.reorder_every) {
    const Real h = p.support();
    // With a Verlet skin the cells are h + skin wide (the candidates' search); every other
    // search of the grids (the bodies') still finds the points within h.
    const Real skin = p.neighbor_skin * p.particle_radius;
    m_fluid_grid = std::make_unique<NeighborGrid>(domain, h + skin, h);
    m_fluid_verlet = VerletLists(h, skin);
    m_boundary_verlet = VerletLists(h, skin);
    m_boundary_grid = std::make_unique<NeighborGrid>(domain, h + skin, h);
}

std::vector<Vec3> NeighborSearch::sort_boundary(const std::vector<Vec3>& xb) {
    // Static boundary particles are sorted by cell once and never again. (Points
    // outside the domain fall into its border cells, which keeps the search exact.)
    m_boundary_grid->build(xb);
    const std::vector<Index> order = m_boundary_grid->locality_order();
    std::vector<Vec3> sorted(xb.size());
    for (std::size_t s = 0; s < xb.size(); ++s) sorted[s] = xb[order[s]];
    m_boundary_grid->renumber(order);
    return sorted;
}

bool NeighborSearch::build_grids(const std::vector<Vec3>& x, const std::vector<Vec3>& xb, std::size_t static_count,
                                 bool bodies, std::uint64_t step) {
    m_lists_due = verlet_due(x, xb, static_count);  // every step without a skin
    if (bodies && m_lists_due) m_boundary_grid->build(xb);  // bodies move their boundary particles
    // Between list builds the fluid grid may be stale: a fluid particle has moved less than
    // the skin since, and cells are h + skin, so a search of radius h (the extrapolated
    // walls') still finds it among the 27 cells (tests/test_verlet.py, continuity-adami).
    if (m_lists_due || bodies) m_fluid_grid->build(x);  // the bodies search it every step
    if (!(m_lists_due && reorder_due(step))) return false;
    m_reordered_step = step;
    return true;
}

bool NeighborSearch::reorder_due(std::uint64_t step) const {
    if (m_reorder_every <= 0) return false;
    const auto every = static_cast<std::uint64_t>(m_reorder_every);
    if (!m_fluid_verlet.skin()) return step % every == 0;
    // Under a skin only when the lists are rebuilt anyway, at least `every` steps apart.
    return m_reordered_step == kNever || step - m_reordered_step >= every;
}

bool NeighborSearch::verlet_due(const std::vector<Vec3>& x, const std::vector<Vec3>& xb,
                                std::size_t static_count) const {
    if (!(m_fluid_verlet.skin() > 0) || !m_fluid_verlet.built()) return true;
    // A pair within h now was within h + skin at the build while d_i + d_j < skin.
    const Real d_fluid = max_displacement(x, m_x_ref);
    const Real d_body = max_displacement(xb, m_body_x_ref, static_count);
    return d_fluid + std::max(d_fluid, d_body) >= m_fluid_verlet.skin();
}

void NeighborSearch::build_verlet_lists(const std::vector<Vec3>& x, const std::vector<Vec3>& xb,
                                        std::size_t static_count) {
    m_fluid_verlet.build(*m_fluid_grid, x, x);
    m_boundary_verlet.build(*m_boundary_grid, x, xb);
    m_x_ref = x;
    m_body_x_ref.assign(xb.begin() + static_cast<std::ptrdiff_t>(static_count), xb.end());
}

void NeighborSearch::find_neighbors(const std::vector<Vec3>& x, const std::vector<Vec3>& xb,
                                    std::size_t static_count, const std::vector<Index>* rows) {
    if (m_fluid_verlet.skin() > 0) {
        if (m_lists_due) build_verlet_lists(x, xb, static_count);
        m_boundary_verlet.find_neighbors(x, xb, rows, m_boundary_nbrs);
    } else {
        m_boundary_grid->find_neighbors(x, xb, rows, m_boundary_nbrs);
    }
    if (m_lists_due) ++m_list_builds;
    find_fluid_neighbors(x, rows, m_fluid_nbrs);
}

void NeighborSearch::find_fluid_neighbors(const std::vector<Vec3>& x, const std::vector<Index>* rows,
                                          NeighborList& out) const {
    if (m_fluid_verlet.skin() > 0) m_fluid_verlet.find_neighbors(x, x, rows, out);
    else m_fluid_grid->find_neighbors(x, x, rows, out);
}

void NeighborSearch::clear_candidates() {
    m_fluid_verlet.clear();
    m_boundary_verlet.clear();
}

void NeighborSearch::clear() {
    clear_candidates();
    m_fluid_nbrs = NeighborList{};
    m_boundary_nbrs = NeighborList{};
}

std::size_t NeighborSearch::bytes() const {
    auto list = [](const NeighborList& l) { return sizeof(Index) * (l.offsets.capacity() + l.indices.capacity()); };
    return list(m_fluid_nbrs) + list(m_boundary_nbrs) + m_fluid_verlet.bytes() + m_boundary_verlet.bytes() +
           sizeof(Vec3) * (m_x_ref.capacity() + m_body_x_ref.capacity());
}

void NeighborSearch::save(FieldSet& out) const {
    // The Verlet candidates are rebuilt on restore from the positions they were built at.
    out.push_back(NamedField{"verlet_x_ref", m_fluid_verlet.built() ? m_x_ref : std::vector<Vec3>{}});
    out.push_back(NamedField{"verlet_body_x_ref", m_fluid_verlet.built() ? m_body_x_ref : std::vector<Vec3>{}});
    out.push_back(NamedField{"verlet_reordered_step", std::vector<std::uint64_t>{m_reordered_step}, true});
}

void NeighborSearch::check(const FieldSet& in, std::size_t n, std::size_t dynamic) const {
    const auto& x_ref = field_of<Vec3>(in, "verlet_x_ref");
    const auto& body_x_ref = field_of<Vec3>(in, "verlet_body_x_ref");
    check_rows(x_ref, x_ref.empty() ? 0 : n, "verlet_x_ref");
    check_rows(body_x_ref, x_ref.empty() ? 0 : dynamic, "verlet_body_x_ref");
    check_finite(x_ref, "verlet_x_ref");
    check_finite(body_x_ref, "verlet_body_x_ref");
    check_rows(field_of<std::uint64_t>(in, "verlet_reordered_step"), 1, "verlet_reordered_step");
}

void NeighborSearch::restore(const FieldSet& in, const std::vector<Vec3>& xb_now, std::size_t static_count,
                             bool bodies) {
    const auto& x_ref = field_of<Vec3>(in, "verlet_x_ref");
    const auto& body_x_ref = field_of<Vec3>(in, "verlet_body_x_ref");
    m_reordered_step = field_of<std::uint64_t>(in, "verlet_reordered_step")[0];
    clear_candidates();
    if (!(m_fluid_verlet.skin() > 0) || x_ref.empty()) return;  // built at the next step
    // The grids and candidates exactly as they were built from these positions.
    std::vector<Vec3> xb = xb_now;
    std::copy(body_x_ref.begin(), body_x_ref.end(), xb.begin() + static_cast<std::ptrdiff_t>(static_count));
    if (bodies) m_boundary_grid->build(xb);
    m_fluid_grid->build(x_ref);
    m_fluid_verlet.build(*m_fluid_grid, x_ref, x_ref);
    m_boundary_verlet.build(*m_boundary_grid, x_ref, xb);
    m_x_ref = x_ref;
    m_body_x_ref = body_x_ref;
}

std::vector<ParamInfo> neighbor_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"reorder_every", &P::reorder_every, "steps", R::count_from(0, "0: never"),
         "steps between Z-order reorderings of the particle arrays, for locality (with neighbor_skin > 0: at the "
         "first rebuild of the lists after that many steps)"},
        {"neighbor_skin", &P::neighbor_skin, "r", R::within(0, 4),
         "Verlet skin in particle radii: neighbour candidates within h + skin are found on the grid and reused "
         "until some fluid or body particle has moved half the skin; each step's lists are the candidates within "
         "h (0: a grid search every step)"},
    };
}

}  // namespace itsph
