// itsph — probes: what a wave-tank experiment measures, evaluated on the fluid state.
//
// Three kinds, each a kernel-weighted reading of the particles (V_j = m/ρ_j, W the
// cubic spline of support h, the neighbours found with a NeighborGrid):
//
// - Height (wave gauges H1–H4): the water level on a vertical line (x, z). The line
//   is sampled from y_lo to y_hi at n + 1 points, spacing ≤ r; at each the Shepard
//   sum S(y) = Σ_j V_j W(|y − x_j|) is the fluid fraction there. The level is the
//   highest y with S ≥ 1/2, refined by linear interpolation of S to the sample above
//   (y_hi when the top sample is wet); reported as y − y_lo, 0 when no sample is wet.
//   On a flat free surface S falls from 1 to 0 across the last particle layer, so the
//   1/2 crossing sits within about r of the surface a block of depth D has at rest.
// - Pressure (sensors P1–P8): the sensor point on a solid surface is moved `offset`
//   (default r) into the fluid along the outward unit normal n of the surface, to
//   q = s + offset n, where the first fluid layer lies (boundary particles are r
//   behind the surface, the fluid r in front of it). The reading is the Shepard
//   average p(q) = Σ_j p_j V_j W_qj / Σ_j V_j W_qj over fluid particles only (so the
//   solid side of the support does not dilute it); 0 (gauge) when no fluid particle
//   is within h of q.
// - Front (surge front): the largest (direction +1) or smallest (−1) coordinate along
//   `axis` over the fluid particles with at least `min_neighbors` fluid particles
//   within h (itself included), plus direction · r (a particle fills r beyond its
//   centre). A lone droplet has 1, a small cluster a few; a particle on the edge of a
//   single-layer sheet still has about 6, so the default 5 skips droplets but follows
//   a thin front. NaN when no particle qualifies.
//
// Probes only read the state; they never change the simulation.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/kernel.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "core/types.hpp"
#include "scenes/probe_settings.hpp"

namespace itsph {

class World;

/// A set of probes bound to a domain and a resolution; samples any fluid state.
class ProbeSet {
   public:
    /// Validates every probe against `domain` (the region particles may occupy) and
    /// fills in the defaults (y_lo/y_hi, offset); std::invalid_argument names the
    /// probe, the field, the value and the rule.
    ProbeSet(std::vector<ProbeSettings> probes, const Box& domain, Real particle_radius);
    /// The probes of a World: its domain and particle radius.
    ProbeSet(std::vector<ProbeSettings> probes, const World& world);

    /// One reading per probe, in order: height [m], pressure [Pa], front [m].
    /// x (N,) positions [m], rho (N,) densities [kg/m^3], p (N,) pressures [Pa], mass [kg].
    std::vector<Real> sample(const std::vector<Vec3>& x, const std::vector<Real>& rho, const std::vector<Real>& p,
                             Real mass);
    /// The World's current fluid state.
    std::vector<Real> sample(const World& world);

    const std::vector<ProbeSettings>& probes() const { return m_probes; }
    std::size_t size() const { return m_probes.size(); }
    /// The sample heights of a height probe (n + 1 points, spacing ≤ r) [m].
    std::vector<Real> line_samples(std::size_t probe) const;

   private:
    Real shepard(const Vec3& q, const std::vector<Vec3>& x, const std::vector<Real>& rho, Real mass) const;
    Real height(const ProbeSettings& s, const std::vector<Vec3>& x, const std::vector<Real>& rho, Real mass) const;
    Real pressure(const ProbeSettings& s, const std::vector<Vec3>& x, const std::vector<Real>& rho,
                  const std::vector<Real>& p, Real mass) const;
    Real front(const ProbeSettings& s, const std::vector<Vec3>& x) const;

    std::vector<ProbeSettings> m_probes;
    Box m_domain;
    Real m_radius;
    SmoothingKernel m_kernel;
    std::unique_ptr<NeighborGrid> m_grid;  ///< over the sampled positions, rebuilt by every sample()
};

}  // namespace itsph
