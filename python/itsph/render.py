"""Pictures of a run folder: particles (or surfaces) projected on the x–y plane as PNGs or
an animated GIF, and a Δt/active timeline.

The walls and obstacles are drawn from the static boundary particles less the two walls
that face the viewer (z lowest and highest), which would otherwise cover the whole
picture: the floor and the side walls then show as the tank's outline, an obstacle as its
silhouette. Particles nearer the viewer are drawn over those behind them.

Needs matplotlib (``pip install itsph[render]``; Pillow, which writes the GIF, comes with
it); it is imported only when a picture is drawn, and always with the non-interactive Agg
canvas, so this works on machines without a display.

    from itsph.render import render_run, render_movie
    render_run("runs/dam-break", frames="last", color="speed")
    render_movie("runs/dam-break")        # runs/dam-break/render/movie.gif
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import meshio
import numpy as np

from .atomic import atomic_write
from .output import read_pvd, read_steps

INSTALL_HINT = "rendering needs matplotlib: pip install itsph[render]"
COLORS = ("speed", "active", "depth")


def _matplotlib():
    """(Figure, FigureCanvasAgg), or ImportError naming the extra to install."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as err:
        raise ImportError(f"{INSTALL_HINT} ({err})") from None
    return Figure, FigureCanvasAgg


def select_frames(spec: str, count: int) -> list[int]:
    """Frame indices from 'all', 'last' or a comma list like '0,5,10' (negative counts from the end)."""
    spec = spec.strip()
    if count == 0:
        raise ValueError("the run has no frames")
    if spec == "all":
        return list(range(count))
    if spec == "last":
        return [count - 1]
    out = []
    for part in spec.split(","):
        try:
            i = int(part)
        except ValueError:
            raise ValueError(f"--frames must be all, last or a comma list of frame numbers, got {spec!r}") from None
        j = i + count if i < 0 else i
        if not 0 <= j < count:
            raise ValueError(f"--frames: frame {i} does not exist (the run has frames 0..{count - 1})")
        out.append(j)
    return out


def _save(fig, canvas_cls, path: Path) -> None:
    canvas_cls(fig)
    atomic_write(path, lambda tmp: fig.savefig(tmp, format="png", dpi=100))


def visible_walls(boundary: np.ndarray) -> np.ndarray:
    """The static boundary particles worth drawing on the x–y plane: all but those on the
    planes of the lowest and the highest z (the back and front walls, seen face on)."""
    if not len(boundary):
        return boundary
    z = boundary[:, 2]
    tol = 1e-9 * max(1.0, float(np.abs(boundary).max()))
    return boundary[(z > z.min() + tol) & (z < z.max() - tol)]


def _bounds(*point_sets: np.ndarray) -> tuple[tuple[float, float], tuple[float, float]]:
    pts = [p[:, :2] for p in point_sets if len(p)]
    if not pts:
        return (0.0, 1.0), (0.0, 1.0)
    allp = np.concatenate(pts)
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    pad = 0.03 * max(float((hi - lo).max()), 1e-9)
    return (lo[0] - pad, hi[0] + pad), (lo[1] - pad, hi[1] + pad)


def _outline(points: np.ndarray) -> np.ndarray:
    """The convex hull (counter-clockwise) of 2-D points: a box's silhouette on the x–y plane."""
    pts = sorted(map(tuple, np.round(points, 12)))
    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1]) -
                                     (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out
    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


class FrontView:
    """The x–y plane seen from +z (orthographic): what itsph render drew first."""

    name = "front"
    forward = np.array([0.0, 0.0, -1.0])  # the direction the viewer looks in

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(picture coordinates (N, 2) [m], distance from the viewer (N,), larger = farther)."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        return points[:, :2], -points[:, 2]

    def scale(self, depth: np.ndarray) -> np.ndarray:
        """How large a metre at `depth` is on the picture, in picture coordinates (1 here)."""
        return np.ones_like(depth)


class PerspectiveView(FrontView):
    """A pinhole camera in front of the box [lo, hi], raised by `elevation` and turned by
    `azimuth` [degrees] about the vertical, `distance` box sizes from its centre, looking at
    the centre; y stays up. Picture coordinates are the image plane at unit focal length."""

    name = "perspective"

    def __init__(self, lo, hi, elevation: float = 25.0, azimuth: float = -30.0, distance: float = 2.0):
        lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        centre, size = (lo + hi) / 2, float((hi - lo).max())
        el, az = np.radians(elevation), np.radians(azimuth)
        towards_eye = np.array([np.sin(az) * np.cos(el), np.sin(el), np.cos(az) * np.cos(el)])
        self.eye = centre + distance * size * towards_eye
        self.forward = -towards_eye
        self.right = np.cross(self.forward, (0.0, 1.0, 0.0))
        self.right /= np.linalg.norm(self.right)
        self.up = np.cross(self.right, self.forward)

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rel = np.asarray(points, dtype=float).reshape(-1, 3) - self.eye
        depth = rel @ self.forward
        safe = np.maximum(depth, 1e-9)
        return np.column_stack([rel @ self.right / safe, rel @ self.up / safe]), depth

    def scale(self, depth: np.ndarray) -> np.ndarray:
        return 1.0 / np.maximum(depth, 1e-9)


VIEWS = ("front", "perspective")


def _view(view, boundary: np.ndarray, fluid: np.ndarray) -> FrontView:
    """The view object for "front", "perspective" (of the static boundary's box, or the fluid's
    without one) or a view object itself."""
    if isinstance(view, FrontView):
        return view
    if view == "front":
        return FrontView()
    if view == "perspective":
        pts = boundary if len(boundary) else fluid
        return PerspectiveView(pts.min(axis=0), pts.max(axis=0)) if len(pts) else PerspectiveView((0, 0, 0), (1, 1, 1))
    raise ValueError(f"--view must be one of {', '.join(VIEWS)}, got {view!r}")


def _picture_frame(view: FrontView, boundary: np.ndarray) -> np.ndarray:
    """Points whose pictures bound the view: the boundary in front, its box's corners in perspective."""
    if view.name == "front" or not len(boundary):
        return boundary
    lo, hi = boundary.min(axis=0), boundary.max(axis=0)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    return np.column_stack([view.project(corners)[0], np.zeros(8)])


def _obstacles(boundary: np.ndarray) -> np.ndarray:
    """The static boundary particles off the container's six wall planes: the obstacles."""
    if not len(boundary):
        return boundary
    tol = 1e-9 * max(1.0, float(np.abs(boundary).max()))
    lo, hi = boundary.min(axis=0), boundary.max(axis=0)
    inside = np.all((boundary > lo + tol) & (boundary < hi - tol), axis=1)
    return boundary[inside]


def _box_edges(lo, hi) -> list[np.ndarray]:
    """The 12 edges of the box [lo, hi], each (2, 3)."""
    c = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    return [c[[i, j]] for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1]


def _draw_surface(ax, surface: meshio.Mesh, vmax: float | None, view: FrontView | None = None):
    """The triangles of `surface` (surface_NNNNN.vtu) as `view` sees them (default from +z): far
    ones first, each coloured by the speed at its vertices and shaded by how much it faces the
    viewer."""
    from matplotlib import colormaps
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import Normalize
    view = view or FrontView()
    x = np.asarray(surface.points)
    tri = surface.cells_dict.get("triangle", np.zeros((0, 3), dtype=np.int64))
    uv, depth = view.project(x)
    order = np.argsort(-depth[tri].mean(axis=1), kind="stable") if len(tri) else np.zeros(0, dtype=np.int64)
    corners = x[tri][order]                               # (T, 3 corners, 3)
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    facing = np.abs(normal @ view.forward) / np.maximum(np.linalg.norm(normal, axis=1), 1e-300)
    v = surface.point_data.get("velocity")
    speed = np.zeros(len(tri)) if v is None else np.linalg.norm(np.asarray(v)[tri[order]], axis=2).mean(axis=1)
    norm = Normalize(0.0, vmax if vmax else max(float(speed.max(initial=0.0)), 1e-9))
    rgba = colormaps["viridis"](norm(speed))
    rgba[:, :3] *= (0.45 + 0.55 * facing)[:, None]
    ax.add_collection(PolyCollection(uv[tri[order]], facecolors=rgba, edgecolors="none"))
    return norm


def render_frame(path: Path, mesh: meshio.Mesh, boundary: np.ndarray, *, color: str = "speed",
                 time: float | None = None, vmax: float | None = None, title: str = "",
                 bodies: meshio.Mesh | None = None, surface: meshio.Mesh | None = None,
                 radius: float | None = None, view: str = "front") -> Path:
    """One PNG: fluid particles of `mesh` on the x–y plane over the walls and obstacles
    (:func:`visible_walls` of the static boundary particles), with the rigid bodies of `bodies`
    (as in bodies_NNNNN.vtu) drawn as outlines on top. With `surface` (a triangle mesh, as in
    surface_NNNNN.vtu) the fluid is drawn as that surface, coloured by speed, instead of its
    particles. `view`: "front" (the x–y plane) or "perspective" (see :class:`PerspectiveView`)."""
    fig, canvas = _frame_figure(mesh, boundary, color=color, time=time, vmax=vmax, title=title, bodies=bodies,
                                surface=surface, name=path.name, radius=radius, view=view)
    atomic_write(path, lambda tmp: fig.savefig(tmp, format="png", dpi=100))
    return path


def _marker_size(fig, ax, x_range: float, radius: float) -> float:
    """A scatter marker's area [pt^2] for a particle of `radius` [m] once the axes, `x_range` [m]
    across, have their final box (equal aspect, colour bar placed)."""
    ax.apply_aspect()
    width_pt = ax.get_position().width * fig.get_figwidth() * 72.0
    return float(max(0.5, (2.0 * radius * width_pt / max(x_range, 1e-12)) ** 2))


def _frame_figure(mesh: meshio.Mesh, boundary: np.ndarray, *, color: str = "speed", time: float | None = None,
                  vmax: float | None = None, title: str = "", bodies: meshio.Mesh | None = None,
                  surface: meshio.Mesh | None = None, name: str = "", limits=None, radius: float | None = None,
                  view: str | FrontView = "front"):
    """(Figure, its Agg canvas) of one frame (see render_frame); `limits` ((x0, x1), (y0, y1))
    fixes the picture's extent (a movie's frames share one); `radius` [m], the particles'
    (summary.json's particle_radius), sizes the dots as the particles are (without it, by their
    count); `view` "front" (the x–y plane) or "perspective" (:class:`PerspectiveView` of the
    static boundary's box), or a view object."""
    if color not in COLORS:
        raise ValueError(f"--color must be one of {', '.join(COLORS)}, got {color!r}")
    if surface is not None and color != "speed":
        raise ValueError(f"--color {color} colours particles; a surface is coloured by speed")
    Figure, Canvas = _matplotlib()
    view = _view(view, boundary, np.asarray(mesh.points))
    x3 = np.asarray(mesh.points)
    uv, depth = view.project(x3)
    order = np.argsort(-depth, kind="stable")  # far to near: nearer particles drawn on top
    x, depth, x3 = uv[order], depth[order], x3[order]
    fig = Figure(figsize=(8, 5))
    canvas = Canvas(fig)
    ax = fig.add_subplot()
    (x0, x1), (y0, y1) = limits if limits is not None else _bounds(x, _picture_frame(view, boundary))
    size = float(np.clip(8000.0 / max(1, len(x)), 1.0, 12.0))
    walls = visible_walls(boundary) if view.name == "front" else _obstacles(boundary)
    wall_dots, fluid_dots = None, []
    if view.name != "front" and len(boundary):  # the container as its edges
        lo, hi = boundary.min(axis=0), boundary.max(axis=0)
        for edge in _box_edges(lo, hi):
            e, _ = view.project(edge)
            ax.plot(e[:, 0], e[:, 1], color="0.35", linewidth=0.8)
    if len(walls):
        w, _ = view.project(walls)
        wall_dots = ax.scatter(w[:, 0], w[:, 1], s=float(np.clip(size, 2.0, 6.0)), c="0.35", linewidths=0,
                               label="walls and obstacles")
    if surface is not None:
        from matplotlib.cm import ScalarMappable
        norm = _draw_surface(ax, surface, vmax, view)
        fig.colorbar(ScalarMappable(norm, "viridis"), ax=ax, label="speed |v| [m/s]")
    elif color == "speed":
        if "velocity" not in mesh.point_data:
            raise ValueError(f"{name}: the frame has no 'velocity' array")
        speed = np.linalg.norm(np.asarray(mesh.point_data["velocity"]).reshape(len(x), -1)[order], axis=1)
        sc = ax.scatter(x[:, 0], x[:, 1], s=size, c=speed, cmap="viridis", vmin=0.0,
                        vmax=vmax if vmax else max(float(speed.max(initial=0.0)), 1e-9), linewidths=0)
        fluid_dots.append((sc, depth))
        fig.colorbar(sc, ax=ax, label="speed |v| [m/s]")
    elif color == "depth":  # the nearer, the lighter
        sc = ax.scatter(x[:, 0], x[:, 1], s=size, c=-depth, cmap="cividis", linewidths=0)
        fluid_dots.append((sc, depth))
        fig.colorbar(sc, ax=ax, label="depth: z [m] (towards the viewer)" if view.name == "front" else
                     "nearness: minus the distance from the camera [m]")
    else:
        if "active" not in mesh.point_data:
            raise ValueError(f"{name}: the frame has no 'active' array (written by an older itsph?)")
        active = np.asarray(mesh.point_data["active"]).reshape(-1)[order] != 0
        fluid_dots.append((ax.scatter(x[~active, 0], x[~active, 1], s=size, c="tab:blue", linewidths=0,
                                      label=f"waiting ({int((~active).sum())})"), depth[~active]))
        fluid_dots.append((ax.scatter(x[active, 0], x[active, 1], s=size, c="tab:orange", linewidths=0,
                                      label=f"active ({int(active.sum())})"), depth[active]))
        ax.legend(loc="upper right", markerscale=max(1.0, 6.0 / size), fontsize="small")
    if bodies is not None:
        from matplotlib.patches import Polygon
        for block in bodies.cells:
            for cell in block.data:
                ax.add_patch(Polygon(_outline(view.project(np.asarray(bodies.points)[cell])[0]), closed=True,
                                     facecolor=(0.8, 0.5, 0.2, 0.35), edgecolor="saddlebrown", linewidth=1.0))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    if view.name == "front":
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    else:
        ax.set_axis_off()
    ax.set_title(title + (f"  t = {time:.4f} s" if time is not None else ""))
    if radius:  # each dot as wide as its particle on this picture's scale
        fluid_size = _marker_size(fig, ax, x1 - x0, radius)
        for dots, d in fluid_dots:  # nearer particles larger in perspective
            dots.set_sizes(fluid_size * view.scale(d) ** 2)
        if wall_dots is not None:
            wall_dots.set_sizes([float(np.clip(0.5 * fluid_size, 1.0, 6.0))])
    return fig, canvas


def render_timeline(path: Path, steps: dict[str, np.ndarray], title: str = "") -> Path:
    """timeline.png, at each frame time (steps.csv): the last step's Δt (log scale), the active
    fraction, the fastest particle's speed and the density error. Under the global scheme with
    the acoustic cap the first two are flat (every step the cap, every particle updated); the
    flow shows in the other two."""
    Figure, Canvas = _matplotlib()
    t, dt, act = steps["time"], steps["dt"], steps["active_fraction"]
    keep = dt > 0  # the frame before the first step has no step
    fig = Figure(figsize=(8, 8))
    ax1, ax2, ax3, ax4 = fig.subplots(4, 1, sharex=True)
    ax1.plot(t[keep], dt[keep], ".-", color="tab:blue")
    if keep.any():
        ax1.set_yscale("log")
    ax1.set_ylabel("Δt of last step [s]")
    ax1.grid(True, which="both", alpha=0.3)
    ax2.plot(t[keep], 100.0 * act[keep], ".-", color="tab:orange")
    ax2.set_ylim(0, 105)
    ax2.set_ylabel("active [%]")
    ax2.grid(True, alpha=0.3)
    ax3.plot(t[keep], steps["v_max"][keep], ".-", color="tab:green")
    ax3.set_ylabel("v_max [m/s]")
    ax3.grid(True, alpha=0.3)
    ax4.plot(t[keep], 100.0 * steps["max_density_error"][keep], ".-", color="tab:red")
    ax4.set_ylabel("density error [%]")
    ax4.set_xlabel("simulated time [s]")
    ax4.grid(True, alpha=0.3)
    ax1.set_title(title or "time steps")
    fig.tight_layout()
    _save(fig, Canvas, path)
    return path


def _particle_radius(run: Path) -> float | None:
    """The run's particle radius [m] from its summary.json, None when it has none (yet)."""
    try:
        r = json.loads((run / "summary.json").read_text())["params"]["particle_radius"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return float(r) if isinstance(r, (int, float)) and r > 0 else None


def _run_inputs(run: Path, frames: str, color: str, surface: bool):
    """What a picture of a run folder needs: the chosen (index, time, fluid mesh), the static
    boundary, the surfaces' series, the bodies of frame i, the shared speed scale."""
    pvd = run / "fluid.pvd"
    if not pvd.is_file():
        raise ValueError(f"{run}: not a run folder (no fluid.pvd)")
    if color not in COLORS:
        raise ValueError(f"--color must be one of {', '.join(COLORS)}, got {color!r}")
    _matplotlib()  # fail before doing any work
    series = read_pvd(pvd)
    chosen = select_frames(frames, len(series))
    surfaces = []
    if surface:
        spvd = run / "surface.pvd"
        surfaces = read_pvd(spvd) if spvd.is_file() else []
        if color != "speed":
            raise ValueError(f"--color {color} colours particles; a surface is coloured by speed")
        if len(surfaces) < len(series):
            raise ValueError(f"{spvd}: lists {len(surfaces)} surfaces for {len(series)} frames; "
                             f"run itsph surface {run} first")
    bpath = run / "boundary.vtu"
    boundary = np.asarray(meshio.read(bpath).points) if bpath.is_file() else np.zeros((0, 3))
    meshes = [(i, series[i][0], meshio.read(run / series[i][1])) for i in chosen]
    vmax = None
    if color == "speed":
        speeds = [np.linalg.norm(np.asarray(m.point_data["velocity"]).reshape(len(m.points), -1), axis=1).max(
            initial=0.0) for _, _, m in meshes if "velocity" in m.point_data]
        vmax = max(speeds, default=0.0) or None
    body_series = read_pvd(run / "bodies.pvd") if (run / "bodies.pvd").is_file() else []
    def bodies_of(i):
        return meshio.read(run / body_series[i][1]) if i < len(body_series) else None
    def surface_of(i):
        return meshio.read(run / surfaces[i][1]) if surface else None
    return meshes, boundary, bodies_of, surface_of, vmax, _particle_radius(run)


def render_movie(run_dir: str | os.PathLike, out: str | os.PathLike | None = None, frames: str = "all",
                 color: str = "speed", surface: bool = False, fps: float | None = None, view: str = "front") -> Path:
    """An animated GIF of a run folder's frames (default: all; out default RUN_DIR/render/movie.gif),
    drawn as :func:`render_frame` draws them with one view and one speed scale for all, played at
    `fps` frames per second (default: real time, the frames' spacing in simulated time, at most
    50 per second, the finest a GIF's delays resolve), looping."""
    run = Path(run_dir)
    out = Path(out) if out is not None else run / "render" / "movie.gif"
    if out.suffix.lower() != ".gif":
        raise ValueError(f"--movie {out}: must end in .gif (an animated GIF, written with Pillow)")
    if fps is not None and not (isinstance(fps, (int, float)) and 0 < fps < float("inf")):
        raise ValueError(f"--movie-fps must be a finite number > 0, got {fps!r}")
    meshes, boundary, bodies_of, surface_of, vmax, radius = _run_inputs(run, frames, color, surface)
    try:
        from PIL import Image
    except ImportError as err:
        raise ImportError(f"{INSTALL_HINT} ({err})") from None
    times = [t for _, t, _ in meshes]
    if fps is None:
        spacing = float(np.median(np.diff(times))) if len(times) > 1 else 0.1
        fps = min(50.0, 1.0 / spacing) if spacing > 0 else 10.0
    camera = _view(view, boundary, np.asarray(meshes[0][2].points))
    limits = _bounds(*[camera.project(m.points)[0] for _, _, m in meshes], _picture_frame(camera, boundary),
                     camera.project(boundary)[0] if camera.name == "front" else np.zeros((0, 2)))
    images = []
    for i, t, m in meshes:
        fig, canvas = _frame_figure(m, boundary, color=color, time=t, vmax=vmax, title=f"{run.name} frame {i}",
                                    bodies=bodies_of(i), surface=surface_of(i), limits=limits, radius=radius,
                                    view=camera)
        fig.set_dpi(80)
        canvas.draw()
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())[:, :, :3]))
    out.parent.mkdir(parents=True, exist_ok=True)
    delay = int(round(1000.0 / fps / 10.0)) * 10 or 10  # GIF delays are in hundredths of a second
    atomic_write(out, lambda tmp: images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                                                 duration=delay, loop=0, optimize=False))
    return out


def render_run(run_dir: str | os.PathLike, frames: str = "last", color: str = "speed",
               out: str | os.PathLike | None = None, surface: bool = False, view: str = "front") -> list[Path]:
    """PNGs of the chosen frames of a run folder (frame_NNNNN.png) and timeline.png; returns their paths.

    Frames are those fluid.pvd lists (the complete ones). The speed colour scale is
    shared by all rendered frames. timeline.png needs steps.csv (written by
    `itsph run`); without it the timeline is skipped. With `surface`, the fluid is drawn
    as the meshes surface.pvd lists (written by `itsph surface`).
    """
    run = Path(run_dir)
    meshes, boundary, bodies_of, surface_of, vmax, radius = _run_inputs(run, frames, color, surface)
    out_dir = Path(out) if out is not None else run / "render"
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [render_frame(out_dir / f"frame_{i:05d}.png", m, boundary, color=color, time=t, vmax=vmax,
                            title=f"{run.name} frame {i}", bodies=bodies_of(i), surface=surface_of(i),
                            radius=radius, view=view)
               for i, t, m in meshes]
    steps = run / "steps.csv"
    if steps.is_file():
        written.append(render_timeline(out_dir / "timeline.png", read_steps(steps), title=f"{run.name}: time steps"))
    return written
