// itsph — simulation settings (immutable while a World runs).
//
// Settings are kept apart from the mutable state: a World copies its SimParams
// at construction. The struct's initialisers are the defaults; each component declares
// the rows of its fields (unit, valid range, doc) next to its code, with the checks
// between its fields, and world/settings.hpp puts them together: parameter_table() gives
// every field's row once, and validate() checks the ranges, naming the field, the value
// and the rule of anything out of range, then each component's checks.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "core/types.hpp"

namespace itsph {

/// How the system time step Δt is chosen.
enum class Scheme {
    Constant,  ///< Δt = dt_fixed every step
    Global,    ///< globally adaptive: Δt = min(λ_v h/v_max, λ_f √(h/a_max), λ_c h/c, dt_max) (Eqs. 15–19)
    Individual,  ///< individual time stepping, the paper's Algorithm 1 (Eqs. 20–24)
    /// Algorithm 1 with steps in power-of-two bins below dt_max (Saitoh & Makino 2009):
    /// a step grows at most ×2 and only at a synchronisation point, is at most 4× the
    /// smallest of its neighbours', and a sleeping particle whose neighbours need a much
    /// smaller step is woken at the next point of its shortened step.
    IndividualBinned,
};

/// How the density is obtained (sph/density_model.hpp).
enum class DensityModel {
    Summation,   ///< ρ_i = Σ_j m W_ij + Σ_k Ψ_k W_ik every step (Eq. 9)
    Continuity,  ///< ρ is state, integrated from dρ/dt (Eq. 1) like x from v
};

/// The density diffusion term added to dρ/dt under the continuity model.
enum class DensityDiffusion {
    None,
    Molteni,    ///< Molteni & Colagrossi 2009: ψ_ij = 2(ρ_j − ρ_i) x_ji/|x_ij|²
    Fourtakas,  ///< Fourtakas et al. 2019: ψ_ij = 2(ρ_ji − ρ^H_ji) x_ji/|x_ij|², the hydrostatic part removed
};

/// The density at t = 0 under the continuity model.
enum class InitialPressure {
    Zero,         ///< ρ = ρ0, p = 0 everywhere
    Hydrostatic,  ///< p = ρ0 |g| (depth below the top of the particle's column), ρ from Tait
    Released,     ///< p of the instant of release: Laplace's equation, p = 0 on free faces (sph/released_pressure.hpp)
};

/// The pressure a static wall's boundary particles carry into Eq. 10.
enum class WallPressure {
    Mirrored,      ///< the fluid particle's own p_i (the paper's Eq. 10)
    Extrapolated,  ///< p_k extrapolated from the fluid around it (Adami et al. 2012), as the bodies'
};

/// The velocity the boundary friction Π_ik of Eq. 11 acts on at a static wall (sph/akinci_boundary.hpp).
enum class BoundaryFrictionModel {
    Eq11,    ///< v_ik, the paper's: damps the approach to the wall and the slip along it
    Normal,  ///< (v_ik·n_k) n_k with the wall's normal n_k: damps the approach only (a free-slip wall)
};

/// The smoothing kernel W (core/kernel.hpp).
enum class KernelKind {
    Cubic,     ///< the cubic spline (Monaghan 1992)
    Wendland,  ///< Wendland C2 (Wendland 1995)
};

/// The viscosity between fluid particles (sph/viscosity.hpp).
enum class ViscosityModel {
    Artificial,  ///< Π_ij of paper Eq. 11 with α (Monaghan 1992), on approaching pairs
    Laminar,     ///< + ν ∇²v with the kinematic viscosity ν (Morris et al. 1997), on every pair
};

/// How the pressure forces are found (sph/pressure_solver.hpp).
enum class PressureSolver {
    Wcsph,  ///< weakly compressible: p from ρ by the Tait equation (Becker & Teschner 2007)
    Dfsph,  ///< divergence-free SPH: p solved so that ρ = ρ0 and Dρ/Dt = 0 (Bender & Koschier 2015, 2017)
};

/// What happens to a fluid particle that ends a step outside the domain (world/outflow.hpp).
enum class Outflow {
    Error,   ///< a BlowUpError, wherever it left
    Remove,  ///< out of the simulation when it left through the domain's top over an open top; an error elsewhere
};

/// A choice setting: the names of its values, in the order of its enum (a value is its index).
template <class E>
const std::vector<std::string>& choice_names();
template <>
const std::vector<std::string>& choice_names<Scheme>();  ///< "constant" | "global" | "individual" | "individual-binned"
template <>
const std::vector<std::string>& choice_names<DensityModel>();  ///< "summation" | "continuity"
template <>
const std::vector<std::string>& choice_names<DensityDiffusion>();  ///< "none" | "molteni" | "fourtakas"
template <>
const std::vector<std::string>& choice_names<InitialPressure>();  ///< "zero" | "hydrostatic" | "released"
template <>
const std::vector<std::string>& choice_names<WallPressure>();  ///< "mirrored" | "extrapolated"
template <>
const std::vector<std::string>& choice_names<BoundaryFrictionModel>();  ///< "eq11" | "normal"
template <>
const std::vector<std::string>& choice_names<KernelKind>();  ///< "cubic" | "wendland"
template <>
const std::vector<std::string>& choice_names<ViscosityModel>();  ///< "artificial" | "laminar"
template <>
const std::vector<std::string>& choice_names<Outflow>();  ///< "error" | "remove"
template <>
const std::vector<std::string>& choice_names<PressureSolver>();  ///< "wcsph" | "dfsph"

template <class E>
std::string choice_name(E e) {
    return choice_names<E>().at(static_cast<std::size_t>(e));
}
/// "'a', 'b' or 'c'", for the rules and the error messages.
std::string choice_list(const std::vector<std::string>& names);
/// The value named `name` of setting `field`; std::invalid_argument "field must be 'a' or 'b', got 'x'".
template <class E>
E parse_choice(const char* field, const std::string& name) {
    const std::vector<std::string>& names = choice_names<E>();
    for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] == name) return static_cast<E>(k);
    throw std::invalid_argument(std::string(field) + " must be " + choice_list(names) + ", got '" + name + "'");
}

inline Scheme parse_scheme(const std::string& name) { return parse_choice<Scheme>("scheme", name); }
inline std::string scheme_name(Scheme s) { return choice_name(s); }
/// True for the schemes that update only the active particles (Algorithm 1).
inline bool is_individual(Scheme s) { return s == Scheme::Individual || s == Scheme::IndividualBinned; }

/// The settings. The initialisers are the defaults (the only place they are written);
/// each field's unit, valid range and one-line doc are its row of parameter_table()
/// (world/settings.hpp, from the rows each component declares), from which validate(),
/// the Python properties, itsph.PARAMETERS, the command line and the settings page are
/// all derived. The notes here say why a default is what it is.
struct SimParams {
    Real particle_radius = 0.01;
    Real rest_density = 1000;
    Real speed_of_sound = 20;
    Real gamma = 7;
    Real viscosity = 0.05;
    ViscosityModel viscosity_model = ViscosityModel::Artificial;
    /// ν of water at 20 °C: μ = 1.0016 mPa s (IAPWS 2008, R12-08) over ρ = 998.2 kg/m^3 is
    /// 1.003e-6 m^2/s.
    Real kinematic_viscosity = 1.0e-6;
    /// σ also damps the wall-normal motion of the first fluid layer: with σ ≲ 0.1 a
    /// tank at rest never settles (measured).
    Real boundary_friction = 0.3;
    BoundaryFrictionModel boundary_friction_model = BoundaryFrictionModel::Eq11;
    /// A single layer of boundary particles one spacing behind the first fluid layer, with
    /// γ_b = 1, overestimates the density there by 6% (flat wall), 11% (edge) and 15%
    /// (corner), and Σ Ψ ∇W by 43% against the missing half-lattice it stands for;
    /// γ_b = 0.7 brings the densities within 1.5% below ρ0 and the gradient sum within
    /// 0.1% (cf. γ = 0.7 of Gissler et al. 2019).
    Real boundary_volume_factor = 0.7;
    /// The settled fluid keeps its Shepard-1/2 surface r in front of a layer of boundary
    /// particles (measured at tank walls and at floating cubes), so r behind the surface,
    /// as for the static solids, makes a body displace its geometric volume.
    Real body_layer_depth = 1.0;
    /// true: p_k = Σ_i (p_i + ρ_i g·(x_k − x_i)) W_ik / Σ_i W_ik, as for a wall at rest
    /// (Adami et al. 2012); false: the fluid particle's own p_i, mirrored (the paper's
    /// Eq. 10). With the mirror, fluid below a particle of a vertical face pushes it up
    /// harder than fluid above pushes it down (p_i grows with depth), so the side faces of
    /// a floating cube carry 11% of its weight and the draft error grows with the draft;
    /// one p_k per boundary particle gives no such lift (bench/rigid/REPORT.md).
    bool extrapolate_body_pressure = true;
    WallPressure wall_pressure = WallPressure::Mirrored;
    bool clamp_negative_pressure = true;
    Real adhesion = 0;
    Vec3 gravity = Vec3(0, -9.81, 0);
    Scheme scheme = Scheme::Global;
    Real dt_fixed = 1e-4;
    Real dt_max = 5e-3;
    /// λ_v, λ_f, λ_c: the global scheme's defaults; apply_scheme_defaults() sets each
    /// scheme's own, apply_density_model_defaults() λ_c for the density model.
    Real lambda_v = 0.4;
    Real lambda_f = 0.25;
    Real lambda_c = 0.2;
    /// λ_ν: DFSPH's bound for its explicit viscosity and friction (time_stepping.hpp, viscous_dt).
    Real lambda_nu = 0.25;
    /// The individual schemes' limiter between neighbours' steps (0: off; dfsph sets kDfsphStepRatio).
    Real step_ratio = 0;
    int reorder_every = 32;
    /// Verlet skin [r]: candidates within h + skin·r reused until a particle moved half of it (0: off).
    Real neighbor_skin = 0;
    bool force_all_active = false;
    DensityModel density_model = DensityModel::Summation;
    DensityDiffusion density_diffusion = DensityDiffusion::None;
    /// δ of the diffusion term: 0.1, as Molteni & Colagrossi, Fourtakas et al. and DualSPHysics.
    Real delta = 0.1;
    InitialPressure initial_pressure = InitialPressure::Zero;
    KernelKind kernel = KernelKind::Cubic;
    /// h/d: 2 (h = 4r), the cubic spline's; the Wendland kernel may take a wider support.
    Real support_factor = 2;
    /// error: the domain's faces catch every runaway particle, as before the setting existed.
    Outflow outflow = Outflow::Error;
    /// wcsph: nothing WCSPH did before the setting existed moves.
    PressureSolver pressure_solver = PressureSolver::Wcsph;
    /// The average density error the density solve stops at, in % of ρ0: 0.05, the peer
    /// harness's maxError (SPlisHSPlasH's own default is 0.01).
    Real dfsph_max_error = 0.05;
    /// The average divergence error the divergence solve stops at, in % of ρ0 per Δt:
    /// 0.1, SPlisHSPlasH's maxErrorV.
    Real dfsph_max_error_v = 0.1;
    /// Iteration bounds of the density solve (SPlisHSPlasH: 2 and 100).
    int dfsph_min_iterations = 2;
    int dfsph_max_iterations = 100;
    /// Iteration bounds of the divergence solve (SPlisHSPlasH: 1 and 100; 0 and 0: no divergence solve).
    int dfsph_min_iterations_v = 1;
    int dfsph_max_iterations_v = 100;
    /// ρ of the Chebyshev acceleration of the density solve's Jacobi iterations (Wang 2015). Measured on
    /// dam-break-obstacle under global beside SPlisHSPlasH (bench/results/README.md, 2026-12-25): 0.9 took
    /// the density solve from 10.7 to 5.9 iterations a step at 32K (0.5 s) and from 17.7 to 8.8 at
    /// 98K (0.2 s); 0.98 overshoots (12.7 against 15.5 at 32K to 0.3 s).
    Real dfsph_chebyshev = 0.9;

    Real spacing() const { return 2 * particle_radius; }        ///< d [m]
    Real support() const { return support_factor * spacing(); }  ///< h [m]
    Real tait_stiffness() const { return rest_density * speed_of_sound * speed_of_sound / gamma; }  ///< B [Pa]
};

/// The values a numeric setting may take, as data: validate() checks them, and its
/// message, the Python table and the README print text().
struct ParamRule {
    Real min = -std::numeric_limits<Real>::infinity();  ///< lower bound (-inf: none)
    Real max = std::numeric_limits<Real>::infinity();   ///< upper bound (+inf: none)
    bool min_inclusive = true;
    bool max_inclusive = true;
    bool finite = true;          ///< NaN and ±inf are rejected
    const char* note = nullptr;  ///< what a special value means, e.g. "0: off"

    bool admits(Real v) const;
    /// "finite and > 0", "in [0, 2]", "finite", ">= 0 [steps] (0: never)" with `unit` ("-" and "" not shown)
    std::string text(const char* unit = nullptr) const;

    /// finite and > lo
    static ParamRule above(Real lo, const char* note = nullptr) { return ParamRule{lo, kInf, false, true, true, note}; }
    /// finite and >= lo
    static ParamRule at_least(Real lo, const char* note = nullptr) { return ParamRule{lo, kInf, true, true, true, note}; }
    /// in [lo, hi]
    static ParamRule within(Real lo, Real hi) { return ParamRule{lo, hi, true, true, true, nullptr}; }
    /// >= lo, for an int (always finite)
    static ParamRule count_from(Real lo, const char* note) { return ParamRule{lo, kInf, true, true, false, note}; }
    /// no bound but finiteness (Vec3 components)
    static ParamRule finite_only() { return ParamRule{}; }
    /// none at all (bool, choice)
    static ParamRule none() { return ParamRule{-kInf, kInf, true, true, false, nullptr}; }

   private:
    static constexpr Real kInf = std::numeric_limits<Real>::infinity();
};

/// The field a table row describes; its type follows from the member, so a row can
/// neither read nor write a field as the wrong type.
using ParamMember = std::variant<Real SimParams::*, int SimParams::*, bool SimParams::*, Vec3 SimParams::*,
                                 Scheme SimParams::*, DensityModel SimParams::*, DensityDiffusion SimParams::*,
                                 InitialPressure SimParams::*, WallPressure SimParams::*, KernelKind SimParams::*,
                                 ViscosityModel SimParams::*, Outflow SimParams::*, BoundaryFrictionModel SimParams::*,
                                 PressureSolver SimParams::*>;

/// The type of the field a member pointer names: MemberType<DensityModel SimParams::*> is DensityModel.
template <class M>
struct MemberType;
template <class T>
struct MemberType<T SimParams::*> {
    using type = T;
};
/// True for the members of a choice (enum) setting.
template <class M>
constexpr bool is_choice_member = std::is_enum_v<typename MemberType<M>::type>;

/// A visitor of one lambda per alternative: std::visit(Overloaded{f_real, f_int, ...}, member).
template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

/// One row of parameter_table().
struct ParamInfo {
    const char* name;    ///< the field's name, in C++ and Python
    ParamMember member;  ///< the field
    const char* unit;    ///< SI unit ("-": dimensionless, "r": particle radii, "": none)
    ParamRule rule;      ///< valid range of a Real or int field (Vec3: per component)
    const char* doc;     ///< one line

    const char* type() const;  ///< "float", "int", "bool", "vec3" or "choice"
    std::vector<std::string> choices() const;  ///< the names of a choice setting's values (empty for the others)
    std::string rule_text() const;  ///< the rule of any type, as validate() states it
};

/// Every scheme, in the order of the enum.
const std::vector<Scheme>& all_schemes();

/// The step-size defaults of a scheme. Global and constant: λ_v = 0.4, λ_f = 0.25 (Becker
/// & Teschner) with the acoustic cap λ_c = 0.2. Individual: the paper's λ_v = 0.05,
/// λ_f = 0.025 ("the method needs small parameters for the asynchrony mechanism"), and
/// λ_c as apply_density_model_defaults gives it for p.density_model.
void apply_scheme_defaults(SimParams& p, Scheme s);

/// The acoustic cap's default for p.scheme under p.density_model. Off (0) for the individual
/// schemes under summation density, so that particles at rest may sleep up to dt_max: ρ is
/// recomputed from positions and no acoustic condition bounds a sleeping particle. 0.2 under
/// continuity density, as the global scheme's: ρ is then state, integrated over a particle's
/// whole step, and the continuity equation with the pressure is an acoustic oscillator
/// (a sleeping particle stepped at c Δt/h = 2.5 drifts; bench/validation/REPORT.md, seventh
/// session).
void apply_density_model_defaults(SimParams& p);

/// λ_v of the global scheme under DFSPH: 0.2, SPlisHSPlasH's cflFactor 1 (Δt = 0.4 d / v_max);
/// at 0.4, the WCSPH default, SPHERIC Test 2 at 15K blew up at 1.07 s (a spray particle at
/// 257 m/s), at 0.2 it ran to 6 s.
constexpr Real kDfsphLambdaV = 0.2;
/// step_ratio under dfsph: no particle's step more than twice a neighbour's (stepping/time_stepping.hpp).
constexpr Real kDfsphStepRatio = 2;

/// Set p.pressure_solver to s with the settings it brings. Under dfsph the weakly
/// compressible model's own settings go back to the engine's defaults (density_model summation,
/// density_diffusion none, initial_pressure zero, wall_pressure mirrored), so that a scene tuned
/// for WCSPH (dam-break-obstacle's continuity set) runs under DFSPH by naming the solver alone,
/// and under every scheme λ_v becomes kDfsphLambdaV, λ_f the global default (apply_scheme_defaults
/// likewise under dfsph) and step_ratio kDfsphStepRatio.
void apply_pressure_solver_defaults(SimParams& p, PressureSolver s);

}  // namespace itsph
