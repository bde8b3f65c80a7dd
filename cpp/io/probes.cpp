#include "io/probes.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/format.hpp"
#include "world/world.hpp"

namespace itsph {

namespace {

[[noreturn]] void bad(const ProbeSettings& s, const std::string& field, const std::string& value,
                      const std::string& rule) {
    throw std::invalid_argument("probe '" + s.name + "' (" + probe_kind_name(s.kind) + "): " + field + " = " + value +
                                " must be " + rule);
}

std::string domain_str(const Box& d) { return "inside the domain " + to_text(d); }

void check_settings(ProbeSettings& s, const Box& d, Real r) {
    switch (s.kind) {
        case ProbeKind::Height: {
            if (!s.position.allFinite() || !(s.position[0] > d.lo[0] && s.position[0] < d.hi[0]) ||
                !(s.position[2] > d.lo[2] && s.position[2] < d.hi[2]))
                bad(s, "position", to_text(s.position), "finite with x and z " + domain_str(d));
            if (std::isnan(s.y_lo)) s.y_lo = d.lo[1];
            if (std::isnan(s.y_hi)) s.y_hi = d.hi[1];
            if (!std::isfinite(s.y_lo) || s.y_lo < d.lo[1] || s.y_lo >= d.hi[1])
                bad(s, "y_lo", to_text(s.y_lo), "finite and " + domain_str(d));
            if (!std::isfinite(s.y_hi) || !(s.y_hi > s.y_lo) || s.y_hi > d.hi[1])
                bad(s, "y_hi", to_text(s.y_hi), "finite, > y_lo = " + to_text(s.y_lo) + " and " + domain_str(d));
            break;
        }
        case ProbeKind::Pressure: {
            if (!s.position.allFinite() || !d.contains(s.position))
                bad(s, "position", to_text(s.position), "finite and " + domain_str(d));
            const Real len = s.normal.norm();
            if (!s.normal.allFinite() || !(len > 0)) bad(s, "normal", to_text(s.normal), "finite and non-zero");
            s.normal /= len;
            if (std::isnan(s.offset)) s.offset = r;
            if (!std::isfinite(s.offset) || s.offset < 0) bad(s, "offset", to_text(s.offset), "finite and >= 0 [m]");
            const Vec3 q = s.position + s.offset * s.normal;
            if (!d.contains(q))
                bad(s, "position + offset * normal", to_text(q), domain_str(d));
            break;
        }
        case ProbeKind::Front:
            if (s.axis < 0 || s.axis > 2) bad(s, "axis", std::to_string(s.axis), "0 (x), 1 (y) or 2 (z)");
            if (s.direction != 1 && s.direction != -1)
                bad(s, "direction", std::to_string(s.direction), "+1 (largest coordinate) or -1 (smallest)");
            if (s.min_neighbors < 1) bad(s, "min_neighbors", std::to_string(s.min_neighbors), ">= 1");
            break;
    }
}

}  // namespace

ProbeSet::ProbeSet(std::vector<ProbeSettings> probes, const Box& domain, Real particle_radius)
    : m_probes(std::move(probes)), m_domain(domain), m_radius(particle_radius), m_kernel(4 * particle_radius) {
    if (!std::isfinite(particle_radius) || !(particle_radius > 0))
        throw std::invalid_argument("particle_radius must be finite and > 0 [m], got " + to_text(particle_radius));
    std::set<std::string> names;
    for (ProbeSettings& s : m_probes) {
        if (s.name.empty() || s.name.find_first_of(",\"\n\r") != std::string::npos)
            throw std::invalid_argument("probe name '" + s.name +
                                        "' must be non-empty without commas, quotes or line breaks (it is a CSV column)");
        if (!names.insert(s.name).second)
            throw std::invalid_argument("probe name '" + s.name + "' must be unique in its set, got it twice");
        check_settings(s, m_domain, m_radius);
    }
    m_grid = std::make_unique<NeighborGrid>(m_domain, m_kernel.h());
}

ProbeSet::ProbeSet(std::vector<ProbeSettings> probes, const World& world)
    : ProbeSet(std::move(probes), world.domain(), world.params().particle_radius) {}

namespace {

/// n + 1 equally spaced heights from y_lo to y_hi, n the fewest intervals of at most `spacing`.
std::vector<Real> line_points(const ProbeSettings& s, Real spacing) {
    const Real len = s.y_hi - s.y_lo;
    const std::size_t n = static_cast<std::size_t>(std::max<Real>(1, std::ceil(len / spacing - 1e-9)));
    std::vector<Real> y(n + 1);
    for (std::size_t k = 0; k <= n; ++k) y[k] = s.y_lo + len * static_cast<Real>(k) / static_cast<Real>(n);
    return y;
}

}  // namespace

std::vector<Real> ProbeSet::line_samples(std::size_t probe) const { return line_points(m_probes.at(probe), m_radius); }

Real ProbeSet::shepard(const Vec3& q, const std::vector<Vec3>& x, const std::vector<Real>& rho, Real mass) const {
    const Real h2 = m_kernel.h2();
    Real sum = 0;
    m_grid->for_each_candidate(q, [&](Index j) {
        const Real r2 = (q - x[j]).squaredNorm();
        if (r2 < h2) sum += mass / rho[j] * m_kernel.w(std::sqrt(r2));
    });
    return sum;
}

Real ProbeSet::height(const ProbeSettings& s, const std::vector<Vec3>& x, const std::vector<Real>& rho,
                      Real mass) const {
    const std::vector<Real> y = line_points(s, m_radius);
    Real above = 0;  // S at the sample above the current one
    for (std::size_t k = y.size(); k-- > 0;) {
        const Real S = shepard(Vec3(s.position[0], y[k], s.position[2]), x, rho, mass);
        if (S >= Real(0.5)) {
            if (k + 1 == y.size()) return s.y_hi - s.y_lo;
            // S falls from S (≥ 1/2) at y[k] to `above` (< 1/2) at y[k + 1].
            return y[k] + (y[k + 1] - y[k]) * (S - Real(0.5)) / (S - above) - s.y_lo;
        }
        above = S;
    }
    return 0;
}

Real ProbeSet::pressure(const ProbeSettings& s, const std::vector<Vec3>& x, const std::vector<Real>& rho,
                        const std::vector<Real>& p, Real mass) const {
    const Vec3 q = s.position + s.offset * s.normal;
    const Real h2 = m_kernel.h2();
    Real num = 0, den = 0;
    m_grid->for_each_candidate(q, [&](Index j) {
        const Real r2 = (q - x[j]).squaredNorm();
        if (r2 >= h2) return;
        const Real vw = mass / rho[j] * m_kernel.w(std::sqrt(r2));
        num += p[j] * vw;
        den += vw;
    });
    return den > 0 ? num / den : 0;
}

Real ProbeSet::front(const ProbeSettings& s, const std::vector<Vec3>& x) const {
    // Visit the particles from the front backwards (a heap) until one has enough neighbours.
    const Real dir = static_cast<Real>(s.direction);
    std::vector<std::pair<Real, Index>> heap(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) heap[i] = {dir * x[i][s.axis], static_cast<Index>(i)};
    std::make_heap(heap.begin(), heap.end());
    const Real h2 = m_kernel.h2();
    while (!heap.empty()) {
        std::pop_heap(heap.begin(), heap.end());
        const Index i = heap.back().second;
        heap.pop_back();
        int count = 0;
        m_grid->for_each_candidate(x[i], [&](Index j) { count += (x[i] - x[j]).squaredNorm() < h2; });
        if (count >= s.min_neighbors) return x[i][s.axis] + dir * m_radius;
    }
    return std::numeric_limits<Real>::quiet_NaN();
}

std::vector<Real> ProbeSet::sample(const std::vector<Vec3>& x, const std::vector<Real>& rho,
                                   const std::vector<Real>& p, Real mass) {
    if (rho.size() != x.size() || p.size() != x.size())
        throw std::invalid_argument("densities and pressures must have as many rows as positions (" +
                                    std::to_string(x.size()) + "), got " + std::to_string(rho.size()) + " and " +
                                    std::to_string(p.size()));
    m_grid->build(x);
    std::vector<Real> out(m_probes.size());
    for (std::size_t k = 0; k < m_probes.size(); ++k) {
        const ProbeSettings& s = m_probes[k];
        switch (s.kind) {
            case ProbeKind::Height: out[k] = height(s, x, rho, mass); break;
            case ProbeKind::Pressure: out[k] = pressure(s, x, rho, p, mass); break;
            case ProbeKind::Front: out[k] = front(s, x); break;
        }
    }
    return out;
}

std::vector<Real> ProbeSet::sample(const World& world) {
    const FluidState& f = world.fluid();
    if (world.step_count() == 0) {  // no density evaluated yet: the particles are at rest density
        const std::vector<Real> rho0(f.size(), world.constants().rest_density);
        return sample(f.x, rho0, f.p, world.constants().mass);
    }
    return sample(f.x, f.rho, f.p, world.constants().mass);
}

}  // namespace itsph
