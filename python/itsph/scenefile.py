"""Scenes as data: a plain description, read from TOML or JSON and written back.

A scene file holds only data (read with ``tomllib``/``json``, nothing is executed; written
with ``tomli-w``/``json``)::

    name = "my-tank"
    particle_radius = 0.005      # m
    end_time = 1.0               # s
    fps = 30.0                   # frames per simulated second

    [container]                  # m
    lo = [0.0, 0.0, 0.0]
    hi = [0.6, 0.4, 0.1]
    open_top = true

    [[fluid_blocks]]
    lo = [0.0, 0.0, 0.0]
    hi = [0.15, 0.3, 0.1]

    [[obstacles]]
    lo = [0.4, 0.0, 0.0]
    hi = [0.45, 0.05, 0.1]

    [[bodies]]                   # dynamic boxes (Bullet); orientation (w, x, y, z)
    size = [0.05, 0.05, 0.05]
    density = 500.0
    position = [0.3, 0.3, 0.05]

    [[bodies]]                   # a body from a closed triangle mesh (OBJ, STL, PLY), path relative to this file
    mesh = "duck.obj"            # (a bare name not found there: one of the built-in meshes)
    scale = 0.05                 # the file's coordinates x scale [m] (or 3 numbers)
    position = [0.3, 0.2, 0.05]  # where the file's origin goes [m]
    density = 600.0              # leave out: a static obstacle

    [[probes]]                   # sampled by itsph run --probe-rate HZ into probes.csv
    kind = "height"              # or "pressure" (position, normal, offset) or "front" (axis, direction)
    name = "H1"
    position = [0.3, 0.0, 0.05]

    [params]                     # any of itsph.PARAMETERS
    scheme = "individual"

Every field is checked before anything runs; a bad one raises ValueError naming the
field, the value and the rule.
"""
from __future__ import annotations

import json
import math
import os
try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib
from pathlib import Path

import tomli_w

from . import _core
from .atomic import atomic_write
from .scene import PARAMETERS, Scene, is_number, make_params

#: Top-level keys of a scene file.
KEYS = ("name", "particle_radius", "end_time", "fps", "container", "fluid_blocks", "obstacles", "bodies", "probes",
        "params")
#: Keys of a probe (see Scene.add_probe).
PROBE_KEYS = ("kind", "name", "position", "y_range", "normal", "offset", "axis", "direction", "min_neighbors")
#: Keys of a rigid body, with defaults (None: required).
BODY_KEYS = {"size": None, "density": None, "position": None, "orientation": [1.0, 0.0, 0.0, 0.0],
             "velocity": [0.0, 0.0, 0.0], "angular_velocity": [0.0, 0.0, 0.0], "friction": 0.5, "restitution": 0.1}
#: Keys of a mesh body, with defaults (None: required; density absent: a static obstacle).
MESH_BODY_KEYS = {"mesh": None, "scale": 1.0, "position": [0.0, 0.0, 0.0], "orientation": [1.0, 0.0, 0.0, 0.0],
                  "density": None, "velocity": [0.0, 0.0, 0.0], "angular_velocity": [0.0, 0.0, 0.0], "friction": 0.5,
                  "restitution": 0.1, "decomposition": "auto"}
#: Bytes per fluid particle the engine needs, all arrays and neighbour lists included (measured order of magnitude).
BYTES_PER_PARTICLE = 1200


def _fail(field: str, value, rule: str):
    raise ValueError(f"{field} = {value!r}: {rule}")


def _number(data: dict, key: str, field: str, *, positive: bool = True, default=None) -> float:
    value = data.get(key, default)
    if not is_number(value):
        _fail(field, value, "must be a number")
    if not math.isfinite(value) or (positive and not value > 0):
        _fail(field, value, "must be finite and > 0" if positive else "must be finite")
    return float(value)


def _vec3(value, field: str) -> tuple[float, float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        _fail(field, value, "must be a list of 3 numbers [m]")
    for v in value:
        if not is_number(v) or not math.isfinite(v):
            _fail(field, value, "must be 3 finite numbers [m]")
    return tuple(float(v) for v in value)


def _box(data, field: str, allowed=("lo", "hi")) -> tuple[tuple, tuple]:
    if not isinstance(data, dict):
        _fail(field, data, "must be a table with lo and hi")
    for key in data:
        if key not in allowed:
            _fail(f"{field}.{key}", data[key], f"unknown key; known: {', '.join(allowed)}")
    if "lo" not in data or "hi" not in data:
        _fail(field, data, "must have both lo and hi")
    lo, hi = _vec3(data["lo"], f"{field}.lo"), _vec3(data["hi"], f"{field}.hi")
    if not all(b > a for a, b in zip(lo, hi)):
        _fail(field, {"lo": list(lo), "hi": list(hi)}, "must have lo < hi on every axis (a positive size)")
    return lo, hi


def _named(field: str, err: Exception) -> ValueError:
    """A ValueError for `err` that names `field` once (the scene's checks already name it)."""
    text = str(err)
    return ValueError(text if text.startswith(field) else f"{field}: {text}")


def _inside(inner, outer) -> bool:
    return all(o0 - 1e-12 <= i0 and i1 <= o1 + 1e-12 for i0, i1, o0, o1 in zip(inner[0], inner[1], outer[0], outer[1]))


def scene_from_dict(data: dict, *, memory_bytes: int | None = None,
                    base_dir: str | os.PathLike | None = None) -> tuple[Scene, float]:
    """A Scene and its frame rate from a scene description; ValueError naming any bad field. Mesh
    paths are relative to `base_dir` (default: the working directory)."""
    if not isinstance(data, dict):
        _fail("scene", data, "must be a table")
    for key in data:
        if key not in KEYS:
            _fail(key, data[key], f"unknown key; known: {', '.join(KEYS)}")
    name = data.get("name", "custom")
    if not isinstance(name, str) or not name:
        _fail("name", name, "must be a non-empty string")
    radius = _number(data, "particle_radius", "particle_radius") if "particle_radius" in data else \
        _fail("particle_radius", None, "is required [m]")
    end_time = _number(data, "end_time", "end_time", default=1.0)
    fps = _number(data, "fps", "fps", default=30.0)
    if "container" not in data:
        _fail("container", None, "is required")
    container = data["container"]
    box = _box(container, "container", allowed=("lo", "hi", "open_top"))
    open_top = container.get("open_top", True)
    if not isinstance(open_top, bool):
        _fail("container.open_top", open_top, "must be true or false")
    blocks, obstacles = [], []
    for key, out in (("fluid_blocks", blocks), ("obstacles", obstacles)):
        items = data.get(key, [])
        if not isinstance(items, list):
            _fail(key, items, "must be a list of tables with lo and hi")
        for k, item in enumerate(items):
            b = _box(item, f"{key}[{k}]")
            if not _inside(b, box):
                _fail(f"{key}[{k}]", {"lo": list(b[0]), "hi": list(b[1])}, "must lie inside the container")
            out.append(b)
    bodies = data.get("bodies", [])
    if not isinstance(bodies, list):
        _fail("bodies", bodies, "must be a list of tables")
    for k, item in enumerate(bodies):
        field = f"bodies[{k}]"
        if not isinstance(item, dict):
            _fail(field, item, "must be a table with size, density and position (or a mesh)")
        if "mesh" in item:
            for key in item:
                if key not in MESH_BODY_KEYS:
                    _fail(f"{field}.{key}", item[key], f"unknown key for a mesh body; known: {', '.join(MESH_BODY_KEYS)}")
            if not isinstance(item["mesh"], str) or not item["mesh"]:
                _fail(f"{field}.mesh", item["mesh"], "must be a file name (OBJ, STL, PLY)")
            if not isinstance(item.get("decomposition", "auto"), str):
                _fail(f"{field}.decomposition", item["decomposition"], "must be a string")
            scale = item.get("scale", MESH_BODY_KEYS["scale"])  # documented default: the file's own size
            if isinstance(scale, list):
                _vec3(scale, f"{field}.scale")
            else:
                _number(item, "scale", f"{field}.scale", default=MESH_BODY_KEYS["scale"])
            if "density" in item:
                _number(item, "density", f"{field}.density")
            _vec3(item.get("position", [0, 0, 0]), f"{field}.position")
            continue
        for key in item:
            if key not in BODY_KEYS:
                _fail(f"{field}.{key}", item[key], f"unknown key; known: {', '.join(BODY_KEYS)}")
        for key, default in BODY_KEYS.items():
            if default is None and key not in item:
                _fail(f"{field}.{key}", None, "is required")
        size = _vec3(item["size"], f"{field}.size")
        centre = _vec3(item["position"], f"{field}.position")
        if not all(box[0][a] <= centre[a] <= box[1][a] for a in range(3)):
            _fail(f"{field}.position", list(centre), "must lie inside the container")
    params = data.get("params", {})
    if not isinstance(params, dict):
        _fail("params", params, "must be a table")
    for key in params:
        if key not in PARAMETERS or key == "particle_radius":
            _fail(f"params.{key}", params[key], "unknown parameter; known: "
                  + ", ".join(k for k in PARAMETERS if k != "particle_radius"))
    d = 2 * radius
    estimate = sum(math.prod((h - l) / d for l, h in zip(lo, hi)) for lo, hi in blocks)
    available = memory_bytes if memory_bytes is not None else _available_memory()
    if available and estimate * BYTES_PER_PARTICLE > available:
        _fail("particle_radius", radius, f"gives about {estimate:.3g} fluid particles, which need "
              f"{estimate * BYTES_PER_PARTICLE / 2**30:.1f} GiB; {available / 2**30:.1f} GiB are available")
    scene = Scene.box_tank(*box, particle_radius=radius, open_top=open_top)
    scene.name, scene.end_time = name, end_time
    for lo, hi in blocks:
        scene.add_fluid_block(lo, hi)
    for lo, hi in obstacles:
        scene.add_obstacle(lo, hi)
    for k, item in enumerate(bodies):
        if "mesh" in item:
            m = {key: item.get(key, default) for key, default in MESH_BODY_KEYS.items()}
            path = Path(m.pop("mesh"))
            if base_dir is not None and not path.is_absolute() and (Path(base_dir) / path).exists():
                path = Path(base_dir) / path
            scene.add_mesh_body(path, **m)  # ValueError naming bodies[k] and the file
            continue
        b = {key: item.get(key, default) for key, default in BODY_KEYS.items()}
        try:
            scene.add_body(b["size"], b["density"], b["position"], orientation=b["orientation"], velocity=b["velocity"],
                           angular_velocity=b["angular_velocity"], friction=b["friction"], restitution=b["restitution"])
        except (TypeError, ValueError) as err:
            raise _named(f"bodies[{k}]", err) from None
    probes = data.get("probes", [])
    if not isinstance(probes, list):
        _fail("probes", probes, "must be a list of tables with kind and name")
    for k, item in enumerate(probes):
        if not isinstance(item, dict):
            _fail(f"probes[{k}]", item, "must be a table with kind and name")
        for key in item:
            if key not in PROBE_KEYS:
                _fail(f"probes[{k}].{key}", item[key], f"unknown key; known: {', '.join(PROBE_KEYS)}")
        for key in ("kind", "name"):
            if key not in item:
                _fail(f"probes[{k}].{key}", None, "is required")
        try:
            scene.add_probe(item["kind"], item["name"], **{key: item[key] for key in PROBE_KEYS[2:] if key in item})
        except TypeError as err:
            raise _named(f"probes[{k}]", err) from None
    # Overlapping solids or fluid blocks, and solids through a wall: the engine's exact check
    # (bodies in their orientation), the one World's constructor runs (cpp/scenes/scene_setup.cpp).
    _core.check_scene(scene.setup())
    if blocks and "speed_of_sound" not in params:
        scene.auto_speed_of_sound()
    try:
        scene.params = make_params(scene.params, **params)
    except ValueError as err:
        raise ValueError(f"params.{err}") from None
    return scene, fps


def scene_to_dict(scene: Scene, fps: float = 30.0) -> dict:
    """The description scene_from_dict reads back to the same scene."""
    box = lambda b: {"lo": list(b.lo), "hi": list(b.hi)}  # noqa: E731
    # Settings that differ from the defaults of the scene's scheme; the scheme itself whenever it
    # is not the default one (it brings its own step factors, so comparing it with the defaults
    # of its own scheme would always drop it), and first: reading it resets the step factors.
    defaults = _core.SimParams()
    default_scheme = defaults.scheme
    defaults.apply_scheme_defaults(scene.params.scheme)
    # λ_c's default also follows the density model, which reading the file sets before the scheme
    steps = _core.SimParams()
    steps.density_model = scene.params.density_model
    steps.apply_scheme_defaults(scene.params.scheme)
    defaults.lambda_c = steps.lambda_c
    params = {k: getattr(scene.params, k) for k in PARAMETERS
              if k not in ("particle_radius", "scheme") and getattr(scene.params, k) != getattr(defaults, k)}
    if scene.params.scheme != default_scheme:
        params = {"scheme": scene.params.scheme, **params}
    if isinstance(params.get("gravity"), tuple):
        params["gravity"] = list(params["gravity"])
    return {"name": scene.name, "particle_radius": scene.params.particle_radius, "end_time": scene.end_time,
            "fps": fps, "container": {**box(scene.container), "open_top": scene.open_top},
            "fluid_blocks": [box(b) for b in scene.fluid_blocks], "obstacles": [box(b) for b in scene.obstacles],
            "bodies": [_mesh_to_dict(*scene.meshes[k]) if k in scene.meshes else
                       {"size": list(b.size), "density": b.density, "position": list(b.position),
                        "orientation": list(b.orientation), "velocity": list(b.velocity),
                        "angular_velocity": list(b.angular_velocity), "friction": b.friction,
                        "restitution": b.restitution} for k, b in enumerate(scene.bodies)],
            **({"probes": [_probe_to_dict(p) for p in scene.probes]} if scene.probes else {}),
            "params": params}


def _mesh_to_dict(body, extra: dict) -> dict:
    d = {"mesh": str(body.file), "scale": body.scale if isinstance(body.scale, float) else list(body.scale),
         "position": list(body.position), "orientation": list(body.orientation)}
    if body.density is not None:
        d["density"] = body.density
    d.update({k: list(v) if isinstance(v, tuple) else v for k, v in extra.items()}, decomposition=body.decomposition)
    return d


def _probe_to_dict(p) -> dict:
    d = {"kind": p.kind, "name": p.name}
    if p.kind == "height":
        d.update(position=list(p.position), y_range=[p.y_lo, p.y_hi])
    elif p.kind == "pressure":
        d.update(position=list(p.position), normal=list(p.normal))
        if not math.isnan(p.offset):
            d["offset"] = p.offset
    else:
        d.update(axis=p.axis, direction=p.direction, min_neighbors=p.min_neighbors)
    return d


def to_toml(data: dict) -> str:
    """TOML text of a scene description (tomli-w: scalars first, then [container], the [[...]]
    lists and [params]; arrays are written one item a line)."""
    return tomli_w.dumps(data)


def read_scene(path: str | os.PathLike, **kw) -> tuple[Scene, float]:
    """Read a .toml or .json scene file."""
    path = Path(path)
    if path.suffix not in (".toml", ".json"):
        raise ValueError(f"scene file {str(path)!r}: must end in .toml or .json")
    try:
        text = path.read_bytes()
    except OSError as err:
        raise ValueError(f"scene file {str(path)!r}: {err.strerror}") from None
    try:
        data = json.loads(text) if path.suffix == ".json" else tomllib.loads(text.decode("utf-8"))
    except (tomllib.TOMLDecodeError, json.JSONDecodeError, UnicodeDecodeError) as err:
        raise ValueError(f"scene file {str(path)!r} is not valid {path.suffix[1:].upper()}: {err}") from None
    return scene_from_dict(data, **{"base_dir": path.parent, **kw})


def write_scene(path: str | os.PathLike, scene: Scene, fps: float = 30.0) -> None:
    """Write a scene file (.toml or .json) that read_scene reads back to the same scene."""
    path = Path(path)
    data = scene_to_dict(scene, fps)
    for b in data["bodies"]:  # mesh paths relative to the scene file where they can be
        if "mesh" in b:
            try:
                b["mesh"] = os.path.relpath(Path(b["mesh"]).resolve(), path.resolve().parent)
            except ValueError:  # another drive
                pass
    if path.suffix == ".json":
        text = json.dumps(data, indent=2) + "\n"
    elif path.suffix == ".toml":
        text = to_toml(data)
    else:
        raise ValueError(f"scene file {str(path)!r}: must end in .toml or .json")
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))


def _available_memory() -> int | None:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None
