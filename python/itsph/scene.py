"""Scene set-up: what the engine is to simulate.

A :class:`Scene` is a plain description — container, fluid blocks, static
obstacles, rigid bodies, probes and the simulation settings — and an
:class:`itsph.simulation.Simulation` runs it::

    import itsph
    scene = itsph.Scene.builtin("dam-break", particles=20000)
    sim = itsph.Simulation(scene)
    sim.advance(0.5)
    print(sim.positions.shape, sim.report)

Units are SI throughout (m, s, kg/m^3, Pa); y points up.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from . import _core

Vec3 = Sequence[float]

#: Every setting once, as declared in C++ (parameter_table(), cpp/world/settings.cpp): a dict per
#: setting with name, type, default, unit, rule, doc and the rule as data (min, max, ...).
PARAMETER_TABLE: tuple[dict, ...] = tuple(_core.parameter_table())


def _described(row: dict) -> str:
    unit = row["unit"] or ("bool" if row["type"] == "bool" else "")
    return f"{row['doc']} [{unit}]" if unit else row["doc"]


#: The settings a user may give: name -> meaning and unit, in declaration order (defaults
#: and valid ranges: PARAMETER_TABLE).
PARAMETERS: dict[str, str] = {row["name"]: _described(row) for row in PARAMETER_TABLE}

SimParams = _core.SimParams

#: The kinds of probe (see :meth:`Scene.add_probe`).
PROBE_KINDS = ("height", "pressure", "front")


def make_params(base: _core.SimParams | None = None, **settings) -> _core.SimParams:
    """SimParams with the given settings applied; ValueError naming any bad field."""
    p = _core.SimParams()
    if base is not None:
        for name in PARAMETERS:
            setattr(p, name, getattr(base, name))
    # The pressure solver, then the density model, then the scheme, before the rest: they bring
    # defaults (dfsph: the weakly compressible model's own settings reset, a scene's continuity
    # set; the scheme's λ_v, λ_f, λ_c; λ_c under the density model), which explicit settings then
    # override, whatever order the settings come in.
    settings = dict(settings)
    solver = settings.pop("pressure_solver", None)
    if solver is not None:
        _apply_with_defaults(p.apply_pressure_solver_defaults, "pressure_solver", solver)
    model, scheme = settings.pop("density_model", None), settings.pop("scheme", None)
    if model is not None:
        _set(p, "density_model", model)
        if scheme is None:
            p.apply_density_model_defaults()
    if scheme is not None:
        _apply_with_defaults(p.apply_scheme_defaults, "scheme", scheme)
    for name, value in settings.items():
        _set(p, name, value)
    p.validate()
    return p


def is_number(value) -> bool:
    """A real number as a scene takes one: int or float (NumPy's too), never a bool or a string."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def _number(value, field_name: str, unit: str = "") -> float:
    """`value` as a float when it is a number (:func:`is_number`), never converted from a string;
    ValueError naming the field otherwise."""
    if not is_number(value):
        raise ValueError(f"{field_name} = {value!r}: must be a number" + (f" [{unit}]" if unit else ""))
    return float(value)


_ROWS = {row["name"]: row for row in PARAMETER_TABLE}


def check_setting_type(name: str, value) -> None:
    """ValueError naming the setting when `value` is not of the type the parameter table gives it
    (a number for a float, an integer, true or false, 3 numbers, a name): a string is never
    converted, and the engine's own setter (pybind11) never sees a value of the wrong type."""
    row = _ROWS[name]
    kind = row["type"]
    if kind == "float":
        ok = is_number(value)
    elif kind == "int":
        ok = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
    elif kind == "bool":
        ok = isinstance(value, (bool, np.bool_))
    elif kind == "vec3":
        ok = isinstance(value, (list, tuple, np.ndarray)) and len(value) == 3 and all(is_number(v) for v in value)
    elif kind == "choice":
        ok = isinstance(value, str)
    else:  # a type this check does not know: the engine's setter decides
        return
    if not ok:
        unit = f" [{row['unit']}]" if row["unit"] not in ("", "-") else ""
        rule = {"float": f"must be a number{unit}, {row['rule']}", "int": f"must be an integer{unit}, {row['rule']}",
                "bool": "must be true or false", "vec3": f"must be 3 numbers{unit}",
                "choice": f"must be {row['rule']}"}[kind]
        raise ValueError(f"{name}: {rule} (got {value!r})")


def _apply_with_defaults(apply, name: str, value) -> None:
    """A setting that brings defaults (SimParams.apply_NAME_defaults), with _set's errors."""
    check_setting_type(name, value)
    try:
        apply(value)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{name}: {err} (got {value!r})") from None


def _set(p: _core.SimParams, name: str, value) -> None:
    if name not in PARAMETERS:
        raise ValueError(f"unknown parameter {name!r}; known: {', '.join(PARAMETERS)}")
    check_setting_type(name, value)
    try:
        setattr(p, name, value)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{name}: {err} (got {value!r})") from None


def _vec3(value, field_name: str, unit: str = "m") -> tuple[float, float, float]:
    try:
        if isinstance(value, str) or not all(is_number(x) for x in value):
            raise TypeError
        v = tuple(float(x) for x in value)
    except TypeError:
        raise ValueError(f"{field_name} must be 3 numbers [{unit}], got {value!r}") from None
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise ValueError(f"{field_name} must be 3 finite numbers [{unit}], got {value!r}")
    return v


def _box(lo, hi, field_name: str) -> _core.Box:
    lo3, hi3 = _vec3(lo, f"{field_name}.lo"), _vec3(hi, f"{field_name}.hi")
    for axis, (a, b) in enumerate(zip(lo3, hi3)):
        if not b > a:
            raise ValueError(f"{field_name} must have lo < hi on every axis, got lo={lo3}, hi={hi3} (axis {axis})")
    return _core.Box(lo3, hi3)


def _pose_and_contact(k: int, orientation, friction, restitution) -> tuple:
    """The orientation of bodies[k] as a tuple, after checking it and the contact coefficients."""
    if isinstance(orientation, str) or not all(is_number(x) for x in orientation):
        raise ValueError(f"bodies[{k}].orientation must be a unit quaternion (w, x, y, z) of 4 numbers, "
                         f"got {orientation!r}")
    q = tuple(float(x) for x in orientation)
    if len(q) != 4 or not all(math.isfinite(x) for x in q) or abs(math.sqrt(sum(x * x for x in q)) - 1) > 1e-6:
        raise ValueError(f"bodies[{k}].orientation must be a unit quaternion (w, x, y, z), got {orientation!r}")
    for name, value, rule in (("friction", friction, "finite and >= 0"), ("restitution", restitution, "in [0, 1]")):
        value = _number(value, f"bodies[{k}].{name}")
        if not math.isfinite(value) or value < 0 or (name == "restitution" and value > 1):
            raise ValueError(f"bodies[{k}].{name} must be {rule}, got {value!r}")
    return q


@dataclass
class Scene:
    """A scene: a container with fluid blocks and static obstacles, and its settings."""

    container: _core.Box
    fluid_blocks: list = field(default_factory=list)
    obstacles: list = field(default_factory=list)
    bodies: list = field(default_factory=list)
    open_top: bool = True
    params: _core.SimParams = field(default_factory=_core.SimParams)
    end_time: float = 1.0
    name: str = "custom"
    probes: list = field(default_factory=list)
    #: the mesh bodies by their index in `bodies`: (itsph.mesh.MeshBody, velocities, friction, restitution)
    meshes: dict = field(default_factory=dict)

    @classmethod
    def box_tank(cls, lo: Vec3, hi: Vec3, *, particle_radius: float, open_top: bool = True, **settings) -> "Scene":
        """An empty tank [lo, hi] (m) with the given particle radius (m) and settings."""
        scene = cls(container=_box(lo, hi, "container"), open_top=bool(open_top))
        scene.params = make_params(particle_radius=particle_radius, **settings)
        return scene

    @classmethod
    def builtin(cls, name: str, particles: int | None = None, **settings) -> "Scene":
        """A built-in scene (see :func:`builtin_scene_names`) at about `particles` fluid particles, with
        the settings the scene brings (:func:`builtin_scene_settings`; SPHERIC's continuity set) and
        `settings` over them."""
        if particles is not None and (not isinstance(particles, (int, np.integer)) or particles < 1):
            raise ValueError(f"particles must be a positive integer, got {particles!r}")
        from .mesh_scenes import MESH_SCENES, mesh_scene_layout
        if name in MESH_SCENES:
            m = mesh_scene_layout(name, particles)
            scene = cls.box_tank(*m["container"], particle_radius=m["particle_radius"])
            scene.name, scene.end_time = name, m["end_time"]
            scene.add_fluid_block(*m["fluid_block"])
            scene.auto_speed_of_sound()
            scene.set(**settings)
            return scene.add_mesh_body(m["mesh"], density=m["density"], scale=m["scale"], position=m["position"])
        s = _core.builtin_scene(name, int(particles or 0))
        scene = cls(container=s.setup.container, fluid_blocks=list(s.setup.fluid_blocks),
                    obstacles=list(s.setup.obstacles), bodies=list(s.setup.bodies), open_top=s.setup.open_top,
                    params=make_params(s.params, **settings), end_time=s.end_time, name=s.name,
                    probes=list(s.probes))
        return scene

    def add_fluid_block(self, lo: Vec3, hi: Vec3) -> "Scene":
        """Fill [lo, hi] (m) with fluid particles on a lattice of spacing d."""
        self.fluid_blocks.append(_box(lo, hi, f"fluid_blocks[{len(self.fluid_blocks)}]"))
        return self

    def add_obstacle(self, lo: Vec3, hi: Vec3) -> "Scene":
        """A static solid box [lo, hi] (m); fluid particles overlapping it are not created."""
        self.obstacles.append(_box(lo, hi, f"obstacles[{len(self.obstacles)}]"))
        return self

    def add_body(self, size: Vec3, density: float, position: Vec3, *, orientation=(1.0, 0.0, 0.0, 0.0),
                 velocity: Vec3 = (0, 0, 0), angular_velocity: Vec3 = (0, 0, 0), friction: float = 0.5,
                 restitution: float = 0.1) -> "Scene":
        """A dynamic box: edge lengths `size` (m), `density` (kg/m^3), centre of mass `position` (m),
        `orientation` a unit quaternion (w, x, y, z), velocities in m/s and rad/s; Bullet's contact
        friction and restitution. Fluid particles overlapping it are not created."""
        k = len(self.bodies)
        b = _core.RigidBodySettings()
        size3 = _vec3(size, f"bodies[{k}].size")
        if not all(s > 0 for s in size3):
            raise ValueError(f"bodies[{k}].size must be > 0 on every axis [m], got {size3}")
        density = _number(density, f"bodies[{k}].density", "kg/m^3")
        if not (math.isfinite(density) and density > 0):
            raise ValueError(f"bodies[{k}].density must be finite and > 0 [kg/m^3], got {density!r}")
        q = _pose_and_contact(k, orientation, friction, restitution)
        b.size, b.density, b.position, b.orientation = size3, density, _vec3(position, f"bodies[{k}].position"), q
        b.velocity = _vec3(velocity, f"bodies[{k}].velocity", "m/s")
        b.angular_velocity = _vec3(angular_velocity, f"bodies[{k}].angular_velocity", "rad/s")
        b.friction, b.restitution = float(friction), float(restitution)
        self.bodies.append(b)
        return self

    def add_mesh_body(self, mesh, *, density: float | None = None, position: Vec3 = (0, 0, 0),
                      orientation=(1.0, 0.0, 0.0, 0.0), scale: float | Vec3 = 1.0, velocity: Vec3 = (0, 0, 0),
                      angular_velocity: Vec3 = (0, 0, 0), friction: float = 0.5, restitution: float = 0.1,
                      decomposition: str = "auto") -> "Scene":
        """A body shaped as the closed triangle mesh in the file `mesh` (OBJ, STL, PLY, ...; a bare name
        such as ``"duck.obj"`` not found as a path is looked up among the built-in meshes): its
        coordinates × `scale`, turned by `orientation` (unit quaternion w, x, y, z) and moved by
        `position` (where the file's origin goes) [m]. With a `density` (kg/m^3) it is dynamic, its mass,
        centre of mass and inertia those of the closed mesh; without, a static obstacle. `decomposition`:
        its convex pieces for Bullet and the guard ("auto": itself when convex, else CoACD; "hull";
        "coacd"). ValueError naming the file and what is wrong with a bad mesh."""
        from pathlib import Path

        from .mesh import DATA_DIR, MeshBody

        k = len(self.bodies)
        path = Path(mesh)
        if not path.exists() and (DATA_DIR / path.name).is_file() and path.parent == Path("."):
            path = DATA_DIR / path.name
        if density is not None:
            density = _number(density, f"bodies[{k}].density", "kg/m^3 (or None: static)")
            if not (math.isfinite(density) and density > 0):
                raise ValueError(f"bodies[{k}].density must be finite and > 0 [kg/m^3] (or None: static), got {density!r}")
        q = _pose_and_contact(k, orientation, friction, restitution)
        scale = _number(scale, f"bodies[{k}].scale") if np.ndim(scale) == 0 else \
            _vec3(scale, f"bodies[{k}].scale", "1, per axis")
        try:
            body = MeshBody(path, scale=scale,
                            position=_vec3(position, f"bodies[{k}].position"), orientation=q, density=density,
                            decomposition=decomposition)
        except ValueError as err:
            raise ValueError(f"bodies[{k}]: {err}") from None
        extra = dict(velocity=_vec3(velocity, f"bodies[{k}].velocity", "m/s"),
                     angular_velocity=_vec3(angular_velocity, f"bodies[{k}].angular_velocity", "rad/s"),
                     friction=float(friction), restitution=float(restitution))
        self.meshes[k] = (body, extra)
        self.bodies.append(body.settings(self.params, **extra))
        return self

    def add_probe(self, kind: str, name: str, *, position: Vec3 | None = None, y_range=None,
                  normal: Vec3 | None = None, offset: float | None = None, axis: int = 0, direction: int = 1,
                  min_neighbors: int = 5) -> "Scene":
        """A probe sampled by :meth:`Simulation.sample_probes` and ``itsph run --probe-rate`` (see probes.hpp).

        - ``"height"``: water level [m] on the vertical line at ``position`` (x, ., z), from
          ``y_range = (y_lo, y_hi)`` (default: the container's floor and top), measured from y_lo;
        - ``"pressure"``: Shepard average of the fluid pressure [Pa] at the sensor ``position`` on a
          solid surface moved ``offset`` (default r) along ``normal`` (the surface's outward normal);
        - ``"front"``: the largest (``direction=1``) or smallest (-1) coordinate along ``axis`` [m]
          of the particles with at least ``min_neighbors`` fluid neighbours within h, plus r.
        """
        k = len(self.probes)
        field_name = f"probes[{k}]"
        p = _core.ProbeSettings()
        if not isinstance(kind, str) or kind not in PROBE_KINDS:
            raise ValueError(f"{field_name}.kind = {kind!r} must be one of {', '.join(PROBE_KINDS)}")
        p.kind = kind
        if not isinstance(name, str) or not name or any(c in name for c in ',"\n\r'):
            raise ValueError(f"{field_name}.name = {name!r} must be a non-empty string without commas, quotes or "
                             "line breaks (it is a CSV column)")
        if any(q.name == name for q in self.probes):
            raise ValueError(f"{field_name}.name = {name!r} must be unique; another probe has it")
        p.name = name
        lo, hi = self.container.lo, self.container.hi
        if kind in ("height", "pressure"):
            if position is None:
                raise ValueError(f"{field_name}.position is required for a {kind} probe [m]")
            pos = _vec3(position, f"{field_name}.position")
            axes = (0, 2) if kind == "height" else (0, 1, 2)
            for a in axes:
                if not lo[a] <= pos[a] <= hi[a]:
                    raise ValueError(f"{field_name}.position = {pos} must lie inside the container "
                                     f"[{tuple(lo)}, {tuple(hi)}] (axis {a})")
            p.position = pos
        if kind == "height":
            try:
                y_lo, y_hi = (lo[1], hi[1]) if y_range is None else y_range
                if not (is_number(y_lo) and is_number(y_hi)):
                    raise TypeError
                y_lo, y_hi = float(y_lo), float(y_hi)
            except (TypeError, ValueError):
                raise ValueError(f"{field_name}.y_range = {y_range!r} must be 2 numbers (y_lo, y_hi) [m]") from None
            if not (math.isfinite(y_lo) and math.isfinite(y_hi) and y_hi > y_lo):
                raise ValueError(f"{field_name}.y_range = {(y_lo, y_hi)} must be finite with y_lo < y_hi [m]")
            p.y_lo, p.y_hi = y_lo, y_hi
        if kind == "pressure":
            if normal is None:
                raise ValueError(f"{field_name}.normal is required for a pressure probe (outward normal of the surface)")
            n = _vec3(normal, f"{field_name}.normal")
            if not any(n):
                raise ValueError(f"{field_name}.normal = {n} must be non-zero")
            p.normal = n
            if offset is not None:
                offset = _number(offset, f"{field_name}.offset", "m")
                if not (math.isfinite(offset) and offset >= 0):
                    raise ValueError(f"{field_name}.offset = {offset!r} must be finite and >= 0 [m]")
                p.offset = offset
        if kind == "front":
            integer = (int, np.integer)
            if not isinstance(axis, integer) or axis not in (0, 1, 2) or isinstance(axis, bool):
                raise ValueError(f"{field_name}.axis = {axis!r} must be 0 (x), 1 (y) or 2 (z)")
            if not isinstance(direction, integer) or direction not in (1, -1) or isinstance(direction, bool):
                raise ValueError(f"{field_name}.direction = {direction!r} must be 1 (largest) or -1 (smallest)")
            if not isinstance(min_neighbors, (int, np.integer)) or min_neighbors < 1:
                raise ValueError(f"{field_name}.min_neighbors = {min_neighbors!r} must be an integer >= 1")
            p.axis, p.direction, p.min_neighbors = int(axis), int(direction), int(min_neighbors)
        self.probes.append(p)
        return self

    def set(self, **settings) -> "Scene":
        """Change settings (see PARAMETERS); ValueError naming a bad field."""
        self.params = make_params(self.params, **settings)
        return self

    def auto_speed_of_sound(self) -> float:
        """c = 10 sqrt(2 g H) for the highest fluid block, and set it."""
        c = _core.default_speed_of_sound(self.setup(), self.params.gravity)
        self.params.speed_of_sound = c
        return c

    def setup(self, params: _core.SimParams | None = None) -> _core.SceneSetup:
        """The engine's geometry description; the mesh bodies sampled at the spacing of `params`
        (default: the scene's)."""
        s = _core.SceneSetup()
        s.container = self.container
        s.open_top = self.open_top
        s.fluid_blocks = list(self.fluid_blocks)
        s.obstacles = list(self.obstacles)
        bodies = list(self.bodies)
        for k, (body, extra) in self.meshes.items():
            bodies[k] = body.settings(params if params is not None else self.params, **extra)
        s.bodies = bodies
        return s


def builtin_scene_names() -> list[str]:
    """Names of the built-in scenes (the engine's, then those with mesh bodies)."""
    from .mesh_scenes import MESH_SCENES
    return list(_core.builtin_scene_names()) + list(MESH_SCENES)


def builtin_scene_description(name: str) -> str:
    """One line on the built-in scene `name`."""
    from .mesh_scenes import MESH_SCENES
    return MESH_SCENES[name][0] if name in MESH_SCENES else _core.builtin_scene(name).description


def builtin_scene_settings(name: str) -> dict:
    """The settings in which the built-in scene `name` departs from the engine's defaults
    (besides particle_radius and speed_of_sound, which every scene sets from its size): name ->
    value. Empty for a scene that runs on the defaults (the mesh scenes all do)."""
    from .mesh_scenes import MESH_SCENES
    if name in MESH_SCENES:
        return {}
    params = _core.builtin_scene(name, 1000).params
    defaults = _core.SimParams()
    own = {}
    for row in PARAMETER_TABLE:
        key = row["name"]
        if key not in ("particle_radius", "speed_of_sound") and getattr(params, key) != getattr(defaults, key):
            own[key] = getattr(params, key)
    return own


def engine_defaults_for(name: str) -> dict:
    """The engine's defaults of the settings the built-in scene `name` brings: given to
    Scene.builtin, they undo the scene's own settings (how the studies made before the scene
    had them are rerun: bench/validation)."""
    defaults = _core.SimParams()
    return {key: getattr(defaults, key) for key in builtin_scene_settings(name)}


def builtin_scene(name: str, particles: int | None = None, **settings) -> Scene:
    """Shorthand for :meth:`Scene.builtin`."""
    return Scene.builtin(name, particles, **settings)
