"""Writing runs to disk: one VTU per frame (meshio), a ParaView .pvd series, a summary.

Every file is written to a temporary name in the same folder and renamed into
place, so an interrupted run never leaves a half-written frame behind.
"""
from __future__ import annotations

import json
import os
import platform
import tempfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np


def _atomic_write(path: Path, write) -> None:
    """Call write(tmp_path) and rename the result to path."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_points_vtu(path: Path, points: np.ndarray, point_data: dict) -> None:
    """A VTU of vertex cells at `points` with the given point data, written atomically."""
    points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    cells = [("vertex", np.arange(len(points), dtype=np.int64).reshape(-1, 1))] if len(points) else []
    mesh = meshio.Mesh(points, cells, point_data={k: np.ascontiguousarray(v) for k, v in point_data.items()})
    _atomic_write(Path(path), lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))


def write_pvd(path: Path, frames: list[tuple[float, str]]) -> None:
    """A ParaView collection listing (time, file) pairs, written atomically."""
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    lines += [f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>' for t, f in frames]
    lines += ["  </Collection>", "</VTKFile>", ""]
    text = "\n".join(lines)
    _atomic_write(Path(path), lambda tmp: Path(tmp).write_text(text))


def write_json(path: Path, data: dict) -> None:
    _atomic_write(Path(path), lambda tmp: Path(tmp).write_text(json.dumps(data, indent=2, sort_keys=True) + "\n"))


def machine() -> dict:
    """What this run ran on."""
    return {"node": platform.node(), "system": platform.system(), "machine": platform.machine(),
            "processor": platform.processor(), "cpus": os.cpu_count(),
            "omp_num_threads": os.environ.get("OMP_NUM_THREADS")}


class FrameWriter:
    """Writes the frames of one simulation into `out_dir`.

    Layout: fluid_NNNNN.vtu (point data velocity, density, pressure, id),
    fluid.pvd (the series with times), boundary.vtu (static solids, once).
    """

    def __init__(self, out_dir: str | os.PathLike, sim) -> None:
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.sim = sim
        self.frames: list[tuple[float, str]] = []
        b = sim.boundary_positions
        write_points_vtu(self.out_dir / "boundary.vtu", b, {"volume": np.asarray(sim.world.boundary_volumes)})

    def write_frame(self) -> Path:
        sim = self.sim
        name = f"fluid_{len(self.frames):05d}.vtu"
        write_points_vtu(self.out_dir / name, sim.positions, {
            "velocity": np.asarray(sim.velocities), "density": np.asarray(sim.densities),
            "pressure": np.asarray(sim.pressures), "id": np.asarray(sim.ids).astype(np.int64)})
        self.frames.append((sim.time, name))
        write_pvd(self.out_dir / "fluid.pvd", self.frames)
        return self.out_dir / name
