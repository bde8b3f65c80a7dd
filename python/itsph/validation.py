"""What the validation tests (tests/) and studies (bench/) share: experimental data, how an
arrival is read off a signal, the floating-box scene and its submerged fraction (against the level
mass conservation gives too), the Taylor–Green scene, a column of the model's compressible fluid
at rest (the tank's pressure oracle), and Shepard sums along arbitrary points.

The data files ship with the package in ``itsph/data/`` (provenance in its README.md and in
each CSV's header)::

    from itsph import validation
    T, Z = validation.martin_moyce()              # dam-break surge front, column 2:1
    exp = validation.spheric_experiment()         # SPHERIC Test 2: time, P1-P8 [Pa], H1-H4 [m]
    validation.arrival(exp["time"], exp["H3"], validation.ARRIVAL_M)

The oracles of the engine's own terms (NumPy reference kernels) are not here: they stay in
tests/reference.py, written independently of the engine. What is here uses the engine
(:func:`shepard_sum` its kernel, :func:`floating_box` its scenes): it is for measuring, not
for checking the engine against.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import _core
from .scene import Scene

#: The package's data folder (README.md there gives each file's provenance).
DATA = Path(__file__).resolve().parent / "data"
MARTIN_MOYCE_CSV = DATA / "martin_moyce_n2_2.csv"
SPHERIC_CSV = DATA / "spheric_test2_exp.csv"

#: Time shifts T of the Martin & Moyce data tried by :func:`front_error` (their gate took time to open).
MARTIN_MOYCE_SHIFTS = np.round(np.arange(0.0, 0.21, 0.05), 2)
#: The surge front's speed dZ/dT is a least-squares slope over this range of T (the data's: 1.40).
FRONT_SPEED_RANGE = (2.0, 3.4)
#: A wave gauge has "arrived" when the height first exceeds this [m] (as spheric_test2_features.csv).
ARRIVAL_M = 0.01
#: A pressure sensor has "arrived" when its (filtered) signal first exceeds this [Pa] (same file).
ARRIVAL_PA = 500.0
#: Edge of the floating cube of :func:`floating_box` [m].
FLOATING_BOX_SIDE = 0.08


def _data_lines(path: Path) -> list[str]:
    """The lines of a data CSV without its '#' provenance header and blank lines."""
    return [line for line in path.read_text().splitlines() if line and not line.startswith("#")]


def martin_moyce() -> tuple[np.ndarray, np.ndarray]:
    """Martin & Moyce (1952), column twice as high as wide: (T, Z) of three digitisations,
    T = t sqrt(2 g / a), Z = front distance from the back wall / a (a the column's width)."""
    rows = [line.split(",") for line in _data_lines(MARTIN_MOYCE_CSV)][1:]
    return np.array([float(r[4]) for r in rows]), np.array([float(r[5]) for r in rows])


def front_error(T, Z, shift: float) -> float:
    """RMS relative error of a simulated front (T, Z) against the Martin & Moyce data with Z <= 4,
    the data time-shifted by `shift` (the experiment's gate took time to open: its front lags)."""
    Te, Ze = martin_moyce()
    sel = (Ze <= 4) & (Te - shift >= 0)
    Zs = np.interp(Te[sel] - shift, T, Z)
    return float(np.sqrt(np.mean(((Zs - Ze[sel]) / Ze[sel]) ** 2)))


def front_speed(T, Z) -> float:
    """dZ/dT of a front (T, Z), the least-squares slope over FRONT_SPEED_RANGE: a wrong speed,
    which no time shift removes, shows here."""
    T, Z = np.asarray(T), np.asarray(Z)
    sel = (T >= FRONT_SPEED_RANGE[0]) & (T <= FRONT_SPEED_RANGE[1])
    return float(np.polyfit(T[sel], Z[sel], 1)[0])


def spheric_experiment() -> dict[str, np.ndarray]:
    """SPHERIC Test 2 (MARIN, Kleefsman et al. 2005) as {"time" [s], "P1".."P8" [Pa], "H1".."H4" [m]};
    columns in the true H1-H4 order (see the file's header: COLUMN FIX), coordinates z-up."""
    lines = _data_lines(SPHERIC_CSV)
    names = [n.split("_")[0] for n in lines[0].split(",")]
    table = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    return {n: table[:, i] for i, n in enumerate(names)}


def arrival(t, y, threshold: float, t_min: float = 0.0, never: float = math.nan) -> float:
    """The first time t >= t_min at which y > threshold; `never` when it does not happen."""
    t, y = np.asarray(t), np.asarray(y)
    idx = np.nonzero((y > threshold) & (t >= t_min))[0]
    return float(t[idx[0]]) if len(idx) else float(never)


def floating_box(spacings: int, density: float, scheme: str, width: float = 2.5, depth: float = 1.25,
                 sound_factor: float = 1.0, settings: dict | None = None, *,
                 top: float | None = None, tilt: float = 0.0) -> tuple[Scene, float, float]:
    """A cube of edge FLOATING_BOX_SIDE spanning `spacings` particle spacings, of `density` [kg/m^3],
    released with its bottom at the surface of a square tank `width` sides wide with water `depth`
    sides deep (both rounded to whole spacings), under `scheme`; the container's top at `top` [m]
    (default 2.5 sides above the water). Speed of sound: `sound_factor` x the automatic one; further
    `settings` applied last. Eight height probes L0-L7 (Shepard sum >= 1/2, the SPHERIC gauges' rule)
    stand on vertical lines half way between the cube and the walls. `tilt` [deg] turns the cube about
    z, its lowest edge at the surface (45: edge down, where a cube of 0.25 < rho_b/rho0 < 0.75 floats
    stably; face down it is stable only below 0.21 or above 0.79, and tips over).

    Returns (scene, w, h): the tank's width and the water depth [m]. tests/test_rigid.py and
    bench/rigid/ (archimedes.py, faces.py, wall_offset.py) use it."""
    side = FLOATING_BOX_SIDE
    d = side / spacings
    w, h = round(width * side / d) * d, round(depth * side / d) * d  # whole lattice cells
    scene = Scene.box_tank((0, 0, 0), (w, h + 2.5 * side if top is None else top, w), particle_radius=d / 2,
                           scheme=scheme)
    scene.add_fluid_block((0, 0, 0), (w, h, w))
    scene.set(speed_of_sound=sound_factor * scene.auto_speed_of_sound(), **(settings or {}))
    t = math.radians(tilt)
    scene.add_body((side, side, side), density, (w / 2, h + side / 2 * (math.cos(t) + math.sin(t)), w / 2),
                   orientation=(math.cos(t / 2), 0.0, 0.0, math.sin(t / 2)))
    a = (w / 2 + side / 2) / 2  # distance of the ring of lines from the tank's centre line
    for k, (u, v) in enumerate([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]):
        scene.add_probe("height", f"L{k}", position=(w / 2 + u * a, 0.0, w / 2 + v * a))
    return scene, w, h


def taylor_green_box(cells: int, layers: int, nu: float, *, speed: float = 0.02, sound_speed: float = 3.0,
                     particle_radius: float = 0.005, **settings) -> tuple[Scene, float, float]:
    """A Taylor–Green vortex in a closed box: fluid filling [0, L]² × [0, L_z], L = `cells` spacings,
    L_z = `layers` spacings, walls on all six sides, free slip (boundary_friction 0), no gravity,
    the laminar viscosity with ν = `nu` [m²/s] alone (α = 0), c = `sound_speed` [m/s]; further
    `settings` applied last. Set the velocities with :func:`taylor_green_velocity`.

    u = U (sin kx cos ky, −cos kx sin ky, 0), k = π/L, U = `speed`, solves the Navier–Stokes
    equations in this box for all time as U e^(−2νk²t) times the same field, with
    p = −(ρ U²/4)(cos 2kx + cos 2ky) e^(−4νk²t): ∇²u = −2k² u, the walls see u·n = 0 and no
    shear stress (∂u_y/∂x ∝ sin kx vanishes at x = 0, L; likewise at y = 0, L; nothing depends
    on z). So its kinetic energy decays as exp(−4νk²t).

    Returns (scene, k [1/m], the kinetic energy's decay rate 4νk² [1/s])."""
    d = 2 * particle_radius
    L, Lz = cells * d, layers * d
    scene = Scene.box_tank((0, 0, 0), (L, L, Lz), particle_radius=particle_radius, open_top=False,
                           gravity=(0, 0, 0), boundary_friction=0.0, viscosity=0.0, viscosity_model="laminar",
                           kinematic_viscosity=nu, speed_of_sound=sound_speed)
    scene.add_fluid_block((0, 0, 0), (L, L, Lz)).set(**settings)
    k = math.pi / L
    return scene, k, 4 * nu * k * k


def taylor_green_velocity(x, k: float, speed: float = 0.02) -> np.ndarray:
    """u = U (sin kx cos ky, −cos kx sin ky, 0) at the positions x (N, 3) [m/s]."""
    x = np.asarray(x, dtype=np.float64)
    u = np.zeros_like(x)
    u[:, 0] = speed * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])
    u[:, 1] = -speed * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1])
    return u


def taylor_green_decay(cells: int, layers: int, nu: float, *, speed: float = 0.02, periods: float = 1.0,
                       skip: float = 0.1, **settings) -> dict:
    """Run :func:`taylor_green_box` (further `settings` passed to it, e.g. scheme) for `periods`
    e-folding times 1/(4νk²) of the analytic kinetic energy, sampling E = ½ Σ |v|² (per unit
    particle mass) after every step, and fit ln E over t ≥ `skip` of the run (the first part
    holds the acoustic start: p = 0 at t = 0, not the solution's pressure).

    Returns {"measured", "analytic": the decay rates [1/s], "ratio", "particles", "steps",
    "energy_ratio": E(end)/E(0), "t_end" [s]}."""
    from .simulation import Simulation
    scene, k, rate = taylor_green_box(cells, layers, nu, speed=speed, **settings)
    sim = Simulation(scene)
    sim.velocities[:] = taylor_green_velocity(sim.positions, k, speed)
    until = periods / rate
    t, e = [0.0], [0.5 * float(np.sum(np.square(sim.velocities)))]
    while sim.time < until:
        sim.step()
        t.append(sim.time)
        e.append(0.5 * float(np.sum(np.square(sim.velocities))))
    t, e = np.array(t), np.array(e)
    late = t >= skip * until
    measured = -float(np.polyfit(t[late], np.log(e[late]), 1)[0])
    return {"measured": measured, "analytic": rate, "ratio": measured / rate, "particles": int(sim.world.fluid_count),
            "steps": len(t) - 1, "energy_ratio": float(e[-1] / e[0]), "t_end": float(t[-1])}


def taylor_green_interior_operator(cells: int, layers: int, nu: float, **settings) -> float:
    """The viscous acceleration at t = 0 of :func:`taylor_green_box`'s particles farther than h from
    every wall (where p = 0 on the initial lattice and nothing else acts) against the
    Navier–Stokes ν∇²u = −2νk²u: Σ a·u / Σ (−2νk² u)·u over them (1: the discrete operator is exact)."""
    from .simulation import Simulation
    scene, k, _ = taylor_green_box(cells, layers, nu, **settings)
    sim = Simulation(scene)
    sim.velocities[:] = taylor_green_velocity(sim.positions, k)
    w = sim.world
    w.build_grid()
    w.find_neighbors()
    w.compute_density_pressure()
    w.compute_accelerations()
    x, u, a = np.array(w.positions), np.array(w.velocities), np.array(w.accelerations)  # rows reordered by the grid
    h = sim.params.support
    inner = np.all((x > h) & (x < np.array(scene.container.hi) - h), axis=1)
    return float((a[inner] * u[inner]).sum() / (-2 * nu * k * k * (u[inner] * u[inner]).sum()))


def _heights_per_axis(orientation) -> np.ndarray:
    """Row y of the rotation of a unit quaternion (w, x, y, z): the height gained per metre along
    each of the body's three axes."""
    w, x, y, z = orientation
    return 2 * np.array([x * y - w * z, 0.5 - x * x - z * z, y * z + w * x])


def submerged_fraction(level: float, position, orientation, size, samples: int = 200) -> float:
    """The fraction of a box's volume below the plane y = `level` [m]: edge lengths `size` [m],
    centre `position` [m], `orientation` a unit quaternion (w, x, y, z) (as Simulation.bodies
    gives them). Exact along the box axis nearest to y; the midpoint rule with `samples`^2 points
    over the other two (exact when the box stands upright, whatever `samples`)."""
    up = _heights_per_axis(orientation)
    half = np.asarray(size, dtype=np.float64) / 2
    k = int(np.argmax(np.abs(up)))
    i, j = [a for a in range(3) if a != k]
    ui, uj = ((np.arange(samples) + 0.5) / samples * 2 - 1) * half[i], ((np.arange(samples) + 0.5) / samples * 2 - 1) * half[j]
    y0 = position[1] + up[i] * ui[:, None] + up[j] * uj[None, :]
    t = (level - y0) / up[k]  # the box coordinate u_k where the plane cuts each line
    below = np.clip(t + half[k], 0, 2 * half[k]) if up[k] > 0 else np.clip(half[k] - t, 0, 2 * half[k])
    return float(below.mean() / (2 * half[k]))


def conserved_fraction(fluid_volume: float, width: float, position, orientation, size) -> float:
    """The submerged fraction of a box (pose as in :func:`submerged_fraction`) in a square tank
    `width` wide [m] holding `fluid_volume` [m^3] of water at rest density, against the level that
    mass conservation gives (issue 15): level = (fluid_volume + fraction * box volume) / width^2,
    solved for the fraction (a fixed point: the level moves by at most the box's area over the
    tank's per unit of fraction). No simulated surface enters it; Archimedes wants rho_b / rho0."""
    volume = float(np.prod(size))
    fraction = 0.0
    for _ in range(100):
        new = submerged_fraction((fluid_volume + fraction * volume) / width ** 2, position, orientation, size)
        if abs(new - fraction) < 1e-12:
            break
        fraction = new
    return new


class CompressibleColumn:
    """A column of the model's own fluid at rest, the oracle of a tank's pressure: the Tait
    equation of state p = B((ρ/ρ0)^γ − 1), B = ρ0 c²/γ, in hydrostatic balance dp/dz = ρ g (z the
    depth below the column's free surface), holding `mass_per_area` [kg/m²] above its floor.

    Integrated in closed form: with u = 1 + (γ − 1) g z / c², ρ/ρ0 = u^(1/(γ−1)) and
    p(z) = B (u^(γ/(γ−1)) − 1), which is g times the mass above depth z; the height H is where
    that mass is all of it, p(H) = g mass_per_area. A weakly compressible fluid is denser below,
    so it stands lower than the incompressible height mass_per_area/ρ0: by about H g/(2c²) of
    its height (0.74 mm, 0.25%, for the built-in tank's 0.3 m at c = 24.3 m/s). Its pressure at
    a depth measured from the incompressible level is short by ρ0 g times that drop, which is
    1% of ρ0 g d at d = 7.4 cm there.

        column = CompressibleColumn(mass / area, p.rest_density, p.speed_of_sound, p.gamma, 9.81)
        column.pressure(floor + column.height - y)   # p at heights y [Pa]
    """

    def __init__(self, mass_per_area: float, rest_density: float, speed_of_sound: float, gamma: float, g: float):
        for name, value in (("mass_per_area", mass_per_area), ("rest_density", rest_density),
                            ("speed_of_sound", speed_of_sound), ("gamma", gamma), ("g", g)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        if not gamma > 1:
            raise ValueError(f"gamma must be > 1, got {gamma!r}")
        self.rest_density, self.c2, self.gamma, self.g = rest_density, speed_of_sound ** 2, gamma, g
        self.stiffness = rest_density * self.c2 / gamma  # B [Pa]
        # u − 1 and u^k − 1 through log1p / expm1: near-incompressible columns (c large) keep their digits
        u_floor_minus_1 = math.expm1((gamma - 1) / gamma * math.log1p(g * mass_per_area / self.stiffness))
        self.height = u_floor_minus_1 * self.c2 / ((gamma - 1) * g)  # [m]

    def _log_u(self, depth) -> np.ndarray:
        z = np.clip(np.asarray(depth, dtype=np.float64), 0, None)
        return np.log1p((self.gamma - 1) * self.g * z / self.c2)

    def pressure(self, depth) -> np.ndarray:
        """p [Pa] at `depth` [m] below the column's surface (0 above it)."""
        return self.stiffness * np.expm1(self.gamma / (self.gamma - 1) * self._log_u(depth))

    def density(self, depth) -> np.ndarray:
        """ρ [kg/m³] at `depth` [m] below the column's surface (ρ0 above it)."""
        return self.rest_density * np.exp(self._log_u(depth) / (self.gamma - 1))


def tilt_deg(orientation) -> float:
    """The angle [deg] between the world's y axis and the box axis nearest to it."""
    return float(np.degrees(np.arccos(min(1.0, np.max(np.abs(_heights_per_axis(orientation)))))))


def shepard_sum(q, x, rho, mass: float, h: float) -> np.ndarray:
    """S(q) = sum_j (m / rho_j) W(|q - x_j|) at the points q (M, 3), over all particles x (N, 3)
    with densities rho (N,), W the engine's kernel of support h; the rule of the engine's height
    probes (S >= 1/2 is wet) along any line. Brute force: O(M N) memory and time."""
    q = np.asarray(q, dtype=np.float64).reshape(-1, 3)
    x = np.asarray(x, dtype=np.float64).reshape(-1, 3)
    r = np.linalg.norm(q[:, None, :] - x[None, :, :], axis=2)
    w = np.asarray(_core.kernel_w(r.ravel(), h)).reshape(r.shape)
    return (w * (mass / np.asarray(rho, dtype=np.float64))[None, :]).sum(axis=1)
