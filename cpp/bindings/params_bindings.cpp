// Bindings of the settings: SimParams, Box, SceneSetup and the built-in scenes.
#include <pybind11/stl.h>

#include "core/params.hpp"
#include "scenes/scenes.hpp"
#include "arrays.hpp"

namespace py = pybind11;
using namespace itsph;
using itsph::bindings::to_vec3;
using itsph::bindings::vec3_tuple;

namespace {

/// The Python value of field `member` of `p`: float, int, bool, (x, y, z) or the chosen value's name.
py::object field_value(const SimParams& p, const ParamMember& member) {
    return std::visit(Overloaded{[&](Real SimParams::*m) -> py::object { return py::float_(p.*m); },
                                 [&](int SimParams::*m) -> py::object { return py::int_(p.*m); },
                                 [&](bool SimParams::*m) -> py::object { return py::bool_(p.*m); },
                                 [&](Vec3 SimParams::*m) -> py::object { return vec3_tuple(p.*m); },
                                 [&](auto m) -> py::object { return py::str(choice_name(p.*m)); }},
                      member);
}

/// One property per row of parameter_table(), typed by its member.
void def_parameter(py::class_<SimParams>& cls, const ParamInfo& info) {
    std::string doc = info.doc;
    if (*info.unit) doc += std::string(" [") + info.unit + "]";
    std::visit(Overloaded{[&](Real SimParams::*m) {
                              cls.def_property(
                                  info.name, [m](const SimParams& p) { return p.*m; },
                                  [m](SimParams& p, Real v) { p.*m = v; }, doc.c_str());
                          },
                          [&](int SimParams::*m) {
                              cls.def_property(
                                  info.name, [m](const SimParams& p) { return p.*m; },
                                  [m](SimParams& p, int v) { p.*m = v; }, doc.c_str());
                          },
                          [&](bool SimParams::*m) {
                              cls.def_property(
                                  info.name, [m](const SimParams& p) { return p.*m; },
                                  [m](SimParams& p, bool v) { p.*m = v; }, doc.c_str());
                          },
                          [&](Vec3 SimParams::*m) {
                              const char* name = info.name;
                              cls.def_property(
                                  info.name, [m](const SimParams& p) { return vec3_tuple(p.*m); },
                                  [m, name](SimParams& p, py::handle v) { p.*m = to_vec3(v, name); }, doc.c_str());
                          },
                          [&](auto m) {  // a choice: its value's name
                              using E = typename MemberType<decltype(m)>::type;
                              const char* name = info.name;
                              cls.def_property(
                                  info.name, [m](const SimParams& p) { return choice_name(p.*m); },
                                  [m, name](SimParams& p, const std::string& s) { p.*m = parse_choice<E>(name, s); },
                                  doc.c_str());
                          }},
               info.member);
}

/// parameter_table() as Python dicts; `default` from a default-constructed SimParams.
py::list parameter_dicts() {
    const SimParams defaults;
    py::list rows;
    for (const ParamInfo& info : parameter_table()) {
        py::dict row;
        row["name"] = info.name;
        row["type"] = info.type();
        row["default"] = field_value(defaults, info.member);
        row["unit"] = info.unit;
        row["rule"] = info.rule_text();
        row["doc"] = info.doc;
        const bool numeric = std::holds_alternative<Real SimParams::*>(info.member) ||
                             std::holds_alternative<int SimParams::*>(info.member) ||
                             std::holds_alternative<Vec3 SimParams::*>(info.member);
        auto bound = [&](Real b) -> py::object { return numeric && std::isfinite(b) ? py::object(py::float_(b)) : py::none(); };
        row["min"] = bound(info.rule.min);
        row["max"] = bound(info.rule.max);
        row["min_inclusive"] = info.rule.min_inclusive;
        row["max_inclusive"] = info.rule.max_inclusive;
        row["finite"] = numeric && info.rule.finite;
        const std::vector<std::string> choices = info.choices();
        row["choices"] = choices.empty() ? py::object(py::none()) : py::object(py::cast(choices));
        rows.append(row);
    }
    return rows;
}

}  // namespace

void register_params(py::module_& m) {
    py::class_<SimParams> params(m, "SimParams",
                                 "Simulation settings; SI units. Each property's doc, unit and valid range: "
                                 "itsph.PARAMETERS, _core.parameter_table().");
    params.def(py::init<>());
    for (const ParamInfo& info : parameter_table()) def_parameter(params, info);
    params
        .def("apply_scheme_defaults", [](SimParams& p, const std::string& s) { apply_scheme_defaults(p, parse_scheme(s)); },
             py::arg("scheme"), "set the scheme and its step-size defaults (lambda_v, lambda_f, lambda_c)")
        .def_property_readonly("spacing", &SimParams::spacing, "d = 2r [m]")
        .def_property_readonly("support", &SimParams::support, "h = 4r [m]")
        .def("validate", [](const SimParams& p) { validate(p); },
             "raise ValueError naming the first field out of its rule, its value and the rule");

    m.def("parameter_table", &parameter_dicts,
          "every SimParams field once, in declaration order: dicts with name, type ('float', 'int', 'bool', 'vec3', "
          "'choice'), default (of SimParams(); lambda_v/f/c: the global scheme's), unit, rule (text), doc, and the "
          "rule as data: min, max (None: unbounded), min_inclusive, max_inclusive, finite, choices (the names of a choice's values)");

    py::class_<Box>(m, "Box", "Axis-aligned box [lo, hi] in metres")
        .def(py::init([](py::handle lo, py::handle hi) { return Box{to_vec3(lo, "lo"), to_vec3(hi, "hi")}; }),
             py::arg("lo"), py::arg("hi"))
        .def_property_readonly("lo", [](const Box& b) { return vec3_tuple(b.lo); })
        .def_property_readonly("hi", [](const Box& b) { return vec3_tuple(b.hi); })
        .def("__repr__", [](const Box& b) {
            return "Box(lo=" + py::repr(vec3_tuple(b.lo)).cast<std::string>() +
                   ", hi=" + py::repr(vec3_tuple(b.hi)).cast<std::string>() + ")";
        });

    py::class_<RigidBodySettings>(m, "RigidBodySettings", "A dynamic box coupled to the fluid through Bullet; SI units")
        .def(py::init<>())
        .def_property(
            "size", [](const RigidBodySettings& b) { return vec3_tuple(b.size); },
            [](RigidBodySettings& b, py::handle v) { b.size = to_vec3(v, "size"); }, "edge lengths [m]")
        .def_readwrite("density", &RigidBodySettings::density, "[kg/m^3]")
        .def_property(
            "position", [](const RigidBodySettings& b) { return vec3_tuple(b.position); },
            [](RigidBodySettings& b, py::handle v) { b.position = to_vec3(v, "position"); }, "centre of mass [m]")
        .def_property(
            "orientation",
            [](const RigidBodySettings& b) {
                return py::make_tuple(b.orientation.w(), b.orientation.x(), b.orientation.y(), b.orientation.z());
            },
            [](RigidBodySettings& b, py::handle v) {
                std::vector<Real> q;
                try {
                    q = v.cast<std::vector<Real>>();
                } catch (const py::cast_error&) {
                }
                if (q.size() != 4) throw py::value_error("orientation must be a quaternion (w, x, y, z), got " + py::repr(v).cast<std::string>());
                b.orientation = Eigen::Quaternion<Real>(q[0], q[1], q[2], q[3]);
            },
            "unit quaternion (w, x, y, z), body to world")
        .def_property(
            "velocity", [](const RigidBodySettings& b) { return vec3_tuple(b.velocity); },
            [](RigidBodySettings& b, py::handle v) { b.velocity = to_vec3(v, "velocity"); }, "[m/s]")
        .def_property(
            "angular_velocity", [](const RigidBodySettings& b) { return vec3_tuple(b.angular_velocity); },
            [](RigidBodySettings& b, py::handle v) { b.angular_velocity = to_vec3(v, "angular_velocity"); }, "[rad/s]")
        .def_readwrite("friction", &RigidBodySettings::friction)
        .def_readwrite("restitution", &RigidBodySettings::restitution)
        .def_property_readonly("mass", &RigidBodySettings::mass, "[kg]");

    py::class_<SceneSetup>(m, "SceneSetup", "Scene geometry: container, fluid blocks, obstacles, rigid bodies")
        .def(py::init<>())
        .def_readwrite("bodies", &SceneSetup::bodies)
        .def_readwrite("container", &SceneSetup::container)
        .def_readwrite("open_top", &SceneSetup::open_top)
        .def_readwrite("fluid_blocks", &SceneSetup::fluid_blocks)
        .def_readwrite("obstacles", &SceneSetup::obstacles);

    py::class_<BuiltinScene>(m, "BuiltinScene")
        .def_readonly("name", &BuiltinScene::name)
        .def_readonly("description", &BuiltinScene::description)
        .def_readonly("params", &BuiltinScene::params)
        .def_readonly("setup", &BuiltinScene::setup)
        .def_readonly("end_time", &BuiltinScene::end_time)
        .def_readonly("probes", &BuiltinScene::probes);

    m.def("check_scene", &check_scene, py::arg("setup"),
          "ValueError naming the field, or both objects, when a field of the scene is bad or solids overlap "
          "(what World's constructor checks, without sampling any particle)");
    m.def("builtin_scene_names", &builtin_scene_names);
    m.def("builtin_scene", &builtin_scene, py::arg("name"), py::arg("particles") = 0);
    m.def("default_speed_of_sound", [](const SceneSetup& s, py::handle g) { return default_speed_of_sound(s, to_vec3(g, "gravity")); },
          py::arg("setup"), py::arg("gravity"));
}
