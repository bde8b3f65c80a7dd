// Bindings of the World: stepping, state views, reports.
#include <pybind11/stl.h>

#include <type_traits>

#include "stepping/individual_binned_scheme.hpp"
#include "stepping/individual_scheme.hpp"
#include "world/world.hpp"
#include "arrays.hpp"

namespace py = pybind11;
using namespace itsph;
using namespace itsph::bindings;

namespace {

py::dict stage_dict(const StageSeconds& s) {
    py::dict d;
    for (int k = 0; k < kStageCount; ++k) d[stage_name(static_cast<Stage>(k))] = s[k];
    return d;
}

py::dict report_dict(const StepReport& r) {
    py::dict d;
    d["step"] = r.step;
    d["t"] = r.t;
    d["dt"] = r.dt;
    d["v_max"] = r.extrema.v_max;
    d["a_max"] = r.extrema.a_max;
    d["max_density_error"] = r.extrema.max_density_error;
    d["boundary_corrections"] = r.boundary_corrections;
    d["escaped"] = r.escaped;
    d["active"] = r.active;
    d["active_fraction"] = r.active_fraction;
    d["divergence_iterations"] = r.divergence_solve.iterations;
    d["divergence_error"] = r.divergence_solve.error;
    d["density_iterations"] = r.density_solve.iterations;
    d["density_error"] = r.density_solve.error;
    d["stage_s"] = stage_dict(r.stage_seconds);
    return d;
}

py::tuple csr(const NeighborList& n) {
    return py::make_tuple(py::array_t<Index>(n.offsets.size(), n.offsets.data()),
                          py::array_t<Index>(n.indices.size(), n.indices.data()));
}

/// The individual schemes' per-particle state (null under the global schemes).
const IndividualState* individual_state(const World& w) {
    const auto* s = dynamic_cast<const IndividualScheme*>(&w.scheme());
    return s ? &s->state() : nullptr;
}

/// The binned scheme's bins (null under the other schemes).
const BinState* bin_state(const World& w) {
    const auto* s = dynamic_cast<const IndividualBinnedScheme*>(&w.scheme());
    return s ? &s->bins() : nullptr;
}

/// A read-only view of one array of the individual schemes' state (empty under the others).
template <class T>
py::array individual_view(py::object self, std::vector<T> IndividualState::*field) {
    const IndividualState* s = individual_state(self.cast<World&>());
    static std::vector<T> none;
    return scalar_view(s ? const_cast<std::vector<T>&>(s->*field) : none, self, false);
}

template <class T>
py::array bin_view(py::object self, std::vector<T> BinState::*field) {
    const BinState* s = bin_state(self.cast<World&>());
    static std::vector<T> none;
    return scalar_view(s ? const_cast<std::vector<T>&>(s->*field) : none, self, false);
}

/// The arrays of state `s` that the fluid frames write, as read-only views kept alive by `self`.
template <class State>
void add_frame_fields(py::dict& out, const State* s, py::object self) {
    if (!s) return;
    State::for_each_field(*s, [&](const FieldInfo& info, const auto& array) {
        if (!info.output) return;
        auto& data = const_cast<std::decay_t<decltype(array)>&>(array);
        if constexpr (std::is_same_v<typename std::decay_t<decltype(array)>::value_type, Vec3>)
            out[info.output] = vec3_view(data, self, false);
        else
            out[info.output] = scalar_view(data, self, false);
    });
}

}  // namespace

namespace itsph::bindings {
py::dict checkpoint_to_dict(const World& w);             // checkpoint_bindings.cpp
void checkpoint_from_dict(World& w, const py::dict& d);  // checkpoint_bindings.cpp
}  // namespace itsph::bindings

void register_world(py::module_& m) {
    py::register_exception<BlowUpError>(m, "BlowUpError", PyExc_RuntimeError);

    py::class_<World>(m, "World", "A running simulation: fluid, solids, neighbour search and clock")
        .def(py::init<const SimParams&, const SceneSetup&>(), py::arg("params"), py::arg("setup"))
        .def(py::init([](const SimParams& p, const Box& domain, py::handle x, py::handle v, py::handle xb) {
                 return std::make_unique<World>(p, domain, to_vec3s(x, "positions"), to_vec3s(v, "velocities"),
                                                to_vec3s(xb, "boundary_positions"));
             }),
             py::arg("params"), py::arg("domain"), py::arg("positions"), py::arg("velocities"),
             py::arg("boundary_positions"))
        .def("step", &World::step, py::arg("max_dt") = std::numeric_limits<Real>::infinity(),
             py::call_guard<py::gil_scoped_release>())
        .def("advance_to", [](World& w, Real until, int check_signals_every) {
                 // The engine runs without the GIL; every `check_signals_every` steps it takes
                 // the GIL back to run Python's signal handlers. One that raises (Ctrl-C, or
                 // the CLI's SIGTERM handler) ends the run after the last completed step, and
                 // its exception is raised here with the World in a consistent state.
                 if (check_signals_every < 1)
                     throw py::value_error("check_signals_every must be >= 1 [steps], got " + std::to_string(check_signals_every));
                 bool raised = false;
                 {
                     py::gil_scoped_release release;
                     w.advance_to(until, [&] {
                         py::gil_scoped_acquire gil;
                         raised = PyErr_CheckSignals() != 0;
                         return raised;
                     }, check_signals_every);
                 }
                 if (raised) throw py::error_already_set();
             },
             py::arg("until"), py::arg("check_signals_every") = 50,
             "step to time `until` [s]; Python signal handlers run every `check_signals_every` steps, and an "
             "exception they raise stops the run after the last completed step")
        .def("take_body_log", [](World& w) {
                 std::vector<Real> rows = w.take_body_log();
                 const py::ssize_t n = static_cast<py::ssize_t>(rows.size() / kBodyLogColumns);
                 py::array_t<Real> out({n, static_cast<py::ssize_t>(kBodyLogColumns)});
                 if (!rows.empty()) std::copy(rows.begin(), rows.end(), out.mutable_data());
                 return out;
             },
             "(rows, 22) per-body rows recorded since the last take, one per body per step (columns: "
             "body_log_columns); empty without bodies")
        .def_property("recording_body_log", &World::recording_body_log, &World::set_recording_body_log,
                      "record one row per body per step for take_body_log (default on; only with bodies)")
        .def_property_readonly_static("body_log_columns", [](py::object) {
            return std::vector<std::string>(kBodyLogNames, kBodyLogNames + kBodyLogColumns);
        })
        .def_property_readonly("contact_points", [](const World& w) {
            return w.rigid_bodies() ? w.rigid_bodies()->contact_points() : std::size_t(0);
        }, "contact points in Bullet's persistent manifolds now (0 without bodies)")
        .def("save_checkpoint", &checkpoint_to_dict,
             "the complete dynamic state as a dict of NumPy arrays (copies), for np.savez")
        .def("restore_checkpoint", &checkpoint_from_dict, py::arg("state"),
             "restore a state from save_checkpoint (of a World built from the same params and scene); "
             "ValueError naming the first bad field, leaving the World unchanged")
        .def("build_grid", &World::build_grid)
        .def("find_neighbors", [](World& w) { w.find_neighbors(nullptr); })
        .def("compute_density_pressure", [](World& w) { w.compute_density_pressure(nullptr); })
        .def("compute_accelerations", [](World& w) { w.compute_accelerations(nullptr); })
        .def("compute_density_rates", [](World& w) {
                 std::vector<Real> drho;
                 w.compute_density_rates(nullptr, drho);
                 return py::array_t<Real>(static_cast<py::ssize_t>(drho.size()), drho.data());
             },
             "dρ/dt of every particle (Eq. 1 and the density diffusion of the continuity model) from the "
             "current positions, velocities and densities, returned as a new (N,) array [kg/m^3/s]")
        .def("reorder", &World::reorder)
        .def_property_readonly("params", &World::params)
        .def_property_readonly("time", &World::time)
        .def_property_readonly("step_count", &World::step_count)
        .def_property_readonly("list_builds", &World::list_builds,
                               "neighbour lists built from the grid so far: every step without neighbor_skin, "
                               "with it the Verlet candidate rebuilds")
        .def_property_readonly("mass", [](const World& w) { return w.constants().mass; }, "fluid particle mass [kg]")
        .def_property_readonly("total_mass", &World::total_mass,
                               "mass of the fluid particles in the simulation now; escaped ones (outflow = 'remove') "
                               "took theirs with them [kg]")
        .def_property_readonly("created_count", &World::created_count,
                               "fluid particles the world was built with (ids 0 .. created_count - 1)")
        .def_property_readonly("domain", [](const World& w) { return w.domain(); })
        .def_property_readonly("fluid_count", [](const World& w) { return w.fluid().size(); })
        .def_property_readonly("boundary_count", [](const World& w) { return w.boundary().size(); })
        .def_property_readonly("positions", [](py::object self) { return vec3_view(self.cast<World&>().fluid().x, self, true); })
        .def_property_readonly("velocities", [](py::object self) { return vec3_view(self.cast<World&>().fluid().v, self, true); })
        .def_property_readonly("dfsph_pressures", [](py::object self) {
            const DfsphSolver* s = self.cast<World&>().dfsph();
            static std::vector<Real> none;
            return scalar_view(s ? const_cast<std::vector<Real>&>(s->pressure()) : none, self, false);
        }, "pressure_solver = dfsph: p of the last density solve, the next one's warm start [Pa], (N,) (empty under wcsph)")
        .def_property_readonly("dfsph_divergence_pressures", [](py::object self) {
            const DfsphSolver* s = self.cast<World&>().dfsph();
            static std::vector<Real> none;
            return scalar_view(s ? const_cast<std::vector<Real>&>(s->divergence_pressure()) : none, self, false);
        }, "pressure_solver = dfsph: P = p dt of the last divergence solve, the next one's warm start [Pa s], (N,) "
           "(empty under wcsph)")
        .def_property_readonly("accelerations", [](py::object self) { return vec3_view(self.cast<World&>().fluid().a, self, false); })
        .def_property_readonly("densities", [](py::object self) { return scalar_view(self.cast<World&>().fluid().rho, self, false); })
        .def_property_readonly("pressures", [](py::object self) { return scalar_view(self.cast<World&>().fluid().p, self, false); })
        .def_property_readonly("active", [](py::object self) { return individual_view(self, &IndividualState::active); },
                               "(N,) 1 where the particle was updated in the last step (individual scheme; empty otherwise)")
        .def_property_readonly("individual_dt", [](py::object self) { return individual_view(self, &IndividualState::individual_dt); },
                               "(N,) Δt_i [s] (individual scheme; empty otherwise)")
        .def_property_readonly("bins", [](py::object self) { return bin_view(self, &BinState::bin); },
                               "(N,) step level b: Δt_i = dt_max / 2^b (individual-binned scheme; empty otherwise)")
        .def_property_readonly("due_ticks", [](py::object self) { return bin_view(self, &BinState::due_tick); },
                               "(N,) tick of the next update, in ticks of dt_max / 2^40 (individual-binned scheme; empty otherwise)")
        .def_property_readonly("condition_dt", [](py::object self) { return individual_view(self, &IndividualState::condition_dt); },
                               "(N,) Δt'_i [s] (individual scheme; empty otherwise)")
        .def_property_readonly("density_rate", [](py::object self) { return individual_view(self, &IndividualState::drho_last); },
                               "(N,) dρ/dt at each particle's last update [kg/m^3/s] (individual scheme; empty otherwise)")
        .def_property_readonly("t_last", [](py::object self) { return individual_view(self, &IndividualState::t_last); },
                               "(N,) time of each particle's last update [s] (individual scheme; empty otherwise)")
        .def_property_readonly("rho_last", [](py::object self) { return individual_view(self, &IndividualState::rho_last); },
                               "(N,) density at each particle's last update [kg/m^3] (individual scheme; empty otherwise)")
        .def("frame_fields", [](py::object self) {
                 const World& w = self.cast<const World&>();
                 py::dict out;
                 add_frame_fields(out, &w.fluid(), self);
                 add_frame_fields(out, individual_state(w), self);
                 add_frame_fields(out, bin_state(w), self);
                 return out;
             },
             "the per-particle arrays the fluid frames write, by point-data name (read-only views, in the "
             "engine's field order: the fluid's, then the scheme's)")
        .def_property_readonly("ids", [](py::object self) { return scalar_view(self.cast<World&>().fluid().id, self, false); })
        .def_property_readonly("boundary_positions", [](py::object self) {
            return vec3_view(const_cast<std::vector<Vec3>&>(self.cast<World&>().boundary().x), self, false);
        })
        .def_property_readonly("boundary_velocities", [](py::object self) {
            return vec3_view(const_cast<std::vector<Vec3>&>(self.cast<World&>().boundary().v), self, false);
        })
        .def_property_readonly("boundary_psi", [](py::object self) {
            return scalar_view(const_cast<std::vector<Real>&>(self.cast<World&>().boundary().psi), self, false);
        }, "(B,) Psi_b = gamma_b rho0 V_b [kg]")
        .def_property_readonly("boundary_body", [](const World& w) {
            const BoundarySet& b = w.boundary();
            py::array_t<std::int64_t> out(static_cast<py::ssize_t>(b.size()));
            auto o = out.mutable_unchecked<1>();
            for (std::size_t k = 0; k < b.size(); ++k) o(k) = k < b.static_count ? std::int64_t(-1) : static_cast<std::int64_t>(b.body[k - b.static_count]);
            return out;
        }, "(B,) body index of each boundary particle, -1 for static solids (a copy)")
        .def_property_readonly("boundary_forces", [](py::object self) {
            return vec3_view(const_cast<std::vector<Vec3>&>(self.cast<World&>().boundary().force), self, false);
        }, "(dynamic particles, 3) force of the fluid on each particle of a body, Eq. 12 [N]")
        .def_property_readonly("bodies", [](const World& w) {
            py::list out;
            const BulletWorld* c = w.rigid_bodies();
            for (std::size_t b = 0; c && b < c->size(); ++b) {
                const RigidBodyState& s = c->state(b);
                py::dict d;
                d["position"] = vec3_tuple(s.position);
                d["orientation"] = py::make_tuple(s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z());
                d["velocity"] = vec3_tuple(s.velocity);
                d["angular_velocity"] = vec3_tuple(s.angular_velocity);
                d["fluid_force"] = vec3_tuple(s.fluid_force);
                d["fluid_torque"] = vec3_tuple(s.fluid_torque);
                d["mass"] = c->settings(b).mass();
                d["size"] = vec3_tuple(c->settings(b).size);
                out.append(d);
            }
            return out;
        }, "state of each rigid body after the last step: pose, velocities, fluid force and torque (SI)")
        .def_property_readonly("has_bullet_world", [](const World& w) { return w.rigid_bodies() != nullptr; })
        .def("compute_body_pressures", &World::compute_body_pressures,
             "with extrapolate_body_pressure, p_k of every body particle, and with wall_pressure = extrapolated, of "
             "every static one (after find_neighbors, before the accelerations)")
        .def_property_readonly("wall_pressures", [](py::object self) {
            return scalar_view(const_cast<std::vector<Real>&>(self.cast<World&>().boundary().wall_pressure), self, false);
        }, "(static particles,) p_k of each static boundary particle with wall_pressure = extrapolated (empty otherwise) [Pa]")
        .def_property_readonly("boundary_pressures", [](py::object self) {
            return scalar_view(const_cast<std::vector<Real>&>(self.cast<World&>().boundary().pressure), self, false);
        }, "(dynamic particles,) p_k of each particle of a body, extrapolated from the fluid around it [Pa]")
        .def("compute_body_forces", &World::compute_body_forces)
        .def_property_readonly("boundary_volumes", [](py::object self) {
            return scalar_view(const_cast<std::vector<Real>&>(self.cast<World&>().boundary().volume), self, false);
        })
        .def("fluid_neighbors", [](const World& w) { return csr(w.fluid_neighbors()); },
             "CSR (offsets, indices) of the fluid neighbours of every fluid particle (itself included)")
        .def("boundary_neighbors", [](const World& w) { return csr(w.boundary_neighbors()); },
             "CSR (offsets, indices) of the boundary neighbours of every fluid particle")
        .def_property_readonly("last_report", [](const World& w) { return report_dict(w.last_report()); })
        .def_property_readonly("stats", [](const World& w) {
            const RunStats& s = w.stats();
            py::dict d;
            d["steps"] = s.steps;
            d["sim_time"] = s.sim_time;
            d["avg_dt"] = s.avg_dt();
            d["max_density_error"] = s.max_density_error;
            d["boundary_corrections"] = s.boundary_corrections;
            d["escaped"] = s.escaped;
            d["escaped_energy"] = s.escaped_energy;
            d["evaluations"] = s.evaluations;
            d["avg_active_fraction"] = s.avg_active_fraction();
            d["divergence_iterations"] = s.divergence_iterations;
            d["density_iterations"] = s.density_iterations;
            d["wall_s"] = s.wall_seconds();
            d["stage_s"] = stage_dict(s.stage_seconds);
            return d;
        });
}
