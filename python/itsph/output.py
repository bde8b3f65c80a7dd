"""Writing runs to disk: one VTU per frame (meshio), a ParaView .pvd series, a summary.

Every file is written to a temporary name in the same folder and renamed into
place, so an interrupted run never leaves a half-written frame behind. The
per-frame step log (steps.csv) and the per-step body log (bodies.csv) are
appended whole lines with one write() each, so they are always valid CSV up to
the last complete frame.
"""
from __future__ import annotations

import json
import os
import platform
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from .atomic import atomic_write


def write_points_vtu(path: Path, points: np.ndarray, point_data: dict) -> None:
    """A VTU of vertex cells at `points` with the given point data, written atomically."""
    points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    cells = [("vertex", np.arange(len(points), dtype=np.int64).reshape(-1, 1))] if len(points) else []
    mesh = meshio.Mesh(points, cells, point_data={k: np.ascontiguousarray(v) for k, v in point_data.items()})
    atomic_write(Path(path), lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))


def write_bodies_vtu(path: Path, bodies: list[dict], meshes: dict | None = None) -> None:
    """A VTU with the rigid bodies at their poses: a hexahedron per box, the triangles of its mesh
    per mesh body (`meshes`: body index -> (vertices (V, 3) in the body frame, triangles (F, 3)));
    cell data body (id), velocity [m/s], angular_velocity [rad/s], fluid_force [N], fluid_torque [N m]."""
    meshes = meshes or {}
    corners = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                        [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)  # VTK_HEXAHEDRON order
    boxes = [k for k in range(len(bodies)) if k not in meshes]
    points, cells, owner = [np.zeros((0, 3))], [], []
    if boxes:
        for k in boxes:
            b = bodies[k]
            points.append(corners * (np.asarray(b["size"]) / 2) @ _rotation(b["orientation"]).T + b["position"])
        cells.append(("hexahedron", np.arange(8 * len(boxes), dtype=np.int64).reshape(-1, 8)))
        owner.append(np.array(boxes, dtype=np.int64))
    base = 8 * len(boxes)
    for k in sorted(meshes):
        v, f = meshes[k]
        b = bodies[k]
        points.append(np.asarray(v) @ _rotation(b["orientation"]).T + b["position"])
        cells.append(("triangle", np.asarray(f, dtype=np.int64) + base))
        owner.append(np.full(len(f), k, dtype=np.int64))
        base += len(v)
    vec = lambda key: [np.array([bodies[k][key] for k in o], dtype=np.float64).reshape(-1, 3) for o in owner]  # noqa: E731
    cell_data = {"body": owner, "velocity": vec("velocity"), "angular_velocity": vec("angular_velocity"),
                 "fluid_force": vec("fluid_force"), "fluid_torque": vec("fluid_torque")} if cells else {}
    mesh = meshio.Mesh(np.vstack(points), cells, cell_data=cell_data)
    atomic_write(Path(path), lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))


def copy_meshes(scene, out_dir: Path) -> None:
    """Copy the mesh files of the scene's mesh bodies (and their convex pieces' cache, if kept beside
    them) into out_dir/meshes/, and point the bodies at the copies: a checkpoint of the run then
    needs nothing outside its folder."""
    import shutil
    for k, (body, _) in sorted(scene.meshes.items()):
        target = out_dir / "meshes" / f"{k}_{body.file.name}"
        if body.file.resolve() == target.resolve():
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        for src, dst in ((body.file, target), (body.file.with_name(f"{body.file.name}.{body.decomposition}.npz"),
                                               target.with_name(f"{target.name}.{body.decomposition}.npz"))):
            if src.is_file():
                atomic_write(dst, lambda tmp, src=src: shutil.copyfile(src, tmp))
        body.file = target.resolve()


def _rotation(q) -> np.ndarray:
    """The rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def write_pvd(path: Path, frames: list[tuple[float, str]]) -> None:
    """A ParaView collection listing (time, file) pairs, written atomically."""
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    lines += [f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>' for t, f in frames]
    lines += ["  </Collection>", "</VTKFile>", ""]
    text = "\n".join(lines)
    atomic_write(Path(path), lambda tmp: Path(tmp).write_text(text))


def write_text(path: Path, text: str) -> None:
    atomic_write(Path(path), lambda tmp: Path(tmp).write_text(text))


def write_json(path: Path, data: dict) -> None:
    atomic_write(Path(path), lambda tmp: Path(tmp).write_text(json.dumps(data, indent=2, sort_keys=True) + "\n"))


def machine() -> dict:
    """What this run ran on."""
    return {"node": platform.node(), "system": platform.system(), "machine": platform.machine(),
            "processor": platform.processor(), "cpus": os.cpu_count(),
            "omp_num_threads": os.environ.get("OMP_NUM_THREADS")}


STEPS_COLUMNS = ("frame", "time", "dt", "active_fraction", "v_max", "max_density_error")


def _append(path: Path, text: str) -> None:
    """Append `text` (whole lines) with a single write() on an O_APPEND descriptor."""
    data = text.encode()
    fd = os.open(path, os.O_WRONLY | os.O_APPEND)
    try:
        while data:  # one write() for any regular-file size in practice; loop only on a short write
            data = data[os.write(fd, data):]
    finally:
        os.close(fd)


def _keep_lines(path: Path, keep) -> None:
    """Rewrite a CSV atomically with its header and the complete rows for which keep(fields) is true."""
    lines = Path(path).read_text().splitlines(keepends=True)
    kept = lines[:1] + [ln for ln in lines[1:] if ln.endswith("\n") and keep(ln.rstrip("\n").split(","))]
    write_text(path, "".join(kept))


class StepLog:
    """steps.csv: one row per frame with the last step's dt, active fraction, v_max, density error.

    The header is written atomically when the log is created (replacing any old
    log); each row is then appended with a single write() of one whole line on
    an O_APPEND descriptor, so an interrupted run leaves a valid file whose rows
    are the frames written so far.
    """

    def __init__(self, path: str | os.PathLike, resume_frames: int | None = None) -> None:
        self.path = Path(path)
        if resume_frames is None:
            write_text(self.path, ",".join(STEPS_COLUMNS) + "\n")
        else:  # continue a run: keep the rows of the first resume_frames frames
            _keep_lines(self.path, lambda f: len(f) == len(STEPS_COLUMNS) and int(f[0]) < resume_frames)

    def append(self, frame: int, sim) -> None:
        rep = sim.report
        row = [str(frame), f"{sim.time:.9g}", f"{rep['dt']:.9g}", f"{rep['active_fraction']:.6g}",
               f"{rep['v_max']:.9g}", f"{rep['max_density_error']:.9g}"]
        _append(self.path, ",".join(row) + "\n")


#: Columns of bodies.csv and of Simulation.body_history(): one row per body per step, the
#: state after step `step` (steps counted from 1) at `time` [s]: centre of mass [m],
#: orientation (w, x, y, z), velocity [m/s], angular velocity [rad/s], and the fluid force
#: [N] and torque [N m] (about the centre of mass) applied during that step.
BODY_COLUMNS = ("step", "time", "body", "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz",
                "wx", "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz")


class BodyLog:
    """bodies.csv: the per-body rows of every step (BODY_COLUMNS), full precision (%.17g).

    Written like StepLog: the header atomically at creation, then each frame's rows
    appended with one write() of whole lines. Resuming keeps the rows up to a step.
    """

    def __init__(self, path: str | os.PathLike, resume_step: int | None = None) -> None:
        self.path = Path(path)
        if resume_step is None or not self.path.is_file():
            write_text(self.path, ",".join(BODY_COLUMNS) + "\n")
        else:
            _keep_lines(self.path, lambda f: len(f) == len(BODY_COLUMNS) and int(f[0]) <= resume_step)

    def append(self, rows: np.ndarray) -> None:
        rows = np.asarray(rows, dtype=np.float64).reshape(-1, len(BODY_COLUMNS))
        if not len(rows):
            return
        lines = []
        for r in rows:
            lines.append(f"{int(r[0])},{r[1]:.17g},{int(r[2])}," + ",".join(f"{x:.17g}" for x in r[3:]) + "\n")
        _append(self.path, "".join(lines))


def _read_table(path, columns: tuple | None, what: str) -> dict[str, np.ndarray]:
    """A CSV written by the logs here as {column: array}: the header must be `columns` (or,
    with None, start with "time"); only complete rows (ending in a line break, the right
    number of fields, all numbers) are kept, so a write cut short is ignored."""
    lines = Path(path).read_text().splitlines(keepends=True)
    header = lines[0].rstrip("\n").split(",") if lines else []
    if not lines or (header != list(columns) if columns is not None else header[:1] != ["time"]):
        raise ValueError(f"{path}: not an itsph {what} (header {lines[:1]})")
    rows = []
    for line in lines[1:]:
        fields = line.rstrip("\n").split(",")
        if not line.endswith("\n") or len(fields) != len(header):
            continue
        try:
            rows.append([float(f) for f in fields])
        except ValueError:
            continue
    table = np.array(rows, dtype=np.float64).reshape(-1, len(header))
    return {name: table[:, i] for i, name in enumerate(header)}


def read_bodies(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """bodies.csv as {column: array}; a trailing incomplete line (if any) is ignored."""
    return _read_table(path, BODY_COLUMNS, "bodies.csv")


def read_steps(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """steps.csv as {column: array}; a trailing incomplete line (if any) is ignored."""
    return _read_table(path, STEPS_COLUMNS, "steps.csv")


class ProbeLog:
    """probes.csv: `time` and one column per probe, sampled `rate` times per simulated second.

    Like StepLog: the header is written atomically when the log is created, then each
    sample is appended as one whole line with a single write() on an O_APPEND
    descriptor, so an interrupted run leaves a valid file. Sample k is due at
    t0 + k / rate (computed from k, so the times do not drift).
    """

    def __init__(self, path: str | os.PathLike, names: list[str], rate: float, t0: float = 0.0) -> None:
        self.path, self.names, self.rate, self.t0 = Path(path), list(names), float(rate), float(t0)
        self.count = 0
        header = ",".join(["time"] + self.names) + "\n"
        atomic_write(self.path, lambda tmp: Path(tmp).write_text(header))

    @classmethod
    def reopen(cls, path: str | os.PathLike, names: list[str], rate: float, t0: float, rows: int) -> "ProbeLog":
        """Continue the log at `path` after its first `rows` samples (a run restored from a checkpoint
        written after sample `rows`): later lines are dropped atomically, the next sample is number `rows`.
        ValueError if the file's header is not `time` and `names`, or it holds fewer than `rows` samples."""
        path = Path(path)
        lines = path.read_text().split("\n")
        header = ",".join(["time"] + list(names))
        if lines[0] != header:
            raise ValueError(f"{path}: header {lines[0][:80]!r} does not match the probes {header[:80]!r}")
        complete = lines[1:-1]  # the last element follows the last line break: incomplete or empty
        if len(complete) < rows:
            raise ValueError(f"{path}: rows = {rows} samples expected, the file holds {len(complete)}")
        atomic_write(path, lambda tmp: Path(tmp).write_text("\n".join([header] + complete[:rows]) + "\n"))
        log = cls.__new__(cls)
        log.path, log.names, log.rate, log.t0, log.count = path, list(names), float(rate), float(t0), int(rows)
        return log

    @property
    def next_time(self) -> float:
        return self.t0 + self.count / self.rate

    def append(self, time: float, values) -> None:
        _append(self.path, ",".join([f"{time:.9g}"] + [f"{v:.9g}" for v in values]) + "\n")
        self.count += 1


def read_probes(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """probes.csv as {column: array} ("time" first); a trailing incomplete line (one without its
    line break: a write cut short) is ignored."""
    return _read_table(path, None, "probes.csv")


def read_pvd(path: str | os.PathLike) -> list[tuple[float, str]]:
    """The (time, file) pairs a .pvd series lists, file names relative to the .pvd's folder."""
    from xml.etree import ElementTree as ET
    return [(float(d.get("timestep")), d.get("file")) for d in ET.parse(path).getroot().iter("DataSet")]


class FrameWriter:
    """Writes the frames of one simulation into `out_dir`.

    Layout: fluid_NNNNN.vtu, fluid.pvd (the series with times), boundary.vtu (the
    static solids' boundary particles, once) and steps.csv (one row per frame, see
    StepLog). With rigid bodies, also per frame: bodies_NNNNN.vtu (one hexahedron per
    box, its triangles per mesh body, series bodies.pvd; the mesh files are copied into meshes/), boundary_NNNNN.vtu (the bodies' boundary particles,
    series boundary.pvd), and bodies.csv (every step, see BodyLog). A scene without
    bodies writes none of these.

    Point data of each fluid frame: velocity [m/s], density [kg/m^3], pressure
    [Pa], id, and
      - active (uint8): 1 where the particle was updated in the last step. Under
        the individual scheme this is the engine's flag; under the constant and
        global schemes every particle is updated every step, so it is 1 for all.
      - individual_dt (float64, [s]): each particle's own step Δt_i, written only
        under the individual scheme (omitted otherwise; the global dt of the last
        step is in steps.csv).
    In the frame before the first step, `active` is 1 for all and individual_dt is 0.

    `resume_frames` continues a run folder (itsph resume): the series keep their first
    `resume_frames` frames, steps.csv their rows, bodies.csv its rows up to the
    simulation's current step; the next frame written is number `resume_frames`.
    """

    def __init__(self, out_dir: str | os.PathLike, sim, steps_log: bool = True,
                 resume_frames: int | None = None) -> None:
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.sim = sim
        self.has_bodies = bool(sim.world.has_bullet_world)
        body = np.asarray(sim.world.boundary_body)
        self.static = body < 0
        self.frames: list[tuple[float, str]] = []
        self.body_frames: list[tuple[float, str]] = []
        self.boundary_frames: list[tuple[float, str]] = []
        self.meshes = {k: (body.vertices, body.triangles) for k, (body, _) in sim.scene.meshes.items()}
        if resume_frames is None:
            copy_meshes(sim.scene, self.out_dir)
            b = np.asarray(sim.boundary_positions)[self.static]
            write_points_vtu(self.out_dir / "boundary.vtu", b,
                             {"volume": np.asarray(sim.world.boundary_volumes)[self.static]})
        else:
            def kept(name):
                path = self.out_dir / name
                series = read_pvd(path)[:resume_frames] if path.is_file() else []
                if len(series) != resume_frames:
                    raise ValueError(f"{path}: lists {len(series)} frames, the checkpoint needs {resume_frames}")
                return series
            self.frames = kept("fluid.pvd")
            if self.has_bodies:
                self.body_frames, self.boundary_frames = kept("bodies.pvd"), kept("boundary.pvd")
            # frames after the checkpoint are computed again: drop the old ones
            for stem in ("fluid", "bodies", "boundary"):
                for path in self.out_dir.glob(f"{stem}_[0-9][0-9][0-9][0-9][0-9].vtu"):
                    if int(path.stem.split("_")[1]) >= resume_frames:
                        path.unlink()
        self.steps = StepLog(self.out_dir / "steps.csv", resume_frames) if steps_log else None
        self.bodies = None
        if self.has_bodies:
            self.bodies = BodyLog(self.out_dir / "bodies.csv", None if resume_frames is None else sim.world.step_count)
            sim.keep_body_history = False  # the rows go to bodies.csv instead of memory,
            sim.body_log_path = self.bodies.path  # where body_history() reads them back

    def point_data(self) -> dict[str, np.ndarray]:
        """The arrays of one fluid frame (copies; see the class docstring), in the order the
        engine declares its fields (``World.frame_fields``)."""
        fields = self.sim.world.frame_fields()
        n = len(fields["id"])
        data = {name: np.array(a, dtype=np.int64 if name == "id" else None) for name, a in fields.items()}
        if "active" not in data:  # the global schemes update every particle every step
            data["active"] = np.ones(n, dtype=np.uint8)
        return data

    def write_frame(self) -> Path:
        sim = self.sim
        k = len(self.frames)
        name = f"fluid_{k:05d}.vtu"
        write_points_vtu(self.out_dir / name, sim.positions, self.point_data())
        if self.has_bodies:
            self.bodies.append(sim.take_body_log())
            write_bodies_vtu(self.out_dir / f"bodies_{k:05d}.vtu", sim.bodies, self.meshes)
            dyn = ~self.static
            w = sim.world
            write_points_vtu(self.out_dir / f"boundary_{k:05d}.vtu", np.asarray(w.boundary_positions)[dyn],
                             {"velocity": np.asarray(w.boundary_velocities)[dyn],
                              "body": np.asarray(w.boundary_body)[dyn],
                              "force": np.asarray(w.boundary_forces), "volume": np.asarray(w.boundary_volumes)[dyn]})
            self.body_frames.append((sim.time, f"bodies_{k:05d}.vtu"))
            self.boundary_frames.append((sim.time, f"boundary_{k:05d}.vtu"))
            write_pvd(self.out_dir / "bodies.pvd", self.body_frames)
            write_pvd(self.out_dir / "boundary.pvd", self.boundary_frames)
        if self.steps is not None:
            self.steps.append(k, sim)
        self.frames.append((sim.time, name))
        write_pvd(self.out_dir / "fluid.pvd", self.frames)
        return self.out_dir / name
