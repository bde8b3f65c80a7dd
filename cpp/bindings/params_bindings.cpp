// Bindings of the settings: SimParams, Box, SceneSetup and the built-in scenes.
#include <pybind11/stl.h>

#include "core/params.hpp"
#include "scenes/scenes.hpp"
#include "world/settings.hpp"
#include "arrays.hpp"

namespace py = pybind11;
using namespace itsph;
using itsph::bindings::to_vec3;
using itsph::bindings::to_vec3s;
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
        .def("apply_pressure_solver_defaults",
             [](SimParams& p, const std::string& s) { apply_pressure_solver_defaults(p, parse_choice<PressureSolver>("pressure_solver", s)); },
             py::arg("pressure_solver"),
             "set the pressure solver and the settings it brings (dfsph: the weakly compressible model's own "
             "settings back to their defaults)")
        .def("apply_density_model_defaults", [](SimParams& p) { apply_density_model_defaults(p); },
             "set lambda_c to the default of the scheme under the density model (individual schemes: 0 under "
             "summation, 0.2 under continuity; others 0.2)")
        .def_property_readonly("spacing", &SimParams::spacing, "d = 2r [m]")
        .def_property_readonly("support", &SimParams::support, "h = support_factor · 2r [m]")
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

    py::class_<MeshShape, std::shared_ptr<MeshShape>>(
        m, "MeshShape",
        "A closed triangle mesh in its body frame (centre of mass at 0, principal axes), read and measured by "
        "itsph.mesh; immutable")
        .def(py::init([](const std::string& file, py::handle vertices, py::handle triangles, Real volume,
                         py::handle inertia_per_density, const std::vector<py::handle>& pieces,
                         const std::vector<py::handle>& planes, py::handle surface) {
                 auto s = std::make_shared<MeshShape>();
                 s->file = file;
                 s->vertices = to_vec3s(vertices, "vertices");
                 auto t = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
                 if (!t || t.ndim() != 2 || t.shape(1) != 3) throw py::value_error("triangles must have shape (F, 3)");
                 auto r = t.unchecked<2>();
                 for (py::ssize_t f = 0; f < t.shape(0); ++f) {
                     std::array<Index, 3> tri;
                     for (int c = 0; c < 3; ++c) {
                         if (r(f, c) < 0 || r(f, c) >= static_cast<std::int64_t>(s->vertices.size()))
                             throw py::value_error("triangles[" + std::to_string(f) + "] = " + std::to_string(r(f, c)) +
                                                   " is not a vertex index (" + std::to_string(s->vertices.size()) +
                                                   " vertices)");
                         tri[c] = static_cast<Index>(r(f, c));
                     }
                     s->triangles.push_back(tri);
                 }
                 s->volume = volume;
                 s->inertia_per_density = to_vec3(inertia_per_density, "inertia_per_density");
                 for (const py::handle& p : pieces) s->pieces.push_back(to_vec3s(p, "pieces"));
                 for (const py::handle& p : planes) {
                     auto a = py::array_t<Real, py::array::c_style | py::array::forcecast>::ensure(p);
                     if (!a || a.ndim() != 2 || a.shape(1) != 4) throw py::value_error("planes must be (P, 4) arrays (n, d)");
                     std::vector<Eigen::Vector4d> rows;
                     for (py::ssize_t i = 0; i < a.shape(0); ++i)
                         rows.emplace_back(a.at(i, 0), a.at(i, 1), a.at(i, 2), a.at(i, 3));
                     s->planes.push_back(std::move(rows));
                 }
                 s->surface = to_vec3s(surface, "surface");
                 return s;
             }),
             py::arg("file"), py::arg("vertices"), py::arg("triangles"), py::arg("volume"),
             py::arg("inertia_per_density"), py::arg("pieces"), py::arg("planes"), py::arg("surface"))
        .def_readonly("file", &MeshShape::file)
        .def_readonly("volume", &MeshShape::volume, "[m^3]")
        .def_property_readonly("vertices", [](const MeshShape& s) {
            py::array_t<Real> out({static_cast<py::ssize_t>(s.vertices.size()), py::ssize_t(3)});
            for (std::size_t i = 0; i < s.vertices.size(); ++i)
                for (int c = 0; c < 3; ++c) out.mutable_at(i, c) = s.vertices[i][c];
            return out;
        }, "(V, 3) body frame [m] (a copy)")
        .def_property_readonly("triangles", [](const MeshShape& s) {
            py::array_t<std::int64_t> out({static_cast<py::ssize_t>(s.triangles.size()), py::ssize_t(3)});
            for (std::size_t i = 0; i < s.triangles.size(); ++i)
                for (int c = 0; c < 3; ++c) out.mutable_at(i, c) = s.triangles[i][c];
            return out;
        }, "(F, 3) vertex indices (a copy)")
        .def_property_readonly("surface_count", [](const MeshShape& s) { return s.surface.size(); },
                               "number of boundary particles")
        .def_property_readonly("piece_count", [](const MeshShape& s) { return s.pieces.size(); },
                               "number of convex pieces (Bullet and the guard)")
        .def("winding_numbers", [](const MeshShape& s, py::handle points) {
            const std::vector<Vec3> p = to_vec3s(points, "points");
            std::vector<Real> out(p.size());
            for (std::size_t i = 0; i < p.size(); ++i) out[i] = s.winding_number(p[i]);
            return out;
        }, py::arg("points"), "generalised winding number of each body-frame point (1 inside, 0 outside)")
        .def("distances", [](const MeshShape& s, py::handle points) {
            const std::vector<Vec3> p = to_vec3s(points, "points");
            std::vector<Real> out(p.size());
            for (std::size_t i = 0; i < p.size(); ++i) out[i] = s.distance(p[i]);
            return out;
        }, py::arg("points"), "distance of each body-frame point from the nearest triangle [m]");

    py::class_<RigidBodySettings>(m, "RigidBodySettings", "A dynamic box, or a mesh body (dynamic or static), coupled to the fluid through Bullet; SI units")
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
        .def_property(
            "mesh", [](const RigidBodySettings& b) { return std::const_pointer_cast<MeshShape>(b.mesh); },
            [](RigidBodySettings& b, std::shared_ptr<MeshShape> m) { b.mesh = std::move(m); },
            "the body's triangle mesh (MeshShape), None for a box")
        .def_property(
            "box_centre", [](const RigidBodySettings& b) { return vec3_tuple(b.box_centre); },
            [](RigidBodySettings& b, py::handle v) { b.box_centre = to_vec3(v, "box_centre"); },
            "centre of the bounding box `size` in the body frame [m] (0 for a box)")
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
