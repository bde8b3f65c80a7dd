// itsph-bench — runs a built-in scene and reports speed as one line of JSON.
//
//   itsph-bench --scene dam-break --particles 30000 --scheme global --until 0.5
//
// Progress goes to stderr; the last line on stdout is the JSON record. Threads
// follow OMP_NUM_THREADS.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "neighbors/distance_filter.hpp"
#include "scenes/scenes.hpp"
#include "world/settings.hpp"
#include "world/world.hpp"

using namespace itsph;

namespace {

void usage(std::ostream& out) {
    out << "usage: itsph-bench [--scene NAME] [--particles N] [--scheme constant|global|individual|individual-binned] [--until T]\n"
           "                   [--dt SECONDS] [--skin R] [--set NAME=VALUE ...] [--without-obstacles] [--quiet]\n\n"
           "Runs a built-in scene and prints one line of JSON with timings on stdout.\n\n"
           "  --scene NAME      built-in scene (default dam-break):";
    for (const std::string& n : builtin_scene_names()) out << " " << n;
    out << "\n"
           "  --particles N     about N fluid particles (default: the scene's resolution)\n"
           "  --scheme S        time stepping: constant, global, individual or individual-binned (default global);\n"
           "                    each with its own step-size defaults (README)\n"
           "  --until T         simulated end time in seconds (default: the scene's)\n"
           "  --dt SECONDS      step of the constant scheme (default 1e-4)\n"
           "  --skin R          neighbor_skin, the Verlet skin in particle radii (default: the engine's)\n"
           "  --set NAME=VALUE  any setting of the parameter table (README), after the scene's and the\n"
           "                    scheme's defaults; repeatable: --set density_model=summation\n"
           "  --without-obstacles  the scene with its static obstacles taken out (dam-break-obstacle\n"
           "                    without its box is the peer harness's dfsph_* and wcsph_* tank)\n"
           "  --quiet           no progress lines on stderr\n"
           "  --table1          the paper's Table I: dam-break-obstacle with constant, global and\n"
           "                    individual steps to --until (JSON line per run, then the table)\n"
           "  --help            this text\n\n"
           "Threads: set OMP_NUM_THREADS.\n";
}

std::string json_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
    }
    return o;
}

[[noreturn]] void fail(const std::string& msg) {
    std::cerr << "itsph-bench: " << msg << "\n";
    std::exit(2);
}

double parse_number(const std::string& flag, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') fail(flag + " must be a number, got '" + text + "'");
    return v;
}

/// The value of setting `info` in `p` as text: a number, true/false, x,y,z or a choice's name.
std::string setting_text(const SimParams& p, const ParamInfo& info) {
    std::ostringstream t;
    t.precision(9);
    std::visit(Overloaded{[&](Real SimParams::*m) { t << p.*m; }, [&](int SimParams::*m) { t << p.*m; },
                          [&](bool SimParams::*m) { t << (p.*m ? "true" : "false"); },
                          [&](Vec3 SimParams::*m) { t << (p.*m)[0] << "," << (p.*m)[1] << "," << (p.*m)[2]; },
                          [&](auto m) { t << choice_name(p.*m); }},
               info.member);
    return t.str();
}

/// --set NAME=VALUE: VALUE read as the setting's type; exits naming the flag and the value otherwise.
/// density_model also sets lambda_c to the scheme's default under it (apply_density_model_defaults);
/// pressure_solver the settings it brings (apply_pressure_solver_defaults), so give it before the others.
void set_setting(SimParams& p, const std::string& text) {
    const std::size_t eq = text.find('=');
    const std::string name = text.substr(0, eq), value = eq == std::string::npos ? "" : text.substr(eq + 1);
    for (const ParamInfo& info : parameter_table()) {
        if (name != info.name) continue;
        if (name == "scheme") fail("--set " + text + ": give the scheme with --scheme (it brings its step-size defaults)");
        std::visit(Overloaded{[&](Real SimParams::*m) { p.*m = parse_number("--set " + name, value); },
                              [&](int SimParams::*m) {
                                  const double v = parse_number("--set " + name, value);
                                  if (v != static_cast<int>(v)) fail("--set " + name + " must be an integer, got '" + value + "'");
                                  p.*m = static_cast<int>(v);
                              },
                              [&](bool SimParams::*m) {
                                  if (value != "true" && value != "false")
                                      fail("--set " + name + " must be true or false, got '" + value + "'");
                                  p.*m = value == "true";
                              },
                              [&](Vec3 SimParams::*m) {
                                  std::istringstream in(value);
                                  std::string part;
                                  for (int a = 0; a < 3; ++a) {
                                      if (!std::getline(in, part, ',')) fail("--set " + name + " must be x,y,z, got '" + value + "'");
                                      (p.*m)[a] = parse_number("--set " + name, part);
                                  }
                              },
                              [&](auto m) {
                                  using E = typename MemberType<decltype(m)>::type;
                                  p.*m = parse_choice<E>(info.name, value);
                              }},
                   info.member);
        if (name == "density_model") apply_density_model_defaults(p);
        if (name == "pressure_solver") apply_pressure_solver_defaults(p, p.pressure_solver);
        return;
    }
    fail("--set '" + text + "': NAME must be a setting of the parameter table (README), got '" + name + "'");
}

}  // namespace

/// A JSON number, or null for a value that is not finite (min_dt when --until cut every step).
std::string number_or_null(double v) {
    if (!std::isfinite(v)) return "null";
    std::ostringstream t;
    t.precision(9);
    t << v;
    return t.str();
}

struct RunResult {
    std::string json;    ///< the one-line record
    double wall = 0;     ///< wall time of the stepping [s]
    double avg_dt = 0;   ///< average Δt [s]
    double min_dt = 0;   ///< smallest Δt taken [s]
    double active = 0;   ///< average active fraction [-]
    std::uint64_t steps = 0;
};

/// Run `scene` with its params to t_end; progress on stderr unless quiet.
RunResult run(const BuiltinScene& scene, Real t_end, bool quiet) {
    const std::string scheme = scheme_name(scene.params.scheme);
    World world(scene.params, scene.setup);
    if (!quiet)
        std::cerr << "itsph-bench: " << scene.name << ", " << world.fluid().size() << " fluid + "
                  << world.boundary().size() << " boundary particles, scheme " << scheme << ", " << thread_count()
                  << " threads, until " << t_end << " s\n";
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    double next_report = 0;
    RunResult out;
    out.min_dt = std::numeric_limits<double>::infinity();
    while (t_end - world.time() > 1e-9 * scene.params.dt_fixed) {
        const Real remaining = t_end - world.time();
        world.step(remaining);
        if (world.last_report().dt < remaining) out.min_dt = std::min<double>(out.min_dt, world.last_report().dt);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!quiet && wall >= next_report) {
            std::fprintf(stderr, "  t = %.4f s  step %llu  dt = %.3e s  v_max = %.3f m/s  active %.1f%%  wall %.1f s\n",
                         world.time(), static_cast<unsigned long long>(world.step_count()), world.last_report().dt,
                         world.last_report().extrema.v_max, 100 * world.last_report().active_fraction, wall);
            next_report = wall + 10;
        }
    }
    out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // CPU seconds of all threads: on a shared machine they move less than the wall time
    // (idle threads sleep with OMP_WAIT_POLICY=passive).
    const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const RunStats& s = world.stats();
    out.avg_dt = s.avg_dt();
    out.active = s.avg_active_fraction();
    out.steps = s.steps;
    const double particle_steps = static_cast<double>(world.fluid().size()) * static_cast<double>(s.steps);
    std::ostringstream j;
    j.precision(9);
    const double steps_or_1 = s.steps ? static_cast<double>(s.steps) : 1.0;
    j << "{\"scene\": \"" << json_escape(scene.name) << "\", \"obstacles\": " << scene.setup.obstacles.size()
      << ", \"scheme\": \"" << scheme
      << "\", \"pressure_solver\": \"" << choice_name(scene.params.pressure_solver)
      << "\", \"density_iterations_per_step\": " << static_cast<double>(s.density_iterations) / steps_or_1
      << ", \"divergence_iterations_per_step\": " << static_cast<double>(s.divergence_iterations) / steps_or_1
      << ", \"fluid_particles\": " << world.fluid().size() << ", \"boundary_particles\": " << world.boundary().size()
      << ", \"particle_radius\": " << scene.params.particle_radius << ", \"threads\": " << thread_count()
      << ", \"steps\": " << s.steps << ", \"sim_time\": " << s.sim_time << ", \"wall_s\": " << out.wall << ", \"cpu_s\": " << cpu
      << ", \"avg_dt\": " << s.avg_dt() << ", \"min_dt\": " << number_or_null(out.min_dt)
      << ", \"avg_active_fraction\": " << s.avg_active_fraction() << ", \"evaluations\": " << s.evaluations
      << ", \"ns_per_particle_step\": " << (particle_steps > 0 ? out.wall * 1e9 / particle_steps : 0)
      << ", \"max_density_error\": " << s.max_density_error << ", \"lambda_v\": " << scene.params.lambda_v
      << ", \"lambda_f\": " << scene.params.lambda_f << ", \"lambda_c\": " << scene.params.lambda_c
      << ", \"dt_fixed\": " << scene.params.dt_fixed << ", \"neighbor_skin\": " << scene.params.neighbor_skin
      << ", \"list_builds\": " << world.list_builds() << ", \"simd\": \"" << simd_level() << "\""
      << ", \"neighbor_bytes_per_fluid_particle\": " << (world.fluid().size() ? static_cast<double>(world.neighbor_bytes()) / world.fluid().size() : 0)
      << ", \"settings\": {";
    bool first = true;
    for (const ParamInfo& info : parameter_table()) {
        j << (first ? "" : ", ") << "\"" << info.name << "\": \"" << setting_text(scene.params, info) << "\"";
        first = false;
    }
    j << "}, \"stage_s\": {";
    for (int k = 0; k < kStageCount; ++k)
        j << (k ? ", " : "") << "\"" << stage_name(static_cast<Stage>(k)) << "\": " << s.stage_seconds[k];
    j << "}";
    if (const BulletWorld* bodies = world.rigid_bodies()) {
        // Afloat: the lowest corner more than one spacing above the floor, and slow.
        std::size_t afloat = 0;
        j << ", \"bodies\": [";
        for (std::size_t b = 0; b < bodies->size(); ++b) {
            const RigidBodyState& st = bodies->state(b);
            Real lowest = std::numeric_limits<Real>::infinity();
            for (int c = 0; c < 8; ++c) {
                const Vec3 corner((c & 1 ? 0.5 : -0.5), (c & 2 ? 0.5 : -0.5), (c & 4 ? 0.5 : -0.5));
                lowest = std::min(lowest, (st.position + st.orientation * corner.cwiseProduct(bodies->settings(b).size))[1]);
            }
            const Real clearance = lowest - scene.setup.container.lo[1];
            if (clearance > scene.params.spacing() && st.velocity.norm() < 0.2) ++afloat;
            j << (b ? ", " : "") << "{\"y\": " << st.position[1] << ", \"clearance\": " << clearance
              << ", \"speed\": " << st.velocity.norm() << "}";
        }
        j << "], \"bodies_afloat\": " << afloat;
    }
    j << "}";
    out.json = j.str();
    return out;
}

/// The paper's Table I: breaking dam with obstacle under constant, global and individual steps.
int table1(std::size_t particles, Real until, Real skin, bool quiet) {
    BuiltinScene base = builtin_scene("dam-break-obstacle", particles);
    if (skin >= 0) base.params.neighbor_skin = skin;
    const Real t_end = until > 0 ? until : base.end_time;
    BuiltinScene global = base, constant = base, individual = base;
    apply_scheme_defaults(global.params, Scheme::Global);
    apply_scheme_defaults(individual.params, Scheme::Individual);
    const RunResult g = run(global, t_end, quiet);
    std::cout << g.json << std::endl;
    apply_scheme_defaults(constant.params, Scheme::Constant);
    constant.params.dt_fixed = g.min_dt;  // the smallest step the adaptive run took: stable throughout
    const RunResult c = run(constant, t_end, quiet);
    std::cout << c.json << std::endl;
    const RunResult i = run(individual, t_end, quiet);
    std::cout << i.json << std::endl;
    std::printf("\nTABLE I. Breaking dam with obstacle (SPHERIC Test 2), to t = %.3g s, %d threads\n", t_end, thread_count());
    std::printf("%-20s %16s %26s %12s\n", "method", "total comp. time", "avg. dt (avg. active pct)", "speed up");
    std::printf("%-20s %14.1f s %16.3f ms (100%%) %12s   (dt = min global dt = %.3g ms)\n", "constant steps", c.wall,
                1e3 * c.avg_dt, "-", 1e3 * g.min_dt);
    std::printf("%-20s %14.1f s %16.3f ms (100%%) %12.2f\n", "globally adaptive", g.wall, 1e3 * g.avg_dt, c.wall / g.wall);
    std::printf("%-20s %14.1f s %16.3f ms (%3.0f%%) %6.2f (%.2f)\n", "individual stepping", i.wall, 1e3 * i.avg_dt,
                100 * i.active, g.wall / i.wall, c.wall / i.wall);
    std::printf("speed up: against the previous row; individual: against globally adaptive (against constant)\n");
    return 0;
}

int main(int argc, char** argv) {
    std::string scene_name = "dam-break", scheme = "global";
    double particles = 0, until = -1, dt = -1, skin = -1;
    bool quiet = false, table = false, without_obstacles = false;
    std::vector<std::string> sets;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        auto value = [&]() -> std::string {
            if (k + 1 >= argc) fail(a + " needs a value");
            return argv[++k];
        };
        if (a == "--help" || a == "-h") {
            usage(std::cout);
            return 0;
        } else if (a == "--scene") {
            scene_name = value();
        } else if (a == "--particles") {
            particles = parse_number(a, value());
            if (!(particles >= 1)) fail("--particles must be >= 1");
        } else if (a == "--scheme") {
            scheme = value();
        } else if (a == "--until") {
            until = parse_number(a, value());
            if (!(until > 0)) fail("--until must be > 0");
        } else if (a == "--dt") {
            dt = parse_number(a, value());
        } else if (a == "--skin") {
            skin = parse_number(a, value());
        } else if (a == "--set") {
            sets.push_back(value());
        } else if (a == "--quiet") {
            quiet = true;
        } else if (a == "--without-obstacles") {
            without_obstacles = true;
        } else if (a == "--table1") {
            table = true;
        } else {
            usage(std::cerr);
            fail("unknown argument '" + a + "'");
        }
    }
    try {
        if (table && !sets.empty()) fail("--table1 runs the scene's own settings; it takes no --set");
        if (table && without_obstacles) fail("--table1 runs dam-break-obstacle as the paper does; it takes no --without-obstacles");
        if (table) return table1(static_cast<std::size_t>(particles), until, skin, quiet);
        BuiltinScene scene = builtin_scene(scene_name, static_cast<std::size_t>(particles));
        if (without_obstacles) {
            if (scene.setup.obstacles.empty()) fail("--without-obstacles: the scene '" + scene_name + "' has no obstacles");
            scene.setup.obstacles.clear();
        }
        apply_scheme_defaults(scene.params, parse_scheme(scheme));
        if (dt > 0) scene.params.dt_fixed = dt;
        if (skin >= 0) scene.params.neighbor_skin = skin;
        // density_model first: it brings lambda_c's default, which an explicit --set lambda_c overrides in any order
        std::stable_partition(sets.begin(), sets.end(),
                              [](const std::string& t) { return t.rfind("density_model=", 0) == 0; });
        for (const std::string& t : sets) set_setting(scene.params, t);
        validate(scene.params);
        std::cout << run(scene, until > 0 ? until : scene.end_time, quiet).json << std::endl;
    } catch (const BlowUpError& e) {
        std::cerr << "itsph-bench: " << e.what() << "\n";
        return 3;
    } catch (const std::invalid_argument& e) {
        fail(e.what());
    }
    return 0;
}
