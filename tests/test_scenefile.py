"""Scene files: TOML/JSON round trip, and a clear error for every bad field."""
import copy
import json
import subprocess
import sys

import pytest

import itsph
from itsph.scenefile import read_scene, scene_from_dict, scene_to_dict, to_toml, write_scene

GOOD = {
    "name": "tank", "particle_radius": 0.01, "end_time": 0.5, "fps": 20.0,
    "container": {"lo": [0.0, 0.0, 0.0], "hi": [0.4, 0.3, 0.2], "open_top": True},
    "fluid_blocks": [{"lo": [0.0, 0.0, 0.0], "hi": [0.1, 0.2, 0.2]}],
    "obstacles": [{"lo": [0.25, 0.0, 0.05], "hi": [0.3, 0.05, 0.15]}],
    "params": {"scheme": "individual", "viscosity": 0.08},
}


def with_change(path, value):
    d = copy.deepcopy(GOOD)
    *keys, last = path
    target = d
    for k in keys:
        target = target[k]
    if value is KeyError:
        del target[last]
    else:
        target[last] = value
    return d


BOX_FIELDS = ("lo", "hi")
BODY_FIELDS = ("size", "density", "position", "orientation", "velocity", "angular_velocity", "friction", "restitution")
PROBE_FIELDS = ("kind", "name", "position", "axis", "direction", "normal", "offset", "y_lo", "y_hi", "min_neighbors")


def fields(obj, names):
    """The named attributes, NaN spelled "nan" so that an unset NaN field compares equal."""
    return {n: "nan" if isinstance(v := getattr(obj, n), float) and v != v else v for n in names}


def assert_scene_equals(got, want):
    """Field by field, read from the Scene objects themselves (not through scene_to_dict)."""
    assert (got.name, got.end_time, got.open_top) == (want.name, want.end_time, want.open_top)
    assert fields(got.container, BOX_FIELDS) == fields(want.container, BOX_FIELDS)
    for key, names in (("fluid_blocks", BOX_FIELDS), ("obstacles", BOX_FIELDS), ("bodies", BODY_FIELDS),
                       ("probes", PROBE_FIELDS)):
        assert [fields(b, names) for b in getattr(got, key)] == [fields(b, names) for b in getattr(want, key)], key
    for name in itsph.PARAMETERS:
        assert getattr(got.params, name) == getattr(want.params, name), name


def assert_same_engine_start(a, b):
    """Worlds built from two scenes start from bit-identical arrays, bodies and probe readings."""
    import numpy as np  # (local: the module's imports are left as they are)

    sa, sb = itsph.Simulation(a), itsph.Simulation(b)
    wa, wb = sa.world, sb.world
    assert wa.fluid_count > 0 and wa.boundary_count > 0
    for key in ("positions", "velocities", "ids", "boundary_positions", "boundary_volumes", "boundary_body"):
        assert np.array_equal(np.asarray(getattr(wa, key)), np.asarray(getattr(wb, key))), key
    assert wa.mass == wb.mass and wa.domain.lo == wb.domain.lo and wa.domain.hi == wb.domain.hi
    assert sa.bodies == sb.bodies
    assert sa.sample_probes() == sb.sample_probes()
    return sa


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_round_trip(tmp_path, suffix):
    """The scene read back from the file equals the input (GOOD, field by field, and the Scene
    built from it), and a World built from it starts from the same particles as one built from
    the original. Catches a writer or reader that drops or alters a field, e.g. the scheme's
    defaults written over the file's viscosity, a lost obstacle or a flipped open_top: the
    serialiser's own dict on both sides would not see a field it drops in both directions."""
    scene, fps = scene_from_dict(GOOD)
    assert fps == 20.0 and scene.params.scheme == "individual" and scene.params.viscosity == 0.08
    assert scene.params.lambda_v == 0.05  # the individual scheme's defaults came with it
    path = tmp_path / f"scene{suffix}"
    write_scene(path, scene, fps)
    again, fps2 = read_scene(path)
    assert fps2 == GOOD["fps"]
    assert (again.name, again.end_time, again.open_top) == (GOOD["name"], GOOD["end_time"], GOOD["container"]["open_top"])
    assert (again.container.lo, again.container.hi) == (tuple(GOOD["container"]["lo"]), tuple(GOOD["container"]["hi"]))
    for key in ("fluid_blocks", "obstacles"):
        assert [(b.lo, b.hi) for b in getattr(again, key)] == [(tuple(b["lo"]), tuple(b["hi"])) for b in GOOD[key]]
    expected = itsph.make_params(particle_radius=GOOD["particle_radius"], **GOOD["params"])
    expected.speed_of_sound = 10 * (2 * 9.81 * GOOD["fluid_blocks"][0]["hi"][1]) ** 0.5  # no c given: 10 sqrt(2 g H)
    assert again.params.speed_of_sound == pytest.approx(expected.speed_of_sound, rel=1e-15)
    for name in set(itsph.PARAMETERS) - {"speed_of_sound"}:
        assert getattr(again.params, name) == getattr(expected, name), name
    assert_scene_equals(again, scene)
    sim = assert_same_engine_start(scene, again)
    assert len(sim.positions) == 5 * 10 * 10  # the block's 0.1 x 0.2 x 0.2 m lattice at d = 0.02 m
    write_scene(tmp_path / f"again{suffix}", again, fps2)
    assert (tmp_path / f"again{suffix}").read_text() == path.read_text()  # written back identically


@pytest.mark.parametrize("name,settings", [("dam-break-obstacle", {}), ("sixteen-cubes", {}),
                                           ("dam-break-obstacle", {"scheme": "individual"}),
                                           ("dam-break-obstacle", {"scheme": "individual", "lambda_c": 0.0})])
def test_builtin_scene_round_trips(tmp_path, name, settings):
    """A built-in scene (obstacle and probes; sixteen bodies) read back equals the Scene
    written, field by field, and its World starts from the same particles, bodies and probe
    readings. Catches a lost or altered obstacle, body, probe or setting; under `individual`
    with the scene's continuity density, an explicit lambda_c = 0 dropped because it equals the
    scheme's default under summation (read back, the continuity default 0.2 replaced it)."""
    scene = itsph.Scene.builtin(name, particles=2000, **settings)
    write_scene(tmp_path / "s.toml", scene)
    again, _ = read_scene(tmp_path / "s.toml")
    assert_scene_equals(again, scene)
    assert len(scene.obstacles) + len(scene.bodies) > 0 and (name != "sixteen-cubes" or len(scene.bodies) == 16)
    sim = assert_same_engine_start(scene, again)
    print(f"{name}: {sim.world.fluid_count} fluid, {sim.world.boundary_count} boundary particles, "
          f"{len(sim.bodies)} bodies, {len(sim.probe_names)} probes identical after the round trip")


BAD = [
    (("name",), "", "name"),
    (("name",), 3, "name"),
    (("particle_radius",), KeyError, "particle_radius"),
    (("particle_radius",), -0.01, "particle_radius"),
    (("particle_radius",), 0, "particle_radius"),
    (("particle_radius",), "0.01", "particle_radius"),
    (("particle_radius",), True, "particle_radius"),
    (("particle_radius",), float("nan"), "particle_radius"),
    (("particle_radius",), 1e-5, "particle_radius.*GiB"),  # too many particles for the memory
    (("end_time",), -1.0, "end_time"),
    (("end_time",), float("inf"), "end_time"),
    (("fps",), 0, "fps"),
    (("container",), KeyError, "container"),
    (("container",), [0, 1], "container"),
    (("container", "lo"), [0, 0], "container.lo"),
    (("container", "hi"), [0.4, "a", 0.2], "container.hi"),
    (("container", "hi"), [0.4, -0.3, 0.2], "container.*lo < hi"),
    (("container", "open_top"), "yes", "container.open_top"),
    (("container", "colour"), "red", "container.colour"),
    (("fluid_blocks",), {"lo": [0, 0, 0]}, "fluid_blocks"),
    (("fluid_blocks", 0, "hi"), KeyError, r"fluid_blocks\[0\]"),
    (("fluid_blocks", 0, "hi"), [0.1, 0.0, 0.2], r"fluid_blocks\[0\].*lo < hi"),
    (("fluid_blocks", 0, "hi"), [0.5, 0.2, 0.2], r"fluid_blocks\[0\].*inside the container"),
    (("fluid_blocks", 0, "lo"), [float("nan"), 0, 0], r"fluid_blocks\[0\].lo"),
    (("obstacles", 0), "box", r"obstacles\[0\]"),
    (("obstacles", 0, "hi"), [0.3, 0.05, 0.25], r"obstacles\[0\].*inside the container"),
    (("params",), [1, 2], "params"),
    (("params", "viscosity"), -1.0, "params.viscosity"),
    (("params", "scheme"), "fastest", "params.*scheme"),
    (("params", "lambda_v"), 0.0, "params.lambda_v"),
    (("params", "particle_radius"), 0.01, "params.particle_radius"),
    (("params", "viscosty"), 0.1, "params.viscosty"),
    (("params", "gravity"), [0, -9.81], "params.*gravity"),
    (("params", "dt_max"), "big", "params.*dt_max"),
    (("unknown",), 1, "unknown"),
    (("bodies",), {"size": [0.1, 0.1, 0.1]}, "bodies"),
    (("bodies",), [{"size": [0.1, 0.1, 0.1], "density": 500}], r"bodies\[0\].position.*required"),
    (("bodies",), [{"size": [0.1, 0.1], "density": 500, "position": [0.2, 0.2, 0.1]}], r"bodies\[0\].size"),
    (("bodies",), [{"size": [0.1, 0.1, 0.1], "density": -5, "position": [0.2, 0.2, 0.1]}], r"bodies\[0\].*density"),
    (("bodies",), [{"size": [0.1, 0.1, 0.1], "density": 500, "position": [0.2, 0.9, 0.1]}],
     r"bodies\[0\].position.*inside the container"),
    (("bodies",), [{"size": [0.05] * 3, "density": 500, "position": [0.2, 0.2, 0.1]},
                   {"size": [0.05] * 3, "density": 500, "position": [0.22, 0.2, 0.1]}], r"bodies\[1\] overlaps bodies\[0\]"),
    (("bodies",), [{"size": [0.05] * 3, "density": 500, "position": [0.2, 0.2, 0.1], "orientation": [2, 0, 0, 0]}],
     r"bodies\[0\].*orientation"),
    (("bodies",), [{"size": [0.05] * 3, "density": 500, "position": [0.2, 0.2, 0.1], "mass": 3}], r"bodies\[0\].mass"),
    # a string is never a number, not even one that reads as one: the field is named, nothing is converted
    (("bodies",), [{"size": [0.05] * 3, "density": "600", "position": [0.2, 0.2, 0.1]}],
     r"^bodies\[0\].density = '600': must be a number"),
    (("bodies",), [{"size": [0.05] * 3, "density": "heavy", "position": [0.2, 0.2, 0.1]}],
     r"^bodies\[0\].density = 'heavy': must be a number"),
    (("bodies",), [{"size": [0.05] * 3, "density": 500, "position": [0.2, 0.2, 0.1], "friction": "0.5"}],
     r"^bodies\[0\].friction = '0.5': must be a number"),
    (("bodies",), [{"size": [0.05] * 3, "density": 500, "position": [0.2, 0.2, 0.1], "restitution": True}],
     r"^bodies\[0\].restitution = True: must be a number"),
    (("bodies",), [{"size": [0.05] * 3, "density": 500, "position": [0.2, 0.2, 0.1], "velocity": [0, "1", 0]}],
     r"^bodies\[0\].velocity must be 3 numbers"),
    (("bodies",), [{"size": [0.05] * 3, "density": 500, "position": [0.2, 0.2, 0.1], "orientation": ["1", 0, 0, 0]}],
     r"^bodies\[0\].orientation"),
    (("bodies",), [{"mesh": "cube.obj", "scale": 0.05, "position": [0.2, 0.2, 0.1], "density": "600"}],
     r"^bodies\[0\].density = '600': must be a number"),
    (("bodies",), [{"mesh": "cube.obj", "scale": "0.05", "position": [0.2, 0.2, 0.1]}],
     r"^bodies\[0\].scale = '0.05': must be a number"),
    (("probes",), [{"kind": "pressure", "name": "P", "position": [0.4, 0.1, 0.1], "normal": [-1, 0, 0],
                    "offset": "0.01"}], r"^probes\[0\].offset = '0.01': must be a number"),
    (("probes",), [{"kind": "height", "name": "H", "position": [0.2, 0, 0.1], "y_range": [0, "0.3"]}],
     r"^probes\[0\].y_range"),
    (("probes",), [{"kind": "front", "name": "F", "axis": 1.0}], r"^probes\[0\].axis = 1.0 must be 0"),
    (("probes",), [{"kind": "front", "name": "F", "direction": "1"}], r"^probes\[0\].direction = '1' must be 1"),
    (("params", "viscosity"), "0.05", r"^params.viscosity: must be a number"),
    (("params", "reorder_every"), 2.5, r"^params.reorder_every: must be an integer"),
    (("params", "force_all_active"), "yes", r"^params.force_all_active: must be true or false"),
    (("params", "force_all_active"), 1, r"^params.force_all_active: must be true or false"),
    (("params", "gravity"), ["0", -9.81, 0], r"^params.gravity: must be 3 numbers"),
    (("params", "scheme"), 3, r"^params.scheme: must be 'constant'"),
    (("params", "kernel"), 1, r"^params.kernel: must be 'cubic'"),
]


@pytest.mark.parametrize("path,value,pattern", BAD, ids=[f"{'.'.join(map(str, p))}={v!r}" for p, v, _ in BAD])
def test_bad_scene_field_is_named(path, value, pattern):
    with pytest.raises(ValueError, match=pattern):
        scene_from_dict(with_change(path, value), memory_bytes=2**34)


def test_a_string_setting_gets_our_message_not_pybind11s():
    """[params] viscosity = "0.05" once leaked pybind11's "incompatible function arguments ...
    typing.SupportsFloat"; every setting of every type is checked before the engine's setter."""
    for row in itsph.scene.PARAMETER_TABLE:
        if row["name"] == "particle_radius":
            continue
        bad = 1 if row["type"] in ("choice", "bool") else "0.05"
        with pytest.raises(ValueError) as err:
            scene_from_dict(with_change(("params", row["name"]), bad))
        text = str(err.value)
        assert text.startswith(f"params.{row['name']}: must be") and "incompatible" not in text, text


def test_mesh_body_without_scale_takes_the_documented_default():
    """A mesh body without `scale` is the file at its own size (the default 1 of add_mesh_body and
    of the module docstring), not "bodies[0].scale = None: must be a number"."""
    data = {"particle_radius": 0.05, "container": {"lo": [0, 0, 0], "hi": [3, 3, 3]},
            "bodies": [{"mesh": "cube.obj", "position": [1.5, 1.5, 1.5], "density": 500}]}
    scene, _ = scene_from_dict(data)
    body, _ = scene.meshes[0]
    assert body.scale == 1.0
    assert scene.bodies[0].mass == pytest.approx(500.0, rel=1e-12)  # the unit cube at 500 kg/m^3
    assert scene_to_dict(scene)["bodies"][0]["scale"] == 1.0


def test_overlaps_are_rejected():
    d = copy.deepcopy(GOOD)
    d["obstacles"].append({"lo": [0.27, 0.0, 0.1], "hi": [0.35, 0.1, 0.18]})
    with pytest.raises(ValueError, match=r"obstacles\[1\] overlaps obstacles\[0\]"):
        scene_from_dict(d)
    d = copy.deepcopy(GOOD)
    d["fluid_blocks"].append({"lo": [0.05, 0.1, 0.0], "hi": [0.2, 0.25, 0.2]})
    with pytest.raises(ValueError, match=r"fluid_blocks\[1\] overlaps fluid_blocks\[0\]"):
        scene_from_dict(d)


def test_bad_files(tmp_path):
    (tmp_path / "broken.toml").write_text("particle_radius = [\n")
    with pytest.raises(ValueError, match="not valid TOML"):
        read_scene(tmp_path / "broken.toml")
    (tmp_path / "broken.json").write_text("{")
    with pytest.raises(ValueError, match="not valid JSON"):
        read_scene(tmp_path / "broken.json")
    with pytest.raises(ValueError, match="must end in .toml or .json"):
        read_scene(tmp_path / "scene.yaml")
    with pytest.raises(ValueError, match="No such file"):
        read_scene(tmp_path / "missing.toml")


def test_cli_runs_a_scene_file_and_reports_bad_ones(tmp_path):
    d = copy.deepcopy(GOOD)
    d["particle_radius"], d["end_time"] = 0.02, 0.02
    (tmp_path / "s.toml").write_text(to_toml(d))
    out = tmp_path / "run"
    subprocess.run([sys.executable, "-m", "itsph.cli", "run", str(tmp_path / "s.toml"), "--out", str(out)],
                   check=True, capture_output=True)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["params"]["scheme"] == "individual"
    info = subprocess.run([sys.executable, "-m", "itsph.cli", "info", str(out)], capture_output=True, text=True,
                          check=True)
    assert "completed" in info.stdout and "individual" in info.stdout
    d["params"]["viscosity"] = -1
    (tmp_path / "bad.toml").write_text(to_toml(d))
    proc = subprocess.run([sys.executable, "-m", "itsph.cli", "run", str(tmp_path / "bad.toml")],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "params.viscosity" in proc.stderr
