"""A headless Blender render of one frame of a run folder, through the `bpy` package.

    itsph blender runs/dam-break --frame last --out dam.png      # needs: pip install itsph[blender]

The frame's surface (surface_NNNNN.vtu, from `itsph surface`) is drawn as water, or, without
surfaces, its fluid particles as small spheres; the bodies' meshes of that frame (bodies_NNNNN.vtu)
and the static boundary particles (boundary.vtu, as grey spheres, without the wall on
the camera's side) are drawn too. itsph's y axis
(up) becomes Blender's z. The camera looks at the frame's bounding box from the front and
above; the picture is rendered with Cycles on the CPU (`samples` per pixel) and written as
a PNG atomically. `bpy` is Blender as a Python module, built for one Python version per
Blender release (bpy 4.5.17: Python 3.11, numpy < 2, a 373 MB wheel), so it is an extra of
its own, not part of the test extra.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path

import meshio
import numpy as np

from .atomic import atomic_write
from .output import read_pvd
from .render import select_frames

INSTALL_HINT = "rendering with Blender needs the bpy package: pip install itsph[blender] (Python 3.11)"


def _bpy():
    try:
        import bpy
    except ImportError as err:
        raise ImportError(f"{INSTALL_HINT} ({err})") from None
    return bpy


def _z_up(points: np.ndarray) -> np.ndarray:
    """itsph (x, y up, z) → Blender (x, -z, y up): a rotation of +90° about x."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return np.column_stack([p[:, 0], -p[:, 2], p[:, 1]])


def _faces(mesh: meshio.Mesh) -> list[list[int]]:
    """Triangles as they are; a hexahedron's six quads (bodies_NNNNN.vtu boxes)."""
    faces: list[list[int]] = []
    for block in mesh.cells:
        if block.type in ("triangle", "quad"):
            faces += block.data.tolist()
        elif block.type == "hexahedron":
            for h in block.data:
                faces += [[h[i] for i in q] for q in ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4),
                                                        (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))]
    return faces


def _material(bpy, name: str, color, *, transmission: float = 0.0, roughness: float = 0.5):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Roughness"].default_value = roughness
    if transmission:
        bsdf.inputs["Transmission Weight"].default_value = transmission
        bsdf.inputs["IOR"].default_value = 1.33
    return mat


def _object(bpy, name: str, points: np.ndarray, faces: list[list[int]], material, smooth: bool = False):
    data = bpy.data.meshes.new(name)
    data.from_pydata(_z_up(points).tolist(), [], faces)
    data.update()
    if smooth:
        for poly in data.polygons:
            poly.use_smooth = True
    obj = bpy.data.objects.new(name, data)
    obj.data.materials.append(material)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def _spheres(bpy, name: str, points: np.ndarray, radius: float, material):
    """One sphere of `radius` at each point: an icosphere instanced on the vertices."""
    cloud = _object(bpy, name, points, [], material)
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=1, radius=radius)
    ball = bpy.context.active_object
    ball.data.materials.append(material)
    ball.parent = cloud
    cloud.instance_type = "VERTS"
    return cloud


def render_frame(run_dir: str | os.PathLike, frame: str = "last", out: str | os.PathLike | None = None, *,
                 resolution: tuple[int, int] = (640, 400), samples: int = 16) -> Path:
    """Render one frame of `run_dir` (see the module docstring); returns the PNG's path
    (default RUN_DIR/render/blender_NNNNN.png)."""
    run = Path(run_dir)
    pvd = run / "fluid.pvd"
    if not pvd.is_file():
        raise ValueError(f"{run}: not a run folder (no fluid.pvd)")
    if not (int(samples) >= 1 and all(int(n) >= 16 for n in resolution)):
        raise ValueError(f"samples must be >= 1 and resolution >= 16 pixels, got {samples}, {resolution}")
    series = read_pvd(pvd)
    chosen = select_frames(frame, len(series))
    if len(chosen) != 1:
        raise ValueError(f"--frame must be one frame number or last, got {frame!r}")
    k = chosen[0]
    bpy = _bpy()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene

    water = _material(bpy, "water", (0.05, 0.3, 0.75), roughness=0.15)
    radius = json.loads((run / "summary.json").read_text())["params"]["particle_radius"]
    surfaces = read_pvd(run / "surface.pvd") if (run / "surface.pvd").is_file() else []
    fluid = meshio.read(run / series[k][1])
    if k < len(surfaces):
        surface = meshio.read(run / surfaces[k][1])
        _object(bpy, "surface", surface.points, _faces(surface), water, smooth=True)
        shown = surface.points
    else:
        _spheres(bpy, "fluid", fluid.points, radius, _material(bpy, "particles", (0.1, 0.35, 0.85)))
        shown = fluid.points
    bodies = read_pvd(run / "bodies.pvd") if (run / "bodies.pvd").is_file() else []
    if k < len(bodies):
        mesh = meshio.read(run / bodies[k][1])
        _object(bpy, "bodies", mesh.points, _faces(mesh), _material(bpy, "bodies", (0.8, 0.45, 0.2)))
    if (run / "boundary.vtu").is_file():
        wall = np.asarray(meshio.read(run / "boundary.vtu").points)
        if len(fluid.points):  # not the wall between the camera and the water
            wall = wall[wall[:, 2] <= fluid.points[:, 2].max()]
        _spheres(bpy, "boundary", wall, radius, _material(bpy, "boundary", (0.35, 0.33, 0.3)))
        shown = np.concatenate([shown, wall])

    # the camera: in front (−y in Blender) and above, looking at the bounding box's centre
    box = _z_up(shown)
    lo, hi = box.min(axis=0), box.max(axis=0)
    centre, size = (lo + hi) / 2, float(np.linalg.norm(hi - lo))
    cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(cam)
    direction = np.array([0.0, -1.0, 0.55]) / np.linalg.norm([0.0, -1.0, 0.55])
    cam.location = tuple(centre + 1.6 * size * direction)
    cam.rotation_euler = (math.pi / 2 - math.atan2(direction[2], math.hypot(direction[0], direction[1])), 0.0, 0.0)
    cam.data.lens = 40
    scene.camera = cam
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", type="SUN"))
    sun.data.energy = 4.0
    sun.rotation_euler = (math.radians(40), math.radians(15), math.radians(30))
    scene.collection.objects.link(sun)
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.9, 0.92, 0.95, 1.0)
    scene.world = world

    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = int(samples)
    scene.render.resolution_x, scene.render.resolution_y = (int(n) for n in resolution)
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.use_file_extension = False
    path = Path(out) if out is not None else run / "render" / f"blender_{k:05d}.png"
    path.parent.mkdir(parents=True, exist_ok=True)

    def write(tmp: str) -> None:
        scene.render.filepath = tmp
        bpy.ops.render.render(write_still=True)
    atomic_write(path, write)
    return path


def render_sequence(run_dir: str | os.PathLike, frames: str = "all", *, resolution: tuple[int, int] = (640, 400),
                    samples: int = 16, render=None) -> list[Path]:
    """Render the frames `frames` of `run_dir` ('all', 'last' or a comma list, as `itsph render
    --frames`), one PNG each in RUN_DIR/render/blender_NNNNN.png (NNNNN the frame number): a
    picture sequence for a movie (e.g. ffmpeg -i render/blender_%05d.png). `render` is
    render_frame (a test may pass another). Returns the paths in frame order."""
    run = Path(run_dir)
    pvd = run / "fluid.pvd"
    if not pvd.is_file():
        raise ValueError(f"{run}: not a run folder (no fluid.pvd)")
    chosen = select_frames(frames, len(read_pvd(pvd)))
    render = render or render_frame
    return [Path(render(run, frame=str(k), resolution=resolution, samples=samples)) for k in chosen]

