#include "io/checkpoint.hpp"

#include <sstream>

namespace itsph {

WorldCheckpoint World::save_checkpoint() const {
    WorldCheckpoint c;
    c.time = m_time;
    c.stats = m_stats;
    c.report = m_report;
    c.fluid = m_fluid;
    c.all_fluid_nbrs = m_all_fluid_nbrs;
    c.all_lists_valid = m_all_lists_valid;
    c.tick = m_tick;
    c.body_particle_x.assign(m_boundary.x.begin() + static_cast<std::ptrdiff_t>(m_boundary.static_count), m_boundary.x.end());
    c.body_particle_v.assign(m_boundary.v.begin() + static_cast<std::ptrdiff_t>(m_boundary.static_count), m_boundary.v.end());
    if (m_coupling) c.bodies = m_coupling->save();
    return c;
}

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& rule) {
    throw std::invalid_argument("checkpoint field '" + field + "' " + rule);
}

template <class T>
void check_size(const std::vector<T>& a, std::size_t n, const std::string& field) {
    if (a.size() != n) {
        std::ostringstream msg;
        msg << "must have " << n << " rows for this scene, got " << a.size();
        bad(field, msg.str());
    }
}

void check_finite(const std::vector<Vec3>& a, const std::string& field) {
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!a[i].allFinite()) bad(field, "must be finite, row " + std::to_string(i) + " is not");
}

void check_finite(const std::vector<Real>& a, const std::string& field) {
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!std::isfinite(a[i])) bad(field, "must be finite, row " + std::to_string(i) + " is not");
}

}  // namespace

void World::restore_checkpoint(const WorldCheckpoint& c) {
    // Check everything first: a bad checkpoint leaves the World as it was.
    const std::size_t n = m_fluid.size();
    const FluidState& f = c.fluid;
    if (!std::isfinite(c.time) || c.time < 0) bad("time", "must be finite and >= 0, got " + std::to_string(c.time));
    for (auto [arr, name] : {std::pair{&f.x, "x"}, {&f.v, "v"}, {&f.a, "a"}}) {
        check_size(*arr, n, name);
        check_finite(*arr, name);
    }
    for (auto [arr, name] : {std::pair{&f.rho, "rho"}, {&f.p, "p"}}) {
        check_size(*arr, n, name);
        check_finite(*arr, name);
    }
    check_size(f.id, n, "id");
    std::vector<std::uint8_t> seen(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (f.id[i] >= n || seen[f.id[i]]) bad("id", "must be a permutation of 0 .. " + std::to_string(n) + " - 1, row " + std::to_string(i) + " is " + std::to_string(f.id[i]));
        seen[f.id[i]] = 1;
    }
    const bool individual = is_individual(m_params.scheme);
    const std::size_t ni = individual ? n : 0;
    for (auto [arr, name] : {std::pair{&f.x_last, "x_last"}, {&f.v_last, "v_last"}, {&f.a_last, "a_last"}}) {
        check_size(*arr, ni, name);
        check_finite(*arr, name);
    }
    for (auto [arr, name] : {std::pair{&f.rho_last, "rho_last"}, {&f.drho_last, "drho_last"}, {&f.t_last, "t_last"},
                             {&f.condition_dt, "condition_dt"}, {&f.individual_dt, "individual_dt"}}) {
        check_size(*arr, ni, name);
        check_finite(*arr, name);
    }
    check_size(f.active, ni, "active");
    const std::size_t nbin = binned() ? n : 0;
    check_size(f.bin, nbin, "bin");
    check_size(f.due_tick, nbin, "due_tick");
    for (std::size_t i = 0; i < f.bin.size(); ++i)
        if (f.bin[i] > kTickBits) bad("bin", "must be <= " + std::to_string(kTickBits) + ", row " + std::to_string(i) + " is " + std::to_string(f.bin[i]));
    if (!binned() && c.tick != 0) bad("tick", "must be 0 under the " + scheme_name(m_params.scheme) + " scheme");
    const NeighborList& L = c.all_fluid_nbrs;
    if (c.all_lists_valid) {
        if (!individual) bad("lists_valid", "must be false under the " + scheme_name(m_params.scheme) + " scheme");
        check_size(L.offsets, n + 1, "nbr_offsets");
        if (L.offsets[0] != 0 || L.offsets[n] != L.indices.size())
            bad("nbr_offsets", "must start at 0 and end at the length of nbr_indices (" + std::to_string(L.indices.size()) + ")");
        for (std::size_t r = 0; r < n; ++r)
            if (L.offsets[r + 1] < L.offsets[r]) bad("nbr_offsets", "must not decrease, row " + std::to_string(r + 1) + " does");
        for (std::size_t k = 0; k < L.indices.size(); ++k)
            if (L.indices[k] >= n) bad("nbr_indices", "must be < " + std::to_string(n) + ", entry " + std::to_string(k) + " is " + std::to_string(L.indices[k]));
    }
    const std::size_t dynamic = m_boundary.size() - m_boundary.static_count;
    check_size(c.body_particle_x, dynamic, "body_particle_x");
    check_size(c.body_particle_v, dynamic, "body_particle_v");
    check_finite(c.body_particle_x, "body_particle_x");
    check_finite(c.body_particle_v, "body_particle_v");
    check_size(c.bodies, m_coupling ? m_coupling->size() : 0, "body_origin");
    for (std::size_t b = 0; b < c.bodies.size(); ++b) {
        const BulletBodyState& s = c.bodies[b];
        bool finite = s.origin.allFinite() && s.velocity.allFinite() && s.angular_velocity.allFinite() &&
                      s.fluid_force.allFinite() && s.fluid_torque.allFinite();
        for (Real x : s.basis) finite = finite && std::isfinite(x);
        if (!finite) bad("body_*", "must be finite, body " + std::to_string(b) + " is not");
    }

    // Then copy. Assign element-wise so that the arrays keep their addresses (NumPy views stay valid).
    auto copy = [](auto& dst, const auto& src) { std::copy(src.begin(), src.end(), dst.begin()); };
    for (auto field : {&FluidState::x, &FluidState::v, &FluidState::a}) copy(m_fluid.*field, f.*field);
    for (auto field : {&FluidState::rho, &FluidState::p}) copy(m_fluid.*field, f.*field);
    copy(m_fluid.id, f.id);
    if (individual) {
        for (auto field : {&FluidState::x_last, &FluidState::v_last, &FluidState::a_last}) copy(m_fluid.*field, f.*field);
        for (auto field : {&FluidState::rho_last, &FluidState::drho_last, &FluidState::t_last, &FluidState::condition_dt,
                           &FluidState::individual_dt})
            copy(m_fluid.*field, f.*field);
        copy(m_fluid.active, f.active);
    }
    if (binned()) {
        copy(m_fluid.bin, f.bin);
        copy(m_fluid.due_tick, f.due_tick);
    }
    m_tick = m_next_tick = c.tick;
    m_all_fluid_nbrs = c.all_lists_valid ? L : NeighborList{};
    m_all_lists_valid = c.all_lists_valid;
    std::copy(c.body_particle_x.begin(), c.body_particle_x.end(), m_boundary.x.begin() + static_cast<std::ptrdiff_t>(m_boundary.static_count));
    std::copy(c.body_particle_v.begin(), c.body_particle_v.end(), m_boundary.v.begin() + static_cast<std::ptrdiff_t>(m_boundary.static_count));
    if (m_coupling) {
        m_coupling->restore(c.bodies);
        place_body_boxes();
        m_boundary_grid->build(m_boundary.x);
    }
    m_time = c.time;
    m_stats = c.stats;
    m_report = c.report;
    m_body_log.clear();
}

}  // namespace itsph
