#include "sph/released_pressure.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

namespace itsph {

namespace {

using Site = std::array<long long, 3>;

std::uint64_t key_of(const Site& k) {  // 21 bits per axis, offset so that negative sites fit
    constexpr long long off = 1 << 20;
    return (static_cast<std::uint64_t>(k[0] + off) << 42) | (static_cast<std::uint64_t>(k[1] + off) << 21) |
           static_cast<std::uint64_t>(k[2] + off);
}

[[noreturn]] void refuse(const std::string& why) {
    throw std::invalid_argument("initial_pressure = released: " + why);
}

/// Union–find root with path halving.
std::size_t root(std::vector<std::size_t>& parent, std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

}  // namespace

std::vector<Real> released_pressure(const std::vector<Vec3>& x, Real d, const Vec3& g, Real rho0, const SolidTest& solid) {
    const std::size_t n = x.size();
    if (n == 0) return {};
    const Vec3 origin = x[0];
    std::vector<Site> site(n);
    std::unordered_map<std::uint64_t, std::size_t> at;
    at.reserve(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
            const Real q = (x[i][a] - origin[a]) / d;
            site[i][a] = std::llround(q);
            if (std::abs(q - static_cast<Real>(site[i][a])) > 1e-6 || std::abs(site[i][a]) >= (1 << 20)) {
                std::ostringstream msg;
                msg.precision(17);
                msg << "needs the fluid on one lattice of spacing d = " << d << " m; particle " << i << " at ("
                    << x[i].transpose() << ") is off the lattice of particle 0 at (" << origin.transpose() << ")";
                refuse(msg.str());
            }
        }
        if (!at.emplace(key_of(site[i]), i).second)
            refuse("particles " + std::to_string(at[key_of(site[i])]) + " and " + std::to_string(i) + " share a lattice site");
    }
    // (n_fluid + 2 n_free) p_i − Σ_fluid p_j = Σ_solid d ρ0 g·n
    std::vector<Eigen::Triplet<Real>> entries;
    entries.reserve(7 * n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    std::vector<std::size_t> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = i;
    std::vector<char> free_face(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        Real diagonal = 0;
        for (int a = 0; a < 3; ++a)
            for (int s : {-1, 1}) {
                Site k = site[i];
                k[a] += s;
                const auto j = at.find(key_of(k));
                if (j != at.end()) {
                    entries.emplace_back(static_cast<int>(i), static_cast<int>(j->second), -1.0);
                    diagonal += 1;
                    parent[root(parent, i)] = root(parent, j->second);
                    continue;
                }
                Vec3 p = origin;
                for (int c = 0; c < 3; ++c) p[c] += d * static_cast<Real>(k[c]);
                if (solid(p)) {
                    b[static_cast<Eigen::Index>(i)] += d * rho0 * g[a] * s;  // the mirror p_i + d ρ0 g·n
                } else {
                    diagonal += 2;  // the mirror −p_i: p = 0 half a spacing out
                    free_face[i] = 1;
                }
            }
        entries.emplace_back(static_cast<int>(i), static_cast<int>(i), diagonal);
    }
    std::vector<char> component_free(n, 0);
    for (std::size_t i = 0; i < n; ++i)
        if (free_face[i]) component_free[root(parent, i)] = 1;
    for (std::size_t i = 0; i < n; ++i)
        if (!component_free[root(parent, i)])
            refuse("the fluid around particle " + std::to_string(i) +
                   " has no free surface (it fills its part of the container), so nothing fixes its pressure");
    Eigen::SparseMatrix<Real> A(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    A.setFromTriplets(entries.begin(), entries.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<Real>, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<Real>> cg;
    cg.setTolerance(1e-12);
    cg.setMaxIterations(static_cast<Eigen::Index>(std::max<std::size_t>(1000, 4 * n)));
    cg.compute(A);
    const Eigen::VectorXd p = cg.solve(b);
    if (cg.info() != Eigen::Success)
        throw std::runtime_error("initial_pressure = released: the conjugate gradients did not converge (error " +
                                 std::to_string(cg.error()) + " after " + std::to_string(cg.iterations()) + " iterations)");
    return std::vector<Real>(p.data(), p.data() + p.size());
}

}  // namespace itsph
