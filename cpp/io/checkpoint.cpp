#include "io/checkpoint.hpp"

namespace itsph {

namespace {

/// The dynamic boundary particles' rows [static_count, B) of a boundary array.
template <class T>
std::vector<T> body_rows(const std::vector<T>& a, std::size_t static_count) {
    return std::vector<T>(a.begin() + static_cast<std::ptrdiff_t>(static_count), a.end());
}

}  // namespace

WorldCheckpoint World::save_checkpoint() const {
    WorldCheckpoint c;
    c.time = m_time;
    c.stats = m_stats;
    c.report = m_report;
    save_fields(m_fluid, c.fields);
    m_scheme->save(c.fields);
    if (m_dfsph) m_dfsph->save(c.fields);
    c.fields.push_back(NamedField{"body_particle_x", body_rows(m_boundary.x, m_boundary.static_count)});
    c.fields.push_back(NamedField{"body_particle_v", body_rows(m_boundary.v, m_boundary.static_count)});
    if (m_bodies) c.bodies = m_bodies->save();
    m_search.save(c.fields);
    return c;
}

void World::restore_checkpoint(const WorldCheckpoint& c) {
    // Check everything first: a bad checkpoint leaves the World as it was.
    if (!std::isfinite(c.time) || c.time < 0) bad_field("time", "must be finite and >= 0, got " + std::to_string(c.time));
    if (c.stats.escaped > m_created || (c.stats.escaped && m_params.outflow != Outflow::Remove))
        bad_field("stats_int", "escaped = " + std::to_string(c.stats.escaped) + " must be 0, or at most " +
                                   std::to_string(m_created) + " with outflow = 'remove'");
    if (!std::isfinite(c.stats.escaped_energy)) bad_field("stats_real", "escaped_energy must be finite");
    const std::size_t n = m_created - c.stats.escaped;  // the particles still in the simulation
    check_fields(m_fluid, c.fields, n);
    const std::vector<Index>& id = field_of<Index>(c.fields, "id");
    std::vector<std::uint8_t> seen(m_created, 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (id[i] >= m_created || seen[id[i]])
            bad_field("id", std::string(n == m_created ? "must be a permutation of" : "must be distinct ids of") +
                                " 0 .. " + std::to_string(m_created) + " - 1, row " + std::to_string(i) + " is " +
                                std::to_string(id[i]));
        seen[id[i]] = 1;
    }
    m_scheme->check(c.fields, n);
    if (m_dfsph) m_dfsph->check(c.fields, n);
    const std::size_t dynamic = m_boundary.size() - m_boundary.static_count;
    for (const char* name : {"body_particle_x", "body_particle_v"}) {
        check_rows(field_of<Vec3>(c.fields, name), dynamic, name);
        check_finite(field_of<Vec3>(c.fields, name), name);
    }
    m_search.check(c.fields, n, dynamic);
    check_rows(c.bodies, m_bodies ? m_bodies->size() : 0, "body_origin");
    for (std::size_t b = 0; b < c.bodies.size(); ++b) {
        const BulletBodyState& s = c.bodies[b];
        bool finite = s.origin.allFinite() && s.velocity.allFinite() && s.angular_velocity.allFinite() &&
                      s.fluid_force.allFinite() && s.fluid_torque.allFinite();
        for (Real x : s.basis) finite = finite && std::isfinite(x);
        if (!finite) bad_field("body_*", "must be finite, body " + std::to_string(b) + " is not");
    }

    // Then copy, element-wise: the arrays keep their addresses (NumPy views stay valid).
    restore_fields(m_fluid, c.fields);
    m_scheme->restore(c.fields);
    if (m_dfsph) m_dfsph->restore(c.fields);
    const auto& bx = field_of<Vec3>(c.fields, "body_particle_x");
    const auto& bv = field_of<Vec3>(c.fields, "body_particle_v");
    const auto offset = static_cast<std::ptrdiff_t>(m_boundary.static_count);
    std::copy(bx.begin(), bx.end(), m_boundary.x.begin() + offset);
    std::copy(bv.begin(), bv.end(), m_boundary.v.begin() + offset);
    if (m_bodies) {
        m_bodies->restore(c.bodies);
        m_search.build_boundary_grid(m_boundary.x);
    }
    m_search.restore(c.fields, m_boundary.x, m_boundary.static_count, m_bodies != nullptr);
    m_time = c.time;
    m_stats = c.stats;
    m_report = c.report;
    m_body_log.clear();
}

}  // namespace itsph
