#include "world/world.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

#include "core/format.hpp"
#include "core/parallel.hpp"
#include "sph/extrapolated_pressure.hpp"
#include "world/settings.hpp"

namespace itsph {

const char* stage_name(Stage s) {
    switch (s) {
        case Stage::Grid: return "grid";
        case Stage::NeighborLists: return "neighbor_lists";
        case Stage::DensityPressure: return "density_pressure";
        case Stage::Accelerations: return "accelerations";
        case Stage::TimeStep: return "time_step";
        case Stage::PressureSolve: return "pressure_solve";
        case Stage::RigidBodies: return "rigid_bodies";
        case Stage::Integrate: return "integrate";
        case Stage::Count: break;
    }
    return "?";
}

double RunStats::wall_seconds() const {
    double s = 0;
    for (double x : stage_seconds) s += x;
    return s;
}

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
    if (!scene.bodies.empty()) {  // no dynamic body: no Bullet world
        if (m_params.outflow == Outflow::Remove)
            throw std::invalid_argument("outflow = 'remove' must not be used with rigid bodies (the scene has " +
                                        std::to_string(scene.bodies.size()) +
                                        "): its energy bound counts the fluid's energy only");
        m_bodies = std::make_unique<BodyCoupling>(scene.bodies, m_solids, m_params, m_constants, m_boundary);
        m_search.build_boundary_grid(m_boundary.x);
    }
    if (m_constants.density_is_state()) {
        const std::function<bool(const Vec3&)> solid = [&](const Vec3& p) {
            return lattice_site_is_solid(setup, p, m_params.particle_radius);
        };
        initialize_density(m_fluid, m_params, m_constants, &solid);
    }
    init_outflow();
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
    if (m_constants.density_is_state()) initialize_density(m_fluid, m_params, m_constants);
    init_outflow();
}

void World::init_outflow() {
    m_outflow = outflow_rule(m_params, m_solids, m_domain);
    m_created = m_fluid.size();
    if (m_outflow.remove) m_energy_bound = EnergyBound(m_fluid.x, m_fluid.v, m_constants.mass, m_params.gravity);
}

World::~World() = default;

void World::init_boundary(std::vector<Vec3> xb) {
    m_search = NeighborSearch(m_params, m_domain);
    m_boundary.x = m_search.sort_boundary(xb);
    m_boundary.volume = akinci_volumes(m_boundary.x, m_constants.kernel);
    m_boundary.psi.resize(m_boundary.size());
    for (std::size_t b = 0; b < m_boundary.size(); ++b)
        m_boundary.psi[b] = m_params.boundary_volume_factor * m_params.rest_density * m_boundary.volume[b];
    m_boundary.v.assign(m_boundary.size(), Vec3::Zero());
    m_boundary.static_count = m_boundary.size();
    if (m_constants.normal_friction) m_boundary.normal = wall_normals(m_boundary.x, m_boundary.volume, m_constants.kernel);
    if (m_constants.extrapolate_wall_pressure) {
        m_boundary.wall_pressure.assign(m_boundary.static_count, 0);
        m_wall_rows.resize(m_boundary.static_count);
        for (std::size_t k = 0; k < m_wall_rows.size(); ++k) m_wall_rows[k] = static_cast<Index>(k);
    }
    m_scheme = make_scheme(m_params, m_fluid.x, m_fluid.v);
    if (m_params.pressure_solver == PressureSolver::Dfsph) {
        m_dfsph = std::make_unique<DfsphSolver>(m_params, m_constants);
        m_dfsph->resize(m_fluid.size());
    }
}

void World::step(Real max_dt) {
    m_report.step = m_stats.steps;
    m_report.t = m_time;
    m_report.stage_seconds.fill(0);
    const Real dt = m_scheme->step(*this, max_dt);
    m_time = m_scheme->advance_clock(m_time, dt);
    m_report.dt = dt;
    m_stats.steps += 1;
    m_stats.sim_time += dt;
    m_stats.max_density_error = std::max(m_stats.max_density_error, m_report.extrema.max_density_error);
    m_stats.evaluations += m_report.active;
    m_stats.active_fraction_sum += m_report.active_fraction;
    m_stats.divergence_iterations += m_report.divergence_solve.iterations;
    m_stats.density_iterations += m_report.density_solve.iterations;
    if (m_bodies) m_body_log.record(m_stats.steps, m_time, m_bodies->bullet());
}

void World::set_active_count(std::size_t n) {
    m_report.active = n;
    m_report.active_fraction = m_fluid.empty() ? 0 : static_cast<Real>(n) / static_cast<Real>(m_fluid.size());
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
    if (m_search.build_grids(m_fluid.x, m_boundary.x, m_boundary.static_count, m_bodies != nullptr, m_stats.steps))
        permute_fluid();
}

void World::permute_fluid() {
    const std::vector<Index> order = m_search.locality_order();
    m_fluid.permute(order);
    m_scheme->permute(order);
    if (m_dfsph) m_dfsph->permute(order);
    m_search.renumber(order);
}

void World::reorder() {
    m_search.build_fluid_grid(m_fluid.x);
    permute_fluid();
    m_search.clear_candidates();  // they hold the old indices
}

void World::find_neighbors(const std::vector<Index>* rows) {
    m_search.find_neighbors(m_fluid.x, m_boundary.x, m_boundary.static_count, rows);
    if (m_bodies) m_bodies->find_fluid_neighbors(m_search.fluid_grid(), m_fluid, m_boundary);
    if (m_constants.extrapolate_wall_pressure)
        m_search.fluid_grid().find_neighbors(m_boundary.x, m_fluid.x, &m_wall_rows, m_wall_nbrs);
}

void World::find_fluid_neighbors(const std::vector<Index>* rows, NeighborList& out) const {
    m_search.find_fluid_neighbors(m_fluid.x, rows, out);
}

std::size_t World::neighbor_bytes() const { return m_search.bytes() + m_scheme->neighbor_bytes(); }

void World::compute_density_pressure(const std::vector<Index>* rows) {
    if (m_dfsph) return;  // DFSPH: ρ comes with its factors (solve_divergence), p from its solves
    if (m_constants.density_is_state()) update_pressures(m_fluid, m_constants);  // ρ(t) of every particle is current
    else
        itsph::compute_density_pressure(m_fluid, m_boundary, fluid_neighbors(), boundary_neighbors(), rows,
                                        m_constants);
}

void World::compute_body_pressures() {
    if (m_dfsph) return;  // DFSPH mirrors p_i at every boundary
    if (m_bodies) m_bodies->extrapolate_pressures(m_fluid, m_boundary);
    if (!m_constants.extrapolate_wall_pressure) return;
    parallel_for(m_wall_rows.size(), [&](std::size_t k) {  // the static particles are rows 0 .. static_count − 1
        m_boundary.wall_pressure[k] =
            extrapolated_pressure(m_boundary.x[k], m_fluid, m_wall_nbrs, k, m_constants.kernel, m_params.gravity);
    });
}

void World::solve_divergence(const SolveRows& rows) {
    if (!m_dfsph) return;
    m_dfsph->compute_factors(m_fluid, m_boundary, fluid_neighbors(), boundary_neighbors(), rows);
    // The tolerance is per Δt: the last step's (the first step's: dt_max, or dt_fixed).
    const Real dt = m_report.dt > 0 ? m_report.dt
                                    : (m_params.scheme == Scheme::Constant ? m_params.dt_fixed : m_params.dt_max);
    m_report.divergence_solve =
        m_dfsph->solve_divergence(m_fluid, fluid_neighbors(), dt);
}

void World::compute_accelerations(const std::vector<Index>* rows, std::vector<Real>* rate) {
    itsph::compute_accelerations(m_fluid, m_boundary, fluid_neighbors(), boundary_neighbors(), rows, m_constants, rate,
                                 /*with_pressure=*/!m_dfsph);
}

void World::solve_pressure(Real dt, const std::vector<Real>* horizons, const std::vector<Real>* remaining) {
    if (!m_dfsph) return;
    m_report.density_solve =
        m_dfsph->solve_density(m_fluid, m_boundary, fluid_neighbors(), boundary_neighbors(), dt, horizons, remaining);
    if (m_bodies) m_bodies->add_pressure_forces(m_fluid, m_boundary, m_fluid.p, kDfsphBodyFactor);
}

void World::compute_density_rates(const std::vector<Index>* rows, std::vector<Real>& drho) const {
    itsph::compute_density_rates(m_fluid, m_boundary, fluid_neighbors(), boundary_neighbors(), rows, m_constants, drho);
}

void World::compute_body_forces() {
    if (m_bodies) m_bodies->compute_forces(m_fluid, m_boundary, /*with_pressure=*/!m_dfsph);
}

Real World::body_cfl_dt() const {
    return m_bodies ? m_bodies->cfl_dt(m_boundary) : std::numeric_limits<Real>::infinity();
}

void World::wake_near_bodies(std::vector<Real>& individual_dt) const {
    if (m_bodies) m_bodies->wake(m_fluid, m_boundary, individual_dt);
}

void World::advance_bodies(Real dt) {
    if (m_bodies) m_bodies->advance(dt, m_boundary);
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

void World::remove_escaped() {
    std::vector<Index> kept;
    kept.reserve(m_fluid.size());
    Real energy = 0;
    for (std::size_t i = 0; i < m_fluid.size(); ++i) {
        if (m_outflow.fate(m_fluid.x[i], m_fluid.v[i], m_domain) != Fate::Escaped) kept.push_back(static_cast<Index>(i));
        else energy += specific_energy(m_fluid.x[i], m_fluid.v[i], m_params.gravity);
    }
    m_stats.escaped += m_fluid.size() - kept.size();
    m_stats.escaped_energy += m_constants.mass * energy;
    m_fluid.permute(kept);
    m_scheme->keep(kept);
    if (m_dfsph) m_dfsph->permute(kept);
    // Everything else that holds fluid indices is rebuilt at the next step: the grid and the
    // Verlet candidates (marked as not built), this step's lists (emptied here).
    m_search.clear();
}

void World::report_blow_up(std::size_t i, Real dt, const std::string& why) const {
    std::ostringstream msg;
    msg.precision(9);
    msg << "simulation blew up at step " << m_stats.steps << ", t = " << m_time + dt << " s: fluid particle id "
        << m_fluid.id[i] << " has x = (" << m_fluid.x[i].transpose() << ") m, v = (" << m_fluid.v[i].transpose()
        << ") m/s, rho = " << m_fluid.rho[i] << " kg/m^3";
    if (m_fluid.x[i].allFinite() && !m_domain.contains(m_fluid.x[i]))
        msg << ", outside the domain [(" << m_domain.lo.transpose() << "), (" << m_domain.hi.transpose() << ")]";
    if (m_outflow.remove && m_fluid.v[i].allFinite() && m_fluid.v[i].norm() >= m_outflow.max_speed)
        msg << ", |v| = " << m_fluid.v[i].norm() << " m/s at or above the speed of sound c = " << m_outflow.max_speed
            << " m/s (Mach 1, the bound of outflow = 'remove')";
    else if (m_outflow.remove && m_fluid.x[i].allFinite() && !m_domain.contains(m_fluid.x[i]))
        msg << " not through its top face (y > " << m_outflow.top << " m" << (std::isinf(m_outflow.top) ? ", a closed container" : "")
            << "): through a wall";
    msg << why;
    msg << "; try a smaller time step (lambda_v, lambda_f, lambda_c, dt_max or dt_fixed)";
    throw BlowUpError(msg.str());
}

}  // namespace itsph
