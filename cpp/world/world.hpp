// itsph — the World: owns the fluid, the solids, the neighbour search and the clock.
//
// There is no global state: everything a simulation needs hangs off one World.
// World::step() runs the stages of one time step in the order of the paper's
// Algorithm 1 (global schemes: every particle active), each timed under its
// Stage name.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>

#include "sph/boundary.hpp"
#include "sph/fluid_state.hpp"
#include "neighbors/neighbor_grid.hpp"
#include "core/params.hpp"
#include "rigid/rigid_coupling.hpp"
#include "scenes/scene_setup.hpp"
#include "stepping/time_stepping.hpp"
#include "sph/wcsph.hpp"

namespace itsph {

/// The stages of one step; their timers are what the bench prints.
enum class Stage : int { Grid, NeighborLists, DensityPressure, Accelerations, TimeStep, RigidBodies, Integrate, Count };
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
    std::size_t active = 0;         ///< particles whose density and forces were evaluated
    Real active_fraction = 0;       ///< active / fluid particles [-]
    StageSeconds stage_seconds{};   ///< wall time per stage [s]
};

/// Totals over all steps so far.
struct RunStats {
    std::uint64_t steps = 0;        ///< steps taken
    Real sim_time = 0;              ///< simulated time advanced [s]
    Real max_density_error = 0;     ///< largest max density error of any step [-]
    std::uint64_t boundary_corrections = 0;  ///< particles put back by the non-penetration guard
    std::uint64_t evaluations = 0;  ///< density and force evaluations, summed over steps
    Real active_fraction_sum = 0;   ///< Σ over steps of the active fraction
    Real avg_active_fraction() const { return steps ? active_fraction_sum / static_cast<Real>(steps) : 0; }
    StageSeconds stage_seconds{};   ///< wall time per stage [s]
    Real avg_dt() const { return steps ? sim_time / static_cast<Real>(steps) : 0; }
    double wall_seconds() const;
};

struct WorldCheckpoint;  // checkpoint.hpp

/// Columns of the per-body time series (World::take_body_log), one row per body per step:
/// the state after the step `step` (1-based count of steps taken) at time `time`, and the
/// fluid force and torque applied during it (Eqs. 13–14). SI units, quaternion (w, x, y, z).
constexpr int kBodyLogColumns = 22;
extern const char* const kBodyLogNames[kBodyLogColumns];

class World {
   public:
    /// Build a scene: sample solids with boundary particles, fill fluid blocks
    /// (dropping particles that would overlap a solid), compute Akinci volumes.
    World(const SimParams& params, const SceneSetup& setup);

    /// A world of given particles (tests, custom set-ups): fluid at x (with
    /// velocities v), static boundary particles at xb, everything inside `domain`.
    World(const SimParams& params, const Box& domain, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
          const std::vector<Vec3>& xb);

    /// One time step; Δt is the scheme's, shortened to at most max_dt.
    void step(Real max_dt = std::numeric_limits<Real>::infinity());
    /// Global schemes: every particle is updated (Algorithm 1 with all particles active).
    Real step_global(Real max_dt);
    /// The individual scheme, Algorithm 1: only the active particles are updated.
    Real step_individual(Real max_dt);
    /// Step until time t_end (the last step is shortened to land on it). When `stop` is
    /// given it is called every `check_every` steps; if it returns true the run ends after
    /// the step just taken (a consistent state) and advance_to returns false.
    bool advance_to(Real t_end, const std::function<bool()>& stop = {}, int check_every = 50);

    // Stages, in the order step() runs them (public for tests and tools).
    void build_grid();                  ///< 1. counting sort by cell; reorder arrays when due
    void find_neighbors();              ///< 2. fluid–fluid and fluid–boundary CSR lists
    void compute_density_pressure();    ///< 3. Eq. 9 and Tait
    void compute_accelerations();       ///< 4. Eqs. 5, 10, 11, viscosity, gravity
    Real choose_dt(Real max_dt);        ///< 5. constant or Eq. 19
    void integrate(Real dt);            ///< 6. semi-implicit Euler, non-penetration guard, blow-up check
    /// Put the arrays in grid order now (stable ids keep track of particles).
    void reorder();

    const SimParams& params() const { return m_params; }
    const WcsphConstants& constants() const { return m_constants; }
    const Box& domain() const { return m_domain; }
    FluidState& fluid() { return m_fluid; }
    const FluidState& fluid() const { return m_fluid; }
    const BoundarySet& boundary() const { return m_boundary; }
    const NeighborList& fluid_neighbors() const { return m_fluid_nbrs; }
    const NeighborList& boundary_neighbors() const { return m_boundary_nbrs; }
    Real time() const { return m_time; }
    std::uint64_t step_count() const { return m_stats.steps; }
    const StepReport& last_report() const { return m_report; }
    const RunStats& stats() const { return m_stats; }
    Real total_mass() const { return m_constants.mass * static_cast<Real>(m_fluid.size()); }
    /// The rigid bodies (null without dynamic bodies: then there is no Bullet world).
    const RigidCoupling* rigid_bodies() const { return m_coupling.get(); }

    /// The per-body rows recorded since the last take (row-major, kBodyLogColumns per row);
    /// recording is on by default and happens only when the scene has bodies.
    std::vector<Real> take_body_log();
    bool recording_body_log() const { return m_record_body_log; }
    void set_recording_body_log(bool on) { m_record_body_log = on; }

    /// The complete dynamic state (checkpoint.cpp): a World built from the same params and
    /// scene and given it continues bit for bit as this one would.
    WorldCheckpoint save_checkpoint() const;
    /// Throws std::invalid_argument naming the first field that does not fit this World.
    void restore_checkpoint(const WorldCheckpoint& c);

    // Rigid coupling stages (no-ops without bodies):
    void compute_body_pressures();       ///< body–fluid neighbours; with the option, p_k of the body particles
    void compute_body_forces();          ///< Eq. 12 on every dynamic boundary particle
    void place_body_boxes();             ///< m_body_boxes from the bodies' current poses
    Vec3 layer_half(const Vec3& size) const;  ///< half extents of a body's layer box: size/2 − body_layer_depth·r
    void advance_bodies(Real dt);        ///< Eqs. 13–14, Bullet by dt, boundary particles follow

   private:
    void init_boundary(std::vector<Vec3> xb);
    void init_bodies(const std::vector<RigidBodySettings>& bodies);
    void place_body_particles();
    void wake_near_bodies();
    void update_extrema();
    void log_bodies();
    void integrate_individual(Real dt);
    bool binned() const { return m_params.scheme == Scheme::IndividualBinned; }
    Real tick_seconds() const { return std::ldexp(m_params.dt_max, -kTickBits); }  ///< one tick [s]
    Real binned_dt(Real max_dt);  ///< line 18 with bins: up to the next due tick, or to max_dt
    [[noreturn]] void report_blow_up(std::size_t i, Real dt) const;
    bool reorder_due() const;
    template <class F>
    void timed(Stage s, F&& f);

    SimParams m_params;
    WcsphConstants m_constants;
    Box m_domain;
    FluidState m_fluid;
    BoundarySet m_boundary;
    SolidGeometry m_solids;
    std::vector<MovingBox> m_body_boxes;  ///< the bodies' layer boxes, for the guard, after they moved
    std::unique_ptr<NeighborGrid> m_fluid_grid;
    std::unique_ptr<NeighborGrid> m_boundary_grid;
    NeighborList m_fluid_nbrs, m_boundary_nbrs;  ///< rows: all particles (global) or the active ones (individual)
    // Individual stepping only:
    std::vector<Index> m_active_rows;  ///< indices of the active particles
    std::vector<Index> m_row_of;       ///< particle -> its row in the active lists, or kNoRow
    NeighborList m_all_fluid_nbrs;     ///< every particle's fluid neighbours, from its last update
    NeighborList m_merge_scratch;
    std::vector<Real> m_drho;          ///< dρ/dt of the active rows
    bool m_all_lists_valid = false;    ///< m_all_fluid_nbrs matches the current particle order
    // The binned variant only:
    std::uint64_t m_tick = 0;          ///< the time in ticks of dt_max / 2^kTickBits
    std::uint64_t m_next_tick = 0;     ///< the tick at the end of the current step
    std::vector<std::uint8_t> m_bin_scratch;
    // Rigid bodies only:
    std::unique_ptr<RigidCoupling> m_coupling;
    std::vector<Index> m_dynamic_rows;     ///< boundary indices of the dynamic particles
    NeighborList m_body_fluid_nbrs;        ///< fluid neighbours of each dynamic boundary particle
    std::vector<Real> m_body_log;          ///< rows of kBodyLogColumns not yet taken
    bool m_record_body_log = true;
    Real m_time = 0;
    StepReport m_report;
    RunStats m_stats;
};

}  // namespace itsph
