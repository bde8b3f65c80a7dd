// itsph — simulation settings (immutable while a World runs).
//
// Settings are kept apart from the mutable state: a World copies its SimParams
// at construction. Every field has its unit and default here; validate() names
// the field and the value of anything out of range.
#pragma once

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

Scheme parse_scheme(const std::string& name);  ///< "constant" | "global" | "individual" | "individual-binned"
std::string scheme_name(Scheme s);
/// True for the schemes that update only the active particles (Algorithm 1).
inline bool is_individual(Scheme s) { return s == Scheme::Individual || s == Scheme::IndividualBinned; }

struct SimParams {
    Real particle_radius = 0.01;       ///< r [m]; spacing d = 2r, kernel support h = 4r
    Real rest_density = 1000;          ///< ρ0 [kg/m^3]
    Real speed_of_sound = 20;          ///< c [m/s] of the Tait equation, B = ρ0 c²/γ
    Real gamma = 7;                    ///< Tait exponent γ [-]
    Real viscosity = 0.05;             ///< artificial viscosity α between fluid particles [-]
    /// friction σ at solid boundaries, Eq. 11 [-]. It also damps the wall-normal motion
    /// of the first fluid layer: with σ ≲ 0.1 a tank at rest never settles (measured).
    Real boundary_friction = 0.3;
    /// γ_b in Ψ_b = γ_b ρ0 V_b (Eq. 8). A single layer of boundary particles one spacing
    /// behind the first fluid layer, with γ_b = 1, overestimates the density there by 6%
    /// (flat wall), 11% (edge) and 15% (corner), and Σ Ψ ∇W by 43% against the missing
    /// half-lattice it stands for; γ_b = 0.7 brings the densities within 1.5% below ρ0
    /// and the gradient sum within 0.1% (cf. γ = 0.7 of Gissler et al. 2019) [-]
    Real boundary_volume_factor = 0.7;
    /// Depth of a rigid body's boundary-particle layer behind its surface, in particle
    /// radii r. The settled fluid keeps its Shepard-1/2 surface r in front of a layer of
    /// boundary particles (measured at tank walls and at floating cubes), so r behind the
    /// surface, as for the static solids, makes a body displace its geometric volume [-]
    Real body_layer_depth = 1.0;
    /// The pressure a rigid body's boundary particle k carries into Eqs. 10 and 12. true:
    /// its own, extrapolated from the fluid around it as for a wall at rest (Adami et al.
    /// 2012), p_k = Σ_i (p_i + ρ_i g·(x_k − x_i)) W_ik / Σ_i W_ik; false: the fluid
    /// particle's own p_i, mirrored (the paper's Eq. 10). With the mirror, fluid below a
    /// particle of a vertical face pushes it up harder than fluid above pushes it down (p_i
    /// grows with depth), so the side faces of a floating cube carry 11% of its weight and
    /// the draft error grows with the draft; one p_k per boundary particle gives no such
    /// lift (bench/rigid/REPORT.md) [bool]
    bool extrapolate_body_pressure = true;
    bool clamp_negative_pressure = true;  ///< p < 0 set to 0 (no tensile state)
    Real adhesion = 0;                 ///< k of Eq. 10 for p < 0 at boundaries, in [0, 2] [-]
    Vec3 gravity = Vec3(0, -9.81, 0);  ///< g [m/s^2]
    Scheme scheme = Scheme::Global;    ///< time-step rule
    Real dt_fixed = 1e-4;              ///< Δt of the constant scheme [s]
    Real dt_max = 5e-3;                ///< upper bound of adaptive steps [s]
    Real lambda_v = 0.4;               ///< CFL factor λ_v, Eq. 15 [-]
    Real lambda_f = 0.25;              ///< force factor λ_f, Eq. 18/20 [-]
    Real lambda_c = 0.2;               ///< acoustic factor λ_c: Δt ≤ λ_c h/c (= 0.4 d/c); 0 switches it off [-]
    int reorder_every = 32;            ///< steps between reorderings of the particle arrays (0: never)
    bool force_all_active = false;     ///< individual scheme: every particle active every step (a test of the scheme)

    Real spacing() const { return 2 * particle_radius; }        ///< d [m]
    Real support() const { return 4 * particle_radius; }        ///< h [m]
    Real tait_stiffness() const { return rest_density * speed_of_sound * speed_of_sound / gamma; }  ///< B [Pa]
};

/// The step-size defaults of a scheme. Global and constant: λ_v = 0.4, λ_f = 0.25 (Becker
/// & Teschner) with the acoustic cap λ_c = 0.2. Individual: the paper's λ_v = 0.05,
/// λ_f = 0.025 ("the method needs small parameters for the asynchrony mechanism"),
/// acoustic cap off, so that particles at rest may sleep up to dt_max.
void apply_scheme_defaults(SimParams& p, Scheme s);

/// Throws std::invalid_argument naming the first field out of range and its value.
void validate(const SimParams& p);

}  // namespace itsph
