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


def _draw_surface(ax, surface: meshio.Mesh, vmax: float | None):
    """The triangles of `surface` (surface_NNNNN.vtu) seen from +z: far ones first, each
    coloured by the speed at its vertices and shaded by how much it faces the viewer."""
    from matplotlib import colormaps
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import Normalize
    x = np.asarray(surface.points)
    tri = surface.cells_dict.get("triangle", np.zeros((0, 3), dtype=np.int64))
    corners = x[tri]                                      # (T, 3 corners, 3)
    order = np.argsort(corners[:, :, 2].mean(axis=1), kind="stable")
    corners = corners[order]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    facing = np.abs(normal[:, 2]) / np.maximum(np.linalg.norm(normal, axis=1), 1e-300)
    v = surface.point_data.get("velocity")
    speed = np.zeros(len(tri)) if v is None else np.linalg.norm(np.asarray(v)[tri[order]], axis=2).mean(axis=1)
    norm = Normalize(0.0, vmax if vmax else max(float(speed.max(initial=0.0)), 1e-9))
    rgba = colormaps["viridis"](norm(speed))
    rgba[:, :3] *= (0.45 + 0.55 * facing)[:, None]
    ax.add_collection(PolyCollection(corners[:, :, :2], facecolors=rgba, edgecolors="none"))
    return norm


def render_frame(path: Path, mesh: meshio.Mesh, boundary: np.ndarray, *, color: str = "speed",
                 time: float | None = None, vmax: float | None = None, title: str = "",
                 bodies: meshio.Mesh | None = None, surface: meshio.Mesh | None = None,
                 radius: float | None = None) -> Path:
    """One PNG: fluid particles of `mesh` on the x–y plane over the walls and obstacles
    (:func:`visible_walls` of the static boundary particles), with the rigid bodies of `bodies`
    (as in bodies_NNNNN.vtu) drawn as outlines on top. With `surface` (a triangle mesh, as in
    surface_NNNNN.vtu) the fluid is drawn as that surface, coloured by speed, instead of its
    particles."""
    fig, canvas = _frame_figure(mesh, boundary, color=color, time=time, vmax=vmax, title=title, bodies=bodies,
                                surface=surface, name=path.name, radius=radius)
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
                  surface: meshio.Mesh | None = None, name: str = "", limits=None, radius: float | None = None):
    """(Figure, its Agg canvas) of one frame (see render_frame); `limits` ((x0, x1), (y0, y1))
    fixes the view (a movie's frames share one); `radius` [m], the particles' (summary.json's
    particle_radius), sizes the dots as the particles are (without it, by their count)."""
    if color not in COLORS:
        raise ValueError(f"--color must be one of {', '.join(COLORS)}, got {color!r}")
    if surface is not None and color != "speed":
        raise ValueError(f"--color {color} colours particles; a surface is coloured by speed")
    Figure, Canvas = _matplotlib()
    x = np.asarray(mesh.points)
    order = np.argsort(x[:, 2], kind="stable")  # viewed from +z: nearer particles drawn on top
    x = x[order]
    fig = Figure(figsize=(8, 5))
    canvas = Canvas(fig)
    ax = fig.add_subplot()
    (x0, x1), (y0, y1) = limits if limits is not None else _bounds(x, boundary)
    size = float(np.clip(8000.0 / max(1, len(x)), 1.0, 12.0))
    walls = visible_walls(boundary)
    wall_dots, fluid_dots = None, []
    if len(walls):
        wall_dots = ax.scatter(walls[:, 0], walls[:, 1], s=float(np.clip(size, 2.0, 6.0)), c="0.35", linewidths=0,
                               label="walls and obstacles")
    if surface is not None:
        from matplotlib.cm import ScalarMappable
        norm = _draw_surface(ax, surface, vmax)
        fig.colorbar(ScalarMappable(norm, "viridis"), ax=ax, label="speed |v| [m/s]")
    elif color == "speed":
        if "velocity" not in mesh.point_data:
            raise ValueError(f"{name}: the frame has no 'velocity' array")
        speed = np.linalg.norm(np.asarray(mesh.point_data["velocity"]).reshape(len(x), -1)[order], axis=1)
        sc = ax.scatter(x[:, 0], x[:, 1], s=size, c=speed, cmap="viridis", vmin=0.0,
                        vmax=vmax if vmax else max(float(speed.max(initial=0.0)), 1e-9), linewidths=0)
        fluid_dots.append(sc)
        fig.colorbar(sc, ax=ax, label="speed |v| [m/s]")
    elif color == "depth":  # z towards the viewer: the nearer, the lighter
        sc = ax.scatter(x[:, 0], x[:, 1], s=size, c=x[:, 2], cmap="cividis", linewidths=0)
        fluid_dots.append(sc)
        fig.colorbar(sc, ax=ax, label="depth: z [m] (towards the viewer)")
    else:
        if "active" not in mesh.point_data:
            raise ValueError(f"{name}: the frame has no 'active' array (written by an older itsph?)")
        active = np.asarray(mesh.point_data["active"]).reshape(-1)[order] != 0
        fluid_dots.append(ax.scatter(x[~active, 0], x[~active, 1], s=size, c="tab:blue", linewidths=0,
                                     label=f"waiting ({int((~active).sum())})"))
        fluid_dots.append(ax.scatter(x[active, 0], x[active, 1], s=size, c="tab:orange", linewidths=0,
                                     label=f"active ({int(active.sum())})"))
        ax.legend(loc="upper right", markerscale=max(1.0, 6.0 / size), fontsize="small")
    if bodies is not None:
        from matplotlib.patches import Polygon
        for block in bodies.cells:
            for cell in block.data:
                ax.add_patch(Polygon(_outline(np.asarray(bodies.points)[cell][:, :2]), closed=True,
                                     facecolor=(0.8, 0.5, 0.2, 0.35), edgecolor="saddlebrown", linewidth=1.0))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title + (f"  t = {time:.4f} s" if time is not None else ""))
    if radius:  # each dot as wide as its particle on this picture's scale
        fluid_size = _marker_size(fig, ax, x1 - x0, radius)
        for dots in fluid_dots:
            dots.set_sizes([fluid_size])
        if wall_dots is not None:
            wall_dots.set_sizes([float(np.clip(0.5 * fluid_size, 1.0, 6.0))])
    return fig, canvas


def render_timeline(path: Path, steps: dict[str, np.ndarray], title: str = "") -> Path:
    """timeline.png: the last step's Δt (log scale) and active fraction at each frame time."""
    Figure, Canvas = _matplotlib()
    t, dt, act = steps["time"], steps["dt"], steps["active_fraction"]
    keep = dt > 0  # the frame before the first step has no step
    fig = Figure(figsize=(8, 5))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(t[keep], dt[keep], ".-", color="tab:blue")
    if keep.any():
        ax1.set_yscale("log")
    ax1.set_ylabel("Δt of last step [s]")
    ax1.grid(True, which="both", alpha=0.3)
    ax2.plot(t[keep], 100.0 * act[keep], ".-", color="tab:orange")
    ax2.set_ylim(0, 105)
    ax2.set_ylabel("active [%]")
    ax2.set_xlabel("simulated time [s]")
    ax2.grid(True, alpha=0.3)
    ax1.set_title(title or "time steps")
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
                 color: str = "speed", surface: bool = False, fps: float | None = None) -> Path:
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
    limits = _bounds(*[np.asarray(m.points) for _, _, m in meshes], boundary)
    images = []
    for i, t, m in meshes:
        fig, canvas = _frame_figure(m, boundary, color=color, time=t, vmax=vmax, title=f"{run.name} frame {i}",
                                    bodies=bodies_of(i), surface=surface_of(i), limits=limits, radius=radius)
        fig.set_dpi(80)
        canvas.draw()
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())[:, :, :3]))
    out.parent.mkdir(parents=True, exist_ok=True)
    delay = int(round(1000.0 / fps / 10.0)) * 10 or 10  # GIF delays are in hundredths of a second
    atomic_write(out, lambda tmp: images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                                                 duration=delay, loop=0, optimize=False))
    return out


def render_run(run_dir: str | os.PathLike, frames: str = "last", color: str = "speed",
               out: str | os.PathLike | None = None, surface: bool = False) -> list[Path]:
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
                            radius=radius)
               for i, t, m in meshes]
    steps = run / "steps.csv"
    if steps.is_file():
        written.append(render_timeline(out_dir / "timeline.png", read_steps(steps), title=f"{run.name}: time steps"))
    return written
