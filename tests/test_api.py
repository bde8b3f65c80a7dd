"""The Python API, the command line and the bench executable."""
import gc
import json
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

import itsph
from itsph import _core


@pytest.mark.parametrize("field,value", [
    ("particle_radius", -0.01), ("particle_radius", float("nan")), ("rest_density", 0.0),
    ("speed_of_sound", -1.0), ("viscosity", -0.1), ("boundary_friction", float("inf")), ("adhesion", 3.0),
    ("dt_fixed", 0.0), ("dt_max", -1.0), ("lambda_v", 0.0), ("lambda_f", -1.0), ("lambda_c", -0.5),
    ("gamma", 0.5), ("reorder_every", -1), ("boundary_volume_factor", 0.0)])
def test_bad_parameter_names_field_and_value(field, value):
    with pytest.raises(ValueError) as err:
        itsph.make_params(**{field: value})
    msg = str(err.value)
    assert msg.startswith(field)
    got = float(msg.rsplit("got ", 1)[1])
    assert got == value or (np.isnan(got) and np.isnan(value))


@pytest.mark.parametrize("field,value", [("viscosity", "0.05"), ("viscosity", True), ("reorder_every", 2.0),
                                         ("force_all_active", 2), ("force_all_active", None), ("gravity", "0,-9.81,0"),
                                         ("density_model", 1), ("scheme", 3)])
def test_a_setting_of_the_wrong_type_is_refused_by_name(field, value):
    """Never converted (pybind11 reads 2 and None as booleans, True as 1.0) and never its
    "incompatible function arguments": the setting named, with its rule."""
    with pytest.raises(ValueError, match=rf"^{field}: must be") as err:
        itsph.make_params(**{field: value})
    assert "incompatible" not in str(err.value) and repr(value) in str(err.value)


def test_scene_numbers_are_never_read_from_strings():
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 1, 1), particle_radius=0.05)
    with pytest.raises(ValueError, match=r"^bodies\[0\].density = '600': must be a number"):
        scene.add_body((0.1, 0.1, 0.1), "600", (0.5, 0.5, 0.5))
    with pytest.raises(ValueError, match=r"^bodies\[0\].position must be 3 numbers"):
        scene.add_body((0.1, 0.1, 0.1), 600, ("0.5", 0.5, 0.5))
    with pytest.raises(ValueError, match=r"^bodies\[0\].scale = '2': must be a number"):
        scene.add_mesh_body("cube.obj", scale="2", position=(0.5, 0.5, 0.5))
    with pytest.raises(ValueError, match=r"^probes\[0\].offset = '0.01': must be a number"):
        scene.add_probe("pressure", "P", position=(1, 0.2, 0.5), normal=(-1, 0, 0), offset="0.01")
    assert scene.bodies == [] and scene.probes == []
    scene.add_body(np.array([0.1, 0.1, 0.1]), np.float64(600), (0.5, 0.5, 0.5))  # NumPy numbers are numbers
    assert scene.bodies[0].density == 600.0


def test_bad_scheme_gravity_and_unknown_names():
    with pytest.raises(ValueError, match="scheme.*'fast'"):
        itsph.make_params(scheme="fast")
    with pytest.raises(ValueError, match="gravity"):
        itsph.make_params(gravity=(0, 1))
    with pytest.raises(ValueError, match="unknown parameter 'viscosty'"):
        itsph.make_params(viscosty=0.1)
    with pytest.raises(ValueError, match="scene must be one of"):
        itsph.Scene.builtin("no-such-scene")
    with pytest.raises(ValueError, match="particles"):
        itsph.Scene.builtin("dam-break", particles=-5)
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 1, 1), particle_radius=0.05)
    with pytest.raises(ValueError, match=r"fluid_blocks\[0\] must have lo < hi"):
        scene.add_fluid_block((0, 0, 0), (0.5, -0.1, 0.5))
    with pytest.raises(ValueError, match=r"obstacles\[0\].lo must be 3"):
        scene.add_obstacle((0, 0), (0.5, 0.1, 0.5))
    with pytest.raises(ValueError, match="until"):
        itsph.Simulation(itsph.Scene.builtin("dam-break", particles=500)).advance(float("nan"))
    with pytest.raises(ValueError, match="until must be a finite time"):  # a string is not read as a time
        itsph.Simulation(itsph.Scene.builtin("dam-break", particles=500)).advance("0.01")
    with pytest.raises(ValueError, match="every must be a number"):
        itsph.Simulation(itsph.Scene.builtin("dam-break", particles=500)).advance(0.01, print, every="0.005")


def test_custom_scene_removes_fluid_inside_obstacles():
    r = 0.02
    scene = itsph.Scene.box_tank((0, 0, 0), (0.4, 0.4, 0.4), particle_radius=r)
    scene.add_fluid_block((0, 0, 0), (0.4, 0.2, 0.4)).add_obstacle((0.1, 0, 0.1), (0.3, 0.1, 0.3))
    scene.auto_speed_of_sound()
    sim = itsph.Simulation(scene)
    x = np.array(sim.positions)
    assert len(x) == 10 * 5 * 10 - 6 * 3 * 6  # lattice minus the points within r of the obstacle
    inside = np.all((x > np.array([0.1, 0, 0.1]) - r + 1e-9) & (x < np.array([0.3, 0.1, 0.3]) + r - 1e-9), axis=1)
    assert not inside.any()


def test_views_alias_engine_memory_and_keep_it_alive():
    """The views are the engine's arrays: a step shows through them, and a position and a
    velocity written through them are what the next step integrates (semi-implicit Euler,
    bit for bit). After the Simulation is deleted and the freed memory handed out again, the
    views still read the last state. Catches views that are copies (the write would be lost),
    and views without an owner (they would read freed, reused memory, here refilled with NaN)."""
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=800), scheme="global", reorder_every=0)
    x, v = sim.positions, sim.velocities
    rho = sim.densities
    assert x.shape == (sim.world.fluid_count, 3) and x.flags.writeable and v.flags.writeable
    assert not rho.flags.writeable
    with pytest.raises(ValueError):
        rho[0] = 1.0
    before = x.copy()
    sim.step()
    assert not np.array_equal(before, x)  # the view sees the engine's update
    k = int(np.argmin(np.linalg.norm(x - x.mean(axis=0), axis=1)))  # inside the column: no wall, no guard
    v_old = v[k].copy()
    x[k] += (0.002, -0.001, 0.0005)
    v[k] = (0.5, 0.25, -0.125)
    x_w, v_w = x[k].copy(), v[k].copy()
    rep = sim.step()
    assert rep["boundary_corrections"] == 0
    a, dt = np.array(sim.world.accelerations)[k], rep["dt"]
    assert np.array_equal(v[k], v_w + dt * a)  # Eq. 23 from the written velocity
    assert np.array_equal(x[k], x_w + dt * v[k])  # Eq. 24 from the written position
    assert np.abs(v_w - v_old).min() > 0.1  # a lost write would have integrated from v_old instead
    kept = {"x": x.copy(), "v": v.copy(), "rho": rho.copy()}
    assert np.isfinite(kept["rho"]).all()
    del sim
    gc.collect()
    refill = [np.full(x.shape, np.nan) for _ in range(64)] + [np.full(rho.shape, np.nan) for _ in range(64)]
    assert np.array_equal(x, kept["x"]) and np.array_equal(v, kept["v"]) and np.array_equal(rho, kept["rho"])
    del refill


def test_blow_up_names_step_time_and_particle():
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=800), scheme="constant", dt_fixed=0.02)
    with pytest.raises(itsph.BlowUpError) as err:
        sim.advance(2.0)
    msg = str(err.value)
    assert re.search(r"step \d+, t = [0-9.e-]+ s: fluid particle id \d+", msg), msg
    assert "nan" not in msg.split("rho")[0] or "outside" in msg


def test_reorder_keeps_ids_and_state():
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=1500), reorder_every=0)
    sim.advance(0.02)
    order = np.argsort(sim.ids)
    x = np.array(sim.positions)[order]
    sim.world.reorder()
    assert sorted(sim.ids) == list(range(sim.world.fluid_count))
    assert np.array_equal(np.array(sim.positions)[np.argsort(sim.ids)], x)


def test_cli_runs_and_writes_frames_paraview_reads(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.run([sys.executable, "-m", "itsph.cli", "run", "dam-break", "--particles", "600",
                           "--until", "0.05", "--fps", "100", "--out", str(out)],
                          capture_output=True, text=True, check=True)
    assert str(out.resolve()) in proc.stdout
    times = [float(d.get("timestep")) for d in ET.parse(out / "fluid.pvd").getroot().iter("DataSet")]
    assert times == pytest.approx([0.0, 0.01, 0.02, 0.03, 0.04, 0.05], abs=1e-12)
    for d in ET.parse(out / "fluid.pvd").getroot().iter("DataSet"):
        mesh = meshio.read(out / d.get("file"))
        assert mesh.points.shape[1] == 3
        assert {"velocity", "density", "pressure", "id"} <= set(mesh.point_data)
        assert np.isfinite(mesh.point_data["density"]).all()
    assert len(meshio.read(out / "boundary.vtu").points) > 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["sim_time"] == pytest.approx(0.05)


def test_cli_bad_input_exits_2():
    proc = subprocess.run([sys.executable, "-m", "itsph.cli", "run", "nope"], capture_output=True, text=True)
    assert proc.returncode == 2 and "scene must be one of" in proc.stderr


def test_bench_executable_prints_json():
    exe = shutil.which("itsph-bench", path=sysconfig.get_path("scripts")) or shutil.which("itsph-bench")
    assert exe, "itsph-bench is installed with the package"
    assert "--particles" in subprocess.run([exe, "--help"], capture_output=True, text=True, check=True).stdout
    proc = subprocess.run([exe, "--scene", "dam-break", "--particles", "1000", "--until", "0.01", "--quiet"],
                          capture_output=True, text=True, check=True)
    rec = json.loads(proc.stdout.strip().splitlines()[-1])
    for key in ("scene", "scheme", "fluid_particles", "boundary_particles", "threads", "steps", "sim_time", "wall_s",
                "avg_dt", "avg_active_fraction", "ns_per_particle_step", "stage_s"):
        assert key in rec
    assert rec["sim_time"] == pytest.approx(0.01) and rec["steps"] > 0
    bad = subprocess.run([exe, "--particles", "x"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--particles" in bad.stderr


def test_bench_executable_runs_the_scene_settings_and_set_changes_them():
    """itsph-bench runs a built-in scene with the scene's own settings (SPHERIC's continuity set),
    --set changes any of them (what bench/peer.py --variant relies on), and the record says what
    ran. Catches a bench that drops the scene's settings, ignores --set, or takes a bad one."""
    exe = shutil.which("itsph-bench", path=sysconfig.get_path("scripts")) or shutil.which("itsph-bench")
    base = [exe, "--scene", "dam-break-obstacle", "--particles", "1000", "--until", "0.002", "--quiet"]
    runs = {}
    for label, extra in (("scene", []), ("set", ["--set", "density_model=summation", "--set", "viscosity=0.05",
                                                 "--set", "gravity=0,-9.8,0"])):
        proc = subprocess.run(base + extra, capture_output=True, text=True, check=True)
        runs[label] = json.loads(proc.stdout.strip().splitlines()[-1])["settings"]
    expected = itsph.Scene.builtin("dam-break-obstacle", particles=1000).params
    assert runs["scene"]["density_model"] == expected.density_model == "continuity"
    assert float(runs["scene"]["viscosity"]) == expected.viscosity
    assert runs["set"]["density_model"] == "summation" and float(runs["set"]["viscosity"]) == 0.05
    assert runs["set"]["gravity"] == "0,-9.8,0" and runs["set"]["wall_pressure"] == runs["scene"]["wall_pressure"]
    # under --scheme individual the cap follows the density model; an explicit lambda_c wins in any order
    for extra, cap in ((["--set", "density_model=summation"], "0"), ([], "0.2"),
                       (["--set", "lambda_c=0.05", "--set", "density_model=continuity"], "0.05")):
        proc = subprocess.run(base + ["--scheme", "individual"] + extra, capture_output=True, text=True, check=True)
        assert json.loads(proc.stdout.strip().splitlines()[-1])["settings"]["lambda_c"] == cap, extra
    for arg, field in (("density_model=sum", "density_model must be 'summation' or 'continuity', got 'sum'"),
                       ("viscosity=-1", "viscosity must be"), ("nope=1", "got 'nope'"), ("viscosity=x", "--set viscosity")):
        bad = subprocess.run(base + ["--set", arg], capture_output=True, text=True)
        assert bad.returncode == 2 and field in bad.stderr, (arg, bad.stderr)


def test_bench_without_obstacles_runs_the_peers_tank():
    """itsph-bench --without-obstacles takes dam-break-obstacle's box out (the peer harness's tank,
    what bench/peer.py runs by default): the record says 0 obstacles, the box's boundary particles
    are gone and the fluid is the same; a scene without obstacles and --table1 refuse it by name.
    Catches a flag that is parsed but not applied (the box's particles stay), one that drops fluid
    with the box, and a comparison silently run on another scene."""
    exe = shutil.which("itsph-bench", path=sysconfig.get_path("scripts")) or shutil.which("itsph-bench")
    base = [exe, "--scene", "dam-break-obstacle", "--particles", "1000", "--until", "0.002", "--quiet"]
    runs = [json.loads(subprocess.run(base + extra, capture_output=True, text=True, check=True).stdout.strip()
                       .splitlines()[-1]) for extra in ([], ["--without-obstacles"])]
    assert runs[0]["obstacles"] == 1 and runs[1]["obstacles"] == 0
    assert runs[1]["fluid_particles"] == runs[0]["fluid_particles"]
    assert runs[1]["boundary_particles"] < runs[0]["boundary_particles"]
    for args, text in ((["--scene", "dam-break", "--without-obstacles"], "the scene 'dam-break' has no obstacles"),
                       (["--table1", "--without-obstacles"], "takes no --without-obstacles")):
        bad = subprocess.run([exe, *args, "--until", "0.002", "--quiet"], capture_output=True, text=True)
        assert bad.returncode == 2 and text in bad.stderr, (args, bad.stderr)


def test_the_acoustic_cap_default_follows_the_scheme_and_the_density_model():
    """lambda_c's default: 0.2 under global; under the individual schemes 0 with summation density
    (a particle at rest sleeps to dt_max) and 0.2 with continuity density (its integrated rho
    drifts when stepped past the acoustic limit). The same whatever order the settings come in,
    on top of a scene's own settings, and an explicit lambda_c always wins. Catches a cap fixed by
    the scheme alone (the SPHERIC scene's continuity set under `individual` then ran uncapped and
    drifted), a make_params whose result depends on the settings' order, and a default that
    overrides the user's lambda_c."""
    make = itsph.scene.make_params
    assert make(scheme="individual").lambda_c == 0
    assert make(scheme="global", density_model="continuity").lambda_c == 0.2
    for settings in (dict(scheme="individual", density_model="continuity"),
                     dict(density_model="continuity", scheme="individual")):
        p = make(**settings)
        assert (p.lambda_c, p.lambda_v, p.lambda_f) == (0.2, 0.05, 0.025), settings
        assert make(lambda_c=0.1, **settings).lambda_c == 0.1
        assert make(**settings, lambda_c=0.1).lambda_c == 0.1
    assert make(make(scheme="individual"), density_model="continuity").lambda_c == 0.2
    assert make(make(scheme="individual", density_model="continuity"), density_model="summation").lambda_c == 0
    assert make(make(scheme="individual", lambda_v=0.1), density_model="continuity").lambda_v == 0.1
    for name, cap in (("dam-break-obstacle", 0.2), ("dam-break", 0.0)):  # the SPHERIC scene runs continuity
        for scheme in ("individual", "individual-binned"):
            assert itsph.Scene.builtin(name, particles=500, scheme=scheme).params.lambda_c == cap, (name, scheme)


@pytest.mark.parametrize("lo,hi,radius", [((1, 1, 1), (1.2, 1.2, 1.2), 0.01),  # outside the container
                                          ((0, 0, 0), (0.2, 0.1, 0.2), 0.5),    # thinner than one spacing
                                          ((0.05, 0, 0.05), (0.15, 0.05, 0.15), 0.01)])  # inside the obstacle
def test_fluid_block_without_particles_is_an_error(lo, hi, radius):
    scene = itsph.Scene.box_tank((0, 0, 0), (0.2, 0.2, 0.2), particle_radius=radius)
    scene.add_fluid_block(lo, hi).add_obstacle((0.04, 0, 0.04), (0.16, 0.06, 0.16))
    with pytest.raises(ValueError, match=r"fluid_blocks\[0\] = .* holds no fluid particle"):
        itsph.Simulation(scene)


@pytest.mark.parametrize("scheme", ["constant", "global", "individual"])
def test_scene_without_fluid_runs_with_bounded_steps(scheme):
    sim = itsph.Simulation(itsph.Scene.box_tank((0, 0, 0), (0.2, 0.2, 0.2), particle_radius=0.01, scheme=scheme))
    sim.step()
    assert 0 < sim.time <= sim.params.dt_max
    sim.advance(0.02)
    assert sim.time == pytest.approx(0.02)


def _raw_body(**fields):
    b = _core.RigidBodySettings()
    b.size, b.density, b.position = (0.05, 0.05, 0.05), 500.0, (0.1, 0.1, 0.1)
    for k, v in fields.items():
        setattr(b, k, v)
    return b


@pytest.mark.parametrize("fields,message", [
    ({"size": (0.05, -0.01, 0.05)}, r"bodies\[0\]\.size = \(0\.05, -0\.01, 0\.05\) must be finite and > 0"),
    ({"density": float("nan")}, r"bodies\[0\]\.density = nan must be finite and > 0"),
    ({"position": (0.1, float("inf"), 0.1)}, r"bodies\[0\]\.position = \(0\.1, inf, 0\.1\) must be finite"),
    ({"orientation": (0.0, 0.0, 0.0, 0.0)}, r"bodies\[0\]\.orientation = \(0, 0, 0, 0\) must be a finite, non-zero"),
    ({"velocity": (0.0, float("nan"), 0.0)}, r"bodies\[0\]\.velocity = \(0, nan, 0\) must be finite"),
    ({"angular_velocity": (float("inf"), 0.0, 0.0)}, r"bodies\[0\]\.angular_velocity = \(inf, 0, 0\) must be finite"),
    ({"position": (0.1, 0.1, 0.7)}, r"bodies\[0\]\.position = \(0\.1, 0\.1, 0\.7\) must be inside the container "
                                     r"\[\(0, 0, 0\), \(0\.2, 0\.2, 0\.2\)\]"),
])
def test_engine_body_errors_name_field_value_and_rule(fields, message):
    """The C++ engine's own checks (behind Scene.add_body's) name the field, the value and the rule."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.2, 0.2, 0.2), particle_radius=0.01)
    setup = scene.setup()
    setup.bodies = [_raw_body(**fields)]
    with pytest.raises(ValueError, match=message):
        _core.World(scene.params, setup)


def test_raw_world_errors_name_the_particle_and_its_value():
    params = itsph.make_params(particle_radius=0.01)
    domain = _core.Box((0, 0, 0), (1, 1, 1))
    x, v = np.array([[0.5, 0.5, 0.5], [0.5, 1.5, 0.5]]), np.zeros((2, 3))
    with pytest.raises(ValueError, match=r"fluid particle 1: x = \(0\.5, 1\.5, 0\.5\), v = \(0, 0, 0\) must be finite "
                                         r"with x inside the domain \[\(0, 0, 0\), \(1, 1, 1\)\]"):
        _core.World(params, domain, x, v, np.zeros((0, 3)))
    with pytest.raises(ValueError, match=r"boundary particle 0: x = \(nan, 0, 0\) must be finite"):
        _core.World(params, domain, x[:1], v[:1], np.array([[np.nan, 0.0, 0.0]]))


def test_a_scene_brings_its_own_settings_and_the_user_overrides_them():
    """SPHERIC's scene carries the study's settings (docs/settings.md, "Built-in scenes and their settings"),
    the other engine scenes the engine's defaults, `itsph scenes` lists them, and a setting given
    to Scene.builtin or Simulation wins over the scene's. Catches the scene's settings lost, leaking
    into other scenes, or overriding what the user asked for."""
    from itsph.scene import builtin_scene_settings
    own = builtin_scene_settings("dam-break-obstacle")
    assert own == {"viscosity": 0.02, "boundary_friction": 0.1, "boundary_friction_model": "normal",
                   "wall_pressure": "extrapolated", "density_model": "continuity", "density_diffusion": "fourtakas",
                   "outflow": "remove"}
    for name in ("dam-break", "hydrostatic-tank", "floating-box", "sixteen-cubes"):
        assert builtin_scene_settings(name) == {}, name
    scene = itsph.Scene.builtin("dam-break-obstacle", particles=1000, density_model="summation", viscosity=0.05)
    assert (scene.params.density_model, scene.params.viscosity, scene.params.wall_pressure) == ("summation", 0.05, "extrapolated")
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break-obstacle", particles=1000), boundary_friction_model="eq11")
    assert sim.params.boundary_friction_model == "eq11" and sim.params.outflow == "remove"
    out = subprocess.run([sys.executable, "-m", "itsph.cli", "scenes"], capture_output=True, text=True, check=True).stdout
    assert "its own settings: viscosity=0.02" in out and out.count("its own settings") == 1


def test_settings_bodies_probes_and_simulations_print_readably():
    """Not pybind11's ``<itsph._core.SimParams object at 0x...>``: every setting by name with its
    value, a body's fields, a probe's fields of its kind, and what a Simulation runs."""
    p = itsph.make_params(scheme="individual", viscosity=0.123, gravity=(0, -1.62, 0))
    text = repr(p)
    assert text.startswith("SimParams(") and "object at" not in text
    assert "scheme='individual'" in text and "viscosity=0.123," in text and "gravity=(0.0, -1.62, 0.0)" in text
    assert [part.split("=")[0] for part in text[len("SimParams("):-1].split(", ") if "=" in part] == \
        list(itsph.PARAMETERS)  # every setting, in the table's order (vector components hold no "=")
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 1, 1), particle_radius=0.05)
    scene.add_body((0.1, 0.2, 0.3), 640, (0.5, 0.5, 0.5), friction=0.25)
    scene.add_probe("pressure", "P1", position=(1, 0.1, 0.5), normal=(-1, 0, 0))
    scene.add_probe("front", "front", axis=0, direction=-1)
    body = repr(scene.bodies[0])
    assert body.startswith("RigidBodySettings(size=(0.1, 0.2, 0.3), density=640.0, position=(0.5, 0.5, 0.5)")
    assert "friction=0.25" in body
    assert repr(scene.probes[0]) == ("ProbeSettings(kind='pressure', name='P1', position=(1.0, 0.1, 0.5), "
                                     "normal=(-1.0, 0.0, 0.0), offset=nan)")
    assert repr(scene.probes[1]) == "ProbeSettings(kind='front', name='front', axis=0, direction=-1, min_neighbors=5)"
    scene.add_fluid_block((0, 0, 0), (0.3, 0.3, 0.3))
    sim = itsph.Simulation(scene)
    sim.advance(0.01)
    text = repr(sim)
    assert text.startswith("Simulation(scene='custom', scheme='global', time=0.01 s, ")
    assert f"steps={sim.world.step_count}, fluid_particles={sim.world.fluid_count}," in text
    assert "bodies=1, probes=2" in text and "SimParams(" in repr(scene)  # the Scene dataclass shows them too


def test_version_flag_and_python_m_itsph():
    """`itsph --version` once failed with "the following arguments are required", and
    `python -m itsph` did not run at all. Both print pyproject.toml's version."""
    from pathlib import Path

    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    version = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())["project"]["version"]
    assert itsph.__version__ == version
    script = Path(sys.executable).with_name("itsph")  # the console script of an installed itsph (.venv)
    cmds = [[sys.executable, "-m", "itsph", "--version"]] + ([[str(script), "--version"]] if script.is_file() else [])
    for cmd in cmds:
        proc = subprocess.run(cmd, capture_output=True, text=True)
        assert proc.returncode == 0 and proc.stdout == f"itsph {version}\n", (cmd, proc.stderr)
    proc = subprocess.run([sys.executable, "-m", "itsph", "scenes"], capture_output=True, text=True)
    assert proc.returncode == 0 and "dam-break" in proc.stdout


def test_run_reports_its_work_and_the_guard_where_the_user_looks(tmp_path):
    """The progress line shows each frame's mean step and active share (the report's own dt is
    the step shortened to land on the frame); summary.json's "work" and `itsph info` give
    evaluations, particle-steps, the active fraction, steps, the run's density error and the
    boundary corrections, and the run says on screen that the guard corrected particles. A
    dam break at 650 particles without viscosity under `individual` is corrected (measured:
    185 corrections by 0.4 s); the same with the scene's viscosity is not."""
    def run(out, *extra):
        proc = subprocess.run([sys.executable, "-m", "itsph", "run", "dam-break", "--particles", "800", "--until",
                               "0.4", "--fps", "10", "--scheme", "individual", "--out", str(out), *extra],
                              capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
        assert proc.returncode == 0, proc.stderr
        return proc.stderr, json.loads((out / "summary.json").read_text())

    err, summary = run(tmp_path / "inviscid", "--set", "viscosity=0")
    work, stats = summary["work"], summary["stats"]
    assert work["boundary_corrections"] == stats["boundary_corrections"] > 0
    assert re.search(rf"note: the non-penetration guard put {work['boundary_corrections']:,} fluid particles back", err)
    assert work["particle_steps"] == work["steps"] * summary["fluid_particles"] and work["steps"] == summary["steps"]
    assert 0 < work["evaluations"] < work["particle_steps"]  # individual stepping skipped updates
    assert work["max_density_error"] == stats["max_density_error"] > 0
    # the last progress line: 0.1 s of frame in its steps, active as evaluations over particle-steps
    last = [line for line in err.splitlines() if line.startswith("100.0%")][-1]
    m = re.search(r"step (\S+) s \((\d+) this frame\)  active (\d+)%", last)
    assert m, last
    assert float(m[1]) * int(m[2]) == pytest.approx(0.1, rel=1e-2) and 0 < int(m[3]) < 100
    info = subprocess.run([sys.executable, "-m", "itsph", "info", str(tmp_path / "inviscid")], capture_output=True,
                          text=True, check=True).stdout
    assert f"{work['evaluations']:,} density/force evaluations in {work['steps']:,} steps" in info
    assert f"{work['boundary_corrections']:,} boundary corrections" in info and "note: the non-penetration" in info
    assert f"max density error {100 * work['max_density_error']:.2f}%" in info
    err, summary = run(tmp_path / "viscous")
    assert summary["work"]["boundary_corrections"] == 0 and "guard" not in err


def test_the_engine_counts_evaluations_and_active_fractions_step_by_step():
    """The totals summary.json's "work" reports against the per-step reports they sum."""
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=800, scheme="individual"))
    active, fractions = 0, []
    for _ in range(300):
        rep = sim.step()
        active += rep["active"]
        fractions.append(rep["active_fraction"])
    assert sim.stats["evaluations"] == active and sim.stats["steps"] == 300
    assert sim.stats["avg_active_fraction"] == pytest.approx(np.mean(fractions), rel=1e-12)
    assert np.mean(fractions) < 0.9  # the scheme did skip particles


def test_scenes_lists_default_size_end_time_and_own_settings():
    out = subprocess.run([sys.executable, "-m", "itsph", "scenes"], capture_output=True, text=True, check=True).stdout
    lines = out.splitlines()  # three lines a scene: name and description, size and end time, settings
    blocks = {lines[k].split()[0]: "\n".join(lines[k:k + 3]) for k in range(0, len(lines), 3)}
    assert list(blocks) == itsph.builtin_scene_names()
    for name in ("dam-break", "dam-break-obstacle"):
        scene = itsph.Scene.builtin(name)
        n = itsph.Simulation(scene).world.fluid_count
        assert f"{n:,} fluid particles by default (--particles N), until {scene.end_time:g} s" in blocks[name]
    assert "its own settings: viscosity=0.02" in blocks["dam-break-obstacle"]
    assert "settings: the engine's defaults" in blocks["dam-break"]
