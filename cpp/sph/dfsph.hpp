// itsph — divergence-free SPH (Bender & Koschier 2015, 2017): the pressure solved, not
// stated. Used with SimParams::pressure_solver = dfsph.
//
// With π_i = p_i/ρ_i², the pressure acceleration is the symmetric form of Eq. 5 with the
// Akinci boundary term of Eq. 10, p_i mirrored onto every boundary particle k:
//   a^p_i = − Σ_j m (π_i + π_j) ∇W_ij − π_i Σ_k k_b Ψ_k ∇W_ik
// k_b = 2 at the static walls (the paper's, as WCSPH's; kDfsphBoundaryFactor), 1 at the bodies'
// particles (Akinci et al. 2012's own factor; kDfsphBodyFactor). Measured (tank_study.py,
// archimedes.py): with 1 at the walls too — SPlisHSPlasH's choice, under which the solves'
// matrix is symmetric, A = −τ MᵀM — the tank at rest (3.2K) read −7…−15% of ρ0 g d and fluid
// crossed the wall layer (the guard put back 1675 particles in 3 s at 12K); with 2 it reads
// +3.4…+4.0% with no correction. With 2 at the bodies too a floating cube floated 10–17% high
// (8 spacings; the mirror at its vertical faces lifts, as under WCSPH); with 1 its draft is
// within −4.8…+1.4% of the mass-conservation level at 8 spacings, −3.0…+7.5% at 12.
// and the rate of density change of Eq. 1 is
//   Dρ_i/Dt = Σ_j m (v_i − v_j)·∇W_ij + Σ_k Ψ_k (v_i − v_k)·∇W_ik.
// Both solves ask that a^p applied over the step cancel a source s_i:
//   (A π)_i = τ [ a^p_i·D_i − Σ_j m a^p_j·∇W_ij ],   D_i = Σ_j m ∇W_ij + Σ_k Ψ_k ∇W_ik,
//   density solve:    τ = Δt²,  s_i = ρ0 − ρ*_i,  ρ*_i = ρ_i + Δt Dρ_i/Dt(v*)
//   divergence solve: τ = 1 on P = p Δt [Pa s], s_i = −Dρ_i/Dt(v); a particle with fewer
//                     than 20 fluid neighbours is held at P = 0 (SPlisHSPlasH zeroes its source)
// with π ≥ 0 (no tension): a complementarity problem — a particle under pressure ends at its
// target, one without may end below it (expanded) — solved by projected, relaxed Jacobi
// iterations, ω = 0.5, π_i ← max(π_i − ω (s_i − (A π)_i) / (−A_ii), 0), the density solve's
// accelerated by Chebyshev's semi-iterative weights (Wang 2015; SimParams::dfsph_chebyshev, ρ):
// from the third iteration on π ← max(ω_k (π_Jacobi − π_prev) + π_prev, 0), ω_2 = 2/(2 − ρ²),
// ω_k+1 = 4/(4 − ρ² ω_k) (ρ 0.9 halves the iterations at 32K; the problem and the stopping rule
// are the same), on the diagonal of A, the DFSPH factor:
//   −A_ii / τ = (Σ_j m ∇W_ij + Σ_k k_b Ψ_k ∇W_ik)·D_i + Σ_j m² |∇W_ij|²
// (0 for a particle without neighbours: it is skipped). SPlisHSPlasH instead clamps the source,
// s_i = ρ0 − max(ρ*_i, ρ0): an expanded particle then resists any compression from where it
// is, so a fluid that overshoots once never settles back (a tank at rest measured rising 7 cm
// in 0.8 s); the projection lets it fall back to ρ0. Each solve stops on the average error of
// that complementarity over the fluid — |residual| under pressure, the compression left
// without — at most dfsph_max_error % of ρ0 (per Δt for the divergence), between its
// iteration bounds.
// Warm starts: the density solve starts from the last step's p [Pa], the divergence solve
// from the last P [Pa s]; neither depends on Δt, so a changed Δt keeps them valid.
//
// The gradients ∇W_ij of the step's lists are computed once per step (compute_factors) and
// reused by every iteration: an iteration is two passes over the fluid pairs and none over
// the boundary pairs, whose sums are per particle (B_i = Σ_k k_b Ψ_k ∇W_ik).
#pragma once

#include <cstdint>
#include <vector>

#include "core/fields.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "sph/boundary.hpp"
#include "sph/fluid_state.hpp"
#include "sph/wcsph.hpp"

namespace itsph {

/// k_b of DFSPH's boundary pressure term at the static walls and at the bodies' particles (see above).
constexpr Real kDfsphBoundaryFactor = 2;
constexpr Real kDfsphBodyFactor = 1;

/// What one solve did.
struct SolveReport {
    std::uint32_t iterations = 0;  ///< Jacobi iterations
    Real error = 0;                ///< the average error it stopped at, in % of ρ0 (divergence: per Δt)
};

/// The particles a solve is over (the stepping scheme's active set).
///
/// Under the global schemes every particle, each over the step Δt. Under the individual
/// schemes the active rows (row r: particle rows[r]), each over its own step Δt_i, its horizon:
/// it holds the acceleration found now until it is next active. The sleeping particles
/// are a moving boundary at their extrapolated state: they move with their held v and a
/// (their displacement enters ρ*), keep their last pressure in the density solve and none in
/// the divergence solve (that impulse acted once, at their update). They answer: a sleeping j
/// holds, in its acceleration, the push of an active neighbour i's pressure as it was at j's
/// update; when π_i changes from π0_i (the warm start), j receives the change over the time T_j
/// it still sleeps as an impulse at t, T_j m (π_i − π0_i) ∇W_ij (in the divergence solve, whose
/// impulse acts once, m π_i ∇W_ij), which the scheme adds to its held motion (sleeping_impulses).
/// The solve counts the answer (row i sees Δv_j / h_i over its step; the diagonal keeps
/// m² |∇W_ij|² T_j / h_i), and the pair conserves momentum. Without an answer a particle active
/// among sleeping ones can hardly change its own density (in the bulk Σ_j ∇W_ij ≈ 0): SPHERIC at
/// 8K under individual-binned measured p = 1.2 MPa and 34 m/s on one particle woken alone by the
/// guard. With the full push as the answer (counted twice: held and again) the tank at rest rang,
/// its kinetic energy 10× global's.
struct SolveRows {
    const std::vector<Index>* rows = nullptr;           ///< the active particles; null: all
    const std::vector<std::uint8_t>* active = nullptr;  ///< per particle, 1 when active; null: all
};

/// A kernel gradient as the solves store it, one per pair: in single precision. The iterations
/// are bound by reading the pairs' gradients, and half the bytes took the density solve at 32K
/// from 5.94–6.12 s to 5.08–5.52 s (bench/results/README.md); the rounding (6e-8 of the value)
/// is far below the solves' tolerances (5e-4 of ρ0), and every sum is taken in double from the
/// rounded values, so the operator, its diagonal and the rates are one matrix's.
using Grad3 = Eigen::Matrix<float, 3, 1>;
/// g rounded to a Grad3, and a stored gradient as a Vec3.
inline Grad3 stored(const Vec3& g) {
    return Grad3(static_cast<float>(g[0]), static_cast<float>(g[1]), static_cast<float>(g[2]));
}
inline Vec3 widened(const Grad3& g) { return Vec3(g[0], g[1], g[2]); }

class DfsphSolver {
   public:
    DfsphSolver(const SimParams& params, const WcsphConstants& constants);

    /// ρ (Eq. 9, into fluid.rho), ∇W_ij and Ψ_k ∇W_ik of the lists, D_i, B_i, the diagonal of A
    /// and Dρ/Dt of the current v (Eq. 1, the divergence solve's source), at the current x, in one
    /// pass over the pairs of the rows (the lists' rows).
    void compute_factors(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                         const NeighborList& boundary_nbrs, const SolveRows& rows = {});
    /// The divergence solve on v of the rows: v += a^p(P), from the source compute_factors found
    /// (called right after it, v unchanged between). `dt` is the tolerance's Δt (the last step's).
    SolveReport solve_divergence(FluidState& fluid, const NeighborList& fluid_nbrs, Real dt);
    /// The density solve of the rows for the step dt (each row over its horizon): a += a^p(p)
    /// with v* = v + Δt a (a: the non-pressure acceleration of the rows, the held one of the
    /// sleeping); fluid.p becomes the pressure that acts over the horizon, p + P/Δt (both
    /// solves': at rest the divergence solve carries part of the weight when the density solve
    /// stops early — the tank at 3K measured 0.51 g from p alone), what probes and frames show,
    /// and what pushes the bodies (Eq. 12 mirrored with kDfsphBodyFactor).
    /// `horizon`: Δt_i per row [s] (null: every row's is dt); `remaining`: per particle, a sleeping
    /// one's time to its next update [s] (null: no sleeping particles).
    SolveReport solve_density(FluidState& fluid, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                              const NeighborList& boundary_nbrs, Real dt, const std::vector<Real>* horizon = nullptr,
                              const std::vector<Real>* remaining = nullptr);

    /// After a solve with sleeping particles: those next to an active one; the impulse Δv [m/s]
    /// of the active particles' pressure on sleeping particle j, to be added to its held motion,
    /// is sleeping_impulse(j) (its m_ap).
    const std::vector<Index>& sleeping_touched() const { return m_touched; }
    const Vec3& sleeping_impulse(Index j) const { return m_ap[j]; }

    /// The warm starts: last density-solve pressure p [Pa] and divergence-solve P [Pa s], (N,).
    const std::vector<Real>& pressure() const { return m_p; }
    const std::vector<Real>& divergence_pressure() const { return m_pv; }

    // The hooks of a per-particle state (as the schemes'): reordering, removal, checkpoints.
    void resize(std::size_t n);
    void permute(const std::vector<Index>& order);
    void save(FieldSet& out) const;
    void check(const FieldSet& in, std::size_t particles) const;
    void restore(const FieldSet& in);

   private:
    /// The particle of row r.
    Index particle(std::size_t r) const { return m_rows.rows ? (*m_rows.rows)[r] : static_cast<Index>(r); }
    /// Row r's horizon: its Δt_i, or the step's dt.
    Real horizon(std::size_t r, Real dt) const { return m_horizon ? (*m_horizon)[r] : dt; }
    /// Relaxed Jacobi with Chebyshev's weights on (A π) = s with τ_r = m_tau[r]; returns the report; π in
    /// m_pi, a^p in m_ap.
    /// `chebyshev`: the weights' ρ (0: plain Jacobi; the divergence solve's, which mostly stops after
    /// one iteration: weighted with 0.9 from its second iteration, SPHERIC at 15K took 5896
    /// divergence iterations in 3000 steps, against 3000).
    /// Rows flagged in `fixed` stay at π = 0 (they feel their neighbours' pressure, have none).
    /// `last_error`: each particle's error when last solved (N,), the sleeping ones' in the average.
    /// `row_grad`: the ∇W_ij the rows' sums read a neighbour's m_ap through (m_row_grad under the
    /// density solve with sleeping neighbours, m_grad otherwise).
    SolveReport iterate(const NeighborList& fluid_nbrs, Real tolerance, int min_iterations, int max_iterations,
                        Real chebyshev, std::vector<Real>& last_error, const std::vector<Grad3>& row_grad,
                        const std::vector<std::uint8_t>* fixed = nullptr);
    /// a^p of every row from m_pi (the sleeping particles' a^p stays 0).
    void pressure_accelerations(const NeighborList& fluid_nbrs);
    /// Dρ_i/Dt of every row from the velocities velocity(r, j) of the fluid and the boundary's.
    template <class Velocity>
    void density_rates(const Velocity& velocity, const BoundarySet& boundary, const NeighborList& fluid_nbrs,
                       const NeighborList& boundary_nbrs);
    /// m_ap zeroed for every particle, the per-row arrays sized.
    void start_solve(std::size_t particles);
    /// The sleeping particles next to the rows, and for each the pairs (row, entry) it is in, in
    /// row order (serial: the same for any thread count).
    void find_touched(const NeighborList& fluid_nbrs, std::size_t particles);
    /// The impulse on touched sleeping particle t: T_t m Σ_i (π_i − π0_i) ∇W_ij over its active
    /// neighbours i (T: its remaining time, 1 in the divergence solve).
    Vec3 response(std::size_t t) const;
    /// The density solve: the sleeping neighbours' part of each row's diagonal (m_diag counts
    /// each with 1) and m_row_grad (the divergence solve, T = h = 1, needs neither).
    void sleeping_diagonal(const NeighborList& fluid_nbrs);

    Real m_mass;         ///< m [kg]
    Real m_rest_density; ///< ρ0 [kg/m^3]
    const SimParams& m_params;
    const WcsphConstants& m_constants;
    // Per step (rebuilt by compute_factors; not state)
    SolveRows m_rows;             ///< the step's rows
    const std::vector<Real>* m_horizon = nullptr;  ///< the density solve's horizons (null: Δt)
    std::size_t m_count = 0;      ///< rows
    std::vector<Grad3> m_grad;    ///< ∇W_ij per fluid pair of the lists [1/m^4]
    std::vector<Grad3> m_bgrad;   ///< Ψ_k ∇W_ik per boundary pair [kg/m^4]
    std::vector<Vec3> m_d;        ///< D_i [kg/m^4], per row
    std::vector<Vec3> m_b;        ///< B_i = Σ_k k_b Ψ_k ∇W_ik [kg/m^4], per row
    std::vector<Real> m_diag;     ///< −A_ii / τ [kg^2/m^8], per row
    std::vector<Real> m_rho2;     ///< ρ_i² [kg^2/m^6], per row
    std::vector<Real> m_source;   ///< s_i [kg/m^3 or kg/m^3/s], per row
    std::vector<Real> m_tau;      ///< τ of the solve, per row
    std::vector<Real> m_step;     ///< h_r of the solve (τ = h_r²), per row
    std::vector<Real> m_diag_sleeping;  ///< the sleeping neighbours' change to −A_rr/τ, per row
    std::vector<Grad3> m_row_grad;  ///< ∇W_ij, over h_r for a sleeping j (rounded again): the iterations' row sums, per pair
    std::vector<Real> m_pi0;      ///< π_i at the solve's start, what the sleeping neighbours hold, (N,)
    const std::vector<Real>* m_remaining = nullptr;  ///< the density solve's sleeping times to update
    std::vector<std::uint8_t> m_sparse;  ///< fewer than 20 fluid neighbours: out of the divergence solve, per row
    std::vector<Real> m_pi;       ///< π_j of the iteration, (N,)
    std::vector<Vec3> m_ap;       ///< a^p_j of the iteration, (N,)
    std::vector<Real> m_error;    ///< the error of each row in the last iteration
    std::vector<Real> m_pi_prev;  ///< π of each row one iteration back (Chebyshev's)
    std::vector<Real> m_rate;     ///< Dρ/Dt scratch, per row
    std::vector<Index> m_touched;        ///< sleeping particles next to a row
    std::vector<Index> m_touch_offsets;  ///< CSR offsets of their pairs (touched + 1,)
    std::vector<Index> m_touch_row;      ///< the row of each pair
    std::vector<Index> m_touch_entry;    ///< the entry (into the fluid lists) of each pair
    std::vector<Index> m_touch_slot;     ///< per particle: its slot in m_touched, or kNone (N,)
    // State (warm starts and errors; reordered, checkpointed), in for_each_state
    std::vector<Real> m_p;        ///< p of the last density solve [Pa], (N,)
    std::vector<Real> m_pv;       ///< P of the last divergence solve [Pa s], (N,)
    std::vector<Real> m_error_p;  ///< each particle's error in its last density solve [kg/m^3], (N,)
    std::vector<Real> m_error_v;  ///< each particle's error in its last divergence solve [kg/m^3/s], (N,)

    template <class Self, class F>
    static void for_each_state(Self& s, F&& f) {
        f("dfsph_p", s.m_p), f("dfsph_pv", s.m_pv), f("dfsph_error", s.m_error_p), f("dfsph_error_v", s.m_error_v);
    }
};

}  // namespace itsph
