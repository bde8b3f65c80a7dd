#include "scenes/scenes.hpp"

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

/// The settings that meet SPHERIC Test 2 best at 110K (bench/validation/REPORT.md, issue 15):
/// continuity density with Fourtakas et al.'s diffusion (δ 0.1), the walls' pressure
/// extrapolated (Adami et al.), α 0.02 and free-slip walls that keep σ 0.1's damping of the
/// approach. The splash leaves over the open top (28 particles of 110K by 6 s), so particles
/// that leave there are removed instead of ending the run.
void dam_break_obstacle_settings(SimParams& p) {
    p.density_model = DensityModel::Continuity;
    p.density_diffusion = DensityDiffusion::Fourtakas;
    p.delta = 0.1;
    p.wall_pressure = WallPressure::Extrapolated;
    p.viscosity = 0.02;
    p.boundary_friction = 0.1;
    p.boundary_friction_model = BoundaryFrictionModel::Normal;
    p.outflow = Outflow::Remove;
}

ProbeSettings height_probe(const std::string& name, Real x, Real z, Real y_lo, Real y_hi) {
    ProbeSettings p;
    p.name = name;
    p.kind = ProbeKind::Height;
    p.position = Vec3(x, 0, z);
    p.y_lo = y_lo;
    p.y_hi = y_hi;
    return p;
}

ProbeSettings pressure_probe(const std::string& name, const Vec3& at, const Vec3& normal) {
    ProbeSettings p;
    p.name = name;
    p.kind = ProbeKind::Pressure;
    p.position = at;
    p.normal = normal;
    return p;
}

ProbeSettings front_probe(const std::string& name, int axis, int direction) {
    ProbeSettings p;
    p.name = name;
    p.kind = ProbeKind::Front;
    p.axis = axis;
    p.direction = direction;
    return p;
}

/// The dam break's surge front: the largest x of the water (from the back wall x = 0).
std::vector<ProbeSettings> dam_break_probes() { return {front_probe("front", 0, +1)}; }

/// SPHERIC Test 2 gauges, mapped from the experiment's z-up frame (x along, y across,
/// z up) to itsph's y-up frame (x along, y up, z across): (x, y, z)_exp -> (x, z, y).
/// Wave gauges H1-H4 at x = 0.496, 0.992, 1.488, 2.638 on the centreline (z = 0.5),
/// floor to lid. Pressure sensors P1-P4 on the face x = 0.8245 (towards the water,
/// normal +x) at heights 0.021, 0.061, 0.101, 0.141; P5-P8 on the top y = 0.161
/// (normal +y) at x = 0.8035, 0.7635, 0.7235, 0.6835; all 0.176 m from the box's side
/// face z = 0.2985, i.e. at z = 0.4745. The front runs towards x = 0: smallest x.
std::vector<ProbeSettings> dam_break_obstacle_probes() {
    std::vector<ProbeSettings> p;
    const Real hx[] = {0.496, 0.992, 1.488, 2.638};
    for (int k = 0; k < 4; ++k) p.push_back(height_probe("H" + std::to_string(k + 1), hx[k], 0.5, 0.0, 1.0));
    const Real across = (0.5 - 0.403 / 2) + 0.176;
    const Real py[] = {0.021, 0.061, 0.101, 0.141};
    for (int k = 0; k < 4; ++k) p.push_back(pressure_probe("P" + std::to_string(k + 1), Vec3(0.8245, py[k], across), Vec3(1, 0, 0)));
    const Real px[] = {0.8035, 0.7635, 0.7235, 0.6835};
    for (int k = 0; k < 4; ++k) p.push_back(pressure_probe("P" + std::to_string(k + 5), Vec3(px[k], 0.161, across), Vec3(0, 1, 0)));
    p.push_back(front_probe("front", 0, -1));
    return p;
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
    std::vector<ProbeSettings> (*probes)() = nullptr;
    void (*settings)(SimParams&) = nullptr;  ///< the scene's own defaults, where the study chose other than SimParams'
};

const Entry kScenes[] = {
    {"dam-break", "Martin & Moyce dam break, column twice as high as wide (a = 0.1 m)", dam_break, 20000, 1.0, dam_break_probes},
    {"hydrostatic-tank", "a tank of water at rest, 0.3 m deep", hydrostatic_tank, 5000, 3.0},
    {"dam-break-obstacle", "SPHERIC Test 2: breaking dam with a box obstacle (MARIN)", dam_break_obstacle, 30000, 6.0, dam_break_obstacle_probes,
     dam_break_obstacle_settings},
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
        if (e.probes) s.probes = e.probes();
        if (e.settings) e.settings(s.params);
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
