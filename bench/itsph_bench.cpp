// itsph-bench — runs a built-in scene and reports speed as one line of JSON.
//
//   itsph-bench --scene dam-break --particles 30000 --scheme global --until 0.5
//
// Progress goes to stderr; the last line on stdout is the JSON record. Threads
// follow OMP_NUM_THREADS.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "parallel.hpp"
#include "scenes.hpp"
#include "world.hpp"

using namespace itsph;

namespace {

void usage(std::ostream& out) {
    out << "usage: itsph-bench [--scene NAME] [--particles N] [--scheme constant|global|individual] [--until T]\n"
           "                   [--dt SECONDS] [--quiet]\n\n"
           "Runs a built-in scene and prints one line of JSON with timings on stdout.\n\n"
           "  --scene NAME      built-in scene (default dam-break):";
    for (const std::string& n : builtin_scene_names()) out << " " << n;
    out << "\n"
           "  --particles N     about N fluid particles (default: the scene's resolution)\n"
           "  --scheme S        time stepping: constant, global or individual (default global);\n"
           "                    each with its own step-size defaults (README)\n"
           "  --until T         simulated end time in seconds (default: the scene's)\n"
           "  --dt SECONDS      step of the constant scheme (default 1e-4)\n"
           "  --quiet           no progress lines on stderr\n"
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

}  // namespace

int main(int argc, char** argv) {
    std::string scene_name = "dam-break", scheme = "global";
    double particles = 0, until = -1, dt = -1;
    bool quiet = false;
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
        } else if (a == "--quiet") {
            quiet = true;
        } else {
            usage(std::cerr);
            fail("unknown argument '" + a + "'");
        }
    }
    try {
        BuiltinScene scene = builtin_scene(scene_name, static_cast<std::size_t>(particles));
        apply_scheme_defaults(scene.params, parse_scheme(scheme));
        if (dt > 0) scene.params.dt_fixed = dt;
        const Real t_end = until > 0 ? until : scene.end_time;
        World world(scene.params, scene.setup);
        if (!quiet)
            std::cerr << "itsph-bench: " << scene.name << ", " << world.fluid().size() << " fluid + "
                      << world.boundary().size() << " boundary particles, scheme " << scheme << ", "
                      << thread_count() << " threads, until " << t_end << " s\n";
        const auto start = std::chrono::steady_clock::now();
        double next_report = 0;
        while (t_end - world.time() > 1e-9 * scene.params.dt_fixed) {
            world.step(t_end - world.time());
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (!quiet && wall >= next_report) {
                std::fprintf(stderr, "  t = %.4f s  step %llu  dt = %.3e s  v_max = %.3f m/s  active %.1f%%  wall %.1f s\n",
                             world.time(), static_cast<unsigned long long>(world.step_count()), world.last_report().dt,
                             world.last_report().extrema.v_max, 100 * world.last_report().active_fraction, wall);
                next_report = wall + 5;
            }
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const RunStats& s = world.stats();
        const double particle_steps = static_cast<double>(world.fluid().size()) * static_cast<double>(s.steps);
        std::ostringstream j;
        j.precision(9);
        j << "{\"scene\": \"" << json_escape(scene.name) << "\", \"scheme\": \"" << scheme
          << "\", \"fluid_particles\": " << world.fluid().size() << ", \"boundary_particles\": " << world.boundary().size()
          << ", \"particle_radius\": " << scene.params.particle_radius << ", \"threads\": " << thread_count()
          << ", \"steps\": " << s.steps << ", \"sim_time\": " << s.sim_time << ", \"wall_s\": " << wall
          << ", \"avg_dt\": " << s.avg_dt() << ", \"avg_active_fraction\": " << s.avg_active_fraction()
          << ", \"evaluations\": " << s.evaluations
          << ", \"ns_per_particle_step\": " << (particle_steps > 0 ? wall * 1e9 / particle_steps : 0)
          << ", \"max_density_error\": " << s.max_density_error << ", \"stage_s\": {";
        for (int k = 0; k < kStageCount; ++k)
            j << (k ? ", " : "") << "\"" << stage_name(static_cast<Stage>(k)) << "\": " << s.stage_seconds[k];
        j << "}}";
        std::cout << j.str() << std::endl;
    } catch (const BlowUpError& e) {
        std::cerr << "itsph-bench: " << e.what() << "\n";
        return 3;
    } catch (const std::invalid_argument& e) {
        fail(e.what());
    }
    return 0;
}
