// itsph — individual time stepping, the paper's Algorithm 1 (Section V, Eqs. 20–24).
//
// Every fluid particle advances with its own step Δt_i = min over its neighbours j of
// Δt'_j; the system step is Δt = min_i Δt_i. Only the active particles — those whose
// step has run out, t_last + Δt_i ≤ t (Eq. 22) — get new neighbour lists, densities,
// forces and steps; the others keep their lists and forces from their last update and
// extrapolate their density with dρ/dt (Eq. 1). Every particle moves every step, from
// its last state (lines 23–26). With every particle forced active, the step is the
// global scheme's, bit for bit (tests/test_individual.py).
//
// Under pressure_solver = dfsph (docs/pressure-solvers.md, "Individual steps under DFSPH") the
// active particles' densities and both solves run over the active rows (sph/dfsph.hpp,
// SolveRows), each row over its horizon (commit_horizon), with the sleeping particles a
// moving boundary that answers by impulses (take_impulses); no density is extrapolated; the
// particle is due at the system time nearest its due time, and its step only shrinks asleep.
//
// The scheme owns the per-particle state (IndividualState) and the persistent lists
// of every particle's fluid neighbours (rows replaced in place for the active particles).
#pragma once

#include "neighbors/persistent_lists.hpp"
#include "stepping/individual_state.hpp"
#include "stepping/scheme.hpp"

namespace itsph {

class IndividualScheme : public SteppingScheme {
   public:
    IndividualScheme(const SimParams& params, const std::vector<Vec3>& x, const std::vector<Vec3>& v);

    Real step(World& world, Real max_dt) override;
    void permute(const std::vector<Index>& order) override;
    void keep(const std::vector<Index>& kept) override;
    std::size_t neighbor_bytes() const override;
    void save(FieldSet& out) const override;
    void check(const FieldSet& in, std::size_t particles) const override;
    void restore(const FieldSet& in) override;

    const IndividualState& state() const { return m_state; }

   protected:
    /// Line 2: the active particles (Eq. 22) into m_active.
    virtual void select_active_rows(World& world);
    /// Lines 17–18 after Δt_i = min_j Δt'_j: moving bodies, then the system step.
    virtual Real system_step(World& world, Real max_dt);
    /// DFSPH: how far ahead active particle i looks in the density solve, at the system step dt:
    /// the time to its next update, over which it holds the acceleration found (dt when forced).
    /// Here Δt_i rounded down to a whole number of steps dt (Δt_i becomes that).
    virtual Real commit_horizon(Index i, Real dt);
    /// DFSPH: how long sleeping particle j still sleeps, from the step's start t (at least dt).
    virtual Real time_to_update(Index j, Real t, Real dt) const;
    /// A particle the guard put back on a wall (x_last, v_last already set there) restarts
    /// at t_next and is woken next step.
    virtual void restart(std::size_t i, Real t_next);
    /// Line 11: dρ_i/dt of the active rows from the current x, v, ρ into dρ/dt_last.
    void record_density_rates(World& world);
    /// m_drho (row r: the active particle m_active[r]) into dρ/dt_last.
    void store_density_rates();

    IndividualState m_state;
    std::vector<Index> m_active;  ///< indices of the active particles
    bool m_force_all;             ///< SimParams::force_all_active
    PersistentLists m_all_nbrs;   ///< every particle's fluid neighbours, from its last update

   private:
    /// Every particle's fluid neighbours (fresh rows for the active) and Δt_i over them (lines 16–17).
    void update_lists_and_dt(World& world);
    void integrate(World& world, Real dt);  ///< lines 23–26
    /// DFSPH: the impulses of the solve just made on the sleeping particles, into their held motion.
    void take_impulses(World& world);

    std::vector<Real> m_drho;      ///< dρ/dt of the active rows (line 11)
    std::vector<Real> m_horizon;   ///< DFSPH: the active rows' horizons
    std::vector<Real> m_remaining; ///< DFSPH: the sleeping particles' times to their next update, (N,)
    std::vector<Real> m_scratch;   ///< limit_step_ratio's
    bool m_all_lists_valid = false;  ///< m_all_nbrs holds every particle's list
};

}  // namespace itsph
