"""Run folders: per-particle active/individual_dt arrays, steps.csv, `itsph render`, Ctrl-C, SIGTERM."""
import json
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

import itsph
from itsph.output import STEPS_COLUMNS, FrameWriter, read_steps

CLI = [sys.executable, "-m", "itsph.cli"]
# one thread: these runs are small, and OpenMP barriers on a busy shared machine only slow them down
ENV = dict(os.environ, OMP_NUM_THREADS="1")


def pvd_frames(run):
    return [(float(d.get("timestep")), d.get("file")) for d in ET.parse(run / "fluid.pvd").getroot().iter("DataSet")]


@pytest.fixture(scope="module")
def individual_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ind") / "run"
    subprocess.run(CLI + ["run", "dam-break", "--particles", "1000", "--until", "0.06", "--fps", "50",
                          "--scheme", "individual", "--out", str(out)],
                   capture_output=True, text=True, check=True, env=ENV)
    return out


def test_individual_frames_carry_active_and_individual_dt(individual_run):
    frames = pvd_frames(individual_run)
    steps = read_steps(individual_run / "steps.csv")
    assert len(frames) == 4
    for k, (t, name) in enumerate(frames):
        mesh = meshio.read(individual_run / name)
        pd = mesh.point_data
        assert {"velocity", "density", "pressure", "id", "active", "individual_dt"} <= set(pd)
        active, dti = np.asarray(pd["active"]).ravel(), np.asarray(pd["individual_dt"]).ravel()
        assert len(active) == len(dti) == len(mesh.points) == 1000
        assert np.issubdtype(active.dtype, np.integer) and set(np.unique(active)) <= {0, 1}
        assert np.issubdtype(dti.dtype, np.floating) and np.isfinite(dti).all()
        if k == 0:  # before the first step: all active, no step taken yet
            assert active.all() and steps["dt"][0] == 0
            continue
        assert (dti > 0).all() and dti.max() < 0.02
        # the frame's flags are the last step's: their mean is the logged active fraction
        assert active.mean() == pytest.approx(steps["active_fraction"][k], abs=1e-6)
        assert 0 < active.mean() < 1  # individual stepping really leaves some particles waiting


def test_no_body_files_without_bodies(individual_run):
    names = {p.name for p in individual_run.iterdir()}
    assert not [n for n in names if n.startswith(("bodies", "boundary_")) or n == "boundary.pvd"], names
    assert "boundary.vtu" in names and "checkpoint.npz" not in names


def test_global_scheme_writes_active_ones_and_no_individual_dt(tmp_path):
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", 300), scheme="global")
    sim.advance(0.004)
    writer = FrameWriter(tmp_path, sim)
    mesh = meshio.read(writer.write_frame())
    assert "individual_dt" not in mesh.point_data
    active = np.asarray(mesh.point_data["active"]).ravel()
    assert len(active) == len(mesh.points) and (active == 1).all()
    steps = read_steps(tmp_path / "steps.csv")
    assert steps["time"][0] == pytest.approx(sim.time) and steps["dt"][0] == pytest.approx(sim.report["dt"])
    assert steps["active_fraction"][0] == 1.0


def test_steps_csv_one_row_per_frame(individual_run):
    text = (individual_run / "steps.csv").read_text()
    lines = text.splitlines()
    assert lines[0] == ",".join(STEPS_COLUMNS) and text.endswith("\n")
    steps = read_steps(individual_run / "steps.csv")
    frames = pvd_frames(individual_run)
    assert list(steps["frame"]) == list(range(len(frames)))
    assert steps["time"] == pytest.approx([t for t, _ in frames], abs=1e-9)
    assert (steps["dt"][1:] > 0).all() and (steps["v_max"][1:] > 0).all()
    assert np.isfinite(steps["max_density_error"]).all()


def test_read_steps_ignores_a_torn_last_line(tmp_path):
    path = tmp_path / "steps.csv"
    path.write_text(",".join(STEPS_COLUMNS) + "\n0,0,0,0,0,0\n1,0.02,1e-4,0.5,0.3,0.01\n2,0.04,1e-")
    steps = read_steps(path)
    assert list(steps["frame"]) == [0, 1] and steps["active_fraction"][1] == 0.5


def _is_png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_render_frames_and_timeline(individual_run, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "pics"
    proc = subprocess.run(CLI + ["render", str(individual_run), "--frames", "0,-1", "--color", "active",
                                 "--out", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in out.iterdir()) == ["frame_00000.png", "frame_00003.png", "timeline.png"]
    assert all(_is_png(p) for p in out.iterdir())
    proc = subprocess.run(CLI + ["render", str(individual_run)], capture_output=True, text=True)  # last, speed
    assert proc.returncode == 0, proc.stderr
    default = individual_run / "render"
    assert sorted(p.name for p in default.iterdir()) == ["frame_00003.png", "timeline.png"]
    assert not [p for p in default.iterdir() if p.name.startswith(".")]


def test_timeline_shows_steps_activity_speed_and_density_error(individual_run, tmp_path):
    """The dam break's timeline was two flat lines under the capped global scheme; it plots
    v_max and the density error of steps.csv beside Δt and the active share."""
    pytest.importorskip("matplotlib")
    from unittest import mock

    from itsph import render
    steps = read_steps(individual_run / "steps.csv")
    drawn = {}
    real = render._save
    def keep(fig, canvas_cls, path):
        drawn.update({ax.get_ylabel(): ax.lines[0].get_ydata() for ax in fig.axes})
        real(fig, canvas_cls, path)
    with mock.patch.object(render, "_save", keep):
        render.render_timeline(tmp_path / "t.png", steps)
    assert list(drawn) == ["Δt of last step [s]", "active [%]", "v_max [m/s]", "density error [%]"]
    assert np.array_equal(drawn["v_max [m/s]"], steps["v_max"][1:])
    assert np.allclose(drawn["density error [%]"], 100 * steps["max_density_error"][1:])
    assert _is_png(tmp_path / "t.png")


def test_render_all_frames_in_process(individual_run, tmp_path):
    pytest.importorskip("matplotlib")
    from itsph.render import render_run
    written = render_run(individual_run, frames="all", color="speed", out=tmp_path)
    assert [p.name for p in written] == [f"frame_{i:05d}.png" for i in range(4)] + ["timeline.png"]
    assert all(_is_png(p) for p in written)


def test_render_draws_the_bodies(tmp_path):
    """A frame of a run with bodies gets one outline per box (the box silhouette on x-y)."""
    pytest.importorskip("matplotlib")
    from itsph.render import _outline, render_run
    run = tmp_path / "box"
    subprocess.run(CLI + ["run", "floating-box", "--particles", "800", "--until", "0.02", "--fps", "100",
                          "--out", str(run)], check=True, capture_output=True)
    written = render_run(run, frames="last", out=tmp_path / "png")
    assert _is_png(written[0])
    # a unit cube turned 45 degrees about z: its silhouette is the square's rotated corners
    c = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    r = np.array([[np.cos(np.pi / 4), -np.sin(np.pi / 4)], [np.sin(np.pi / 4), np.cos(np.pi / 4)]])
    hull = _outline(c[:, :2] @ r.T)
    assert len(hull) == 4 and np.allclose(np.sort(np.abs(hull).max(axis=1)), np.sqrt(0.5))


def test_render_movie_is_a_gif_of_every_frame_in_real_time(individual_run, tmp_path):
    """`itsph render --movie`: one GIF frame per run frame, the run's own frames in order (the
    fluid moves between them), each shown 1/50 s (the run's 50 frames per simulated second:
    real time), looping; a path that is not .gif is refused."""
    pytest.importorskip("matplotlib")
    from PIL import Image, ImageSequence
    proc = subprocess.run(CLI + ["render", str(individual_run), "--movie"], capture_output=True, text=True, env=ENV)
    assert proc.returncode == 0, proc.stderr
    movie = individual_run / "render" / "movie.gif"
    assert proc.stdout.strip() == str(movie) and "movie" in proc.stderr
    with Image.open(movie) as im:
        assert im.format == "GIF" and im.n_frames == len(pvd_frames(individual_run)) == 4
        assert im.size == (640, 400) and im.info["loop"] == 0
        frames = [(f.info["duration"], np.asarray(f.convert("RGB"))) for f in ImageSequence.Iterator(im)]
    assert [d for d, _ in frames] == [20] * 4
    assert not np.array_equal(frames[0][1], frames[-1][1])
    proc = subprocess.run(CLI + ["render", str(individual_run), "--movie", str(tmp_path / "m.mp4")],
                          capture_output=True, text=True, env=ENV)
    assert proc.returncode == 2 and "must end in .gif" in proc.stderr
    proc = subprocess.run(CLI + ["render", str(individual_run), "--movie", str(tmp_path / "slow.gif"), "--movie-fps",
                                 "5", "--frames", "0,3"], capture_output=True, text=True, env=ENV)
    assert proc.returncode == 0, proc.stderr
    with Image.open(tmp_path / "slow.gif") as im:
        assert im.n_frames == 2 and im.info["duration"] == 200


def test_pictures_draw_walls_and_obstacles_not_the_wall_facing_the_viewer():
    """The back and front walls (lowest and highest z) covered the whole x-y picture with
    grey dots and hid the obstacles: the walls kept for drawing leave the tank's inside clear
    and keep an obstacle's silhouette."""
    from itsph.render import visible_walls
    scene = itsph.Scene.box_tank((0, 0, 0), (0.4, 0.3, 0.2), particle_radius=0.01)
    scene.add_fluid_block((0, 0, 0), (0.1, 0.2, 0.2)).add_obstacle((0.25, 0, 0.05), (0.3, 0.05, 0.15))
    sim = itsph.Simulation(scene)
    b = np.asarray(sim.boundary_positions)[np.asarray(sim.world.boundary_body) < 0]
    kept = visible_walls(b)
    assert 0 < len(kept) < len(b) and kept[:, 2].min() > b[:, 2].min() and kept[:, 2].max() < b[:, 2].max()
    x, y = kept[:, 0], kept[:, 1]
    inside = (x > 0.02) & (x < 0.38) & (y > 0.02)  # the tank's inside, clear of its side walls and floor
    in_obstacle = (x > 0.24) & (x < 0.31) & (y < 0.06)
    assert inside.any() and not (inside & ~in_obstacle).any()  # nothing in the picture's inside but the obstacle
    back = b[b[:, 2] == b[:, 2].min()]
    assert ((back[:, 0] > 0.02) & (back[:, 0] < 0.38) & (back[:, 1] > 0.02)).any()  # what the old picture drew


def test_picture_dots_are_as_wide_as_the_particles(individual_run):
    """With the run's particle radius (summary.json) each fluid dot is 2r wide on the picture's
    scale, measured on the drawn axes; without it the dots keep the count-based size."""
    pytest.importorskip("matplotlib")
    from itsph import render
    r = json.loads((individual_run / "summary.json").read_text())["params"]["particle_radius"]
    mesh = meshio.read(individual_run / pvd_frames(individual_run)[-1][1])
    boundary = np.asarray(meshio.read(individual_run / "boundary.vtu").points)
    fig, canvas = render._frame_figure(mesh, boundary, radius=r)
    canvas.draw()
    ax = fig.axes[0]
    box = ax.get_window_extent()                                   # pixels, after layout
    points_per_metre = box.width / (ax.get_xlim()[1] - ax.get_xlim()[0]) * 72.0 / fig.dpi
    fluid = [c for c in ax.collections if len(c.get_offsets()) == len(mesh.points)]
    assert len(fluid) == 1 and fluid[0].get_sizes()[0] == pytest.approx((2 * r * points_per_metre) ** 2, rel=1e-6)
    fig, _ = render._frame_figure(mesh, boundary)
    assert [c.get_sizes()[0] for c in fig.axes[0].collections if len(c.get_offsets()) == len(mesh.points)] == [8.0]
    fig, _ = render._frame_figure(mesh, boundary, color="depth", radius=r)  # shaded by z, drawn far to near
    dots = [c for c in fig.axes[0].collections if len(c.get_offsets()) == len(mesh.points)][0]
    z = np.asarray(mesh.points)[:, 2]
    assert np.array_equal(np.asarray(dots.get_array()), np.sort(z, kind="stable")) and np.ptp(z) > 0


def test_perspective_view_projects_like_a_camera_in_front_of_the_tank():
    """A pinhole camera raised in front of the box, looking at its centre, y up: the centre at
    the picture's centre, up is up, the side nearer the viewer bigger on the picture."""
    from itsph.render import PerspectiveView
    view = PerspectiveView((0, 0, 0), (2, 1, 1), elevation=25, azimuth=-30, distance=2)
    centre = np.array([[1.0, 0.5, 0.5]])
    uv, depth = view.project(centre)
    assert np.allclose(uv, 0, atol=1e-12) and depth[0] == pytest.approx(4.0)  # 2 box sizes of 2 m
    above, _ = view.project(centre + [0, 0.1, 0])
    assert above[0, 1] > 0 and abs(above[0, 0]) < 1e-12  # the camera's up is y's
    near, far = view.project(np.array([[1, 0.5, 1.0], [1, 0.5, 0.0]]))[1]
    assert near < far  # the front (z = 1) is nearer than the back (z = 0)
    assert view.scale(np.array([near]))[0] > view.scale(np.array([far]))[0]
    assert np.allclose(np.linalg.norm([view.right, view.up, view.forward], axis=1), 1)
    assert abs(view.right @ view.forward) < 1e-12 and abs(view.up @ view.forward) < 1e-12


def test_render_perspective_frames_and_movie(individual_run, tmp_path):
    """--view perspective: the nearer particles drawn after and larger than the farther ones;
    the movie too."""
    pytest.importorskip("matplotlib")
    from PIL import Image

    from itsph import render
    mesh = meshio.read(individual_run / pvd_frames(individual_run)[-1][1])
    boundary = np.asarray(meshio.read(individual_run / "boundary.vtu").points)
    fig, _ = render._frame_figure(mesh, boundary, radius=0.005, view="perspective")
    dots = [c for c in fig.axes[0].collections if len(c.get_offsets()) == len(mesh.points)][0]
    sizes = dots.get_sizes()
    assert len(sizes) == len(mesh.points) and np.all(np.diff(sizes) >= 0) and sizes[-1] > sizes[0]
    proc = subprocess.run(CLI + ["render", str(individual_run), "--view", "perspective", "--movie",
                                 str(tmp_path / "p.gif")], capture_output=True, text=True, env=ENV)
    assert proc.returncode == 0, proc.stderr
    with Image.open(tmp_path / "p.gif") as im:
        assert im.n_frames == 4
    with pytest.raises(ValueError, match="--view must be one of"):
        render.render_run(individual_run, view="top", out=tmp_path)


@pytest.mark.parametrize("args, message", [(["--frames", "7"], "frame 7 does not exist"),
                                           (["--frames", "x"], "--frames must be")])
def test_render_bad_frames_exit_2(individual_run, tmp_path, args, message):
    pytest.importorskip("matplotlib")
    proc = subprocess.run(CLI + ["render", str(individual_run), "--out", str(tmp_path)] + args,
                          capture_output=True, text=True)
    assert proc.returncode == 2 and message in proc.stderr


def test_render_not_a_run_folder_exit_2(tmp_path):
    proc = subprocess.run(CLI + ["render", str(tmp_path)], capture_output=True, text=True)
    assert proc.returncode == 2 and "not a run folder" in proc.stderr


def test_render_without_matplotlib_exits_2_naming_the_extra(individual_run, tmp_path):
    code = ("import sys; sys.modules['matplotlib'] = None; from itsph.cli import main; "
            f"sys.exit(main(['render', {str(individual_run)!r}, '--out', {str(tmp_path)!r}]))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "pip install itsph[render]" in proc.stderr
    assert not list(tmp_path.iterdir())


def signal_run(tmp_path, args, sig, ready, delay=0.0):
    """Start `itsph run ARGS` with the default handler of `sig`, send `sig` once ready() holds
    (then `delay` s later); return (exit code, output)."""
    log = open(tmp_path / "log.txt", "w")
    # the signal may be ignored in the test runner (background jobs); the child must see the default handler
    proc = subprocess.Popen(CLI + ["run"] + args, stdout=log, stderr=subprocess.STDOUT, env=ENV,
                            preexec_fn=lambda: signal.signal(sig, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 60
        while not ready():
            assert proc.poll() is None, (tmp_path / "log.txt").read_text()
            assert time.monotonic() < deadline, "not ready within 60 s"
            time.sleep(0.05)
        time.sleep(delay)
        proc.send_signal(sig)
        rc = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.close()
    return rc, (tmp_path / "log.txt").read_text()


def test_ctrl_c_stops_cleanly_with_complete_frames(tmp_path):
    out = tmp_path / "run"
    rc, output = signal_run(tmp_path, ["dam-break", "--particles", "2000", "--until", "5", "--fps", "50", "--out", str(out)],
                            signal.SIGINT, lambda: len(list(out.glob("fluid_*.vtu"))) >= 3)
    assert rc == 130, output
    assert "Traceback" not in output
    summary = json.loads((out / "summary.json").read_text())
    frames = pvd_frames(out)
    assert summary["status"] == "interrupted"
    assert 0 < summary["sim_time"] < 5
    assert summary["frames"] == len(frames) >= 3
    assert summary["sim_time"] == pytest.approx(frames[-1][0], abs=1e-9)  # stopped at a written frame
    for t, name in frames:
        mesh = meshio.read(out / name)
        assert len(mesh.points) == summary["fluid_particles"]
        assert {"velocity", "density", "pressure", "id", "active"} <= set(mesh.point_data)
        assert np.isfinite(mesh.point_data["density"]).all()
    steps = read_steps(out / "steps.csv")
    assert steps["time"] == pytest.approx([t for t, _ in frames], abs=1e-9)
    assert not [p.name for p in out.iterdir() if p.name.startswith(".")]
    assert sorted(p.name for p in out.glob("fluid_*.vtu")) == sorted(name for _, name in frames)


def test_sigterm_inside_a_long_frame_stops_after_a_step_and_resumes(tmp_path):
    """One frame every 2 s of simulated time: SIGTERM must not wait for it (the engine checks
    Python's signal handlers every 50 steps); the state it stopped at is written as a frame
    and a checkpoint, and `itsph resume` continues on the original frame times."""
    out = tmp_path / "run"
    rc, output = signal_run(tmp_path, ["dam-break", "--particles", "2000", "--until", "5", "--fps", "0.5",
                                       "--checkpoint-every", "1", "--out", str(out)],
                            signal.SIGTERM, lambda: (out / "fluid.pvd").exists(), delay=1.0)
    assert rc == 143, output
    assert "Traceback" not in output and "interrupted by SIGTERM after step" in output
    summary = json.loads((out / "summary.json").read_text())
    stop = summary["stopped_at"]
    assert summary["status"] == "interrupted" and stop["signal"] == "SIGTERM" and stop["mid_frame"]
    assert stop["step"] % 50 == 0 and 0 < summary["sim_time"] < 2  # long before the first regular frame
    frames = pvd_frames(out)
    assert len(frames) == summary["frames"] == 2 and frames[-1][0] == pytest.approx(summary["sim_time"], abs=1e-9)
    assert len(meshio.read(out / frames[-1][1]).points) == summary["fluid_particles"]
    assert len(read_steps(out / "steps.csv")["frame"]) == 2
    sim, meta = itsph.load_checkpoint(out / "checkpoint.npz")
    assert sim.time == summary["sim_time"] and meta["run"]["frames"] == 2 and meta["run"]["frame_base"] == 0
    until = summary["sim_time"] + 0.01
    proc = subprocess.run(CLI + ["resume", str(out), "--until", str(until)], capture_output=True, text=True, env=ENV)
    assert proc.returncode == 0, proc.stderr
    frames = pvd_frames(out)
    assert len(frames) == 3 and frames[-1][0] == pytest.approx(until, abs=1e-9)
    assert len({t for t, _ in frames}) == 3 and list(read_steps(out / "steps.csv")["frame"]) == [0, 1, 2]
    assert sorted(p.name for p in out.glob("fluid_*.vtu")) == sorted(name for _, name in frames)


def test_body_time_series_has_one_row_per_body_per_step():
    scene = itsph.Scene.box_tank((0, 0, 0), (0.2, 0.3, 0.2), particle_radius=0.01)
    scene.add_fluid_block((0, 0, 0), (0.2, 0.08, 0.2))
    scene.add_body(size=(0.06, 0.06, 0.06), density=500, position=(0.06, 0.2, 0.1))
    scene.add_body(size=(0.06, 0.06, 0.06), density=800, position=(0.14, 0.2, 0.1), angular_velocity=(0, 1, 0))
    sim = itsph.Simulation(scene)
    sim.advance(0.01)
    first = sim.take_body_log()
    sim.advance(0.02)
    rest = sim.take_body_log()
    assert len(sim.take_body_log()) == 0  # drained
    steps = sim.world.step_count
    table = np.concatenate([first, rest])
    assert table.shape == (2 * steps, len(itsph.BODY_COLUMNS)) and np.array_equal(table, sim.body_history())
    assert table[:, 0].tolist() == [s for s in range(1, steps + 1) for _ in range(2)]
    assert table[:, 2].tolist() == [0, 1] * steps
    assert table[-1, 1] == sim.time
    for b, state in enumerate(sim.bodies):  # the last row of each body is its state now
        row = sim.body_history(body=b)[-1]
        assert tuple(row[3:6]) == state["position"] and tuple(row[6:10]) == state["orientation"]
        assert tuple(row[10:13]) == state["velocity"] and tuple(row[13:16]) == state["angular_velocity"]
        assert tuple(row[16:19]) == state["fluid_force"] and tuple(row[19:22]) == state["fluid_torque"]
    free_fall = sim.body_history(body=0)
    assert np.allclose(free_fall[:, 11], -9.81 * free_fall[:, 1], rtol=1e-9)  # vy = -g t before it reaches the water


def test_body_history_is_every_row_with_or_without_a_frame_writer(tmp_path):
    """body_history() returns every body row since the start whether or not a FrameWriter
    streams them to bodies.csv: it once returned (0, 22) with one attached and (40, 22)
    without. Compared row for row with a twin run that keeps them in memory, at a frame and
    between frames (rows not yet in the file)."""
    from itsph.output import FrameWriter

    def scene():
        s = itsph.Scene.box_tank((0, 0, 0), (0.2, 0.3, 0.2), particle_radius=0.01)
        s.add_fluid_block((0, 0, 0), (0.2, 0.08, 0.2))
        return s.add_body(size=(0.06, 0.06, 0.06), density=500, position=(0.1, 0.2, 0.1))

    kept, written = itsph.Simulation(scene()), itsph.Simulation(scene())
    writer = FrameWriter(tmp_path / "run", written)
    writer.write_frame()
    for until in (0.01, 0.02):
        kept.advance(until)
        written.advance(until)
        writer.write_frame()
    assert len(kept.body_history()) == kept.world.step_count > 0
    assert np.array_equal(written.body_history(), kept.body_history())
    kept.advance(0.025)
    written.advance(0.025)  # past the last frame: its rows are not in bodies.csv yet
    assert np.array_equal(written.body_history(), kept.body_history())
    assert np.array_equal(written.body_history(body=0), kept.body_history(body=0))
    writer.write_frame()
    assert np.array_equal(written.body_history(), kept.body_history())


def test_run_files_have_the_usual_permissions(tmp_path):
    """Files written atomically get 0666 less the umask, as open() gives, so a run folder can
    be read by others (a Blender user, a cluster's other account). Catches the owner-only
    0600 of the temporary file they are written under."""
    from itsph.atomic import atomic_write
    old = os.umask(0o022)
    try:
        atomic_write(tmp_path / "a.txt", lambda tmp: open(tmp, "w").write("x"))
    finally:
        os.umask(old)
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o644
