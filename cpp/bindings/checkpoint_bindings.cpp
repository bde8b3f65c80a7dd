// Bindings of checkpoints: a WorldCheckpoint as a dict of NumPy arrays (what np.savez
// stores) and back, every field checked for presence, dtype and shape by name.
#include <pybind11/stl.h>

#include <cstring>
#include <tuple>

#include "io/checkpoint.hpp"

#include <type_traits>
#include "arrays.hpp"

namespace py = pybind11;
using namespace itsph;

namespace {

template <class T>
py::array_t<T> array_of(const std::vector<T>& a) {
    py::array_t<T> out(static_cast<py::ssize_t>(a.size()));
    if (!a.empty()) std::memcpy(out.mutable_data(), a.data(), a.size() * sizeof(T));
    return out;
}

py::array_t<Real> array_of(const std::vector<Vec3>& a) {
    py::array_t<Real> out({static_cast<py::ssize_t>(a.size()), py::ssize_t(3)});
    auto o = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int k = 0; k < 3; ++k) o(static_cast<py::ssize_t>(i), k) = a[i][k];
    return out;
}

/// The field `key` of `d`: present, of dtype T, with `ndim` axes (and `cols` columns when ndim = 2).
template <class T>
py::array_t<T> field(const py::dict& d, const char* key, int ndim, py::ssize_t cols = 0) {
    if (!d.contains(key)) throw py::value_error(std::string("checkpoint is missing the field '") + key + "'");
    py::array a = py::array::ensure(d[key]);
    if (!a) throw py::value_error(std::string("checkpoint field '") + key + "' must be an array");
    if (!a.dtype().is(py::dtype::of<T>()))
        throw py::value_error(std::string("checkpoint field '") + key + "' must have dtype " +
                              py::str(py::dtype::of<T>()).cast<std::string>() + ", got " +
                              py::str(a.dtype()).cast<std::string>());
    std::string shape = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += std::to_string(a.shape(k)) + (a.ndim() == 1 || k + 1 < a.ndim() ? ", " : "");
    shape += ")";
    if (a.ndim() != ndim || (ndim == 2 && a.shape(1) != cols))
        throw py::value_error(std::string("checkpoint field '") + key + "' must have " +
                              (ndim == 0 ? std::string("shape ()") : ndim == 1 ? std::string("shape (n,)") : "shape (n, " + std::to_string(cols) + ")") +
                              ", got " + shape);
    return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

template <class T>
std::vector<T> vector_field(const py::dict& d, const char* key) {
    auto a = field<T>(d, key, 1);
    return std::vector<T>(a.data(), a.data() + a.size());
}

std::vector<Vec3> vec3_field(const py::dict& d, const char* key) {
    auto a = field<Real>(d, key, 2, 3);
    std::vector<Vec3> out(static_cast<std::size_t>(a.shape(0)));
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) out[i] = Vec3(r(i, 0), r(i, 1), r(i, 2));
    return out;
}

template <class T>
T scalar_field(const py::dict& d, const char* key) {
    return *field<T>(d, key, 0).data();
}

template <class T, std::size_t N>
std::array<T, N> fixed_field(const py::dict& d, const char* key) {
    auto a = field<T>(d, key, 1);
    if (a.shape(0) != static_cast<py::ssize_t>(N))
        throw py::value_error(std::string("checkpoint field '") + key + "' must have shape (" + std::to_string(N) +
                              ",), got (" + std::to_string(a.shape(0)) + ",)");
    std::array<T, N> out;
    std::copy(a.data(), a.data() + N, out.begin());
    return out;
}

/// A group of scalar members as one 1-D array field, and back: each group is listed once (below) as
/// a std::tie of the members, used by both directions.
template <class T, class Tuple>
py::array_t<T> pack(const Tuple& members) {
    return std::apply([](const auto&... m) { return array_of(std::vector<T>{static_cast<T>(m)...}); }, members);
}

template <class T, class Tuple>
void unpack(const py::dict& d, const char* key, Tuple members) {
    const auto a = fixed_field<T, std::tuple_size_v<Tuple>>(d, key);
    std::size_t k = 0;
    std::apply([&](auto&... m) { ((m = a[k++]), ...); }, members);
}

template <class S>
auto stats_int(S& s) {
    return std::tie(s.steps, s.boundary_corrections, s.evaluations, s.escaped, s.divergence_iterations,
                    s.density_iterations);
}
template <class S>
auto stats_real(S& s) { return std::tie(s.sim_time, s.max_density_error, s.active_fraction_sum, s.escaped_energy); }
template <class R>
auto report_int(R& r) {
    return std::tie(r.step, r.boundary_corrections, r.active, r.escaped, r.divergence_solve.iterations,
                    r.density_solve.iterations);
}
template <class R>
auto report_real(R& r) {
    return std::tie(r.t, r.dt, r.extrema.v_max, r.extrema.a_max, r.extrema.max_density_error, r.active_fraction,
                    r.divergence_solve.error, r.density_solve.error);
}

}  // namespace

namespace itsph::bindings {

py::dict checkpoint_to_dict(const World& w) {
    const WorldCheckpoint c = w.save_checkpoint();
    py::dict d;
    d["version"] = py::array_t<std::int64_t>(std::vector<py::ssize_t>{}, std::vector<std::int64_t>{WorldCheckpoint::kVersion}.data());
    auto scalar = [](auto x) { using T = decltype(x); return py::array_t<T>(std::vector<py::ssize_t>{}, &x); };
    d["time"] = scalar(c.time);
    d["stats_int"] = pack<std::uint64_t>(stats_int(c.stats));
    d["stats_real"] = pack<Real>(stats_real(c.stats));
    d["stats_stage_s"] = array_of(std::vector<double>(c.stats.stage_seconds.begin(), c.stats.stage_seconds.end()));
    d["report_int"] = pack<std::uint64_t>(report_int(c.report));
    d["report_real"] = pack<Real>(report_real(c.report));
    d["report_stage_s"] = array_of(std::vector<double>(c.report.stage_seconds.begin(), c.report.stage_seconds.end()));
    for (const NamedField& f : c.fields)  // every named array, as the engine lists them
        d[f.name.c_str()] = std::visit([&](const auto& a) -> py::object {
            using T = typename std::decay_t<decltype(a)>::value_type;
            if constexpr (!std::is_same_v<T, Vec3>)
                if (f.scalar) return scalar(a.at(0));
            return array_of(a);
        }, f.data);
    std::vector<Real> basis;
    std::vector<Vec3> origin, vel, ang, force, torque;
    for (const BulletBodyState& s : c.bodies) {
        basis.insert(basis.end(), s.basis.begin(), s.basis.end());
        origin.push_back(s.origin);
        vel.push_back(s.velocity);
        ang.push_back(s.angular_velocity);
        force.push_back(s.fluid_force);
        torque.push_back(s.fluid_torque);
    }
    d["body_basis"] = array_of(basis).reshape({static_cast<py::ssize_t>(c.bodies.size()), py::ssize_t(9)});
    d["body_origin"] = array_of(origin);
    d["body_velocity"] = array_of(vel);
    d["body_angular_velocity"] = array_of(ang);
    d["body_fluid_force"] = array_of(force);
    d["body_fluid_torque"] = array_of(torque);
    return d;
}

void checkpoint_from_dict(World& w, const py::dict& d) {
    const auto version = scalar_field<std::int64_t>(d, "version");
    if (version != WorldCheckpoint::kVersion)
        throw py::value_error("checkpoint field 'version' must be " + std::to_string(WorldCheckpoint::kVersion) +
                              " (this itsph), got " + std::to_string(version));
    WorldCheckpoint c;
    c.time = scalar_field<Real>(d, "time");
    unpack<std::uint64_t>(d, "stats_int", stats_int(c.stats));
    unpack<Real>(d, "stats_real", stats_real(c.stats));
    c.stats.stage_seconds = fixed_field<double, kStageCount>(d, "stats_stage_s");
    unpack<std::uint64_t>(d, "report_int", report_int(c.report));
    unpack<Real>(d, "report_real", report_real(c.report));
    c.report.stage_seconds = fixed_field<double, kStageCount>(d, "report_stage_s");
    // The fields this World expects, with their types, come from its own checkpoint.
    c.fields = w.save_checkpoint().fields;
    for (NamedField& f : c.fields)
        std::visit([&](auto& a) {
            using T = typename std::decay_t<decltype(a)>::value_type;
            if constexpr (std::is_same_v<T, Vec3>) a = vec3_field(d, f.name.c_str());
            else if (f.scalar) a = std::vector<T>{scalar_field<T>(d, f.name.c_str())};
            else a = vector_field<T>(d, f.name.c_str());
        }, f.data);
    auto basis = field<Real>(d, "body_basis", 2, 9);
    const std::vector<Vec3> origin = vec3_field(d, "body_origin"), vel = vec3_field(d, "body_velocity"),
                            ang = vec3_field(d, "body_angular_velocity"), force = vec3_field(d, "body_fluid_force"),
                            torque = vec3_field(d, "body_fluid_torque");
    const std::size_t nb = origin.size();
    for (auto [n, name] : {std::pair{static_cast<std::size_t>(basis.shape(0)), "body_basis"}, {vel.size(), "body_velocity"},
                           {ang.size(), "body_angular_velocity"}, {force.size(), "body_fluid_force"},
                           {torque.size(), "body_fluid_torque"}})
        if (n != nb)
            throw py::value_error(std::string("checkpoint field '") + name + "' must have as many rows as body_origin (" +
                                  std::to_string(nb) + "), got " + std::to_string(n));
    c.bodies.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) {
        for (int k = 0; k < 9; ++k) c.bodies[b].basis[k] = basis.at(static_cast<py::ssize_t>(b), k);
        c.bodies[b].origin = origin[b];
        c.bodies[b].velocity = vel[b];
        c.bodies[b].angular_velocity = ang[b];
        c.bodies[b].fluid_force = force[b];
        c.bodies[b].fluid_torque = torque[b];
    }
    w.restore_checkpoint(c);
}

}  // namespace itsph::bindings
