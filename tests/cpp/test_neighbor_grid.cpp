// The neighbour grid (cpp/neighbors/neighbor_grid.hpp) against a brute-force search:
// every stored j with |q − x_j|² < h² (the grid's own formula, (dx² + dy²) + dz², so that
// pairs at exactly h are decided the same way), for all rows and a row subset, on cell
// borders, outside the domain; the fixed neighbour order whatever the thread count; and
// PersistentLists.
#include <algorithm>
#include <map>
#include <random>
#include <set>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "check.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "neighbors/persistent_lists.hpp"
#include "neighbors/verlet_lists.hpp"

using namespace itsph;

namespace {

Real squared_distance(const Vec3& q, const Vec3& x) {
    const Real dx = q[0] - x[0], dy = q[1] - x[1], dz = q[2] - x[2];
    return (dx * dx + dy * dy) + dz * dz;
}

/// The neighbours of q among x, ascending.
std::vector<Index> brute_force(const Vec3& q, const std::vector<Vec3>& x, Real h) {
    std::vector<Index> out;
    for (std::size_t j = 0; j < x.size(); ++j)
        if (squared_distance(q, x[j]) < h * h) out.push_back(static_cast<Index>(j));
    return out;
}

std::vector<Index> row_of(const NeighborList& l, std::size_t r) {
    return std::vector<Index>(l.indices.begin() + l.begin(r), l.indices.begin() + l.end(r));
}

std::vector<Vec3> random_points(std::size_t n, const Box& region, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::vector<Vec3> x(n);
    for (Vec3& p : x)
        for (int a = 0; a < 3; ++a) p[a] = std::uniform_real_distribution<Real>(region.lo[a], region.hi[a])(rng);
    return x;
}

/// Row r of `list` (the neighbours of query[rows[r]], or of query[r] without rows) holds the
/// brute-force neighbours as a set, and in the documented order: the candidates of
/// for_each_candidate (cell by cell, then by sorted position) that are within h.
/// Returns the number of rows that differ.
int compare_with_brute_force(const NeighborGrid& grid, const std::vector<Vec3>& query, const std::vector<Vec3>& x,
                             const std::vector<Index>* rows, const NeighborList& list) {
    const Real h = grid.cell_size();
    const std::size_t n_rows = rows ? rows->size() : query.size();
    int bad = 0;
    if (list.rows() != n_rows) return static_cast<int>(n_rows) + 1;
    for (std::size_t r = 0; r < n_rows; ++r) {
        const Vec3& q = query[rows ? (*rows)[r] : r];
        std::vector<Index> got = row_of(list, r);
        std::vector<Index> in_order;
        grid.for_each_candidate(q, [&](Index j) {
            if (squared_distance(q, x[j]) < h * h) in_order.push_back(j);
        });
        const bool order_ok = got == in_order;
        std::sort(got.begin(), got.end());
        const bool set_ok = got == brute_force(q, x, h);
        bad += !(order_ok && set_ok);
    }
    return bad;
}

/// Random points in a box whose edges are not multiples of h, all rows: the lists equal the
/// brute force as sets and come in the documented order. Catches a search of fewer than the
/// 27 cells around a point, a `<=` for `<`, a wrong cell index (x and z mixed in the linear
/// index, a bad Morton rank), and a compaction of the four-wide distance test that drops or
/// reorders neighbours.
void random_points_all_rows() {
    const Box domain{Vec3(0, 0, 0), Vec3(1.0, 0.6, 0.43)};
    const Real h = 0.07;
    const std::vector<Vec3> x = random_points(3000, domain, 1);
    NeighborGrid grid(domain, h);
    grid.build(x);
    NeighborList list;
    grid.find_neighbors(x, x, nullptr, list);
    CHECK_EQ(compare_with_brute_force(grid, x, x, nullptr, list), 0);
    for (std::size_t i = 0; i < x.size(); ++i) {  // a stored point is its own neighbour
        const std::vector<Index> r = row_of(list, i);
        CHECK(std::count(r.begin(), r.end(), static_cast<Index>(i)) == 1);
    }
}

/// locality_order() is a stable sort by cell: a permutation of 0..N−1 in which each cell's points are
/// contiguous and ascending. Catches an unstable or non-contiguous counting sort (a chunk's
/// slots handed out after the next cell's, say).
void order_is_a_stable_sort_by_cell() {
    const Box domain{Vec3(0, 0, 0), Vec3(1.0, 0.6, 0.43)};
    const Real h = 0.07;
    const std::vector<Vec3> x = random_points(3000, domain, 2);
    NeighborGrid grid(domain, h);
    grid.build(x);
    const std::vector<Index> order = grid.locality_order();
    std::vector<Index> sorted(order);
    std::sort(sorted.begin(), sorted.end());
    bool permutation = sorted.size() == x.size();
    for (std::size_t k = 0; permutation && k < sorted.size(); ++k) permutation = sorted[k] == k;
    CHECK(permutation);
    auto cell = [&](Index i) {
        std::array<long, 3> c;
        for (int a = 0; a < 3; ++a) c[a] = static_cast<long>(std::floor((x[i][a] - domain.lo[a]) / h));
        return c;
    };
    std::set<std::array<long, 3>> done;
    int bad = 0;
    for (std::size_t k = 1; k < order.size(); ++k) {
        if (cell(order[k]) == cell(order[k - 1])) {
            bad += !(order[k] > order[k - 1]);
        } else {
            done.insert(cell(order[k - 1]));
            bad += done.count(cell(order[k])) != 0;  // a cell seen before: not contiguous
        }
    }
    CHECK_EQ(bad, 0);
}

/// A shuffled subset of rows, and query points that are not the stored points (as for
/// fluid particles among boundary particles). Catches row r answered for query[r] instead
/// of query[rows[r]], and offsets of the subset mis-assembled.
void row_subset_and_separate_query() {
    const Box domain{Vec3(-0.2, 0, 0), Vec3(0.5, 0.5, 0.3)};
    const Real h = 0.06;
    const std::vector<Vec3> x = random_points(2500, domain, 3);
    const std::vector<Vec3> query = random_points(1500, domain, 4);
    NeighborGrid grid(domain, h);
    grid.build(x);
    std::vector<Index> rows;
    for (Index i = 0; i < query.size(); i += 3) rows.push_back(i);
    std::shuffle(rows.begin(), rows.end(), std::mt19937(5));
    NeighborList list;
    grid.find_neighbors(query, x, &rows, list);
    CHECK_EQ(list.rows(), rows.size());
    CHECK_EQ(compare_with_brute_force(grid, query, x, &rows, list), 0);
    // the same subset of the stored points themselves
    grid.find_neighbors(x, x, &rows, list);
    CHECK_EQ(compare_with_brute_force(grid, x, x, &rows, list), 0);
}

/// Points on a lattice of spacing h/2 aligned with the cells (h = 0.25, exact in binary):
/// many lie exactly on cell faces and on the domain's upper faces, and many pairs are exactly
/// h apart (not neighbours) or one ulp closer (neighbours). Catches a cell index rounded
/// instead of floored, points on the upper domain face put in a cell past the end, and a
/// `<=` for `<`.
void points_on_cell_borders() {
    const Real h = 0.25;
    const Box domain{Vec3(0, 0, 0), Vec3(1, 1, 0.75)};
    std::vector<Vec3> x;
    for (int k = 0; k <= 6; ++k)
        for (int j = 0; j <= 8; ++j)
            for (int i = 0; i <= 8; ++i) x.push_back(Vec3(i, j, k) * (h / 2));
    // the lattice again, nudged by an ulp towards the origin on one axis (pairs just inside h)
    const std::size_t lattice = x.size();
    for (std::size_t p = 0; p < lattice; p += 5) {
        Vec3 y = x[p];
        y[p % 3] = std::nextafter(y[p % 3], Real(-1));
        x.push_back(y);
    }
    NeighborGrid grid(domain, h);
    grid.build(x);
    NeighborList list;
    grid.find_neighbors(x, x, nullptr, list);
    CHECK_EQ(compare_with_brute_force(grid, x, x, nullptr, list), 0);
    // a lattice point has its lattice neighbours at h/2 (6 of them inside) but not those at h
    const std::vector<Index> centre = row_of(list, static_cast<std::size_t>(4 + 9 * (4 + 9 * 3)));
    CHECK(std::find(centre.begin(), centre.end(), static_cast<Index>(6 + 9 * (4 + 9 * 3))) == centre.end());
    CHECK(std::find(centre.begin(), centre.end(), static_cast<Index>(5 + 9 * (4 + 9 * 3))) != centre.end());
}

/// Stored and query points up to 2h outside the domain on every side are clamped into the
/// border cells, and the search stays exact. Catches a clamp that drops such points, or
/// wraps them around (a cast of a negative floor to unsigned), or indexes past the grid.
void points_outside_the_domain_are_clamped() {
    const Box domain{Vec3(0, 0, 0), Vec3(0.6, 0.4, 0.3)};
    const Real h = 0.05;
    const Box wide{domain.lo - Vec3::Constant(2 * h), domain.hi + Vec3::Constant(2 * h)};
    const std::vector<Vec3> x = random_points(2500, wide, 6);
    const std::vector<Vec3> query = random_points(1000, wide, 7);
    int outside = 0;
    for (const Vec3& p : x) outside += !domain.contains(p);
    CHECK(outside > 500);  // the test exercises the clamp
    NeighborGrid grid(domain, h);
    grid.build(x);
    NeighborList list;
    grid.find_neighbors(query, x, nullptr, list);
    CHECK_EQ(compare_with_brute_force(grid, query, x, nullptr, list), 0);
}

/// Enough points for several sort chunks (N > 4096) and search chunks (rows > 1024): the
/// sorted order and every neighbour list are identical bit for bit with 1 and 2 threads
/// (8 and 16 search chunks). Catches chunk buffers concatenated in the order the threads
/// finish, per-thread offsets not rebased, and a counting sort whose result depends on the
/// number of chunks.
void order_independent_of_thread_count() {
#ifdef _OPENMP
    const Box domain{Vec3(0, 0, 0), Vec3(1, 0.5, 0.5)};
    const Real h = 0.04;
    const std::vector<Vec3> x = random_points(20000, domain, 8);
    std::vector<Index> rows;
    for (Index i = 0; i < x.size(); i += 2) rows.push_back(i);
    const int threads_before = omp_get_max_threads();
    std::vector<Index> order[2];
    NeighborList all[2], subset[2];
    for (int t = 0; t < 2; ++t) {
        omp_set_num_threads(t + 1);
        NeighborGrid grid(domain, h);
        grid.build(x);
        order[t] = grid.locality_order();
        grid.find_neighbors(x, x, nullptr, all[t]);
        grid.find_neighbors(x, x, &rows, subset[t]);
    }
    omp_set_num_threads(threads_before);
    CHECK(order[0] == order[1]);
    CHECK(all[0].offsets == all[1].offsets);
    CHECK(all[0].indices == all[1].indices);
    CHECK(subset[0].offsets == subset[1].offsets);
    CHECK(subset[0].indices == subset[1].indices);
    CHECK(all[0].indices.size() > 10 * x.size());  // not a vacuous comparison of empty lists
#else
    std::printf("(no OpenMP: one thread only)\n");
#endif
}

NeighborList csr(const std::vector<std::vector<Index>>& rows) {
    NeighborList l;
    for (const std::vector<Index>& r : rows) {
        l.indices.insert(l.indices.end(), r.begin(), r.end());
        l.offsets.push_back(static_cast<Index>(l.indices.size()));
    }
    return l;
}

/// PersistentLists: rows replaced in place, a row that outgrows its room (the whole laid out
/// again, the other rows kept), and the CSR round trip, against the lists written out by
/// hand. Catches a replaced row written over its neighbour's room and a re-layout that
/// loses the untouched rows.
void persistent_rows() {
    auto rows_of = [](const PersistentLists& l) {
        std::vector<std::vector<Index>> r;
        for (std::size_t i = 0; i < l.rows(); ++i) r.emplace_back(l.begin(i), l.end(i));
        return r;
    };
    using Rows = std::vector<std::vector<Index>>;
    PersistentLists l;
    l.assign(csr({{0, 1}, {1}, {2, 0, 1}, {}, {4, 3}}));
    l.replace_rows({3, 1, 2}, csr({{3, 4, 2, 1}, {}, {0, 2}}));  // row 3 fits its room of 4
    CHECK(rows_of(l) == (Rows{{0, 1}, {}, {0, 2}, {3, 4, 2, 1}, {4, 3}}));
    std::vector<Index> big(40);
    for (Index k = 0; k < big.size(); ++k) big[k] = k % 5;
    l.replace_rows({0, 4}, csr({big, {0}}));  // row 0 outgrows its room: laid out again
    CHECK(rows_of(l) == (Rows{big, {}, {0, 2}, {3, 4, 2, 1}, {0}}));
    const NeighborList c = l.to_csr();
    PersistentLists again;
    again.assign(c);
    CHECK(rows_of(again) == rows_of(l));
    CHECK(c.offsets.back() == c.indices.size() && c.indices.size() == 47);
}

}  // namespace

/// Every SIMD level of the distance filter gives the same lists, entry for entry, and the
/// brute-force neighbours, on points a cell apart and on exact-distance pairs (a lattice
/// of spacing h/2, binary-exact). Catches a level that keeps a lane past a run's end (a
/// neighbour of the next cell counted twice), drops one, or tests ≤ instead of <.
void simd_levels_agree() {
    const Box domain{Vec3(0, 0, 0), Vec3(1.0, 0.5, 0.375)};
    const Real h = 0.125;
    std::vector<Vec3> x = random_points(4000, domain, 11);
    for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 4; ++j)
            for (int k = 0; k <= 3; ++k) x.push_back(Vec3(i * h / 2, j * h / 2, k * h / 2));
    std::vector<Index> rows;
    for (Index i = 0; i < x.size(); i += 3) rows.push_back(i);
    NeighborGrid grid(domain, h);
    grid.build(x);
    NeighborList want_all, want_rows, want_verlet;
    set_simd_level("scalar");
    grid.find_neighbors(x, x, nullptr, want_all);
    grid.find_neighbors(x, x, &rows, want_rows);
    // Verlet candidates within h from a wider grid: filter_indexed at each level.
    NeighborGrid wide(domain, 1.25 * h, h);
    wide.build(x);
    VerletLists verlet(h, 0.25 * h);
    verlet.build(wide, x, x);
    verlet.find_neighbors(x, x, &rows, want_verlet);
    CHECK(want_verlet.indices.size() == want_rows.indices.size());
    CHECK_EQ(compare_with_brute_force(grid, x, x, nullptr, want_all), 0);
    int levels = 0;
    for (const char* level : {"sse2", "avx2", "avx512"}) {
        try {
            set_simd_level(level);
        } catch (const std::invalid_argument&) {
            std::printf("(no %s here)\n", level);
            continue;
        }
        ++levels;
        NeighborList all, subset, from_verlet;
        grid.find_neighbors(x, x, nullptr, all);
        grid.find_neighbors(x, x, &rows, subset);
        verlet.find_neighbors(x, x, &rows, from_verlet);
        CHECK(from_verlet.offsets == want_verlet.offsets && from_verlet.indices == want_verlet.indices);
        CHECK(all.offsets == want_all.offsets && all.indices == want_all.indices);
        CHECK(subset.offsets == want_rows.offsets && subset.indices == want_rows.indices);
    }
    set_simd_level("auto");
    CHECK(levels > 0);
    bool refused = false;
    try {
        set_simd_level("avx9");
    } catch (const std::invalid_argument&) {
        refused = true;
    }
    CHECK(refused);
}

/// A grid renumbered with its locality order gives the lists of a fresh build on the
/// renumbered points, entry for entry (World::reorder relies on it). Catches a renumbering
/// that leaves a cell's slots out of index order or maps an index the wrong way.
void renumber_equals_a_fresh_build() {
    const Box domain{Vec3(0, 0, 0), Vec3(1, 0.5, 0.5)};
    const Real h = 0.05;
    const std::vector<Vec3> x = random_points(8000, domain, 5);
    NeighborGrid grid(domain, h);
    grid.build(x);
    const std::vector<Index> order = grid.locality_order();
    std::vector<Vec3> y(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) y[k] = x[order[k]];
    grid.renumber(order);
    NeighborGrid fresh(domain, h);
    fresh.build(y);
    NeighborList a, b;
    grid.find_neighbors(y, y, nullptr, a);
    fresh.find_neighbors(y, y, nullptr, b);
    CHECK(a.offsets == b.offsets && a.indices == b.indices);
    CHECK(fresh.locality_order() == grid.locality_order());
    bool identity = true;  // sorted points stay sorted
    const std::vector<Index> again = fresh.locality_order();
    for (std::size_t k = 0; k < again.size(); ++k) identity = identity && again[k] == k;
    CHECK(identity);
    CHECK(a.indices.size() > 5 * x.size());
}

int main() {
    return itsph_test::run_tests({
        {"random_points_all_rows", random_points_all_rows},
        {"order_is_a_stable_sort_by_cell", order_is_a_stable_sort_by_cell},
        {"row_subset_and_separate_query", row_subset_and_separate_query},
        {"points_on_cell_borders", points_on_cell_borders},
        {"points_outside_the_domain_are_clamped", points_outside_the_domain_are_clamped},
        {"order_independent_of_thread_count", order_independent_of_thread_count},
        {"persistent_rows", persistent_rows},
        {"simd_levels_agree", simd_levels_agree},
        {"renumber_equals_a_fresh_build", renumber_equals_a_fresh_build},
    });
}
