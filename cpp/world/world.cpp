#include "world/world.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "core/format.hpp"
#include "core/parallel.hpp"

namespace itsph {

const char* stage_name(Stage s) {
    switch (s) {
        case Stage::Grid: return "grid";
        case Stage::NeighborLists: return "neighbor_lists";
        case Stage::DensityPressure: return "density_pressure";
        case Stage::Accelerations: return "accelerations";
        case Stage::TimeStep: return "time_step";
        case Stage::RigidBodies: return "rigid_bodies";
        case Stage::Integrate: return "integrate";
        case Stage::Count: break;
    }
    return "?";
}

const char* const kBodyLogNames[kBodyLogColumns] = {
    "step", "time", "body", "x",  "y",  "z",  "qw", "qx", "qy", "qz", "vx",
    "vy",   "vz",   "wx",   "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz"};

double RunStats::wall_seconds() const {
    double s = 0;
    for (double x : stage_seconds) s += x;
    return s;
}

namespace {

/// Eq. 15 for the particles of the moving bodies: Δt ≤ λ_v h / max_k |v_k|, so that no body
/// moves more than λ_v h in one step (a fast body would otherwise jump into fluid that had no
/// chance to push back: at dt_max = 5 ms a body at 20 m/s moves 10 cm). Infinite without bodies.
Real body_cfl_dt(const SimParams& p, const BoundarySet& b) {
    Real v2 = 0;
    for (std::size_t k = b.static_count; k < b.size(); ++k) v2 = std::max(v2, b.v[k].squaredNorm());
    return v2 > 0 ? p.lambda_v * p.support() / std::sqrt(v2) : std::numeric_limits<Real>::infinity();
}

}  // namespace

namespace {
SimParams checked(const SimParams& p) {
    validate(p);
    return p;
}
}  // namespace

World::World(const SimParams& params, const SceneSetup& setup)
    : m_params(checked(params)), m_constants(params) {
    SceneParticles scene = build_scene(m_params, setup);
    m_domain = scene.domain;
    m_solids = std::move(scene.solids);
    m_fluid.resize(scene.fluid_x.size());
    m_fluid.x = scene.fluid_x;
    for (std::size_t i = 0; i < m_fluid.size(); ++i) m_fluid.id[i] = static_cast<Index>(i);
    init_boundary(std::move(scene.boundary_x));
    init_bodies(scene.bodies);
}

World::World(const SimParams& params, const Box& domain, const std::vector<Vec3>& x, const std::vector<Vec3>& v,
             const std::vector<Vec3>& xb)
    : m_params(checked(params)), m_constants(params), m_domain(domain) {
    check_box(domain, "domain");
    if (v.size() != x.size())
        throw std::invalid_argument("velocities must have as many rows as positions (" + std::to_string(x.size()) +
                                    "), got " + std::to_string(v.size()));
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!x[i].allFinite() || !v[i].allFinite() || !domain.contains(x[i]))
            throw std::invalid_argument("fluid particle " + std::to_string(i) + ": x = " + to_text(x[i]) +
                                        ", v = " + to_text(v[i]) + " must be finite with x inside the domain " +
                                        to_text(domain));
    for (std::size_t b = 0; b < xb.size(); ++b)
        if (!xb[b].allFinite())
            throw std::invalid_argument("boundary particle " + std::to_string(b) + ": x = " + to_text(xb[b]) +
                                        " must be finite");
    m_fluid.resize(x.size());
    m_fluid.x = x;
    m_fluid.v = v;
    for (std::size_t i = 0; i < x.size(); ++i) m_fluid.id[i] = static_cast<Index>(i);
    init_boundary(xb);
}

void World::init_boundary(std::vector<Vec3> xb) {
    const Real h = m_params.support();
    m_fluid_grid = std::make_unique<NeighborGrid>(m_domain, h);
    // Static boundary particles are sorted by cell once and never again. (Points
    // outside the domain fall into its border cells, which keeps the search exact.)
    m_boundary_grid = std::make_unique<NeighborGrid>(m_domain, h);
    m_boundary_grid->build(xb);
    std::vector<Vec3> sorted(xb.size());
    for (std::size_t s = 0; s < xb.size(); ++s) sorted[s] = xb[m_boundary_grid->order()[s]];
    m_boundary_grid->set_sorted();
    m_boundary.x = std::move(sorted);
    m_boundary.volume = akinci_volumes(m_boundary.x, m_constants.kernel);
    m_boundary.psi.resize(m_boundary.size());
    for (std::size_t b = 0; b < m_boundary.size(); ++b) m_boundary.psi[b] = m_params.boundary_volume_factor * m_params.rest_density * m_boundary.volume[b];
    m_boundary.v.assign(m_boundary.size(), Vec3::Zero());
    m_boundary.static_count = m_boundary.size();
    if (is_individual(m_params.scheme)) m_fluid.enable_individual(m_params.scheme == Scheme::IndividualBinned);
}

void World::init_bodies(const std::vector<RigidBodySettings>& bodies) {
    if (bodies.empty()) return;  // no dynamic body: no Bullet world
    m_coupling = std::make_unique<RigidCoupling>(bodies, m_solids.container, m_solids.open_top, m_solids.obstacles,
                                                 m_params.gravity);
    // Each body: one layer of particles body_layer_depth·r behind its surface, Akinci
    // volumes of its own.
    const Real d = m_params.spacing();
    BoundarySet& bs = m_boundary;
    bs.static_count = bs.size();
    for (std::size_t b = 0; b < bodies.size(); ++b) {
        const Vec3 half = layer_half(bodies[b].size);
        const std::vector<Vec3> local = sample_box_surface(Box{-half, half}, d, false);
        const std::vector<Real> volume = akinci_volumes(local, m_constants.kernel);
        for (std::size_t k = 0; k < local.size(); ++k) {
            bs.x_local.push_back(local[k]);
            bs.body.push_back(static_cast<std::uint32_t>(b));
            bs.volume.push_back(volume[k]);
            bs.psi.push_back(m_params.boundary_volume_factor * m_params.rest_density * volume[k]);
        }
    }
    const std::size_t dynamic = bs.x_local.size();
    bs.x.resize(bs.static_count + dynamic);
    bs.v.resize(bs.static_count + dynamic);
    bs.force.assign(dynamic, Vec3::Zero());
    bs.pressure.assign(dynamic, 0);
    m_dynamic_rows.resize(dynamic);
    for (std::size_t k = 0; k < dynamic; ++k) m_dynamic_rows[k] = static_cast<Index>(bs.static_count + k);
    place_body_particles();
    place_body_boxes();
    m_boundary_grid->build(bs.x);
}

void World::place_body_particles() {
    BoundarySet& bs = m_boundary;
    parallel_for(bs.x_local.size(), [&](std::size_t k) {
        const RigidBodyState& s = m_coupling->state(bs.body[k]);
        const Vec3 arm = s.orientation * bs.x_local[k];
        bs.x[bs.static_count + k] = s.position + arm;                         // x = R x_local + c
        bs.v[bs.static_count + k] = s.velocity + s.angular_velocity.cross(arm);  // v = v_c + ω × (x − c)
    });
}

Vec3 World::layer_half(const Vec3& size) const {
    const Real depth = m_params.body_layer_depth * m_params.particle_radius;
    return (size / 2 - Vec3::Constant(depth)).cwiseMax(Vec3::Zero());
}

void World::place_body_boxes() {
    m_body_boxes.clear();
    for (std::size_t b = 0; m_coupling && b < m_coupling->size(); ++b) {
        const RigidBodyState& s = m_coupling->state(b);
        m_body_boxes.push_back(MovingBox{s.position, s.orientation.toRotationMatrix(), s.velocity, s.angular_velocity,
                                         layer_half(m_coupling->settings(b).size)});
    }
}

void World::compute_body_pressures() {
    if (!m_coupling) return;
    BoundarySet& bs = m_boundary;
    m_fluid_grid->find_neighbors(bs.x, m_fluid.x, &m_dynamic_rows, m_body_fluid_nbrs);
    if (!m_constants.extrapolate_body_pressure) return;
    // p_k = Σ_i (p_i + ρ_i g·(x_k − x_i)) W_ik / Σ_i W_ik: Adami et al. 2012 for a wall at rest
    // (the body's own acceleration is left out: it matters only while a body accelerates,
    // when the fluid's dynamic pressure dwarfs ρ g h).
    const CubicSplineKernel& W = m_constants.kernel;
    parallel_for(m_dynamic_rows.size(), [&](std::size_t r) {
        const Index k = m_dynamic_rows[r];
        Real sum_pw = 0, sum_w = 0;
        for (Index n = m_body_fluid_nbrs.begin(r); n < m_body_fluid_nbrs.end(r); ++n) {
            const Index i = m_body_fluid_nbrs.indices[n];
            const Real w = W.w((m_fluid.x[i] - bs.x[k]).norm());
            sum_pw += (m_fluid.p[i] + m_fluid.rho[i] * m_params.gravity.dot(bs.x[k] - m_fluid.x[i])) * w;
            sum_w += w;
        }
        bs.pressure[r] = sum_w > 0 ? sum_pw / sum_w : Real(0);
    });
}

void World::compute_body_forces() {
    if (!m_coupling) return;
    BoundarySet& bs = m_boundary;
    const CubicSplineKernel& W = m_constants.kernel;
    const Real h = W.h(), eps_h2 = 0.01 * h * h;
    const Real fric = m_constants.sigma * h * m_constants.sound_speed / 2;  // ν ρ_i, as in Eq. 11
    const Real m = m_constants.mass;
    // Eq. 12, the counterpart of Eqs. 10–11 pair by pair: the fluid particle i gets
    // −m (k p_i/ρ_i² + Π_ik) Ψ_k ∇W_ik, the boundary particle k the opposite.
    parallel_for(m_dynamic_rows.size(), [&](std::size_t r) {
        const Index k = m_dynamic_rows[r];
        Vec3 f = Vec3::Zero();
        for (Index n = m_body_fluid_nbrs.begin(r); n < m_body_fluid_nbrs.end(r); ++n) {
            const Index i = m_body_fluid_nbrs.indices[n];
            const Vec3 xik = m_fluid.x[i] - bs.x[k];
            const Real rhoi = m_fluid.rho[i];
            const Real pk = m_constants.extrapolate_body_pressure ? bs.pressure[r] : m_fluid.p[i];
            const Real kb = pk >= 0 ? Real(2) : m_constants.adhesion;
            Real coeff = kb * (pk / (rhoi * rhoi));
            const Real vx = (m_fluid.v[i] - bs.v[k]).dot(xik);
            if (vx < 0) coeff += -(fric / rhoi) * vx / (xik.squaredNorm() + eps_h2);
            f += (m * coeff) * W.grad_w(xik);
        }
        bs.force[r] = bs.psi[k] * f;
    });
}

void World::wake_near_bodies() {
    if (!m_coupling) return;
    // Line 17 with moving boundary neighbours: Δt_i ≤ λ_v h / |v_i − v_k| (serial: a min
    // per fluid particle over the bodies' particles, the same for any thread count).
    const BoundarySet& bs = m_boundary;
    const Real lh = m_params.lambda_v * m_params.support();
    for (std::size_t r = 0; r < m_dynamic_rows.size(); ++r) {
        const Index k = m_dynamic_rows[r];
        for (Index n = m_body_fluid_nbrs.begin(r); n < m_body_fluid_nbrs.end(r); ++n) {
            const Index i = m_body_fluid_nbrs.indices[n];
            const Real rel = (m_fluid.v[i] - bs.v[k]).norm();
            if (rel > 0) m_fluid.individual_dt[i] = std::min(m_fluid.individual_dt[i], lh / rel);
        }
    }
}

void World::advance_bodies(Real dt) {
    if (!m_coupling) return;
    const BoundarySet& bs = m_boundary;
    std::vector<Vec3> force(m_coupling->size(), Vec3::Zero()), torque(m_coupling->size(), Vec3::Zero());
    for (std::size_t r = 0; r < bs.force.size(); ++r) {  // a fixed order: deterministic sums
        const std::uint32_t b = bs.body[r];
        force[b] += bs.force[r];                                                            // Eq. 13
        torque[b] += (bs.x[bs.static_count + r] - m_coupling->state(b).position).cross(bs.force[r]);  // Eq. 14
    }
    m_coupling->step(force, torque, dt);
    place_body_particles();
    place_body_boxes();
}

template <class F>
void World::timed(Stage s, F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    m_report.stage_seconds[static_cast<int>(s)] += sec;  // a stage may run in two parts
    m_stats.stage_seconds[static_cast<int>(s)] += sec;
}

void World::step(Real max_dt) {
    m_report.step = m_stats.steps;
    m_report.t = m_time;
    m_report.stage_seconds.fill(0);
    const Real dt = is_individual(m_params.scheme) ? step_individual(max_dt) : step_global(max_dt);
    if (m_params.scheme == Scheme::IndividualBinned) {
        m_tick = m_next_tick;  // time counts ticks: no rounding drift, exact activity
        m_time = static_cast<Real>(m_tick) * tick_seconds();
    } else {
        m_time += dt;
    }
    m_report.dt = dt;
    m_stats.steps += 1;
    m_stats.sim_time += dt;
    m_stats.max_density_error = std::max(m_stats.max_density_error, m_report.extrema.max_density_error);
    m_stats.evaluations += m_report.active;
    m_stats.active_fraction_sum += m_report.active_fraction;
    log_bodies();
}

void World::log_bodies() {
    if (!m_coupling || !m_record_body_log) return;
    for (std::size_t b = 0; b < m_coupling->size(); ++b) {
        const RigidBodyState& s = m_coupling->state(b);
        const Real row[kBodyLogColumns] = {
            static_cast<Real>(m_stats.steps), m_time, static_cast<Real>(b),
            s.position[0], s.position[1], s.position[2],
            s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z(),
            s.velocity[0], s.velocity[1], s.velocity[2],
            s.angular_velocity[0], s.angular_velocity[1], s.angular_velocity[2],
            s.fluid_force[0], s.fluid_force[1], s.fluid_force[2],
            s.fluid_torque[0], s.fluid_torque[1], s.fluid_torque[2]};
        m_body_log.insert(m_body_log.end(), row, row + kBodyLogColumns);
    }
}

std::vector<Real> World::take_body_log() {
    std::vector<Real> out;
    out.swap(m_body_log);
    return out;
}

Real World::step_global(Real max_dt) {
    timed(Stage::Grid, [&] { build_grid(); });                           // 1. grid, counting sort in Z-order
    timed(Stage::NeighborLists, [&] { find_neighbors(); });              // 2. fluid and boundary neighbours
    timed(Stage::DensityPressure, [&] { compute_density_pressure(); });  // 3. ρ (Eq. 9), p (Tait)
    timed(Stage::RigidBodies, [&] { compute_body_pressures(); });        //    p_k of the body particles
    timed(Stage::Accelerations, [&] { compute_accelerations(); });       // 4. dv/dt (Eqs. 5, 10, 11)
    Real dt = 0;
    timed(Stage::TimeStep, [&] { dt = choose_dt(max_dt); });             // 5. Δt (constant or Eq. 19)
    timed(Stage::RigidBodies, [&] {                                      // 6. Eqs. 12–14, Bullet by Δt
        compute_body_forces();
        advance_bodies(dt);
    });
    timed(Stage::Integrate, [&] { integrate(dt); });                     // 7. v, x (Eqs. 23–24, Δt' = Δt)
    m_report.active = m_fluid.size();
    m_report.active_fraction = m_fluid.empty() ? 0 : 1;
    return dt;
}

Real World::step_individual(Real max_dt) {
    FluidState& f = m_fluid;
    const std::vector<Index>* rows = &m_active_rows;
    timed(Stage::Grid, [&] {
        if (reorder_due()) m_all_lists_valid = false;  // reordering renumbers the particles
        build_grid();
        if (binned())
            select_due(f, m_tick, m_params.force_all_active, m_active_rows);    // line 2, bins
        else
            select_active(f, m_time, m_params.force_all_active, m_active_rows);  // line 2 (Eq. 22)
    });
    timed(Stage::NeighborLists, [&] {                                          // lines 3–4
        m_fluid_grid->find_neighbors(f.x, f.x, rows, m_fluid_nbrs);
        m_boundary_grid->find_neighbors(f.x, m_boundary.x, rows, m_boundary_nbrs);
    });
    timed(Stage::DensityPressure, [&] {                                        // lines 5–9
        itsph::compute_density_pressure(f, m_boundary, m_fluid_nbrs, m_boundary_nbrs, rows, m_constants);
        interpolate_inactive_density(f, m_time, [&](Real rho) { return m_constants.pressure(rho); });
    });
    timed(Stage::RigidBodies, [&] { compute_body_pressures(); });             // p_k of the body particles
    timed(Stage::Accelerations, [&] {                                          // lines 10–11
        itsph::compute_accelerations(f, m_boundary, m_fluid_nbrs, m_boundary_nbrs, rows, m_constants, &m_drho);
    });
    Real dt = 0;
    timed(Stage::TimeStep, [&] {
        record_active(f, m_active_rows, m_drho, m_time, m_params);             // lines 12–13
        // Every particle's neighbours: fresh rows for the active, kept rows for the others.
        if (m_all_lists_valid) {
            m_row_of.assign(f.size(), kNoRow);
            for (std::size_t r = 0; r < m_active_rows.size(); ++r) m_row_of[m_active_rows[r]] = static_cast<Index>(r);
            merge_neighbor_rows(m_all_fluid_nbrs, m_fluid_nbrs, m_row_of, m_merge_scratch);
            std::swap(m_all_fluid_nbrs, m_merge_scratch);
        } else {
            m_fluid_grid->find_neighbors(f.x, f.x, nullptr, m_all_fluid_nbrs);
            m_all_lists_valid = true;
        }
        compute_individual_dt(f, m_all_fluid_nbrs);                            // line 17
    });
    timed(Stage::RigidBodies, [&] {
        compute_body_forces();                                                 // lines 14–15 (Eq. 12)
        wake_near_bodies();                                                    // line 17, moving neighbours
    });
    timed(Stage::TimeStep, [&] {
        const Real body_dt = body_cfl_dt(m_params, m_boundary);                 // moving bodies (Eq. 15)
        if (binned()) {
            assign_bins(f, m_all_fluid_nbrs, m_tick, m_params.dt_max, m_bin_scratch);  // line 17, bins
            dt = binned_dt(std::min(max_dt, body_dt));                              // line 18, bins
        } else {
            dt = std::min({min_individual_dt(f), m_params.dt_max, max_dt, body_dt});  // line 18 (Eq. 21)
        }
        update_extrema();
    });
    timed(Stage::RigidBodies, [&] { advance_bodies(dt); });                   // lines 19–22
    timed(Stage::Integrate, [&] { integrate_individual(dt); });               // lines 23–26
    m_report.active = m_active_rows.size();
    m_report.active_fraction = f.empty() ? 0 : static_cast<Real>(m_active_rows.size()) / static_cast<Real>(f.size());
    return dt;
}

Real World::binned_dt(Real max_dt) {
    std::uint64_t next = std::min(next_due_tick(m_fluid), m_tick + bin_ticks(0));
    const Real tau = tick_seconds();
    if (max_dt < static_cast<Real>(next - m_tick) * tau)  // land on the requested time, to the nearest tick
        next = m_tick + std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(max_dt / tau)));
    m_next_tick = next;
    return static_cast<Real>(next - m_tick) * tau;
}

bool World::advance_to(Real t_end, const std::function<bool()>& stop, int check_every) {
    if (!std::isfinite(t_end)) throw std::invalid_argument("until must be finite, got " + std::to_string(t_end));
    if (check_every < 1) throw std::invalid_argument("check_every must be >= 1, got " + std::to_string(check_every));
    // Stop when the rest is below a part in 10^9 of a step: t is a sum of steps.
    for (int since_check = 0; t_end - m_time > 1e-9 * m_params.dt_fixed;) {
        step(t_end - m_time);
        if (stop && ++since_check >= check_every) {
            since_check = 0;
            if (stop()) return false;
        }
    }
    return true;
}

void World::build_grid() {
    if (m_coupling) m_boundary_grid->build(m_boundary.x);  // bodies move their boundary particles
    m_fluid_grid->build(m_fluid.x);
    if (reorder_due()) {
        m_fluid.permute(m_fluid_grid->order());
        m_fluid_grid->set_sorted();
    }
}

bool World::reorder_due() const {
    return m_params.reorder_every > 0 && m_stats.steps % static_cast<std::uint64_t>(m_params.reorder_every) == 0;
}

void World::reorder() {
    m_fluid_grid->build(m_fluid.x);
    m_fluid.permute(m_fluid_grid->order());
    m_fluid_grid->set_sorted();
}

void World::find_neighbors() {
    m_fluid_grid->find_neighbors(m_fluid.x, m_fluid.x, nullptr, m_fluid_nbrs);
    m_boundary_grid->find_neighbors(m_fluid.x, m_boundary.x, nullptr, m_boundary_nbrs);
}

void World::compute_density_pressure() {
    itsph::compute_density_pressure(m_fluid, m_boundary, m_fluid_nbrs, m_boundary_nbrs, nullptr, m_constants);
}

void World::compute_accelerations() {
    itsph::compute_accelerations(m_fluid, m_boundary, m_fluid_nbrs, m_boundary_nbrs, nullptr, m_constants);
}

void World::update_extrema() {
    StateExtrema e;
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(m_fluid.size());
    Real v2 = 0, a2 = 0, rho_max = 0;
#pragma omp parallel for schedule(static) reduction(max : v2, a2, rho_max)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
        v2 = std::max(v2, m_fluid.v[i].squaredNorm());
        a2 = std::max(a2, m_fluid.a[i].squaredNorm());
        rho_max = std::max(rho_max, m_fluid.rho[i]);
    }
    e.v_max = std::sqrt(v2);
    e.a_max = std::sqrt(a2);
    e.max_density_error = n ? std::max<Real>(0, rho_max / m_params.rest_density - 1) : 0;
    m_report.extrema = e;
}

Real World::choose_dt(Real max_dt) {
    update_extrema();
    Real dt = system_dt(m_params, m_report.extrema);
    if (m_params.scheme != Scheme::Constant) dt = std::min(dt, body_cfl_dt(m_params, m_boundary));  // Eq. 15, bodies
    return std::min(dt, max_dt);
}

void World::integrate(Real dt) {
    const std::size_t n = m_fluid.size();
    Index first_bad = std::numeric_limits<Index>::max();
    std::uint64_t corrections = 0;
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) reduction(min : first_bad) reduction(+ : corrections)
    for (std::ptrdiff_t s = 0; s < count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        m_fluid.v[i] += dt * m_fluid.a[i];  // Eq. 23
        m_fluid.x[i] += dt * m_fluid.v[i];  // Eq. 24
        bool corrected = m_solids.enforce(m_fluid.x[i], m_fluid.v[i]);
        for (const MovingBox& b : m_body_boxes) corrected = b.enforce(m_fluid.x[i], m_fluid.v[i]) || corrected;
        if (corrected) ++corrections;
        if (!m_fluid.x[i].allFinite() || !m_fluid.v[i].allFinite() || !m_domain.contains(m_fluid.x[i]))
            first_bad = std::min(first_bad, static_cast<Index>(i));
    }
    m_report.boundary_corrections = corrections;
    m_stats.boundary_corrections += corrections;
    if (first_bad != std::numeric_limits<Index>::max()) report_blow_up(first_bad, dt);
}

void World::integrate_individual(Real dt) {
    FluidState& f = m_fluid;
    Index first_bad = std::numeric_limits<Index>::max();
    std::uint64_t corrections = 0;
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(f.size());
    const Real t_next = m_time + dt;
#pragma omp parallel for schedule(static) reduction(min : first_bad) reduction(+ : corrections)
    for (std::ptrdiff_t s = 0; s < count; ++s) {
        const std::size_t i = static_cast<std::size_t>(s);
        const Real dt_i = (m_time - f.t_last[i]) + dt;  // line 24: Δt' = t + Δt − t_last (exactly Δt when active)
        f.v[i] = f.v_last[i] + dt_i * f.a_last[i];      // line 25, Eq. 23
        f.x[i] = f.x_last[i] + dt_i * f.v[i];           // line 26, Eq. 24
        bool corrected = m_solids.enforce(f.x[i], f.v[i]);
        for (const MovingBox& b : m_body_boxes) corrected = b.enforce(f.x[i], f.v[i]) || corrected;
        if (corrected) {
            // Put back on a wall: restart the particle from there, and wake it next step.
            f.x_last[i] = f.x[i];
            f.v_last[i] = f.v[i];
            f.t_last[i] = t_next;
            f.individual_dt[i] = 0;
            if (!f.due_tick.empty()) f.due_tick[i] = 0;
            ++corrections;
        }
        if (!f.x[i].allFinite() || !f.v[i].allFinite() || !m_domain.contains(f.x[i]))
            first_bad = std::min(first_bad, static_cast<Index>(i));
    }
    m_report.boundary_corrections = corrections;
    m_stats.boundary_corrections += corrections;
    if (first_bad != std::numeric_limits<Index>::max()) report_blow_up(first_bad, dt);
}

void World::report_blow_up(std::size_t i, Real dt) const {
    std::ostringstream msg;
    msg.precision(9);
    msg << "simulation blew up at step " << m_stats.steps << ", t = " << m_time + dt << " s: fluid particle id "
        << m_fluid.id[i] << " has x = (" << m_fluid.x[i].transpose() << ") m, v = (" << m_fluid.v[i].transpose()
        << ") m/s, rho = " << m_fluid.rho[i] << " kg/m^3";
    if (m_fluid.x[i].allFinite() && !m_domain.contains(m_fluid.x[i]))
        msg << ", outside the domain [(" << m_domain.lo.transpose() << "), (" << m_domain.hi.transpose() << ")]";
    msg << "; try a smaller time step (lambda_v, lambda_f, lambda_c, dt_max or dt_fixed)";
    throw BlowUpError(msg.str());
}

}  // namespace itsph
