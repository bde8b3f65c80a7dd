// itsph — the World: owns the fluid, the solids, the neighbour search, the rigid
// bodies, the stepping scheme and the clock.
//
// There is no global state: everything a simulation needs hangs off one World.
// World::step() delegates to the scheme (stepping/scheme.hpp), which runs the stages
// below in one order for every scheme, each timed once under its Stage name.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>

#include "sph/boundary.hpp"
#include "core/parallel.hpp"
#include "sph/fluid_state.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "neighbors/neighbor_search.hpp"
#include "core/params.hpp"
#include "rigid/body_coupling.hpp"
#include "rigid/body_log.hpp"
#include "scenes/scene_setup.hpp"
#include "stepping/scheme.hpp"
#include "stepping/time_stepping.hpp"
#include "sph/dfsph.hpp"
#include "sph/wcsph.hpp"
#include "world/outflow.hpp"

namespace itsph {

/// The stages of one step; their timers are what the bench prints.
enum class Stage : int { Grid, NeighborLists, DensityPressure, Accelerations, TimeStep, PressureSolve, RigidBodies, Integrate, Count };
constexpr int kStageCount = static_cast<int>(Stage::Count);
const char* stage_name(Stage s);

using StageSeconds = std::array<double, kStageCount>;

/// What one step did.
struct StepReport {
    std::uint64_t step = 0;         ///< index of the step, from 0
    Real t = 0;                     ///< time at the start of the step [s]
    Real dt = 0;                    ///< Δt taken [s]
    StateExtrema extrema;           ///< v_max, a_max, max density error at t
    std::uint64_t boundary_corrections = 0;  ///< particles put back by the non-penetration guard
    std::uint64_t escaped = 0;      ///< fluid particles taken out (outflow = remove)
    std::size_t active = 0;         ///< particles whose density and forces were evaluated
    Real active_fraction = 0;       ///< active / fluid particles [-]
    SolveReport divergence_solve;   ///< pressure_solver = dfsph: the divergence solve's iterations and error
    SolveReport density_solve;      ///< pressure_solver = dfsph: the density solve's iterations and error
    StageSeconds stage_seconds{};   ///< wall time per stage [s]
};

/// Totals over all steps so far.
struct RunStats {
    std::uint64_t steps = 0;        ///< steps taken
    Real sim_time = 0;              ///< simulated time advanced [s]
    Real max_density_error = 0;     ///< largest max density error of any step [-]
    std::uint64_t boundary_corrections = 0;  ///< particles put back by the non-penetration guard
    std::uint64_t escaped = 0;      ///< fluid particles taken out so far (outflow = remove)
    Real escaped_energy = 0;        ///< their mechanical energy when they left, ½ m v² − m g·x [J]
    std::uint64_t evaluations = 0;  ///< density and force evaluations, summed over steps
    Real active_fraction_sum = 0;   ///< Σ over steps of the active fraction
    std::uint64_t divergence_iterations = 0;  ///< pressure_solver = dfsph: divergence solve iterations, summed
    std::uint64_t density_iterations = 0;     ///< pressure_solver = dfsph: density solve iterations, summed
    Real avg_active_fraction() const { return steps ? active_fraction_sum / static_cast<Real>(steps) : 0; }
    StageSeconds stage_seconds{};   ///< wall time per stage [s]
    Real avg_dt() const { return steps ? sim_time / static_cast<Real>(steps) : 0; }
    double wall_seconds() const;
};

struct WorldCheckpoint;  // checkpoint.hpp

class World {
   public:
    /// Build a scene: sample solids with boundary particles, fill fluid blocks
    /// (dropping particles that would overlap a solid), compute Akinci volumes.
    World(const SimParams& params, const SceneSetup& setup);

    /// A world of given particles (tests, custom set-ups): fluid at x (with
    /// velocities v), static boundary particles at xb, everything inside `domain`.
    World(const SimParams& params, const Box& domain, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
          const std::vector<Vec3>& xb);
    ~World();

    /// One time step of the scheme; Δt is the scheme's, shortened to at most max_dt.
    void step(Real max_dt = std::numeric_limits<Real>::infinity());
    /// Step until time t_end (the last step is shortened to land on it). When `stop` is
    /// given it is called every `check_every` steps; if it returns true the run ends after
    /// the step just taken (a consistent state) and advance_to returns false.
    bool advance_to(Real t_end, const std::function<bool()>& stop = {}, int check_every = 50);

    // ---- Stages, called by the schemes in this order (public for tests and tools) ----
    /// 1. counting sort by cell; reorders the fluid and the scheme's state when due. With
    ///    neighbor_skin > 0 only when the Verlet lists are due (or bodies need the grid).
    void build_grid();
    /// 2. fluid–fluid and fluid–boundary CSR lists of `rows` (all when null), and the
    ///    fluid neighbours of every body particle
    void find_neighbors(const std::vector<Index>* rows = nullptr);
    /// Fluid–fluid lists of `rows` (all when null) into `out`, as find_neighbors makes them.
    void find_fluid_neighbors(const std::vector<Index>* rows, NeighborList& out) const;
    /// 3. Eq. 9 and Tait for `rows` (all when null); under the continuity model, where ρ is
    ///    state, only Tait, for every particle; under dfsph nothing (solve_divergence sums Eq. 9)
    void compute_density_pressure(const std::vector<Index>* rows = nullptr);
    /// True under the continuity model: ρ is state, and the schemes' Euler step advances it
    /// with dρ/dt from the step's new velocities.
    bool density_is_state() const { return m_constants.density_is_state(); }
    /// 3. p_k of the body particles (with extrapolate_body_pressure; no-op without bodies) and
    ///    of the static walls' (with wall_pressure = extrapolated), Adami et al. 2012
    void compute_body_pressures();
    /// 3. pressure_solver = dfsph: ρ with the DFSPH factors, and the divergence solve on v, of
    ///    the rows (every particle by default; the lists are theirs) (no-op under wcsph)
    void solve_divergence(const SolveRows& rows = {});
    /// 4. Eqs. 5, 10, 11, viscosity, gravity for `rows`; under dfsph without the pressure terms
    void compute_accelerations(const std::vector<Index>* rows = nullptr, std::vector<Real>* rate = nullptr);
    /// 8. dρ/dt (Eq. 1 and the density diffusion) of `rows` (all when null) from the current
    ///    x, v, ρ over this step's lists; the schemes call it after their velocity update
    void compute_density_rates(const std::vector<Index>* rows, std::vector<Real>& drho) const;
    /// 4. Eq. 12 on every body particle (no-op without bodies)
    void compute_body_forces();
    /// 5. v_max, a_max and the largest compression into the step's report
    void update_extrema();
    /// 5. Eq. 15 for the bodies' particles (infinite without moving bodies)
    Real body_cfl_dt() const;
    /// 5. individual schemes: line 17 with moving boundary neighbours
    void wake_near_bodies(std::vector<Real>& individual_dt) const;
    /// 6. pressure_solver = dfsph: the density solve for the step dt, its pressure acceleration
    ///    added to a, and both solves' pressure forces added to the bodies' (no-op under wcsph)
    ///    `horizons`: each row's Δt_i under the individual schemes (null: dt for every particle),
    ///    `remaining`: each sleeping particle's time to its next update
    void solve_pressure(Real dt, const std::vector<Real>* horizons = nullptr, const std::vector<Real>* remaining = nullptr);
    /// 7. Eqs. 13–14, Bullet by dt, body particles follow (no-op without bodies)
    void advance_bodies(Real dt);
    /// 8. For every particle: move(i) (the scheme's Euler step), then the non-penetration
    ///    guard (restart(i) for each particle it put back) and the blow-up check; then, with
    ///    outflow = remove, the escaped particles taken out and the energy bound checked.
    template <class Move, class Restart>
    void integrate(Real dt, Move&& move, Restart&& restart);

    /// Run f and add its wall time to stage s (each scheme times each stage once per step).
    template <class F>
    void timed(Stage s, F&& f);
    /// The number of particles the step evaluated (for the report and stats).
    void set_active_count(std::size_t n);
    /// Put the arrays in grid order now (stable ids keep track of particles).
    void reorder();

    const SimParams& params() const { return m_params; }
    const WcsphConstants& constants() const { return m_constants; }
    const Box& domain() const { return m_domain; }
    FluidState& fluid() { return m_fluid; }
    const FluidState& fluid() const { return m_fluid; }
    const BoundarySet& boundary() const { return m_boundary; }
    const NeighborGrid& fluid_grid() const { return m_search.fluid_grid(); }
    const NeighborList& fluid_neighbors() const { return m_search.fluid_neighbors(); }
    const NeighborList& boundary_neighbors() const { return m_search.boundary_neighbors(); }
    /// Verlet lists rebuilt so far (every step without a skin).
    std::uint64_t list_builds() const { return m_search.list_builds(); }
    /// Bytes of the neighbour lists, candidates and reference positions (not the grids).
    std::size_t neighbor_bytes() const;
    const SteppingScheme& scheme() const { return *m_scheme; }
    /// The DFSPH solver (null under pressure_solver = wcsph).
    const DfsphSolver* dfsph() const { return m_dfsph.get(); }
    Real time() const { return m_time; }
    std::uint64_t step_count() const { return m_stats.steps; }
    const StepReport& last_report() const { return m_report; }
    const RunStats& stats() const { return m_stats; }
    /// The fluid's mass now: particles that escaped (outflow = remove) took theirs with them.
    Real total_mass() const { return m_constants.mass * static_cast<Real>(m_fluid.size()); }
    /// Fluid particles the World was built with (ids 0 .. created − 1).
    std::size_t created_count() const { return m_created; }
    /// The rigid bodies (null without dynamic bodies: then there is no Bullet world).
    const BulletWorld* rigid_bodies() const { return m_bodies ? &m_bodies->bullet() : nullptr; }

    /// The per-body rows recorded since the last take (row-major, kBodyLogColumns per row);
    /// recording is on by default and happens only when the scene has bodies (rigid/body_log.hpp).
    std::vector<Real> take_body_log() { return m_body_log.take(); }
    bool recording_body_log() const { return m_body_log.recording(); }
    void set_recording_body_log(bool on) { m_body_log.set_recording(on); }

    /// The complete dynamic state (io/checkpoint.cpp): a World built from the same params and
    /// scene and given it continues bit for bit as this one would.
    WorldCheckpoint save_checkpoint() const;
    /// Throws std::invalid_argument naming the first field that does not fit this World.
    void restore_checkpoint(const WorldCheckpoint& c);

   private:
    void init_boundary(std::vector<Vec3> xb);
    /// The outflow rule, the count of particles created and the energy bound's reference.
    void init_outflow();
    /// BlowUpError naming particle i, with `why` (the broken rule) when given.
    [[noreturn]] void report_blow_up(std::size_t i, Real dt, const std::string& why = {}) const;
    /// Take out the particles whose fate is Escaped (World::integrate found some).
    void remove_escaped();
    /// Permute the fluid arrays (and the scheme's) into the grid's locality order.
    void permute_fluid();

    SimParams m_params;
    WcsphConstants m_constants;
    Box m_domain;
    OutflowRule m_outflow;
    EnergyBound m_energy_bound;  ///< outflow = remove: the fluid's energy at construction
    std::size_t m_created = 0;   ///< fluid particles at construction
    FluidState m_fluid;
    BoundarySet m_boundary;
    SolidGeometry m_solids;
    NeighborSearch m_search;     ///< grids, Verlet candidates and this step's fluid and boundary lists
    std::vector<Index> m_wall_rows;              ///< 0 .. static_count − 1, with wall_pressure = extrapolated
    NeighborList m_wall_nbrs;                    ///< the fluid neighbours of every static boundary particle
    std::unique_ptr<BodyCoupling> m_bodies;      ///< null without dynamic bodies
    std::unique_ptr<SteppingScheme> m_scheme;
    std::unique_ptr<DfsphSolver> m_dfsph;        ///< null under pressure_solver = wcsph
    BodyLog m_body_log;                          ///< rows per body per step, not yet taken
    Real m_time = 0;
    StepReport m_report;
    RunStats m_stats;
};

template <class F>
void World::timed(Stage s, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m_report.stage_seconds[static_cast<int>(s)] = sec;
    m_stats.stage_seconds[static_cast<int>(s)] += sec;
}

template <class Move, class Restart>
void World::integrate(Real dt, Move&& move, Restart&& restart) {
    Index first_bad = std::numeric_limits<Index>::max();
    std::uint64_t corrections = 0, escaped = 0;
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(m_fluid.size());
#pragma omp parallel for schedule(static) reduction(min : first_bad) reduction(+ : corrections, escaped)
    for (std::ptrdiff_t s = 0; s < count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        move(i);
        Vec3& x = m_fluid.x[i];
        Vec3& v = m_fluid.v[i];
        bool corrected = m_solids.enforce(x, v);
        if (m_bodies) corrected = m_bodies->enforce(x, v) || corrected;
        if (corrected) {
            restart(i);
            ++corrections;
        }
        const Fate fate = m_outflow.fate(x, v, m_domain);
        if (fate == Fate::BlownUp) first_bad = std::min(first_bad, static_cast<Index>(i));
        escaped += fate == Fate::Escaped;
    }
    m_report.boundary_corrections = corrections;
    m_stats.boundary_corrections += corrections;
    if (first_bad != std::numeric_limits<Index>::max()) report_blow_up(first_bad, dt);
    m_report.escaped = escaped;
    if (escaped) remove_escaped();
    if (!m_outflow.remove) return;
    std::size_t fastest = 0;
    const std::string why = m_energy_bound.check(m_fluid.x, m_fluid.v, m_stats.escaped_energy, fastest);
    if (!why.empty()) report_blow_up(fastest, dt, why);
}

}  // namespace itsph
