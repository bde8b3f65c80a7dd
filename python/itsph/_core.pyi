# Generated with pybind11-stubgen from the built itsph._core; regenerate after changing the bindings.
"""
itsph engine (C++): WCSPH with Akinci boundaries and individual time stepping
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BlowUpError', 'Box', 'BuiltinScene', 'SceneSetup', 'SimParams', 'World', 'akinci_volumes', 'builtin_scene', 'builtin_scene_names', 'default_speed_of_sound', 'find_neighbors', 'kernel_grad_w', 'kernel_w', 'lattice_kernel_sum', 'parameter_table', 'sample_box_surface']
class SimParams:
    """
    Simulation settings; SI units. Each property's doc, unit and valid range: itsph.PARAMETERS, _core.parameter_table().
    """
    def __init__(self) -> None:
        ...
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
    def lambda_c(self) -> float:
        """
        acoustic factor λ_c: Δt ≤ λ_c h/c; its default depends on the scheme [-]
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
    def lambda_v(self) -> float:
        """
        CFL factor λ_v: Δt ≤ λ_v h/v_max (Eq. 15); its default depends on the scheme [-]
        """
    @lambda_v.setter
    def lambda_v(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def particle_radius(self) -> float:
        """
        particle radius r; spacing d = 2r, kernel support h = 4r (a scene sets it from its particle count) [m]
        """
    @particle_radius.setter
    def particle_radius(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def reorder_every(self) -> int:
        """
        steps between Z-order reorderings of the particle arrays, for locality [steps]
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
        time stepping: constant (Δt = dt_fixed), global (adaptive, Eqs. 15–19), individual (Algorithm 1) or individual-binned (Algorithm 1 in power-of-two bins); setting it sets lambda_v, lambda_f and lambda_c to the scheme's defaults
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
    def support(self) -> float:
        """
        h = 4r [m]
        """
    @property
    def viscosity(self) -> float:
        """
        artificial viscosity α between fluid particles [-]
        """
    @viscosity.setter
    def viscosity(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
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
class SceneSetup:
    """
    Scene geometry: container, fluid blocks, obstacles
    """
    container: Box
    open_top: bool
    def __init__(self) -> None:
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
    def probes(self) -> list[ProbeSettings]:
        ...
    @property
    def setup(self) -> SceneSetup:
        ...
class ProbeSettings:
    """One probe: kind (height, pressure, front), name and where (SI units)"""
    name: str
    kind: str
    position: tuple[float, float, float]
    y_lo: float
    y_hi: float
    normal: tuple[float, float, float]
    offset: float
    axis: int
    direction: int
    min_neighbors: int
    def __init__(self) -> None:
        ...
class ProbeSet:
    """Probes validated against a world's domain; sample() reads its fluid state"""
    @typing.overload
    def __init__(self, probes: collections.abc.Sequence[ProbeSettings], world: World) -> None:
        ...
    @typing.overload
    def __init__(self, probes: collections.abc.Sequence[ProbeSettings], domain: Box, particle_radius: typing.SupportsFloat) -> None:
        ...
    @property
    def probes(self) -> list[ProbeSettings]:
        ...
    @property
    def names(self) -> list[str]:
        ...
    def line_samples(self, probe: typing.SupportsInt) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def sample(self, world: World) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def sample_state(self, positions: typing.Any, densities: typing.Any, pressures: typing.Any, mass: typing.SupportsFloat) -> numpy.typing.NDArray[numpy.float64]:
        ...
class BlowUpError(RuntimeError):
    pass
class World:
    """
    A running simulation: fluid, solids, neighbour search and clock
    """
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
    def take_body_log(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (rows, 22) per-body rows recorded since the last take, one per body per step (columns: body_log_columns); empty without bodies
        """
    def save_checkpoint(self) -> dict[str, numpy.ndarray]:
        """
        the complete dynamic state as a dict of NumPy arrays (copies), for np.savez
        """
    def restore_checkpoint(self, state: dict[str, numpy.ndarray]) -> None:
        """
        restore a state from save_checkpoint (of a World built from the same params and scene); ValueError naming the first bad field, leaving the World unchanged
        """
    body_log_columns: typing.ClassVar[list[str]]
    recording_body_log: bool
    @property
    def contact_points(self) -> int:
        """
        contact points in Bullet's persistent manifolds now (0 without bodies)
        """
    def boundary_neighbors(self) -> tuple:
        """
        CSR (offsets, indices) of the boundary neighbours of every fluid particle
        """
    def build_grid(self) -> None:
        ...
    def compute_accelerations(self) -> None:
        ...
    def compute_density_pressure(self) -> None:
        ...
    def find_neighbors(self) -> None:
        ...
    def fluid_neighbors(self) -> tuple:
        """
        CSR (offsets, indices) of the fluid neighbours of every fluid particle (itself included)
        """
    def reorder(self) -> None:
        ...
    def step(self, max_dt: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        ...
    @property
    def accelerations(self) -> numpy.ndarray:
        ...
    @property
    def active(self) -> numpy.ndarray:
        """
        (N,) 1 where the particle was updated in the last step (individual scheme; empty otherwise)
        """
    @property
    def boundary_count(self) -> int:
        ...
    @property
    def boundary_positions(self) -> numpy.ndarray:
        ...
    @property
    def boundary_volumes(self) -> numpy.ndarray:
        ...
    @property
    def bins(self) -> numpy.ndarray:
        """
        (N,) step level b: Δt_i = dt_max / 2^b (individual-binned scheme; empty otherwise)
        """
    @property
    def due_ticks(self) -> numpy.ndarray:
        """
        (N,) tick of the next update, in ticks of dt_max / 2^40 (individual-binned scheme; empty otherwise)
        """
    @property
    def condition_dt(self) -> numpy.ndarray:
        """
        (N,) Δt'_i [s] (individual scheme; empty otherwise)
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
    def domain(self) -> Box:
        ...
    @property
    def fluid_count(self) -> int:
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
        ...
    @property
    def velocities(self) -> numpy.ndarray:
        ...
def akinci_volumes(x: typing.Any, h: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    ...
def builtin_scene(name: str, particles: typing.SupportsInt | typing.SupportsIndex = 0) -> BuiltinScene:
    ...
def builtin_scene_names() -> list[str]:
    ...
def default_speed_of_sound(setup: SceneSetup, gravity: typing.Any) -> float:
    ...
def find_neighbors(query: typing.Any, points: typing.Any, h: typing.SupportsFloat | typing.SupportsIndex, domain: Box, rows: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] | None = None) -> tuple[numpy.typing.NDArray[numpy.uint32], numpy.typing.NDArray[numpy.uint32]]:
    """
    CSR neighbour lists of query points (or the subset `rows`) among points, |x_ij| < h
    """
def kernel_grad_w(x: typing.Any, h: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    cubic spline gradient at offsets x (N, 3)
    """
def kernel_w(r: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], h: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    cubic spline W(r) for distances r (flattened)
    """
def lattice_kernel_sum(h: typing.SupportsFloat | typing.SupportsIndex, spacing: typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def parameter_table() -> list:
    """
    every SimParams field once, in declaration order: dicts with name, type ('float', 'int', 'bool', 'vec3', 'scheme'), default (of SimParams(); lambda_v/f/c: the global scheme's), unit, rule (text), doc, and the rule as data: min, max (None: unbounded), min_inclusive, max_inclusive, finite, choices (scheme names)
    """
def sample_box_surface(box: Box, spacing: typing.SupportsFloat | typing.SupportsIndex, open_top: bool = False) -> numpy.typing.NDArray[numpy.float64]:
    ...
