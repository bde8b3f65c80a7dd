#include "scenes.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace itsph {

namespace {

Box box(Real x0, Real y0, Real z0, Real x1, Real y1, Real z1) { return Box{Vec3(x0, y0, z0), Vec3(x1, y1, z1)}; }

/// Martin & Moyce (1952) column, twice as high as wide: a = 0.1 m wide, 0.2 m high,
/// against the back wall x = 0 of a 0.6 m long tank; 0.05 m deep (z), walls on both sides.
SceneSetup dam_break() {
    SceneSetup s;
    s.container = box(0, 0, 0, 0.6, 0.3, 0.05);
    s.fluid_blocks = {box(0, 0, 0, 0.1, 0.2, 0.05)};
    return s;
}

/// A 0.2 × 0.2 m tank of water 0.3 m deep, at rest.
SceneSetup hydrostatic_tank() {
    SceneSetup s;
    s.container = box(0, 0, 0, 0.2, 0.4, 0.2);
    s.fluid_blocks = {box(0, 0, 0, 0.2, 0.3, 0.2)};
    return s;
}

/// SPHERIC Test 2 (MARIN, Kleefsman et al. 2005): 3.22 × 1 × 1 m tank, water
/// 1.228 × 0.55 × 1 m against the far wall, a 0.161 × 0.161 × 0.403 m box on the floor.
SceneSetup dam_break_obstacle() {
    SceneSetup s;
    s.container = box(0, 0, 0, 3.22, 1.0, 1.0);
    s.fluid_blocks = {box(1.992, 0, 0, 3.22, 0.55, 1.0)};
    const Real cx = 0.744, half = 0.161 / 2, zc = 0.5, half_z = 0.403 / 2;
    s.obstacles = {box(cx - half, 0, zc - half_z, cx + half, 0.161, zc + half_z)};
    return s;
}

RigidBodySettings cube(Real side, Real density, const Vec3& centre) {
    RigidBodySettings b;
    b.size = Vec3::Constant(side);
    b.density = density;
    b.position = centre;
    return b;
}

/// A box of density 500 kg/m^3 (8 cm) released at the surface of a 0.24 m wide tank of water 0.15 m deep.
SceneSetup floating_box() {
    SceneSetup s;
    s.container = box(0, 0, 0, 0.24, 0.4, 0.24);
    s.fluid_blocks = {box(0, 0, 0, 0.24, 0.15, 0.24)};
    s.bodies = {cube(0.08, 500, Vec3(0.12, 0.19, 0.12))};
    return s;
}

/// Paper Fig. 2 (no dimensions given there): a 4 x 4 array of light cubes (6 cm, 400 kg/m^3,
/// tilted a little each) dropped from 0.25-0.35 m above the floor into a 0.8 x 0.8 m tank
/// with 0.15 m of water.
SceneSetup sixteen_cubes() {
    SceneSetup s;
    s.container = box(0, 0, 0, 0.8, 0.6, 0.8);
    s.fluid_blocks = {box(0, 0, 0, 0.8, 0.15, 0.8)};
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) {
            RigidBodySettings b = cube(0.06, 400, Vec3(0.16 + 0.16 * i, 0.25 + 0.03 * ((i + k) % 4), 0.16 + 0.16 * k));
            b.orientation = Eigen::Quaternion<Real>(Eigen::AngleAxis<Real>(0.2 * (i - 1.5), Vec3(0, 0, 1)) *
                                                    Eigen::AngleAxis<Real>(0.15 * (k - 1.5), Vec3(1, 0, 0)));
            s.bodies.push_back(b);
        }
    return s;
}

struct Entry {
    const char* name;
    const char* description;
    SceneSetup (*make)();
    std::size_t default_particles;
    Real end_time;
};

const Entry kScenes[] = {
    {"dam-break", "Martin & Moyce dam break, column twice as high as wide (a = 0.1 m)", dam_break, 20000, 1.0},
    {"hydrostatic-tank", "a tank of water at rest, 0.3 m deep", hydrostatic_tank, 5000, 3.0},
    {"dam-break-obstacle", "SPHERIC Test 2: breaking dam with a box obstacle (MARIN)", dam_break_obstacle, 30000, 6.0},
    {"floating-box", "a light box (500 kg/m^3) released at the surface of a tank of water", floating_box, 8640, 2.0},
    {"sixteen-cubes", "paper Fig. 2: a 4 x 4 array of light cubes dropped into water", sixteen_cubes, 50000, 3.0},
};

}  // namespace

Real fluid_volume(const SceneSetup& setup) {
    Real v = 0;
    for (const Box& b : setup.fluid_blocks) v += b.size().prod();
    return v;
}

Real default_speed_of_sound(const SceneSetup& setup, const Vec3& gravity) {
    Real height = 0;
    for (const Box& b : setup.fluid_blocks) height = std::max(height, b.hi[1] - setup.container.lo[1]);
    const Real g = gravity.norm();
    return std::max<Real>(1, 10 * std::sqrt(2 * g * height));
}

std::vector<std::string> builtin_scene_names() {
    std::vector<std::string> names;
    for (const Entry& e : kScenes) names.emplace_back(e.name);
    return names;
}

BuiltinScene builtin_scene(const std::string& name, std::size_t particles) {
    for (const Entry& e : kScenes) {
        if (name != e.name) continue;
        BuiltinScene s;
        s.name = e.name;
        s.description = e.description;
        s.setup = e.make();
        s.end_time = e.end_time;
        const std::size_t n = particles ? particles : e.default_particles;
        // Spacing from the wanted count, snapped so that the first fluid block is a
        // whole number of spacings wide (the column width a of the dam break is exact).
        const Real d = std::cbrt(fluid_volume(s.setup) / static_cast<Real>(n));
        const Real width = s.setup.fluid_blocks[0].size()[0];
        s.params.particle_radius = width / std::max<Real>(1, std::round(width / d)) / 2;
        s.params.speed_of_sound = default_speed_of_sound(s.setup, s.params.gravity);
        return s;
    }
    std::string known;
    for (const Entry& e : kScenes) known += std::string(known.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("scene must be one of " + known + ", got '" + name + "'");
}

}  // namespace itsph
