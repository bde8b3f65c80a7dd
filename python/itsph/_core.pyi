"""
itsph engine (C++): WCSPH with Akinci boundaries and individual time stepping
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BlowUpError', 'Box', 'BuiltinScene', 'MeshShape', 'ProbeSet', 'ProbeSettings', 'RigidBodySettings', 'SceneSetup', 'SimParams', 'World', 'akinci_volumes', 'builtin_scene', 'builtin_scene_names', 'check_scene', 'default_speed_of_sound', 'find_neighbors', 'kernel_grad_w', 'kernel_w', 'lattice_kernel_sum', 'parameter_table', 'sample_box_surface', 'set_simd_level', 'simd_level', 'wall_normals']
class SimParams:
    """
    Simulation settings; SI units. Each property's doc, unit and valid range: itsph.PARAMETERS, _core.parameter_table().
    """
    def __init__(self) -> None:
        ...
    def apply_density_model_defaults(self) -> None:
        """
        set lambda_c to the default of the scheme under the density model (individual schemes: 0 under summation, 0.2 under continuity; others 0.2)
        """
    def apply_pressure_solver_defaults(self, pressure_solver: str) -> None:
        """
        set the pressure solver and the settings it brings (dfsph: the weakly compressible model's own settings back to their defaults)
        """
    def apply_scheme_defaults(self, scheme: str) -> None:
        """
        set the scheme and its step-size defaults (lambda_v, lambda_f, lambda_c)
        """
    def validate(self) -> None:
        """
        raise ValueError naming the first field out of its rule, its value and the rule
        """
    @property
    def adhesion(self) -> float:
        """
        k of paper Eq. 10 for p < 0 at boundaries (with clamp_negative_pressure false) [-]
        """
    @adhesion.setter
    def adhesion(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def body_layer_depth(self) -> float:
        """
        depth of a rigid body's boundary-particle layer behind its surface, in particle radii [r]
        """
    @body_layer_depth.setter
    def body_layer_depth(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def boundary_friction(self) -> float:
        """
        friction σ at solid boundaries (paper Eq. 11); below about 0.1 a tank at rest never settles [-]
        """
    @boundary_friction.setter
    def boundary_friction(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def boundary_friction_model(self) -> str:
        """
        the velocity σ's Π_ik acts on at a static wall: eq11 (v_ik, the paper's: it damps the approach and the slip) or normal (v_ik's component along the wall's normal n_k: the approach only, a free-slip wall); body particles keep eq11
        """
    @boundary_friction_model.setter
    def boundary_friction_model(self, arg1: str) -> None:
        ...
    @property
    def boundary_volume_factor(self) -> float:
        """
        γ_b in Ψ_b = γ_b ρ0 V_b (paper Eq. 8); 0.7 puts the density at a wall within 1.5% of ρ0 [-]
        """
    @boundary_volume_factor.setter
    def boundary_volume_factor(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def clamp_negative_pressure(self) -> bool:
        """
        set p < 0 to 0 (no tensile state)
        """
    @clamp_negative_pressure.setter
    def clamp_negative_pressure(self, arg1: bool) -> None:
        ...
    @property
    def delta(self) -> float:
        """
        δ of the density diffusion term, δ (h/2) c Σ_j ψ_ij·∇W_ij m/ρ_j [-]
        """
    @delta.setter
    def delta(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def density_diffusion(self) -> str:
        """
        continuity only: density diffusion in dρ/dt, none, molteni (Molteni & Colagrossi 2009) or fourtakas (its hydrostatic part removed, Fourtakas et al. 2019)
        """
    @density_diffusion.setter
    def density_diffusion(self, arg1: str) -> None:
        ...
    @property
    def density_model(self) -> str:
        """
        summation: ρ from the kernel sum every step (Eq. 9); continuity: ρ integrated from dρ/dt (Eq. 1) with the schemes' Euler step, from initial_pressure at t = 0; setting it sets lambda_c to the scheme's default under it
        """
    @density_model.setter
    def density_model(self, arg1: str) -> None:
        ...
    @property
    def dfsph_chebyshev(self) -> float:
        """
        dfsph: the spectral radius ρ the Chebyshev acceleration of the density solve's relaxed Jacobi iterations assumes (Wang 2015): from the third iteration on, π ← max(ω_k (π_Jacobi − π_prev) + π_prev, 0), ω_2 = 2/(2 − ρ²), ω_k+1 = 4/(4 − ρ² ω_k); 0: plain relaxed Jacobi (the divergence solve's, always) [-]
        """
    @dfsph_chebyshev.setter
    def dfsph_chebyshev(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dfsph_max_error(self) -> float:
        """
        dfsph: the density solve stops when the average compression is at most this percentage of ρ0 [%]
        """
    @dfsph_max_error.setter
    def dfsph_max_error(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dfsph_max_error_v(self) -> float:
        """
        dfsph: the divergence solve stops when the average Dρ/Dt is at most this percentage of ρ0 per Δt [%]
        """
    @dfsph_max_error_v.setter
    def dfsph_max_error_v(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dfsph_max_iterations(self) -> int:
        """
        dfsph: density solve iterations at most
        """
    @dfsph_max_iterations.setter
    def dfsph_max_iterations(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dfsph_max_iterations_v(self) -> int:
        """
        dfsph: divergence solve iterations at most (0: no divergence solve)
        """
    @dfsph_max_iterations_v.setter
    def dfsph_max_iterations_v(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dfsph_min_iterations(self) -> int:
        """
        dfsph: density solve iterations at least
        """
    @dfsph_min_iterations.setter
    def dfsph_min_iterations(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dfsph_min_iterations_v(self) -> int:
        """
        dfsph: divergence solve iterations at least
        """
    @dfsph_min_iterations_v.setter
    def dfsph_min_iterations_v(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dt_fixed(self) -> float:
        """
        Δt of the constant scheme [s]
        """
    @dt_fixed.setter
    def dt_fixed(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dt_max(self) -> float:
        """
        upper bound of the adaptive steps [s]
        """
    @dt_max.setter
    def dt_max(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def extrapolate_body_pressure(self) -> bool:
        """
        a body's boundary particle carries the pressure extrapolated from the fluid around it (Adami et al. 2012); false: the fluid particle's own, mirrored (paper Eq. 10)
        """
    @extrapolate_body_pressure.setter
    def extrapolate_body_pressure(self, arg1: bool) -> None:
        ...
    @property
    def force_all_active(self) -> bool:
        """
        individual schemes: update every particle every step (then equal to global bit for bit; a test of the scheme)
        """
    @force_all_active.setter
    def force_all_active(self, arg1: bool) -> None:
        ...
    @property
    def gamma(self) -> float:
        """
        Tait exponent γ [-]
        """
    @gamma.setter
    def gamma(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravity(self) -> tuple:
        """
        gravity g (y up) [m/s^2]
        """
    @gravity.setter
    def gravity(self, arg1: typing.Any) -> None:
        ...
    @property
    def initial_pressure(self) -> str:
        """
        continuity only: the state at t = 0, zero (ρ = ρ0), hydrostatic (p = ρ0 |g| times the depth below the top particle of the column + r, ρ from Tait) or released (the pressure at the instant a column is released: Laplace's equation on the initial lattice, p = 0 on every free face, ∂p/∂n = ρ0 g·n at walls; hydrostatic behind a dam-break column, zero at its open face)
        """
    @initial_pressure.setter
    def initial_pressure(self, arg1: str) -> None:
        ...
    @property
    def kernel(self) -> str:
        """
        the smoothing kernel W: cubic (the cubic spline, Monaghan 1992) or wendland (Wendland C2)
        """
    @kernel.setter
    def kernel(self, arg1: str) -> None:
        ...
    @property
    def kinematic_viscosity(self) -> float:
        """
        ν of the laminar viscosity; water's at 20 °C (1.0016 mPa s / 998.2 kg/m^3, IAPWS 2008) [m^2/s]
        """
    @kinematic_viscosity.setter
    def kinematic_viscosity(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lambda_c(self) -> float:
        """
        acoustic factor λ_c: Δt ≤ λ_c h/c; its default depends on the scheme, and under the individual schemes on the density model (continuity: 0.2); setting density_model sets it to that default [-]
        """
    @lambda_c.setter
    def lambda_c(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lambda_f(self) -> float:
        """
        force factor λ_f: Δt ≤ λ_f √(h/a_max) (Eqs. 18, 20); its default depends on the scheme [-]
        """
    @lambda_f.setter
    def lambda_f(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lambda_nu(self) -> float:
        """
        dfsph: viscous factor λ_ν, Δt ≤ λ_ν h/(c max(viscosity, boundary_friction)): the explicit viscosity and wall friction scale with c, which no longer bounds the step; under the individual schemes the friction's bound holds only for the particles with boundary neighbours [-]
        """
    @lambda_nu.setter
    def lambda_nu(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lambda_v(self) -> float:
        """
        CFL factor λ_v: Δt ≤ λ_v h/v_max (Eq. 15); its default depends on the scheme (and under dfsph: 0.2) [-]
        """
    @lambda_v.setter
    def lambda_v(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbor_skin(self) -> float:
        """
        Verlet skin in particle radii: neighbour candidates within h + skin are found on the grid and reused until some fluid or body particle has moved half the skin; each step's lists are the candidates within h (0: a grid search every step) [r]
        """
    @neighbor_skin.setter
    def neighbor_skin(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outflow(self) -> str:
        """
        a fluid particle that ends a step outside the domain: error (a BlowUpError) or remove (taken out of the simulation, counted in stats['escaped'], with its mass, when it left through the domain's top face over an open top; through another face, or at speed_of_sound or faster, or the fluid's mechanical energy up by half its initial potential range, a BlowUpError)
        """
    @outflow.setter
    def outflow(self, arg1: str) -> None:
        ...
    @property
    def particle_radius(self) -> float:
        """
        particle radius r; spacing d = 2r, kernel support h = support_factor d (a scene sets it from its particle count) [m]
        """
    @particle_radius.setter
    def particle_radius(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pressure_solver(self) -> str:
        """
        wcsph (p from ρ by the Tait equation, c bounds the step: lambda_c) or dfsph (divergence-free SPH, Bender & Koschier 2017: p solved by relaxed Jacobi iterations so that Dρ/Dt = 0 and ρ = ρ0; the step is bound by the flow alone, lambda_c unused; c only scales the viscosity and friction); dfsph needs summation density and mirrors p_i at every boundary; setting it to dfsph sets density_model, density_diffusion, initial_pressure and wall_pressure to their defaults, lambda_v to 0.2 and lambda_f to 0.25 under every scheme, and step_ratio to 2
        """
    @pressure_solver.setter
    def pressure_solver(self, arg1: str) -> None:
        ...
    @property
    def reorder_every(self) -> int:
        """
        steps between Z-order reorderings of the particle arrays, for locality (with neighbor_skin > 0: at the first rebuild of the lists after that many steps) [steps]
        """
    @reorder_every.setter
    def reorder_every(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_density(self) -> float:
        """
        rest density ρ0 [kg/m^3]
        """
    @rest_density.setter
    def rest_density(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scheme(self) -> str:
        """
        time stepping: constant (Δt = dt_fixed), global (adaptive, Eqs. 15–19), individual (Algorithm 1) or individual-binned (Algorithm 1 in power-of-two bins); setting it sets lambda_v, lambda_f and lambda_c to the scheme's defaults (lambda_c: under its density model)
        """
    @scheme.setter
    def scheme(self, arg1: str) -> None:
        ...
    @property
    def spacing(self) -> float:
        """
        d = 2r [m]
        """
    @property
    def speed_of_sound(self) -> float:
        """
        c of the Tait equation p = B((ρ/ρ0)^γ − 1), B = ρ0 c²/γ; a scene with fluid sets it to 10 √(2gH), H the fluid's height [m/s]
        """
    @speed_of_sound.setter
    def speed_of_sound(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step_ratio(self) -> float:
        """
        individual schemes: no particle's step more than this times a neighbour's (Saitoh & Makino 2009), over its own list and the active particles' fresh lists, so that a sleeping particle whose neighbour's step dropped wakes at the next step; setting pressure_solver to dfsph sets it to 2 [-]
        """
    @step_ratio.setter
    def step_ratio(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def support(self) -> float:
        """
        h = support_factor · 2r [m]
        """
    @property
    def support_factor(self) -> float:
        """
        kernel support h in spacings d = 2r (2: h = 4r); the neighbour search, the time-step conditions (λ h) and the viscosity (α h c) follow h [d]
        """
    @support_factor.setter
    def support_factor(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscosity(self) -> float:
        """
        artificial viscosity α between fluid particles (paper Eq. 11), under either viscosity_model [-]
        """
    @viscosity.setter
    def viscosity(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscosity_model(self) -> str:
        """
        the viscosity between fluid particles: artificial (α alone, on approaching pairs) or laminar (ν ∇²v with kinematic_viscosity, Morris et al. 1997, on every pair, added to α's; viscosity 0 for it alone); σ at the boundaries either way
        """
    @viscosity_model.setter
    def viscosity_model(self, arg1: str) -> None:
        ...
    @property
    def wall_pressure(self) -> str:
        """
        the pressure a static wall's boundary particle carries into Eq. 10: mirrored (the fluid particle's own p_i, the paper's) or extrapolated from the fluid around it (Adami et al. 2012)
        """
    @wall_pressure.setter
    def wall_pressure(self, arg1: str) -> None:
        ...
class Box:
    """
    Axis-aligned box [lo, hi] in metres
    """
    def __init__(self, lo: typing.Any, hi: typing.Any) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def hi(self) -> tuple:
        ...
    @property
    def lo(self) -> tuple:
        ...
class MeshShape:
    """
    A closed triangle mesh in its body frame (centre of mass at 0, principal axes), read and measured by itsph.mesh; immutable
    """
    def __init__(self, file: str, vertices: typing.Any, triangles: typing.Any, volume: typing.SupportsFloat | typing.SupportsIndex, inertia_per_density: typing.Any, pieces: collections.abc.Sequence[typing.Any], planes: collections.abc.Sequence[typing.Any], surface: typing.Any) -> None:
        ...
    def distances(self, points: typing.Any) -> list[float]:
        """
        distance of each body-frame point from the nearest triangle [m]
        """
    def winding_numbers(self, points: typing.Any) -> list[float]:
        """
        generalised winding number of each body-frame point (1 inside, 0 outside)
        """
    @property
    def file(self) -> str:
        ...
    @property
    def piece_count(self) -> int:
        """
        number of convex pieces (Bullet and the guard)
        """
    @property
    def surface_count(self) -> int:
        """
        number of boundary particles
        """
    @property
    def triangles(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (F, 3) vertex indices (a copy)
        """
    @property
    def vertices(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (V, 3) body frame [m] (a copy)
        """
    @property
    def volume(self) -> float:
        """
        [m^3]
        """
class RigidBodySettings:
    """
    A dynamic box, or a mesh body (dynamic or static), coupled to the fluid through Bullet; SI units
    """
    def __init__(self) -> None:
        ...
    @property
    def angular_velocity(self) -> tuple:
        """
        [rad/s]
        """
    @angular_velocity.setter
    def angular_velocity(self, arg1: typing.Any) -> None:
        ...
    @property
    def box_centre(self) -> tuple:
        """
        centre of the bounding box `size` in the body frame [m] (0 for a box)
        """
    @box_centre.setter
    def box_centre(self, arg1: typing.Any) -> None:
        ...
    @property
    def density(self) -> float:
        """
        [kg/m^3]
        """
    @density.setter
    def density(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> float:
        ...
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        [kg]
        """
    @property
    def mesh(self) -> MeshShape:
        """
        the body's triangle mesh (MeshShape), None for a box
        """
    @mesh.setter
    def mesh(self, arg1: MeshShape) -> None:
        ...
    @property
    def orientation(self) -> tuple[float, float, float, float]:
        """
        unit quaternion (w, x, y, z), body to world
        """
    @orientation.setter
    def orientation(self, arg1: typing.Any) -> None:
        ...
    @property
    def position(self) -> tuple:
        """
        centre of mass [m]
        """
    @position.setter
    def position(self, arg1: typing.Any) -> None:
        ...
    @property
    def restitution(self) -> float:
        ...
    @restitution.setter
    def restitution(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def size(self) -> tuple:
        """
        edge lengths [m]
        """
    @size.setter
    def size(self, arg1: typing.Any) -> None:
        ...
    @property
    def velocity(self) -> tuple:
        """
        [m/s]
        """
    @velocity.setter
    def velocity(self, arg1: typing.Any) -> None:
        ...
class SceneSetup:
    """
    Scene geometry: container, fluid blocks, obstacles, rigid bodies
    """
    container: Box
    open_top: bool
    def __init__(self) -> None:
        ...
    @property
    def bodies(self) -> list[RigidBodySettings]:
        ...
    @bodies.setter
    def bodies(self, arg0: collections.abc.Sequence[RigidBodySettings]) -> None:
        ...
    @property
    def fluid_blocks(self) -> list[Box]:
        ...
    @fluid_blocks.setter
    def fluid_blocks(self, arg0: collections.abc.Sequence[Box]) -> None:
        ...
    @property
    def obstacles(self) -> list[Box]:
        ...
    @obstacles.setter
    def obstacles(self, arg0: collections.abc.Sequence[Box]) -> None:
        ...
class BuiltinScene:
    @property
    def description(self) -> str:
        ...
    @property
    def end_time(self) -> float:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def params(self) -> SimParams:
        ...
    @property
    def probes(self) -> list[...]:
        ...
    @property
    def setup(self) -> SceneSetup:
        ...
class BlowUpError(RuntimeError):
    pass
class World:
    """
    A running simulation: fluid, solids, neighbour search and clock
    """
    body_log_columns: typing.ClassVar[list] = ['step', 'time', 'body', 'x', 'y', 'z', 'qw', 'qx', 'qy', 'qz', 'vx', 'vy', 'vz', 'wx', 'wy', 'wz', 'fx', 'fy', 'fz', 'tx', 'ty', 'tz']
    @typing.overload
    def __init__(self, params: SimParams, setup: SceneSetup) -> None:
        ...
    @typing.overload
    def __init__(self, params: SimParams, domain: Box, positions: typing.Any, velocities: typing.Any, boundary_positions: typing.Any) -> None:
        ...
    def advance_to(self, until: typing.SupportsFloat | typing.SupportsIndex, check_signals_every: typing.SupportsInt | typing.SupportsIndex = 50) -> None:
        """
        step to time `until` [s]; Python signal handlers run every `check_signals_every` steps, and an exception they raise stops the run after the last completed step
        """
    def boundary_neighbors(self) -> tuple:
        """
        CSR (offsets, indices) of the boundary neighbours of every fluid particle
        """
    def build_grid(self) -> None:
        ...
    def compute_accelerations(self) -> None:
        ...
    def compute_body_forces(self) -> None:
        ...
    def compute_body_pressures(self) -> None:
        """
        with extrapolate_body_pressure, p_k of every body particle, and with wall_pressure = extrapolated, of every static one (after find_neighbors, before the accelerations)
        """
    def compute_density_pressure(self) -> None:
        ...
    def compute_density_rates(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        dρ/dt of every particle (Eq. 1 and the density diffusion of the continuity model) from the current positions, velocities and densities, returned as a new (N,) array [kg/m^3/s]
        """
    def find_neighbors(self) -> None:
        ...
    def fluid_neighbors(self) -> tuple:
        """
        CSR (offsets, indices) of the fluid neighbours of every fluid particle (itself included)
        """
    def frame_fields(self) -> dict:
        """
        the per-particle arrays the fluid frames write, by point-data name (read-only views, in the engine's field order: the fluid's, then the scheme's)
        """
    def reorder(self) -> None:
        ...
    def restore_checkpoint(self, state: dict) -> None:
        """
        restore a state from save_checkpoint (of a World built from the same params and scene); ValueError naming the first bad field, leaving the World unchanged
        """
    def save_checkpoint(self) -> dict:
        """
        the complete dynamic state as a dict of NumPy arrays (copies), for np.savez
        """
    def step(self, max_dt: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        ...
    def take_body_log(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (rows, 22) per-body rows recorded since the last take, one per body per step (columns: body_log_columns); empty without bodies
        """
    @property
    def accelerations(self) -> numpy.ndarray:
        ...
    @property
    def active(self) -> numpy.ndarray:
        """
        (N,) 1 where the particle was updated in the last step (individual scheme; empty otherwise)
        """
    @property
    def bins(self) -> numpy.ndarray:
        """
        (N,) step level b: Δt_i = dt_max / 2^b (individual-binned scheme; empty otherwise)
        """
    @property
    def bodies(self) -> list:
        """
        state of each rigid body after the last step: pose, velocities, fluid force and torque (SI)
        """
    @property
    def boundary_body(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (B,) body index of each boundary particle, -1 for static solids (a copy)
        """
    @property
    def boundary_count(self) -> int:
        ...
    @property
    def boundary_forces(self) -> numpy.ndarray:
        """
        (dynamic particles, 3) force of the fluid on each particle of a body, Eq. 12 [N]
        """
    @property
    def boundary_positions(self) -> numpy.ndarray:
        ...
    @property
    def boundary_pressures(self) -> numpy.ndarray:
        """
        (dynamic particles,) p_k of each particle of a body, extrapolated from the fluid around it [Pa]
        """
    @property
    def boundary_psi(self) -> numpy.ndarray:
        """
        (B,) Psi_b = gamma_b rho0 V_b [kg]
        """
    @property
    def boundary_velocities(self) -> numpy.ndarray:
        ...
    @property
    def boundary_volumes(self) -> numpy.ndarray:
        ...
    @property
    def condition_dt(self) -> numpy.ndarray:
        """
        (N,) Δt'_i [s] (individual scheme; empty otherwise)
        """
    @property
    def contact_points(self) -> int:
        """
        contact points in Bullet's persistent manifolds now (0 without bodies)
        """
    @property
    def created_count(self) -> int:
        """
        fluid particles the world was built with (ids 0 .. created_count - 1)
        """
    @property
    def densities(self) -> numpy.ndarray:
        ...
    @property
    def density_rate(self) -> numpy.ndarray:
        """
        (N,) dρ/dt at each particle's last update [kg/m^3/s] (individual scheme; empty otherwise)
        """
    @property
    def dfsph_divergence_pressures(self) -> numpy.ndarray:
        """
        pressure_solver = dfsph: P = p dt of the last divergence solve, the next one's warm start [Pa s], (N,) (empty under wcsph)
        """
    @property
    def dfsph_pressures(self) -> numpy.ndarray:
        """
        pressure_solver = dfsph: p of the last density solve, the next one's warm start [Pa], (N,) (empty under wcsph)
        """
    @property
    def domain(self) -> Box:
        ...
    @property
    def due_ticks(self) -> numpy.ndarray:
        """
        (N,) tick of the next update, in ticks of dt_max / 2^40 (individual-binned scheme; empty otherwise)
        """
    @property
    def fluid_count(self) -> int:
        ...
    @property
    def has_bullet_world(self) -> bool:
        ...
    @property
    def ids(self) -> numpy.ndarray:
        ...
    @property
    def individual_dt(self) -> numpy.ndarray:
        """
        (N,) Δt_i [s] (individual scheme; empty otherwise)
        """
    @property
    def last_report(self) -> dict:
        ...
    @property
    def list_builds(self) -> int:
        """
        neighbour lists built from the grid so far: every step without neighbor_skin, with it the Verlet candidate rebuilds
        """
    @property
    def mass(self) -> float:
        """
        fluid particle mass [kg]
        """
    @property
    def params(self) -> SimParams:
        ...
    @property
    def positions(self) -> numpy.ndarray:
        ...
    @property
    def pressures(self) -> numpy.ndarray:
        ...
    @property
    def recording_body_log(self) -> bool:
        """
        record one row per body per step for take_body_log (default on; only with bodies)
        """
    @recording_body_log.setter
    def recording_body_log(self, arg1: bool) -> None:
        ...
    @property
    def rho_last(self) -> numpy.ndarray:
        """
        (N,) density at each particle's last update [kg/m^3] (individual scheme; empty otherwise)
        """
    @property
    def stats(self) -> dict:
        ...
    @property
    def step_count(self) -> int:
        ...
    @property
    def t_last(self) -> numpy.ndarray:
        """
        (N,) time of each particle's last update [s] (individual scheme; empty otherwise)
        """
    @property
    def time(self) -> float:
        ...
    @property
    def total_mass(self) -> float:
        """
        mass of the fluid particles in the simulation now; escaped ones (outflow = 'remove') took theirs with them [kg]
        """
    @property
    def velocities(self) -> numpy.ndarray:
        ...
    @property
    def wall_pressures(self) -> numpy.ndarray:
        """
        (static particles,) p_k of each static boundary particle with wall_pressure = extrapolated (empty otherwise) [Pa]
        """
class ProbeSettings:
    """
    One probe: kind (height, pressure, front), name and where (SI units)
    """
    def __init__(self) -> None:
        ...
    @property
    def axis(self) -> int:
        """
        front: 0 (x), 1 (y), 2 (z)
        """
    @axis.setter
    def axis(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def direction(self) -> int:
        """
        front: +1 largest coordinate, -1 smallest
        """
    @direction.setter
    def direction(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def kind(self) -> str:
        """
        'height', 'pressure' or 'front'
        """
    @kind.setter
    def kind(self, arg1: str) -> None:
        ...
    @property
    def min_neighbors(self) -> int:
        """
        front: fluid neighbours within h to count
        """
    @min_neighbors.setter
    def min_neighbors(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def name(self) -> str:
        """
        column name in probes.csv
        """
    @name.setter
    def name(self, arg0: str) -> None:
        ...
    @property
    def normal(self) -> tuple:
        """
        pressure: outward normal of the surface, into the fluid
        """
    @normal.setter
    def normal(self, arg1: typing.Any) -> None:
        ...
    @property
    def offset(self) -> float:
        """
        pressure: distance into the fluid [m] (NaN: r)
        """
    @offset.setter
    def offset(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def position(self) -> tuple:
        """
        height: (x, ., z) of the vertical line; pressure: sensor point on the surface [m]
        """
    @position.setter
    def position(self, arg1: typing.Any) -> None:
        ...
    @property
    def y_hi(self) -> float:
        """
        height: upper end of the line [m] (NaN: the domain's)
        """
    @y_hi.setter
    def y_hi(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def y_lo(self) -> float:
        """
        height: lower end of the line [m] (NaN: the domain's)
        """
    @y_lo.setter
    def y_lo(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ProbeSet:
    """
    Probes validated against a world's domain; sample() reads its fluid state
    """
    @typing.overload
    def __init__(self, probes: collections.abc.Sequence[ProbeSettings], world: World) -> None:
        ...
    @typing.overload
    def __init__(self, probes: collections.abc.Sequence[ProbeSettings], domain: Box, particle_radius: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def line_samples(self, probe: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        sample heights of height probe k [m]
        """
    def sample(self, world: World) -> numpy.typing.NDArray[numpy.float64]:
        """
        one reading per probe of the world's current state
        """
    def sample_state(self, positions: typing.Any, densities: typing.Any, pressures: typing.Any, mass: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        one reading per probe of a given state (N, 3), (N,), (N,) and particle mass [kg]
        """
    @property
    def names(self) -> list[str]:
        ...
    @property
    def probes(self) -> list[ProbeSettings]:
        """
        the probes with their defaults filled in (copies)
        """
def akinci_volumes(x: typing.Any, h: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    ...
def builtin_scene(name: str, particles: typing.SupportsInt | typing.SupportsIndex = 0) -> BuiltinScene:
    ...
def builtin_scene_names() -> list[str]:
    ...
def check_scene(setup: SceneSetup) -> None:
    """
    ValueError naming the field, or both objects, when a field of the scene is bad or solids overlap (what World's constructor checks, without sampling any particle)
    """
def default_speed_of_sound(setup: SceneSetup, gravity: typing.Any) -> float:
    ...
def find_neighbors(query: typing.Any, points: typing.Any, h: typing.SupportsFloat | typing.SupportsIndex, domain: Box, rows: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] | None = None) -> tuple[numpy.typing.NDArray[numpy.uint32], numpy.typing.NDArray[numpy.uint32]]:
    """
    CSR neighbour lists of query points (or the subset `rows`) among points, |x_ij| < h
    """
def kernel_grad_w(x: typing.Any, h: typing.SupportsFloat | typing.SupportsIndex, kernel: str = 'cubic') -> numpy.typing.NDArray[numpy.float64]:
    """
    ∇W at offsets x (N, 3), kernel 'cubic' or 'wendland' of support h
    """
def kernel_w(r: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], h: typing.SupportsFloat | typing.SupportsIndex, kernel: str = 'cubic') -> numpy.typing.NDArray[numpy.float64]:
    """
    W(r) for distances r (flattened), kernel 'cubic' or 'wendland' of support h
    """
def lattice_kernel_sum(h: typing.SupportsFloat | typing.SupportsIndex, spacing: typing.SupportsFloat | typing.SupportsIndex, kernel: str = 'cubic') -> float:
    ...
def parameter_table() -> list:
    """
    every SimParams field once, in declaration order: dicts with name, type ('float', 'int', 'bool', 'vec3', 'choice'), default (of SimParams(); lambda_v/f/c: the global scheme's), unit, rule (text), doc, and the rule as data: min, max (None: unbounded), min_inclusive, max_inclusive, finite, choices (the names of a choice's values)
    """
def sample_box_surface(box: Box, spacing: typing.SupportsFloat | typing.SupportsIndex, open_top: bool = False) -> numpy.typing.NDArray[numpy.float64]:
    ...
def set_simd_level(level: str) -> None:
    """
    choose it: auto, avx512, avx2, sse2 or scalar (the same pairs from each; for tests and measurements)
    """
def simd_level() -> str:
    """
    the instruction set of the neighbour search's distance test: avx512, avx2, sse2 or scalar
    """
def wall_normals(x: typing.Any, h: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    (B, 3) the unit normal line of a one-layer wall at each point (sign arbitrary; 0 without neighbours): the smallest principal axis of the neighbours within h, or at an edge or corner the bisector of the faces
    """
