"""Fluid surfaces of a run folder: one triangle mesh per frame, reconstructed with splashsurf.

    itsph surface runs/dam-break                         # every frame, default parameters
    itsph surface runs/dam-break --smoothing-length 2 --iso-level 0.6 --cube-size 0.75

    from itsph.surface import reconstruct_run
    reconstruct_run("runs/dam-break")

The particles of each ``fluid_NNNNN.vtu`` go to pysplashsurf (the Python package of
splashsurf; ``pip install itsph[surface]``), which interpolates the SPH "colour field"
(the particles' volume fraction) on a marching-cubes grid and extracts its iso-surface.
Each frame becomes ``surface_NNNNN.vtu``: triangles, with the particles' velocity
interpolated to the vertices as point data ``velocity``; ``surface.pvd`` lists them with
the fluid frames' times. splashsurf runs on one thread unless ``parallel`` is set: its
threads change the vertex order and the last bits from run to run, one thread gives the
same mesh every time. The parameters (smoothing length, iso level, cube size, in
multiples of the particle radius where they are lengths) go into the run's
``summary.json`` under ``surface``.

Files follow the run folder's rules (:mod:`itsph.atomic`): each mesh is written to a
temporary name and renamed into place, so a stopped reconstruction never leaves half a
file. Run again with the same parameters, it keeps the meshes that are newer than their
fluid frame and reconstructs the rest; with other parameters, or after the run was
`itsph resume` keeps the surfaces of the frames before its checkpoint (see
:func:`keep_frames`), so running this again after it reconstructs the new frames only.
"""
from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import meshio
import numpy as np

from .atomic import atomic_write
from .output import read_pvd, write_json, write_pvd

INSTALL_HINT = "surface reconstruction needs pysplashsurf: pip install itsph[surface]"

#: Defaults (splashsurf's recommended values). Lengths in multiples of the particle radius r.
DEFAULTS = {"smoothing_length": 2.0, "iso_level": 0.6, "cube_size": 1.0}


def _pysplashsurf():
    try:
        import pysplashsurf
    except ImportError as err:
        raise ImportError(f"{INSTALL_HINT} ({err})") from None
    return pysplashsurf


def check_parameters(smoothing_length: float, iso_level: float, cube_size: float) -> dict:
    """The parameters as a dict, or ValueError naming the one out of range."""
    rules = {"smoothing_length": (smoothing_length, "a length in multiples of r, > 0"),
             "iso_level": (iso_level, "a colour-field level, > 0 and < 1"),
             "cube_size": (cube_size, "a length in multiples of r, > 0")}
    for name, (value, rule) in rules.items():
        ok = np.isfinite(value) and value > 0 and (name != "iso_level" or value < 1)
        if not ok:
            raise ValueError(f"{name} must be {rule}, got {value}")
    return {name: float(value) for name, (value, _) in rules.items()}


def surface_mesh(points: np.ndarray, velocity: np.ndarray | None, *, particle_radius: float,
                 rest_density: float = 1000.0, smoothing_length: float = DEFAULTS["smoothing_length"],
                 iso_level: float = DEFAULTS["iso_level"], cube_size: float = DEFAULTS["cube_size"],
                 parallel: bool = False) -> meshio.Mesh:
    """The surface of the particles at `points` [m], (N, 3), as a triangle mesh; with `velocity`
    [m/s], (N, 3), interpolated to its vertices. No particles: an empty mesh. `parallel`:
    splashsurf's threads (faster; the mesh then varies in vertex order and last bits)."""
    points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    if not len(points):
        return meshio.Mesh(np.zeros((0, 3)), [])
    pss = _pysplashsurf()
    attrs = {} if velocity is None else {"velocity": np.ascontiguousarray(velocity, dtype=np.float64).reshape(-1, 3)}
    mesh, _ = pss.reconstruction_pipeline(points, attributes_to_interpolate=attrs, particle_radius=particle_radius,
                                          rest_density=rest_density, smoothing_length=smoothing_length,
                                          cube_size=cube_size, iso_surface_threshold=iso_level,
                                          multi_threading=parallel)
    vertices = np.array(mesh.mesh.vertices, dtype=np.float64).reshape(-1, 3)
    triangles = np.array(mesh.mesh.triangles, dtype=np.int64).reshape(-1, 3)
    point_data = {name: np.array(a, dtype=np.float64) for name, a in mesh.point_attributes.items()}
    return meshio.Mesh(vertices, [("triangle", triangles)] if len(triangles) else [], point_data=point_data)


def keep_frames(run_dir: str | os.PathLike, frames: int, record: dict | None) -> dict | None:
    """For a run continued after its first `frames` frames: drop the later surface meshes,
    list the rest in surface.pvd, and return the summary's `surface` record to carry over
    (None when the run had no surfaces)."""
    run = Path(run_dir)
    _drop_meshes(run, lambda k: k >= frames)
    pvd = run / "surface.pvd"
    if not pvd.is_file():
        return None
    series = read_pvd(pvd)[:frames]
    write_pvd(pvd, series)
    return None if not record else dict(record, frames=len(series), status="interrupted")


def _drop_meshes(run: Path, drop) -> None:
    """Delete the surface_NNNNN.vtu of `run` whose frame number k has drop(k)."""
    for path in run.glob("surface_[0-9][0-9][0-9][0-9][0-9].vtu"):
        if drop(int(path.stem.split("_")[1])):
            path.unlink()


def _summary(run: Path) -> dict:
    path = run / "summary.json"
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: not a run folder with a readable summary.json ({err})") from None


def _fresh(surface: Path, fluid: Path) -> bool:
    """A surface file is kept when it was written after its fluid frame."""
    return surface.is_file() and surface.stat().st_mtime_ns >= fluid.stat().st_mtime_ns


class _Progress:
    """Frame k of n, meshes' sizes and an ETA: one line redrawn on a terminal, a line per 10 s otherwise."""

    def __init__(self, total: int, stream=sys.stderr) -> None:
        self.total, self.stream, self.tty = total, stream, stream.isatty()
        self.start, self.last = time.monotonic(), -1e9

    def update(self, done: int, info: str) -> None:
        now = time.monotonic()
        wall = now - self.start
        eta = wall / done * (self.total - done) if done else float("nan")
        text = f"surface: {done}/{self.total} frames  wall {wall:.0f} s  ETA {eta:.0f} s  {info}"
        if self.tty:
            self.stream.write("\r" + text)
        elif now - self.last >= 10.0 or done == self.total:
            self.stream.write(text + "\n")
            self.last = now
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")


def reconstruct_run(run_dir: str | os.PathLike, *, smoothing_length: float = DEFAULTS["smoothing_length"],
                    iso_level: float = DEFAULTS["iso_level"], cube_size: float = DEFAULTS["cube_size"],
                    parallel: bool = False, progress: bool = True) -> list[Path]:
    """Write surface_NNNNN.vtu for every frame fluid.pvd lists, and surface.pvd; return the
    paths of the meshes reconstructed now (kept ones are not listed). See the module docstring."""
    run = Path(run_dir)
    pvd = run / "fluid.pvd"
    if not pvd.is_file():
        raise ValueError(f"{run}: not a run folder (no fluid.pvd)")
    params = check_parameters(smoothing_length, iso_level, cube_size)
    summary = _summary(run)
    try:
        radius = float(summary["params"]["particle_radius"])
        density = float(summary["params"]["rest_density"])
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{run / 'summary.json'}: params.particle_radius and params.rest_density are needed, "
                         f"got {summary.get('params')!r}") from None
    _pysplashsurf()  # fail before any file changes
    from importlib.metadata import version
    series = read_pvd(pvd)
    previous = summary.get("surface") or {}
    same = all(previous.get(k) == v for k, v in params.items())
    # meshes of frames the run no longer has, or made with other parameters, go first
    _drop_meshes(run, lambda k: k >= len(series) or not same)
    record = dict(params, units="smoothing_length and cube_size in multiples of particle_radius",
                  particle_radius=radius, tool=f"pysplashsurf {version('pysplashsurf')}",
                  parallel=bool(parallel), status="running", frames=0)
    write_json(run / "summary.json", dict(summary, surface=record))  # a stopped reconstruction continues with these

    frames, written = [], []
    bar = _Progress(len(series)) if progress else None
    start = time.perf_counter()
    try:
        for k, (t, name) in enumerate(series):
            out = run / f"surface_{k:05d}.vtu"
            if not _fresh(out, run / name):
                fluid = meshio.read(run / name)
                mesh = surface_mesh(fluid.points, fluid.point_data.get("velocity"), particle_radius=radius,
                                    rest_density=density, parallel=parallel, **params)
                atomic_write(out, lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))
                written.append(out)
                info = f"{len(mesh.points)} vertices"
            else:
                info = "kept"
            frames.append((t, out.name))
            write_pvd(run / "surface.pvd", frames)
            if bar:
                bar.update(k + 1, info)
    finally:
        if bar:
            bar.close()
        record.update(status="completed" if len(frames) == len(series) else "interrupted", frames=len(frames),
                      reconstructed=len(written), wall_s=time.perf_counter() - start)
        write_json(run / "summary.json", dict(_summary(run), surface=record))
    return written

