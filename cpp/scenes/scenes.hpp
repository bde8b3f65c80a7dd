// itsph — the built-in scenes, defined once and shared by the Python package,
// the tests and the itsph-bench executable.
//
// Each scene is given at a resolution: the particle radius follows from the wanted
// number of fluid particles (before solids remove any), r = (V_fluid/N)^(1/3)/2.
#pragma once

#include "core/params.hpp"
#include "scenes/probe_settings.hpp"
#include "scenes/scene_setup.hpp"

namespace itsph {

struct BuiltinScene {
    std::string name;        ///< as on the command line
    std::string description; ///< one line
    SimParams params;        ///< particle radius, speed of sound and the scene's own defaults filled in
    SceneSetup setup;        ///< geometry [m]
    Real end_time = 1;       ///< a sensible simulated duration [s]
    std::vector<ProbeSettings> probes;  ///< predefined probes (the experiment's gauges), may be empty
};

/// The names of the built-in scenes.
std::vector<std::string> builtin_scene_names();

/// The scene `name` with about `particles` fluid particles (0: its default resolution).
BuiltinScene builtin_scene(const std::string& name, std::size_t particles = 0);

/// c = 10 √(2 g H), H the highest fluid top above the container floor: the speed
/// of sound that keeps density variation near 1% for a column of height H.
Real default_speed_of_sound(const SceneSetup& setup, const Vec3& gravity);

/// Total volume of the fluid blocks [m^3].
Real fluid_volume(const SceneSetup& setup);

}  // namespace itsph
