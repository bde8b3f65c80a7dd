"""Checkpoints: a run 0 -> T equals 0 -> T/2, checkpointed, restored in a new World, -> T.

The oracle is the uninterrupted run itself: positions, velocities, densities, ids
and body poses must be equal bit for bit (np.array_equal), under the global and the
individual scheme, with and without a floating body. The limit: Bullet's contact
caches are not saved, so a body touching the floor at the checkpoint continues
slightly differently (measured here: ~1e-7 m after 0.05 s). Tests that must fail
show that the comparison is sharp (a 1-ulp perturbation, dropped neighbour lists).
"""
import hashlib
import json
import os
import subprocess
import sys

import meshio
import numpy as np
import pytest

import itsph
from itsph.output import BODY_COLUMNS, read_bodies, read_pvd, read_steps

CLI = [sys.executable, "-m", "itsph.cli"]
ENV = dict(os.environ, OMP_NUM_THREADS="1")
FIELDS = ("positions", "velocities", "densities", "pressures", "ids")


def halves(scene, until, change=None):
    """(uninterrupted, restored) simulations at `until`, the restored one from a checkpoint at until/2."""
    a = itsph.Simulation(scene)
    a.advance(until / 2)
    state = a.world.save_checkpoint()
    contacts = a.world.contact_points
    a.checkpoint_step = a.world.step_count
    a.advance(until)
    if change is not None:
        change(state)
    b = itsph.Simulation(scene)
    b.world.restore_checkpoint(state)
    b.advance(until)
    return a, b, contacts


def equal(a, b):
    same = all(np.array_equal(getattr(a, f), getattr(b, f)) for f in FIELDS)
    poses = [(x["position"], x["orientation"], x["velocity"], x["angular_velocity"]) for x in a.bodies]
    return same and poses == [(x["position"], x["orientation"], x["velocity"], x["angular_velocity"]) for x in b.bodies]


@pytest.mark.parametrize("scheme", ["global", "individual", "individual-binned"])
def test_restored_dam_break_is_bit_exact(scheme):
    a, b, _ = halves(itsph.Scene.builtin("dam-break", 1000, scheme=scheme), 0.2)
    # several reorderings before and after; the next step is not one (lists are carried over)
    assert a.checkpoint_step > 100 and a.checkpoint_step % 32 != 0
    assert equal(a, b)
    assert a.stats["steps"] == b.stats["steps"] and a.stats["evaluations"] == b.stats["evaluations"]


@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_restored_continuity_dam_break_is_bit_exact(scheme):
    """Under the continuity model ρ is state (saved with the fluid, ρ_last and dρ/dt_last with
    the individual scheme). Catches a density recomputed or re-initialised at the restore."""
    scene = itsph.Scene.builtin("dam-break", 1000, scheme=scheme, density_model="continuity",
                                density_diffusion="fourtakas", initial_pressure="hydrostatic")
    a, b, _ = halves(scene, 0.2)
    assert equal(a, b)
    assert np.ptp(a.densities) > 1.0  # the densities evolve (they are not all rho0)


@pytest.mark.parametrize("scheme", ["global", "individual", "individual-binned"])
def test_restored_floating_box_is_bit_exact(scheme):
    a, b, contacts = halves(itsph.Scene.builtin("floating-box", 3000, scheme=scheme), 0.1)
    assert contacts == 0  # the precondition of bit-exactness (no Bullet contact cache)
    assert len(a.bodies) == 1 and equal(a, b)
    ha, hb = a.body_history(), b.body_history()
    assert hb.shape[1] == len(BODY_COLUMNS) and len(hb) == b.world.step_count - hb[0, 0] + 1
    assert np.array_equal(ha[-len(hb):], hb)  # the whole per-step series after the restore


# stops decided by the errors, not the minimum (at 0.01% the Chebyshev-weighted solves of this run
# stop where they would without the sleeping particles' errors: zeroing them changed nothing)
TIGHT = dict(dfsph_max_error=0.005, dfsph_min_iterations=1)


@pytest.mark.parametrize("scene, particles, until, scheme, field, settings", [
    ("dam-break", 1000, 0.2, "global", "dfsph_p", {}), ("floating-box", 3000, 0.1, "global", "dfsph_p", {}),
    ("dam-break", 2000, 0.2, "individual", "dfsph_error", TIGHT),
    ("floating-box", 3000, 0.1, "individual-binned", "dfsph_p", {})])
def test_restored_dfsph_run_is_bit_exact_and_needs_its_state(scene, particles, until, scheme, field, settings):
    """pressure_solver = dfsph: the solves' warm starts (dfsph_p, dfsph_pv) are state, and under the
    individual schemes each particle's last errors (dfsph_error, dfsph_error_v: the sleeping ones'
    enter the stopping rule). Restored, the run continues bit for bit; restored with one of
    them zeroed, it does not (a checkpoint that forgot it would pass the first assert only by luck)."""
    a, b, contacts = halves(itsph.Scene.builtin(scene, particles, pressure_solver="dfsph", scheme=scheme, **settings),
                            until)
    assert contacts == 0 and equal(a, b)
    assert a.stats["density_iterations"] == b.stats["density_iterations"] > 0

    def cold(state):
        state[field][:] = 0.0
    c, d, _ = halves(itsph.Scene.builtin(scene, particles, pressure_solver="dfsph", scheme=scheme, **settings),
                     until, cold)
    assert not equal(c, d)


def test_one_ulp_in_one_position_changes_the_result():
    # under the individual scheme x is integrated from x_last (Algorithm 1 line 26): that is the state
    # (a 1-ulp change of a velocity may vanish below the ulp of x + dt v). Every particle's x_last is
    # nudged: a particle active in the next step overwrites its x_last with x (line 13) before using it,
    # so one nudged particle tests nothing when it happens to be active then; the sleeping ones carry it.
    def nudge(state):
        state["x_last"][:, 1] = np.nextafter(state["x_last"][:, 1], 1.0)
    a, b, _ = halves(itsph.Scene.builtin("dam-break", 1000, scheme="individual"), 0.2, nudge)
    assert not equal(a, b)


def test_individual_scheme_needs_its_saved_neighbour_lists():
    """Sleeping particles keep the lists of their last update (Algorithm 1 line 16; Delta t_i is the
    min over them and over the active newcomers): the lists are state. Restored with them, the next
    step's lists and Delta t_i are the uninterrupted run's, bit for bit; restored with them dropped
    (so rebuilt from the positions), the sleeping particles' lists differ. Catches a checkpoint
    without the lists, or a restore that searches them again."""
    def drop_lists(state):
        state["lists_valid"] = np.array(0, dtype=np.uint8)
        state["nbr_offsets"], state["nbr_indices"] = state["nbr_offsets"][:0], state["nbr_indices"][:0]

    def lists(world):
        s = world.save_checkpoint()
        return [set(s["nbr_indices"][a:b].tolist()) for a, b in zip(s["nbr_offsets"][:-1], s["nbr_offsets"][1:])]
    scene = itsph.Scene.builtin("dam-break", 1000, scheme="individual")
    a = itsph.Simulation(scene)
    a.advance(0.1)
    state = a.world.save_checkpoint()
    a.world.step()
    after = []
    for change in (None, drop_lists):
        b = itsph.Simulation(scene)
        s = dict(state)
        if change is not None:
            change(s)
        b.world.restore_checkpoint(s)
        b.world.step()
        after.append((lists(b.world), np.asarray(b.world.individual_dt)))
    (kept, kept_dt), (rebuilt, _) = after
    want = lists(a.world)
    differ = sum(x != y for x, y in zip(rebuilt, want))
    print(f"after one step, {differ} of {len(want)} lists differ with the lists rebuilt at the restore")
    assert kept == want and np.array_equal(kept_dt, np.asarray(a.world.individual_dt))
    assert differ > 0


def test_contact_at_the_checkpoint_limits_exactness():
    """A heavy box resting on the floor: Bullet's warm-starting impulses are lost on restore."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.2, 0.2, 0.2), particle_radius=0.005)
    scene.add_fluid_block((0, 0, 0), (0.2, 0.04, 0.2))
    scene.add_body(size=(0.06, 0.06, 0.06), density=2000, position=(0.1, 0.0305, 0.1))
    scene.auto_speed_of_sound()
    a, b, contacts = halves(scene, 0.1)
    assert contacts > 0
    body = np.abs(np.subtract(a.bodies[0]["position"], b.bodies[0]["position"])).max()
    fluid = np.abs(np.asarray(a.positions) - np.asarray(b.positions)).max()
    print(f"contact deviation after {a.world.step_count // 2} steps: body {body:.2e} m, fluid {fluid:.2e} m")
    assert body < 1e-5 and fluid < 1e-5  # measured 9e-8 m and 1.3e-7 m


def test_checkpoint_file_round_trip_in_a_new_simulation(tmp_path):
    scene = itsph.Scene.builtin("floating-box", 3000, scheme="individual")
    a = itsph.Simulation(scene)
    a.advance(0.03)
    a.save_checkpoint(tmp_path / "c.npz", note="mine")
    a.advance(0.06)
    b, meta = itsph.load_checkpoint(tmp_path / "c.npz")
    assert meta["note"] == "mine" and meta["step"] == b.world.step_count and meta["scene"]["name"] == "floating-box"
    b.advance(0.06)
    assert equal(a, b)
    with np.load(tmp_path / "c.npz", allow_pickle=False) as z:  # no object arrays anywhere
        assert all(z[k].dtype.kind != "O" for k in z.files)


# --- bad checkpoint files -------------------------------------------------------

@pytest.fixture(scope="module")
def good_checkpoint(tmp_path_factory):
    path = tmp_path_factory.mktemp("ck") / "checkpoint.npz"
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", 300, scheme="individual"))  # 294 particles
    sim.advance(0.01)
    sim.save_checkpoint(path)
    with np.load(path, allow_pickle=False) as z:
        return path, {k: z[k] for k in z.files}


def rewrite(path, arrays, **changes):
    arrays = dict(arrays, **changes)
    for k in [k for k, v in changes.items() if v is None]:
        del arrays[k]
    with open(path, "wb") as f:
        np.savez(f, **arrays)


def meta_with(arrays, **changes):
    meta = json.loads(str(arrays["meta"]))
    meta.update(changes)
    return np.array(json.dumps(meta))


@pytest.mark.parametrize("change, message", [
    (lambda a: {"rho": None}, "missing the field 'rho'"),
    (lambda a: {"x": a["x"][:-1]}, "'x' must have 294 rows"),
    (lambda a: {"x": a["x"][:, :2].copy()}, "'x' must have shape (n, 3), got (294, 2)"),
    (lambda a: {"id": a["id"].astype(np.float64)}, "'id' must have dtype uint32, got float64"),
    (lambda a: {"id": np.zeros_like(a["id"])}, "'id' must be a permutation"),
    (lambda a: {"nbr_indices": a["nbr_indices"] + 10**6}, "'nbr_indices' must be < 294"),
    (lambda a: {"version": np.array(99)}, "'version' must be 4 (this itsph), got 99"),
    (lambda a: {"meta": meta_with(a, version=2)}, "'meta.version' must be 1 (this itsph), got 2"),
    (lambda a: {"meta": None}, "missing the field 'meta'"),
    (lambda a: {"v": np.full_like(a["v"], np.nan)}, "'v' must be finite"),
])
def test_bad_checkpoint_names_the_field(tmp_path, good_checkpoint, change, message):
    path = tmp_path / "bad.npz"
    rewrite(path, good_checkpoint[1], **change(good_checkpoint[1]))
    with pytest.raises(ValueError) as err:
        itsph.load_checkpoint(path)
    assert message in str(err.value)


def test_corrupt_and_pickled_checkpoints_are_refused(tmp_path, good_checkpoint):
    data = good_checkpoint[0].read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="not a readable itsph checkpoint"):
        itsph.load_checkpoint(tmp_path / "cut.npz")
    with open(tmp_path / "pickled.npz", "wb") as f:
        np.savez(f, **dict(good_checkpoint[1], x=np.array([{"a": 1}], dtype=object)))
    with pytest.raises(ValueError, match="not a readable itsph checkpoint"):
        itsph.load_checkpoint(tmp_path / "pickled.npz")


# --- the command line -------------------------------------------------------------

def cli(*args, check=True):
    proc = subprocess.run(CLI + [str(a) for a in args], capture_output=True, text=True, env=ENV)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def digest(run):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(run.iterdir())}


@pytest.fixture(scope="module")
def resumed_and_straight(tmp_path_factory):
    """floating-box, individual: run to 0.08 s with checkpoints every 0.03 s (the last at 0.06 s),
    resume to 0.12 s (frames 0.08 s are computed again); and one run straight to 0.12 s."""
    base = tmp_path_factory.mktemp("cli")
    common = ["--particles", "3000", "--fps", "50", "--scheme", "individual"]
    cli("run", "floating-box", "--until", "0.08", "--checkpoint-every", "0.03", "--out", base / "resumed", *common)
    proc = cli("resume", base / "resumed", "--until", "0.12")
    cli("run", "floating-box", "--until", "0.12", "--out", base / "straight", *common)
    return base / "resumed", base / "straight", proc


def test_cli_resume_equals_an_uninterrupted_run(resumed_and_straight):
    resumed, straight, proc = resumed_and_straight
    assert "resuming floating-box at t = 0.06 s" in proc.stderr
    a, b = digest(resumed), digest(straight)
    assert set(a) - set(b) == {"checkpoint.npz"}
    for name in b:
        if name != "summary.json":
            assert a[name] == b[name], name  # every frame, series and log, byte for byte
    assert len(read_pvd(resumed / "fluid.pvd")) == 7 and read_steps(resumed / "steps.csv")["frame"].tolist() == list(range(7))
    summary = json.loads((resumed / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["resumed_from_frame"] == 3 and summary["frames"] == 7


def test_bad_checkpoint_leaves_the_run_folder_untouched(resumed_and_straight, tmp_path):
    resumed = resumed_and_straight[0]
    run = tmp_path / "run"
    run.mkdir()
    for p in resumed.iterdir():
        (run / p.name).write_bytes(p.read_bytes())
    with np.load(run / "checkpoint.npz", allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    rewrite(run / "checkpoint.npz", arrays, body_particle_x=arrays["body_particle_x"][:-1])
    before = digest(run)
    proc = cli("resume", run, "--until", "0.2", check=False)
    assert proc.returncode == 2 and "'body_particle_x' must have" in proc.stderr and proc.stderr.count("\n") == 1
    assert digest(run) == before


def test_body_files_and_bodies_csv(resumed_and_straight):
    run = resumed_and_straight[1]
    table = read_bodies(run / "bodies.csv")
    steps = json.loads((run / "summary.json").read_text())["steps"]
    assert table["step"].tolist() == list(range(1, steps + 1)) and (table["body"] == 0).all()
    frames = read_pvd(run / "bodies.pvd")
    assert [t for t, _ in frames] == [t for t, _ in read_pvd(run / "fluid.pvd")]
    assert [t for t, _ in read_pvd(run / "boundary.pvd")] == [t for t, _ in frames]
    mesh = meshio.read(run / frames[-1][1])
    assert mesh.cells[0].type == "hexahedron" and len(mesh.cells[0].data) == 1
    last = {k: v[-1] for k, v in table.items()}
    assert np.allclose(mesh.points.mean(axis=0), [last["x"], last["y"], last["z"]], atol=1e-12)
    edges = np.linalg.norm(mesh.points[1] - mesh.points[0]), np.linalg.norm(mesh.points[3] - mesh.points[0])
    assert np.allclose(edges, 0.08)
    cd = {k: np.asarray(v[0]) for k, v in mesh.cell_data.items()}
    assert np.array_equal(cd["velocity"][0], [last["vx"], last["vy"], last["vz"]])
    assert np.array_equal(cd["fluid_force"][0], [last["fx"], last["fy"], last["fz"]])
    assert last["fy"] > 0  # buoyancy
    static = meshio.read(run / "boundary.vtu")
    moving = meshio.read(run / read_pvd(run / "boundary.pvd")[-1][1])
    world = itsph.Simulation(itsph.Scene.builtin("floating-box", 3000)).world
    assert len(moving.points) == (np.asarray(world.boundary_body) == 0).sum()
    assert len(static.points) + len(moving.points) == world.boundary_count
