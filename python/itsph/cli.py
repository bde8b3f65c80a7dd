"""The `itsph` command: run built-in scenes headless, with progress, into a folder.

    itsph scenes
    itsph params
    itsph run dam-break --until 1 --fps 30 --out runs/dam-break --checkpoint-every 0.5
    itsph run dam-break --set viscosity=0.02 --set gravity=0,-9.81,0
    itsph resume runs/dam-break --until 2
    itsph render runs/dam-break --frames last --color speed
    itsph render runs/dam-break --movie
    itsph surface runs/dam-break --smoothing-length 2 --iso-level 0.6 --cube-size 1
    itsph blender runs/dam-break --frame last
    itsph sweep --scene dam-break --particles 2000 --until 0.5 --quick --dask-workers 2
"""
from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from pathlib import Path

from . import _core, render
from .output import FrameWriter, machine, write_json
from .scene import (PARAMETER_TABLE, PARAMETERS, Scene, builtin_scene_description, builtin_scene_names,
                    builtin_scene_settings)
from .scenefile import read_scene
from .simulation import Simulation, load_checkpoint
from .version import __version__


class Progress:
    """A one-line progress bar on a terminal; periodic log lines otherwise.

    The step and the active fraction shown are those of the last frame: its mean step (the
    frame's simulated time over its steps; the report's own dt is the last step, shortened to
    land on the frame time) and the share of particle updates its steps made (evaluations over
    steps x particles: 100% under constant and global; what individual stepping saves)."""

    def __init__(self, until: float, stream=sys.stderr, log_every: float = 10.0, sim=None) -> None:
        self.until, self.stream, self.log_every = until, stream, log_every
        self.tty = stream.isatty()
        self.start = time.monotonic()
        self.last_log = -1e9
        self.mark = self._mark(sim) if sim is not None else None

    @staticmethod
    def _mark(sim) -> tuple[float, int, int]:
        st = sim.stats
        return sim.time, st["steps"], st["evaluations"]

    def frame_work(self, sim) -> tuple[float, float, int]:
        """(mean step [s], active fraction [-], steps) since the last call (or the start)."""
        now = self._mark(sim)
        if self.mark is None:
            self.mark = (0.0, 0, 0)
        t0, steps0, ev0 = self.mark
        self.mark = now
        steps = now[1] - steps0
        if steps <= 0:
            return float("nan"), float("nan"), 0
        n = max(1, sim.world.fluid_count)
        return (now[0] - t0) / steps, (now[2] - ev0) / (steps * n), steps

    def update(self, sim) -> None:
        now = time.monotonic()
        wall = now - self.start
        frac = min(1.0, sim.time / self.until) if self.until > 0 else 1.0
        eta = wall / frac - wall if frac > 0 else float("nan")
        dt, active, steps = self.frame_work(sim)
        text = (f"t = {sim.time:.4f}/{self.until:g} s  wall {wall:.0f} s  ETA {eta:.0f} s  "
                f"step {dt:.2e} s ({steps} this frame)  active {100 * active:.0f}%  "
                f"v_max = {sim.report['v_max']:.2f} m/s")
        if self.tty:
            width = 24
            bar = "#" * int(frac * width) + "-" * (width - int(frac * width))
            self.stream.write(f"\r[{bar}] {100 * frac:5.1f}%  {text}")
            self.stream.flush()
        elif now - self.last_log >= self.log_every or frac >= 1.0:
            self.stream.write(f"{100 * frac:5.1f}%  {text}\n")
            self.stream.flush()
            self.last_log = now

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")


class _Interrupted(Exception):
    """Raised when a run stops on SIGINT or SIGTERM (at a frame boundary, or inside the engine)."""


_SIGNALS = {signal.SIGINT: ("SIGINT", 130), signal.SIGTERM: ("SIGTERM", 143)}


class _StopOnSignals:
    """While active, the first SIGINT (Ctrl-C) or SIGTERM asks the run to stop cleanly.

    Outside the engine the handler only sets a flag, checked after each frame, so a
    frame being written is never cut short. Inside the engine (`in_engine`), which
    runs Python's signal handlers every 50 steps, the handler raises _Interrupted:
    the engine stops after its last completed step and the run writes a frame of
    that state. Either way the summary follows. A second signal raises
    KeyboardInterrupt at once (files are still written atomically). A signal that
    is ignored (SIG_IGN) or has a handler of its own, and any signal when this is not
    the main thread, is left alone.
    """

    def __init__(self) -> None:
        self.requested: int | None = None
        self.in_engine = False
        self.previous: dict = {}

    def _handler(self, signum, frame) -> None:
        if self.requested is not None:
            raise KeyboardInterrupt
        self.requested = signum
        if self.in_engine:
            raise _Interrupted

    def __enter__(self) -> "_StopOnSignals":
        defaults = {signal.SIGINT: signal.default_int_handler, signal.SIGTERM: signal.SIG_DFL}
        try:
            for sig, default in defaults.items():
                if signal.getsignal(sig) is default:
                    self.previous[sig] = signal.signal(sig, self._handler)
        except ValueError:  # not the main thread
            pass
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self.previous.items():
            signal.signal(sig, handler)
        self.previous = {}

    def check(self) -> None:
        if self.requested is not None:
            raise _Interrupted

    @property
    def name(self) -> str:
        return _SIGNALS.get(self.requested, ("SIGINT", 130))[0]

    @property
    def exit_code(self) -> int:
        return _SIGNALS.get(self.requested, ("SIGINT", 130))[1]


_SCHEMES = next(row["choices"] for row in PARAMETER_TABLE if row["name"] == "scheme")
#: What --set may change: every setting but particle_radius (--particles or the scene file's).
_SETTABLE = {row["name"]: row for row in PARAMETER_TABLE if row["name"] != "particle_radius"}


def _setting(text: str) -> tuple[str, object]:
    """NAME=VALUE of --set, VALUE read as the setting's type in the parameter table."""
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if name == "particle_radius":
        raise ValueError(f"--set {text!r}: particle_radius comes from --particles or the scene file")
    if not sep or name not in _SETTABLE:
        raise ValueError(f"--set {text!r}: must be NAME=VALUE with NAME one of {', '.join(_SETTABLE)}")
    row = _SETTABLE[name]
    kind = row["type"]
    try:
        if kind == "float":
            return name, float(value)
        if kind == "int":
            return name, int(value)
        if kind == "bool":
            flags = {"true": True, "1": True, "yes": True, "false": False, "0": False, "no": False}
            return name, flags[value.lower()]
        if kind == "vec3":
            v = tuple(float(x) for x in value.strip("()[] ").split(","))
            if len(v) != 3:
                raise ValueError
            return name, v
        return name, value  # a choice: make_params checks the name
    except (KeyError, ValueError):
        shape = {"float": "a number", "int": "an integer", "bool": "true or false", "vec3": "3 numbers x,y,z"}[kind]
        raise ValueError(f"--set {name}={value}: {name} must be {shape} ({row['rule']}), got {value!r}") from None


def _print_params() -> int:
    for row in PARAMETER_TABLE:
        unit = f" [{row['unit']}]" if row["unit"] not in ("", "-") else ""
        default = row["default"]
        if row["type"] == "vec3":
            default = ",".join(f"{x:g}" for x in default)
        elif row["type"] == "bool":
            default = str(default).lower()
        elif row["type"] == "float":
            default = f"{default:g}"
        print(f"{row['name']} = {default}{unit}; {row['rule']}\n    {row['doc']}")
    return 0


def _print_scenes() -> int:
    """Each built-in scene: what it is, its fluid particles by default (built, so exact), its end
    time, and the settings it brings over the engine's defaults."""
    for name in builtin_scene_names():
        scene = Scene.builtin(name)
        n = Simulation(scene).world.fluid_count
        print(f"{name:20s} {builtin_scene_description(name)}")
        print(f"{'':20s}   {n:,} fluid particles by default (--particles N), until {scene.end_time:g} s")
        own = builtin_scene_settings(name)
        print(f"{'':20s}   " + ("its own settings: " + ", ".join(f"{k}={v}" for k, v in own.items()) if own else
                                    "settings: the engine's defaults"))
    return 0


def _load_scene(args):
    settings = dict(_setting(text) for text in args.set or ())
    if args.scheme:
        settings["scheme"] = args.scheme
    if args.scene.endswith((".toml", ".json")) or Path(args.scene).is_file():
        if args.particles is not None:
            raise ValueError("--particles applies to built-in scenes; a scene file sets particle_radius")
        scene, fps = read_scene(args.scene)
        if settings:
            scene.set(**settings)
        if args.fps is None:
            args.fps = fps
    else:
        scene = Scene.builtin(args.scene, args.particles, **settings)
    if args.fps is None:
        args.fps = 30.0
    return scene


def _check_checkpoint_every(value) -> None:
    if value is not None and not value > 0:
        raise ValueError(f"--checkpoint-every must be > 0 [s], got {value}")


def _run(args) -> int:
    scene = _load_scene(args)
    until = args.until if args.until is not None else scene.end_time
    if not until > 0:
        raise ValueError(f"--until must be > 0 [s], got {until}")
    if not args.fps > 0:
        raise ValueError(f"--fps must be > 0, got {args.fps}")
    _check_checkpoint_every(args.checkpoint_every)
    if args.probe_rate is not None and not (args.probe_rate > 0 and args.probe_rate < float("inf")):
        raise ValueError(f"--probe-rate = {args.probe_rate}: must be a finite number > 0 [Hz]")
    out = Path(args.out or f"runs/{scene.name}")
    sim = Simulation(scene)
    if args.probe_rate is not None and not sim.probe_names:
        raise ValueError(f"--probe-rate = {args.probe_rate}: scene {scene.name!r} has no probes to sample")
    print(f"itsph: {scene.name}: {sim.world.fluid_count} fluid + {sim.world.boundary_count} boundary particles, "
          f"scheme {sim.params.scheme}, until {until:g} s, writing to {out}", file=sys.stderr)
    run = {"fps": args.fps, "until": until, "checkpoint_every": args.checkpoint_every, "frame_base": 0.0,
           "next_checkpoint": args.checkpoint_every, "probe_rate": args.probe_rate}
    return _drive(sim, out, run, resume_frames=None)


def _resume(args) -> int:
    out = Path(args.run_dir)
    path = out / "checkpoint.npz"
    # Everything is checked (the file, the scene, the state, the run folder) before any output changes.
    sim, meta = load_checkpoint(path)
    run = meta.get("run")
    if not isinstance(run, dict) or not all(k in run for k in ("fps", "until", "frames", "frame_base")):
        raise ValueError(f"{path}: checkpoint field 'meta.run' must hold fps, until, frames and frame_base "
                         f"(a checkpoint written by itsph run), got {run!r}")
    until = args.until if args.until is not None else run["until"]
    if not until > sim.time:
        raise ValueError(f"--until must be later than the checkpoint time {sim.time:.9g} s, got {until}")
    run = dict(run, until=until)
    if meta.get("contact_points"):
        print(f"itsph: note: {meta['contact_points']} rigid-body contact points at the checkpoint; Bullet's contact "
              "caches are not saved, so the resumed run may differ slightly from an uninterrupted one", file=sys.stderr)
    print(f"itsph: resuming {sim.scene.name} at t = {sim.time:.6g} s (step {sim.world.step_count}, frame "
          f"{run['frames'] - 1}) until {until:g} s in {out}", file=sys.stderr)
    return _drive(sim, out, run, resume_frames=int(run["frames"]))


def _surface_record(out: Path) -> dict | None:
    """The `surface` entry (itsph surface's parameters) of a run folder's summary, if any."""
    try:
        record = json.loads((out / "summary.json").read_text()).get("surface")
    except (OSError, ValueError, AttributeError):
        return None
    return record if isinstance(record, dict) else None


def _drive(sim, out: Path, run: dict, resume_frames: int | None) -> int:
    """Run sim to run['until'], writing frames every 1/fps, checkpoints, and the summary.

    Frame times follow Simulation.advance: each frame lands at min(until, t_frame + 1/fps)
    from the last regular frame, so a resumed run lands on the same times as an
    uninterrupted one (and, from a checkpoint, takes the same steps).
    """
    until, every, ck_every = run["until"], 1.0 / run["fps"], run.get("checkpoint_every")
    status, error = "completed", None
    stopped_at = None
    base = run["frame_base"]
    next_ck = run.get("next_checkpoint")

    def checkpoint():
        log = sim.probe_log
        sim.save_checkpoint(out / "checkpoint.npz", run=dict(run, frames=len(writer.frames), frame_base=base,
                                                              next_checkpoint=next_ck,
                                                              probe_rows=None if log is None else log.count))

    # SIGINT and SIGTERM only set a flag, or stop the engine, from here until the summary is written.
    with _StopOnSignals() as stop:
        writer = FrameWriter(out, sim, resume_frames=resume_frames)
        surfaces = None  # the surfaces (itsph surface) of the frames kept by a resumed run
        if resume_frames is not None:
            from .surface import keep_frames
            surfaces = keep_frames(out, resume_frames, _surface_record(out))
        if run.get("probe_rate") is not None:
            if resume_frames is None:
                sim.record_probes(out / "probes.csv", run["probe_rate"])
            elif run.get("probe_rows") is not None:  # continue probes.csv after the checkpoint's samples
                sim.record_probes(out / "probes.csv", run["probe_rate"], continue_after=run["probe_rows"])
            else:  # a checkpoint written before probe logs could continue
                print("itsph: note: this checkpoint does not say how many probe samples it had seen; probes.csv "
                      "keeps the samples up to the stop and is not continued", file=sys.stderr)
        try:
            if resume_frames is None:
                writer.write_frame()
            progress = Progress(until, sim=sim)
            stop.check()
            try:
                while base < until - 1e-12:
                    stop.in_engine = True
                    try:
                        sim.advance(min(until, base + every))  # lands on probe sample times too
                    finally:
                        stop.in_engine = False
                    base = sim.time
                    writer.write_frame()
                    progress.update(sim)
                    if ck_every and sim.time >= next_ck - 1e-12:
                        while next_ck <= sim.time + 1e-12:
                            next_ck += ck_every
                        checkpoint()
                    stop.check()
            finally:
                progress.close()
        except (KeyboardInterrupt, _Interrupted):
            status = "interrupted"
            mid_frame = sim.time != writer.frames[-1][0] if writer.frames else True
            stopped_at = {"time": sim.time, "step": sim.world.step_count, "signal": stop.name,
                          "mid_frame": bool(mid_frame)}
            if mid_frame:  # the engine stopped inside a frame: write the state it reached
                writer.write_frame()
            if ck_every:
                checkpoint()
        except _core.BlowUpError as err:
            status, error = "blew up", str(err)
        p = sim.params
        write_json(out / "summary.json", {
            "scene": sim.scene.name, "status": status, "error": error, "sim_time": sim.time, "until": until,
            "stopped_at": stopped_at, "steps": sim.world.step_count,
            "fluid_particles": sim.world.fluid_count, "boundary_particles": sim.world.boundary_count,
            "bodies": len(sim.bodies),
            "params": {name: getattr(p, name) for name in PARAMETERS},
            "stats": sim.stats, "work": work_summary(sim.stats, sim.world.fluid_count, p.scheme),
            "frames": len(writer.frames), "checkpoint_every": ck_every,
            "resumed_from_frame": None if resume_frames is None else resume_frames - 1,
            **({"surface": surfaces} if surfaces else {}),
            "machine": machine(), "version": __version__})
    if error:
        print(f"itsph: {error}", file=sys.stderr)
    note = guard_note(sim.stats)
    if note:
        print(f"itsph: note: {note}", file=sys.stderr)
    where = f" by {stopped_at['signal']} after step {stopped_at['step']}" if stopped_at else ""
    print(f"itsph: {status}{where} at t = {sim.time:.4f} s; {len(writer.frames)} frames in {out.resolve()} "
          f"(open {out.resolve() / 'fluid.pvd'} in ParaView)")
    return 0 if status == "completed" else (stop.exit_code if status == "interrupted" else 3)


def work_summary(stats: dict, fluid_particles: int, scheme: str) -> dict:
    """summary.json's "work": what the run cost and what it kept, from the engine's totals (the
    same numbers as its "stats"): steps, mean step avg_dt [s], density/force evaluations,
    particle_steps (steps x fluid particles: what a scheme updating every particle every step
    would evaluate in as many steps), avg_active_fraction (mean over steps of the share
    evaluated), max_density_error (largest of any step, (rho_max / rho0) - 1 [-]),
    boundary_corrections (particles the non-penetration guard put back on a wall) and wall_s."""
    steps = int(stats.get("steps", 0))
    return {"scheme": scheme, "steps": steps, "avg_dt": stats.get("avg_dt", 0.0),
            "evaluations": int(stats.get("evaluations", 0)), "particle_steps": steps * int(fluid_particles),
            "avg_active_fraction": stats.get("avg_active_fraction", 0.0),
            "max_density_error": stats.get("max_density_error", 0.0),
            "boundary_corrections": int(stats.get("boundary_corrections", 0)), "wall_s": stats.get("wall_s", 0.0)}


def guard_note(stats: dict) -> str | None:
    """The line a run (and itsph info) prints when the non-penetration guard corrected particles."""
    n = int(stats.get("boundary_corrections", 0) or 0)
    if not n:
        return None
    return (f"the non-penetration guard put {n:,} fluid particle{'s' if n != 1 else ''} back on a wall surface "
            "(each crossed a wall the boundary pressure did not stop; the count is the run's boundary_corrections)")


def _render(args) -> int:
    try:
        if args.movie is not None:
            movie = render.render_movie(args.run_dir, out=args.movie or None, frames=args.frames or "all",
                                        color=args.color, surface=args.surface, fps=args.movie_fps, view=args.view)
            print(movie)
            print(f"itsph: the movie of {args.run_dir} is {Path(movie).resolve()} (open it in a web browser)",
                  file=sys.stderr)
            return 0
        written = render.render_run(args.run_dir, frames=args.frames or "last", color=args.color, out=args.out,
                                    surface=args.surface, view=args.view)
    except ImportError:
        print(f"itsph: {render.INSTALL_HINT}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    if not any(p.name == "timeline.png" for p in written):
        print(f"itsph: no steps.csv in {args.run_dir}, so no timeline.png", file=sys.stderr)
    return 0


def _surface(args) -> int:
    from . import surface
    try:
        written = surface.reconstruct_run(args.run_dir, smoothing_length=args.smoothing_length,
                                          iso_level=args.iso_level, cube_size=args.cube_size,
                                          parallel=args.parallel)
    except ImportError:
        print(f"itsph: {surface.INSTALL_HINT}", file=sys.stderr)
        return 2
    run = Path(args.run_dir).resolve()
    print(f"itsph: {len(written)} surface meshes reconstructed in {run} (open {run / 'surface.pvd'} in ParaView)")
    return 0


def _blender(args) -> int:
    from . import blender
    try:
        if args.frames is not None:
            if args.out is not None:
                raise ValueError("--out names one picture; --frames writes RUN_DIR/render/blender_NNNNN.png")
            paths = blender.render_sequence(args.run_dir, args.frames, samples=args.samples,
                                            resolution=tuple(args.resolution))
        else:
            paths = [blender.render_frame(args.run_dir, frame=args.frame, out=args.out, samples=args.samples,
                                          resolution=tuple(args.resolution))]
    except ImportError:
        print(f"itsph: {blender.INSTALL_HINT}", file=sys.stderr)
        return 2
    for path in paths:
        print(path)
    return 0


def _info(run_dir: str) -> int:
    path = Path(run_dir) / "summary.json"
    try:
        s = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: not a run folder with a readable summary.json ({err})") from None
    st = s.get("stats", {})
    print(f"{s.get('scene')}: {s.get('status')} at t = {s.get('sim_time', 0):.4f} of {s.get('until')} s, "
          f"{s.get('frames')} frames; {s.get('fluid_particles')} fluid + {s.get('boundary_particles')} boundary "
          f"particles; scheme {s.get('params', {}).get('scheme')}; {st.get('steps')} steps, avg dt "
          f"{st.get('avg_dt', 0):.3g} s, avg active {100 * st.get('avg_active_fraction', 0):.0f}%, "
          f"wall {st.get('wall_s', 0):.1f} s" + (f", {st['escaped']} escaped (outflow = remove)" if st.get("escaped") else ""))
    w = s.get("work") or work_summary(st, s.get("fluid_particles") or 0, s.get("params", {}).get("scheme"))
    share = w["evaluations"] / w["particle_steps"] if w["particle_steps"] else 0.0
    print(f"work: {w['evaluations']:,} density/force evaluations in {w['steps']:,} steps ({100 * share:.1f}% of "
          f"{w['particle_steps']:,} particle-steps), max density error {100 * w['max_density_error']:.2f}%, "
          f"{w['boundary_corrections']:,} boundary corrections")
    note = guard_note(st)
    if note:
        print(f"note: {note}")
    if s.get("error"):
        print(f"error: {s['error']}")
    return 0


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["sweep"]:  # its own parser (itsph.sweep), shared with bench/trade/sweep.py
        from . import sweep
        return sweep.main(argv[1:])
    parser = argparse.ArgumentParser(prog="itsph", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"itsph {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("scenes", help="list the built-in scenes")
    sub.add_parser("params", help="list the settings: default, unit, valid range, meaning")
    sub.add_parser("sweep", help="the speed-accuracy sweep of the schemes on local processes or Dask "
                   "(itsph sweep --help)", add_help=False)
    run = sub.add_parser("run", help="run a built-in scene and write frames")
    run.add_argument("scene", help="built-in scene name (itsph scenes) or a .toml/.json scene file")
    run.add_argument("--until", type=float, help="simulated end time [s] (default: the scene's)")
    run.add_argument("--fps", type=float, help="frames per simulated second (default: the scene file's, or 30)")
    run.add_argument("--out", help="output folder (default runs/SCENE)")
    run.add_argument("--scheme", choices=_SCHEMES, help="time stepping (each with its own step-size defaults)")
    run.add_argument("--set", action="append", metavar="NAME=VALUE",
                     help="change a setting, repeatable (after the scene's own; x,y,z for gravity): "
                          + ", ".join(_SETTABLE) + "; itsph params describes them")
    run.add_argument("--particles", type=int, help="about this many fluid particles")
    run.add_argument("--checkpoint-every", type=float, metavar="T",
                     help="write OUT/checkpoint.npz at the first frame after every T simulated seconds "
                          "(and when stopped by a signal), for itsph resume")
    run.add_argument("--probe-rate", type=float, metavar="HZ",
                     help="sample the scene's probes HZ times per simulated second into probes.csv")
    res = sub.add_parser("resume", help="continue a run from its checkpoint.npz, appending frames")
    res.add_argument("run_dir")
    res.add_argument("--until", type=float, help="new end time [s] (default: the run's)")
    info = sub.add_parser("info", help="what a run folder holds (its summary.json)")
    info.add_argument("run_dir")
    ren = sub.add_parser("render", help="PNG previews of a run's frames and a time-step timeline, or a movie "
                         "(needs matplotlib)")
    ren.add_argument("run_dir")
    ren.add_argument("--frames", help="all, last or a comma list of frame numbers: 0,5,10 "
                     "(default: last for PNGs, all for --movie)")
    ren.add_argument("--movie", nargs="?", const="", metavar="GIF",
                     help="write an animated GIF of the frames instead of PNGs (default RUN_DIR/render/movie.gif)")
    ren.add_argument("--view", choices=list(render.VIEWS), default="front",
                     help="front: the x-y plane (default); perspective: a camera raised in front of the tank")
    ren.add_argument("--movie-fps", type=float, metavar="FPS",
                     help="frames per second of the movie (default: real time, at most 50)")
    ren.add_argument("--color", choices=list(render.COLORS), default="speed",
                     help="colour particles by speed |v| (default), by the active flag of the last step, or by "
                          "depth (z, towards the viewer)")
    ren.add_argument("--out", help="folder for the PNGs (default RUN_DIR/render)")
    ren.add_argument("--surface", action="store_true",
                     help="draw the fluid as its surface meshes (written by itsph surface) instead of particles")
    srf = sub.add_parser("surface", help="a triangle surface per frame (surface_NNNNN.vtu, surface.pvd; "
                         "needs pysplashsurf: pip install itsph[surface])")
    srf.add_argument("run_dir")
    srf.add_argument("--smoothing-length", type=float, default=2.0,
                     help="SPH smoothing length in multiples of the particle radius (default 2)")
    srf.add_argument("--iso-level", type=float, default=0.6,
                     help="colour-field level of the surface, between 0 and 1 (default 0.6)")
    srf.add_argument("--cube-size", type=float, default=1.0,
                     help="marching-cubes cell size in multiples of the particle radius (default 1)")
    srf.add_argument("--parallel", action="store_true",
                     help="use splashsurf's threads (faster; without it every run gives the same meshes)")
    bl = sub.add_parser("blender", help="a Blender (Cycles) picture of one frame: its surface, bodies and walls "
                        "(needs bpy: pip install itsph[blender])")
    bl.add_argument("run_dir")
    bl.add_argument("--frame", default="last", help="frame number or last (default)")
    bl.add_argument("--frames", help="a picture sequence instead: all, last or a comma list of frame numbers, "
                    "one RUN_DIR/render/blender_NNNNN.png each")
    bl.add_argument("--out", help="PNG path (default RUN_DIR/render/blender_NNNNN.png)")
    bl.add_argument("--samples", type=int, default=16, help="Cycles samples per pixel (default 16)")
    bl.add_argument("--resolution", type=int, nargs=2, default=[640, 400], metavar=("W", "H"))
    args = parser.parse_args(argv)
    try:
        if args.command == "info":
            return _info(args.run_dir)
        if args.command == "render":
            return _render(args)
        if args.command == "surface":
            return _surface(args)
        if args.command == "blender":
            return _blender(args)
        if args.command == "resume":
            return _resume(args)
        if args.command == "params":
            return _print_params()
        if args.command == "scenes":
            return _print_scenes()
        return _run(args)
    except ValueError as err:
        print(f"itsph: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("itsph: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
