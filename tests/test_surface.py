"""`itsph surface`: triangle surfaces of a run's frames (pysplashsurf), against mass conservation."""
import json
import os
import shutil
import subprocess
import sys

import meshio
import numpy as np
import pytest

import itsph
from itsph.output import read_pvd

pytest.importorskip("pysplashsurf")
from itsph import surface  # noqa: E402

CLI = [sys.executable, "-m", "itsph.cli"]
ENV = dict(os.environ, OMP_NUM_THREADS="1")

FALLING_BLOCK = """
name = "falling-block"
particle_radius = 0.01
end_time = 0.1
fps = 50.0

[container]
lo = [0.0, 0.0, 0.0]
hi = [0.4, 0.5, 0.4]

[[fluid_blocks]]
lo = [0.1, 0.2, 0.1]
hi = [0.3, 0.36, 0.26]
"""


def edge_counts(triangles: np.ndarray) -> np.ndarray:
    """How many triangles share each undirected edge."""
    t = np.asarray(triangles, dtype=np.int64)
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    return np.unique(edges, axis=0, return_counts=True)[1]


def enclosed_volume(points: np.ndarray, triangles: np.ndarray) -> float:
    """The signed volume a closed, consistently oriented triangle mesh encloses (divergence theorem)."""
    a, b, c = (points[triangles[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def run_cli(*args):
    return subprocess.run(CLI + list(args), capture_output=True, text=True, env=ENV)


@pytest.fixture(scope="module")
def tank_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tank") / "run"
    subprocess.run(CLI + ["run", "hydrostatic-tank", "--particles", "1000", "--until", "1.5", "--fps", "2",
                          "--out", str(out)], capture_output=True, text=True, check=True, env=ENV)
    done = run_cli("surface", str(out))
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def block_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("block")
    (folder / "falling-block.toml").write_text(FALLING_BLOCK)
    out = folder / "run"
    subprocess.run(CLI + ["run", str(folder / "falling-block.toml"), "--out", str(out)],
                   capture_output=True, text=True, check=True, env=ENV)
    done = run_cli("surface", str(out), "--cube-size", "0.75")
    assert done.returncode == 0, done.stderr
    return out


def test_settled_tank_surface_is_flat_at_the_mass_level(tank_run):
    """After 1.5 s at rest, the surface's top (its vertices above mid-depth, 4 r or more from
    the walls) lies within r of the level the fluid's mass fills at ρ0 (mass conservation), at
    frame 0 (the lattice) and at the last frame (measured: -0.04 r; -0.22 r to +0.59 r, the
    surface still rocking). Catches lengths handed to splashsurf in the
    wrong unit (metres instead of multiples of r: a blob or nothing), a wrong iso level, a
    mesh built from the wrong frame or with its axes swapped, and a surface that is not flat."""
    summary = json.loads((tank_run / "summary.json").read_text())
    r = summary["params"]["particle_radius"]
    scene = itsph.Scene.builtin("hydrostatic-tank", particles=1000)
    mass = itsph.Simulation(scene).world.total_mass
    lo, hi = np.array(scene.container.lo), np.array(scene.container.hi)
    level = lo[1] + mass / (summary["params"]["rest_density"] * (hi[0] - lo[0]) * (hi[2] - lo[2]))
    series = read_pvd(tank_run / "surface.pvd")
    assert [t for t, _ in series] == [t for t, _ in read_pvd(tank_run / "fluid.pvd")]
    for k in (0, len(series) - 1):
        v = meshio.read(tank_run / series[k][1]).points
        inner = np.all((v[:, [0, 2]] > lo[[0, 2]] + 4 * r) & (v[:, [0, 2]] < hi[[0, 2]] - 4 * r), axis=1)
        top = v[inner & (v[:, 1] > lo[1] + 0.5 * (level - lo[1])), 1]
        print(f"frame {k}: {len(top)} top vertices, (y - mass level) / r in "
              f"[{(top.min() - level) / r:+.3f}, {(top.max() - level) / r:+.3f}]")
        assert len(top) > 50
        assert np.all(np.abs(top - level) < r)


def test_falling_block_surface_is_closed_and_holds_its_volume(block_run):
    """Every frame of a block falling freely (not yet at the floor): each edge is shared by
    exactly two triangles (watertight), the triangles face outwards, and the enclosed volume
    is within 5% of the fluid's mass over ρ0 (measured: -1.8% to -1.9% at cube size 0.75 r; the
    faces lie about 0.15 r outside the outer particles' cells, the edges and corners are
    rounded). Catches a writer that drops or scrambles
    triangles, a mesh clipped by the domain, inverted faces, and a surface of the wrong size."""
    summary = json.loads((block_run / "summary.json").read_text())
    params = summary["params"]
    assert summary["surface"]["status"] == "completed" and summary["surface"]["cube_size"] == 0.75
    series = read_pvd(block_run / "surface.pvd")
    assert len(series) == summary["frames"] == 6
    for t, name in series:
        mesh = meshio.read(block_run / name)
        tri = mesh.cells_dict["triangle"]
        counts = edge_counts(tri)
        fluid = meshio.read(block_run / name.replace("surface", "fluid"))
        volume = len(fluid.points) * (2 * params["particle_radius"]) ** 3  # lattice spacing 2r, mass ρ0 (2r)^3
        rel = enclosed_volume(mesh.points, tri) / volume - 1
        print(f"t = {t:.3f} s: {len(tri)} triangles, volume / (m / ρ0) - 1 = {rel:+.4f}")
        assert np.all(counts == 2)
        assert abs(rel) < 0.05
        assert mesh.point_data["velocity"].shape == (len(mesh.points), 3)
    # the last frame falls at g t (interpolated velocity of the vertices)
    vy = meshio.read(block_run / series[-1][1]).point_data["velocity"][:, 1]
    assert np.median(vy) == pytest.approx(-9.81 * series[-1][0], rel=0.05)


def test_stopped_reconstruction_continues_and_new_parameters_redo_it(block_run, tmp_path, monkeypatch):
    """A reconstruction stopped at frame 2 leaves frames 0-1 complete and no temporary file;
    run again it reconstructs frames 2-5 only, giving the meshes an uninterrupted run gives;
    another iso level reconstructs every frame. Catches a stop that leaves half a mesh, a
    re-run that redoes finished frames or keeps meshes made with other parameters."""
    run = tmp_path / "run"
    shutil.copytree(block_run, run, ignore=shutil.ignore_patterns("surface*"))
    real, calls = surface.surface_mesh, []

    def stop_at_third(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args, **kwargs)
    monkeypatch.setattr(surface, "surface_mesh", stop_at_third)
    with pytest.raises(KeyboardInterrupt):
        surface.reconstruct_run(run, cube_size=0.75, progress=False)
    assert sorted(p.name for p in run.glob("*surface*")) == ["surface.pvd", "surface_00000.vtu", "surface_00001.vtu"]
    record = json.loads((run / "summary.json").read_text())["surface"]
    assert record["status"] == "interrupted" and record["frames"] == 2
    monkeypatch.setattr(surface, "surface_mesh", real)
    written = surface.reconstruct_run(run, cube_size=0.75, progress=False)
    assert [p.name for p in written] == [f"surface_{k:05d}.vtu" for k in range(2, 6)]
    for k in range(6):
        a, b = (meshio.read(d / f"surface_{k:05d}.vtu") for d in (run, block_run))
        assert np.array_equal(a.points, b.points) and np.array_equal(a.cells_dict["triangle"], b.cells_dict["triangle"])
    assert json.loads((run / "summary.json").read_text())["surface"]["status"] == "completed"
    assert len(surface.reconstruct_run(run, cube_size=0.75, progress=False)) == 0
    assert len(surface.reconstruct_run(run, cube_size=0.75, iso_level=0.5, progress=False)) == 6


def test_surface_errors(tmp_path, block_run, monkeypatch, capsys):
    """A folder that is not a run, a parameter out of range and a missing pysplashsurf each
    give one clear message (exit code 2) and change no file. Catches a traceback instead of
    the message, or a reconstruction that starts before its inputs are checked."""
    from itsph import cli
    assert cli.main(["surface", str(tmp_path)]) == 2
    assert "not a run folder (no fluid.pvd)" in capsys.readouterr().err
    before = {p.name: p.read_bytes() for p in block_run.iterdir()}
    assert cli.main(["surface", str(block_run), "--iso-level", "1.5"]) == 2
    assert "iso_level must be a colour-field level, > 0 and < 1, got 1.5" in capsys.readouterr().err
    monkeypatch.setitem(sys.modules, "pysplashsurf", None)  # import pysplashsurf raises ImportError
    assert cli.main(["surface", str(block_run)]) == 2
    assert "pip install itsph[surface]" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in block_run.iterdir()} == before


def test_render_draws_the_surface(block_run, tmp_path):
    """`itsph render --surface` draws each chosen frame's surface mesh in place of the
    particles (a picture other than the particles' one), and without surfaces says to run
    `itsph surface` first. Catches a render that ignores the surface or draws a stale series."""
    pytest.importorskip("matplotlib")
    from itsph import cli, render
    assert cli.main(["render", str(block_run), "--frames", "last", "--surface", "--out", str(tmp_path / "s")]) == 0
    assert cli.main(["render", str(block_run), "--frames", "last", "--out", str(tmp_path / "p")]) == 0
    drawn, particles = (tmp_path / d / "frame_00005.png" for d in ("s", "p"))
    assert drawn.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and drawn.read_bytes() != particles.read_bytes()
    bare = tmp_path / "bare"
    shutil.copytree(block_run, bare, ignore=shutil.ignore_patterns("surface*"))
    with pytest.raises(ValueError, match="run itsph surface"):
        render.render_run(bare, surface=True)


def test_movie_of_the_surfaces(block_run, tmp_path):
    """`itsph render --movie --surface`: one GIF frame per surface, not the particles' movie."""
    pytest.importorskip("matplotlib")
    from PIL import Image, ImageSequence

    from itsph import render
    surfaces = render.render_movie(block_run, out=tmp_path / "s.gif", surface=True)
    particles = render.render_movie(block_run, out=tmp_path / "p.gif")
    with Image.open(surfaces) as a, Image.open(particles) as b:
        assert a.n_frames == b.n_frames == len(render.read_pvd(block_run / "surface.pvd"))
        last = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(a)][-1]
        assert not np.array_equal(last, [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(b)][-1])


#: What blender-sequence-loader (0.4, bseq/importer.py) turns into Blender geometry: points
#: from every cell block, edges from lines, faces from triangles and quads, the outer faces
#: of tetrahedra and hexahedra; it copies point data of 1 to 3 components as attributes.
BLENDER_CELLS = {"vertex", "line", "triangle", "quad", "tetra", "hexahedron"}


def test_frames_are_sequences_blender_sequence_loader_reads(block_run, tmp_path):
    """Every per-frame file of a run with a body and of a surfaced run forms a sequence
    NAME_00000.vtu, NAME_00001.vtu, ... (what the loader's fileseq detects) as long as its
    .pvd, holds only cell types the loader draws, and point data it can attach (1-3
    components). Catches a writer switching to a cell type Blender would show as nothing
    (polyhedra, poly-vertices), point data the loader drops, or a gap in a sequence."""
    body_run = tmp_path / "body"
    subprocess.run(CLI + ["run", "floating-box", "--particles", "400", "--until", "0.02", "--fps", "100",
                          "--out", str(body_run)], capture_output=True, text=True, check=True, env=ENV)
    checked = set()
    for run in (block_run, body_run):
        for pvd in run.glob("*.pvd"):
            series = read_pvd(pvd)
            assert [name for _, name in series] == [f"{pvd.stem}_{k:05d}.vtu" for k in range(len(series))]
            for _, name in series:
                mesh = meshio.read(run / name)
                assert {c.type for c in mesh.cells} <= BLENDER_CELLS, name
                for key, a in mesh.point_data.items():
                    assert len(a) == len(mesh.points) and (a.ndim == 1 or a.shape[1] <= 3), (name, key)
            checked.add(pvd.stem)
    assert checked >= {"fluid", "surface", "bodies", "boundary"}
    assert {c.type for c in meshio.read(block_run / "surface_00000.vtu").cells} == {"triangle"}


def test_blender_renders_the_surface(block_run, tmp_path):
    """With the optional bpy package (Blender as a module; not in CI), `itsph blender`
    renders the last frame with Cycles: the water's blue covers part of the picture, neither
    nothing nor all of it. Catches a camera that looks away, a surface not loaded or put on
    another axis, and a render that writes no PNG."""
    pytest.importorskip("bpy")
    from matplotlib.image import imread
    from itsph import cli
    out = tmp_path / "frame.png"
    assert cli.main(["blender", str(block_run), "--out", str(out), "--samples", "2", "--resolution", "160", "100"]) == 0
    rgb = imread(out)[:, :, :3]
    blue = (rgb[:, :, 2] > rgb[:, :, 0] + 0.15).mean()
    print(f"blue fraction {blue:.3f}")
    assert rgb.shape[:2] == (100, 160) and 0.01 < blue < 0.6


def test_blender_sequence_renders_each_chosen_frame_once(block_run, capsys):
    """`itsph blender --frames`: one render_frame call per chosen frame, in order, each with its
    own frame number (so each writes its own render/blender_NNNNN.png), without bpy: the renderer
    is replaced by a recorder. Catches a loop that renders the last frame N times, skips the first,
    or reorders; and --out beside --frames (one path for many pictures) is refused by name."""
    from itsph import blender, cli
    calls = []

    def record(run, frame, resolution, samples):
        calls.append((frame, resolution, samples))
        return run / "render" / f"blender_{int(frame):05d}.png"

    count = len(read_pvd(block_run / "fluid.pvd"))
    paths = blender.render_sequence(block_run, "all", samples=3, resolution=(32, 24), render=record)
    assert [c[0] for c in calls] == [str(k) for k in range(count)] and count >= 3
    assert all(c[1:] == ((32, 24), 3) for c in calls)
    assert [p.name for p in paths] == [f"blender_{k:05d}.png" for k in range(count)]
    calls.clear()
    blender.render_sequence(block_run, "2,0,-1", render=record)
    assert [c[0] for c in calls] == ["2", "0", str(count - 1)]
    assert cli.main(["blender", str(block_run), "--frames", "all", "--out", "x.png"]) == 2
    assert "--out names one picture" in capsys.readouterr().err


def test_resumed_run_keeps_earlier_surfaces(tmp_path):
    """`itsph resume` from a checkpoint at frame 2 of 0-3 drops the surfaces after it and keeps
    the rest with their parameters; `itsph surface` then reconstructs the new frames only,
    with surface.pvd listing the fluid's frames. Catches stale surfaces of dropped frames
    shown with the new particles, and a re-run that redoes the whole run."""
    (tmp_path / "falling-block.toml").write_text(FALLING_BLOCK)
    run = tmp_path / "run"
    subprocess.run(CLI + ["run", str(tmp_path / "falling-block.toml"), "--out", str(run), "--until", "0.05",
                          "--checkpoint-every", "0.03"], capture_output=True, text=True, check=True, env=ENV)
    assert run_cli("surface", str(run), "--cube-size", "0.75").returncode == 0
    assert len(read_pvd(run / "surface.pvd")) == 4
    subprocess.run(CLI + ["resume", str(run), "--until", "0.08"], capture_output=True, text=True, check=True, env=ENV)
    record = json.loads((run / "summary.json").read_text())["surface"]
    assert record["cube_size"] == 0.75 and record["frames"] == 3
    kept = {p.name: p.stat().st_mtime_ns for p in run.glob("surface_*.vtu")}
    assert sorted(kept) == [f"surface_{k:05d}.vtu" for k in range(3)]
    written = surface.reconstruct_run(run, cube_size=0.75, progress=False)
    assert [p.name for p in written] == [f"surface_{k:05d}.vtu" for k in range(3, 5)]
    assert [t for t, _ in read_pvd(run / "surface.pvd")] == [t for t, _ in read_pvd(run / "fluid.pvd")]
    assert {n: (run / n).stat().st_mtime_ns for n in kept} == kept
