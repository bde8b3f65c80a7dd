// Bindings of the settings: SimParams, Box, SceneSetup and the built-in scenes.
#include <pybind11/stl.h>

#include "core/params.hpp"
#include "scenes/scenes.hpp"
#include "arrays.hpp"

namespace py = pybind11;
using namespace itsph;
using itsph::bindings::to_vec3;
using itsph::bindings::vec3_tuple;

void register_params(py::module_& m) {
    py::class_<SimParams>(m, "SimParams", "Simulation settings; SI units. See itsph.SimParams for the documented defaults.")
        .def(py::init<>())
        .def_readwrite("particle_radius", &SimParams::particle_radius, "r [m]; spacing d = 2r, support h = 4r")
        .def_readwrite("rest_density", &SimParams::rest_density, "rho0 [kg/m^3]")
        .def_readwrite("speed_of_sound", &SimParams::speed_of_sound, "c [m/s]")
        .def_readwrite("gamma", &SimParams::gamma, "Tait exponent [-]")
        .def_readwrite("viscosity", &SimParams::viscosity, "artificial viscosity alpha [-]")
        .def_readwrite("boundary_friction", &SimParams::boundary_friction, "boundary friction sigma, Eq. 11 [-]")
        .def_readwrite("boundary_volume_factor", &SimParams::boundary_volume_factor, "gamma_b in Psi_b = gamma_b rho0 V_b [-]")
        .def_readwrite("body_layer_depth", &SimParams::body_layer_depth,
                       "depth of a rigid body's boundary-particle layer behind its surface, in particle radii [-]")
        .def_readwrite("extrapolate_body_pressure", &SimParams::extrapolate_body_pressure,
                       "body particles carry the pressure extrapolated from the fluid (Adami et al. 2012), not the mirrored p_i")
        .def_readwrite("clamp_negative_pressure", &SimParams::clamp_negative_pressure)
        .def_readwrite("adhesion", &SimParams::adhesion, "k of Eq. 10 for p < 0, in [0, 2]")
        .def_property(
            "gravity", [](const SimParams& p) { return vec3_tuple(p.gravity); },
            [](SimParams& p, py::handle g) { p.gravity = to_vec3(g, "gravity"); }, "g [m/s^2]")
        .def_property(
            "scheme", [](const SimParams& p) { return scheme_name(p.scheme); },
            [](SimParams& p, const std::string& s) { p.scheme = parse_scheme(s); }, "'constant', 'global', 'individual' or 'individual-binned'")
        .def_readwrite("dt_fixed", &SimParams::dt_fixed, "constant scheme step [s]")
        .def_readwrite("dt_max", &SimParams::dt_max, "largest adaptive step [s]")
        .def_readwrite("lambda_v", &SimParams::lambda_v)
        .def_readwrite("lambda_f", &SimParams::lambda_f)
        .def_readwrite("lambda_c", &SimParams::lambda_c, "acoustic factor; 0 switches the term off")
        .def_readwrite("reorder_every", &SimParams::reorder_every)
        .def_readwrite("force_all_active", &SimParams::force_all_active, "individual scheme: every particle active (tests)")
        .def("apply_scheme_defaults", [](SimParams& p, const std::string& s) { apply_scheme_defaults(p, parse_scheme(s)); },
             py::arg("scheme"), "set the scheme and its step-size defaults (lambda_v, lambda_f, lambda_c)")
        .def_property_readonly("spacing", &SimParams::spacing)
        .def_property_readonly("support", &SimParams::support)
        .def("validate", [](const SimParams& p) { validate(p); });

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

    m.def("builtin_scene_names", &builtin_scene_names);
    m.def("builtin_scene", &builtin_scene, py::arg("name"), py::arg("particles") = 0);
    m.def("default_speed_of_sound", [](const SceneSetup& s, py::handle g) { return default_speed_of_sound(s, to_vec3(g, "gravity")); },
          py::arg("setup"), py::arg("gravity"));
}
