// Bindings of the probes: ProbeSettings and ProbeSet.
#include <pybind11/stl.h>

#include "io/probes.hpp"
#include "world/world.hpp"
#include "arrays.hpp"

namespace py = pybind11;
using namespace itsph;
using itsph::bindings::to_vec3;
using itsph::bindings::to_vec3s;
using itsph::bindings::vec3_tuple;

namespace {

std::vector<Real> to_reals(const py::handle& obj, const char* field) {
    auto a = py::array_t<Real, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 1) throw py::value_error(std::string(field) + " must be a 1-D array of floats");
    return std::vector<Real>(a.data(), a.data() + a.shape(0));
}

py::array_t<Real> to_array(const std::vector<Real>& v) { return py::array_t<Real>(v.size(), v.data()); }

}  // namespace

void register_probes(py::module_& m) {
    py::class_<ProbeSettings>(m, "ProbeSettings", "One probe: kind (height, pressure, front), name and where (SI units)")
        .def(py::init<>())
        .def_readwrite("name", &ProbeSettings::name, "column name in probes.csv")
        .def_property(
            "kind", [](const ProbeSettings& s) { return probe_kind_name(s.kind); },
            [](ProbeSettings& s, const std::string& k) { s.kind = parse_probe_kind(k); }, "'height', 'pressure' or 'front'")
        .def_property(
            "position", [](const ProbeSettings& s) { return vec3_tuple(s.position); },
            [](ProbeSettings& s, py::handle v) { s.position = to_vec3(v, "position"); },
            "height: (x, ., z) of the vertical line; pressure: sensor point on the surface [m]")
        .def_readwrite("y_lo", &ProbeSettings::y_lo, "height: lower end of the line [m] (NaN: the domain's)")
        .def_readwrite("y_hi", &ProbeSettings::y_hi, "height: upper end of the line [m] (NaN: the domain's)")
        .def_property(
            "normal", [](const ProbeSettings& s) { return vec3_tuple(s.normal); },
            [](ProbeSettings& s, py::handle v) { s.normal = to_vec3(v, "normal"); },
            "pressure: outward normal of the surface, into the fluid")
        .def_readwrite("offset", &ProbeSettings::offset, "pressure: distance into the fluid [m] (NaN: r)")
        .def_readwrite("axis", &ProbeSettings::axis, "front: 0 (x), 1 (y), 2 (z)")
        .def_readwrite("direction", &ProbeSettings::direction, "front: +1 largest coordinate, -1 smallest")
        .def_readwrite("min_neighbors", &ProbeSettings::min_neighbors, "front: fluid neighbours within h to count");

    py::class_<ProbeSet>(m, "ProbeSet", "Probes validated against a world's domain; sample() reads its fluid state")
        .def(py::init<std::vector<ProbeSettings>, const World&>(), py::arg("probes"), py::arg("world"))
        .def(py::init<std::vector<ProbeSettings>, const Box&, Real>(), py::arg("probes"), py::arg("domain"),
             py::arg("particle_radius"))
        .def_property_readonly("probes", &ProbeSet::probes, "the probes with their defaults filled in (copies)")
        .def_property_readonly("names", [](const ProbeSet& s) {
            std::vector<std::string> n;
            for (const ProbeSettings& p : s.probes()) n.push_back(p.name);
            return n;
        })
        .def("line_samples", [](const ProbeSet& s, std::size_t k) { return to_array(s.line_samples(k)); }, py::arg("probe"),
             "sample heights of height probe k [m]")
        .def("sample", [](ProbeSet& s, const World& w) {
                 std::vector<Real> out;
                 {
                     py::gil_scoped_release release;
                     out = s.sample(w);
                 }
                 return to_array(out);
             },
             py::arg("world"), "one reading per probe of the world's current state")
        .def("sample_state", [](ProbeSet& s, py::handle x, py::handle rho, py::handle p, Real mass) {
                 return to_array(s.sample(to_vec3s(x, "positions"), to_reals(rho, "densities"), to_reals(p, "pressures"), mass));
             },
             py::arg("positions"), py::arg("densities"), py::arg("pressures"), py::arg("mass"),
             "one reading per probe of a given state (N, 3), (N,), (N,) and particle mass [kg]");
}
