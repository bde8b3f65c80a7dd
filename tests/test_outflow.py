"""outflow = "remove": fluid particles that leave above the walls of an open top are taken out.

Oracles: a run of the same state with the escaped particle dropped by hand (NumPy, from a
checkpoint: every per-particle array and the persistent neighbour lists shrunk here
independently of the engine), the ids, count and mass that must remain, the ballistic energy
the particle carries out, and the uninterrupted run for restarts. The explosion detectors that
stand in for the domain's top are tested in tests/test_extremes.py (the step-factor cases).
"""
import numpy as np
import pytest

import itsph
from itsph import _core
from itsph.scene import make_params

SCHEMES = ["global", "individual", "individual-binned", "constant"]
STATE = ("positions", "velocities", "densities", "pressures", "ids")


def kicked(scheme, v=(0.0, 6.0, 0.0), pick=None):
    """A 500-particle dam break under outflow = remove whose highest particle (or `pick`'s
    choice) starts with velocity v; returns (sim, its id)."""
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", 500, scheme=scheme), outflow="remove")
    ck = sim.world.save_checkpoint()
    row = int(np.argmax(ck["x"][:, 1])) if pick is None else pick(ck["x"])
    for key in ("v", "v_last"):
        if key in ck:
            ck[key][row] = v
    sim.world.restore_checkpoint(ck)
    return sim, int(sim.ids[row])


def drop_row(ck, row):
    """The checkpoint with fluid row `row` taken out, as the engine should do it: every array of
    the fluid's row count loses the row; the persistent lists lose the row and every entry
    naming it, the other entries renumbered."""
    n = len(ck["x"])
    out = dict(ck)
    for key, a in ck.items():
        if key not in ("nbr_offsets", "nbr_indices") and isinstance(a, np.ndarray) and a.ndim >= 1 and len(a) == n:
            out[key] = np.delete(a, row, axis=0)
    if "lists_valid" in ck and ck["lists_valid"]:
        off, idx = ck["nbr_offsets"], ck["nbr_indices"]
        rows = [idx[off[i]:off[i + 1]] for i in range(n) if i != row]
        rows = [r[r != row] - (r[r != row] > row) for r in rows]
        out["nbr_offsets"] = np.concatenate([[0], np.cumsum([len(r) for r in rows])]).astype(off.dtype)
        out["nbr_indices"] = np.concatenate(rows).astype(idx.dtype)
    return out


@pytest.mark.parametrize("scheme", SCHEMES)
def test_droplet_out_of_the_open_top_is_removed_and_the_rest_is_unaffected(scheme):
    """A particle thrown up out of the open top at 6 m/s (c = 19.8 m/s) is removed at the step
    it leaves the domain: counted once, its id gone and every other id kept, the mass of the
    remaining particles, and the energy it carried out that of its ballistic flight, ½ m v² +
    m g y at the exit, equal to its energy the step before. The rest of the tank then continues
    bit for bit as a run from the step before with that particle dropped by hand (NumPy, every
    per-particle array and the neighbour lists). Catches an array of the fluid or the scheme not
    shrunk or shrunk out of line (another particle's state moves into the slot), the wrong
    particle removed, a removal not counted, and mass or energy bookkeeping that forgets the
    escaped particle; and persistent lists searched afresh instead of renumbered (checked by
    mutation: the individual case fails, the binned one does not see it here)."""
    sim, pid = kicked(scheme)
    n0, m, g = sim.world.fluid_count, sim.world.mass, np.array(sim.params.gravity)
    top = sim.world.domain.hi[1]
    before = sim.world.save_checkpoint()
    while sim.stats["escaped"] == 0:
        assert sim.time < 1.0
        before = sim.world.save_checkpoint()
        sim.step()
    assert sim.stats["escaped"] == 1 and sim.report["escaped"] == 1
    assert sim.world.fluid_count == n0 - 1 == len(sim.positions) == len(sim.ids)
    assert sorted(sim.ids.tolist()) == sorted(set(range(n0)) - {pid})
    assert sim.world.total_mass == pytest.approx((n0 - 1) * m, rel=1e-12)
    row = int(np.flatnonzero(before["id"] == pid)[0])
    x, v = before["x"][row], before["v"][row]
    assert x[1] <= top < x[1] + sim.report["dt"] * v[1]  # it left through the top in this step (decelerating)
    e_before = 0.5 * m * v @ v - m * g @ x  # ballistic since: the energy it carries out is unchanged
    assert sim.stats["escaped_energy"] == pytest.approx(e_before, rel=1e-3)
    # the reference: the state before the step with the particle dropped, stepped once
    ref = itsph.Simulation(itsph.Scene.builtin("dam-break", 500, scheme=scheme), outflow="remove")
    dropped = drop_row(before, row)
    dropped["stats_int"] = before["stats_int"].copy()
    dropped["stats_int"][3] = 1
    dropped["stats_real"] = sim.world.save_checkpoint()["stats_real"].copy()
    ref.world.restore_checkpoint(dropped)
    ref.step()
    until = sim.time + 0.02
    sim.advance(until)
    ref.advance(until)
    for f in STATE:
        assert np.array_equal(getattr(sim, f), getattr(ref, f)), f


def test_through_the_top_is_removed_through_a_side_is_an_error():
    """In a raw world (no walls, no guard) a particle leaving through the domain's top face is
    removed; one leaving through a side face is a BlowUpError naming it and saying it went
    through a wall. (In a scene the guard holds the side walls up to any height, so only the
    top face can be reached.) Catches a rule that removes through every face (a penetration
    hidden) or none."""
    params = make_params(particle_radius=0.01, outflow="remove", gravity=(0, 0, 0))
    box = _core.Box((0, 0, 0), (1, 1, 1))
    x = np.array([[0.5, 0.99, 0.5], [0.2, 0.5, 0.5]])
    w = _core.World(params, box, x, np.array([[0, 5.0, 0], [0, 0, 0]]), np.zeros((0, 3)))
    while w.time < 0.01:
        w.step()
    assert w.stats["escaped"] == 1 and w.fluid_count == 1 and list(w.ids) == [1]
    w = _core.World(params, box, x, np.array([[0, 0, 0], [-15.0, 0, 0]]), np.zeros((0, 3)))
    with pytest.raises(itsph.BlowUpError, match=r"fluid particle id 1 .*outside the domain .* not through its top face .*through a wall"):
        while w.time < 0.03:
            w.step()


@pytest.mark.parametrize("scheme", ["global", "individual", "individual-binned"])
def test_restart_after_a_removal_is_bit_exact(scheme):
    """A checkpoint taken after a particle escaped (fewer rows than the scene builds) restores
    into a fresh World of the scene, which continues bit for bit as the uninterrupted run, with
    the same escaped count. Catches a restore that insists on the scene's particle count, ids
    checked against the wrong range, the escaped count or energy not carried over, and a
    checkpoint with removals taken by a World that may not remove."""
    a, _ = kicked(scheme)
    while a.stats["escaped"] == 0:
        a.step()
    a.advance(a.time + 0.01)
    state = a.world.save_checkpoint()
    b = itsph.Simulation(itsph.Scene.builtin("dam-break", 500, scheme=scheme), outflow="remove")
    b.world.restore_checkpoint(state)
    until = a.time + 0.03
    a.advance(until)
    b.advance(until)
    for f in STATE:
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    assert a.stats["escaped"] == b.stats["escaped"] == 1
    assert a.stats["escaped_energy"] == b.stats["escaped_energy"]
    # an inconsistent checkpoint: rows that do not match the escaped count
    bad = dict(state)
    bad["stats_int"] = state["stats_int"].copy()
    bad["stats_int"][3] = 0
    with pytest.raises(ValueError, match="'x' must have 512 rows"):
        b.world.restore_checkpoint(bad)
    strict = itsph.Simulation(itsph.Scene.builtin("dam-break", 500, scheme=scheme))  # outflow = error
    with pytest.raises(ValueError, match=r"'stats_int' escaped = 1 must be 0, or at most 512 with outflow = 'remove'"):
        strict.world.restore_checkpoint(state)


def test_bad_outflow_names_the_field():
    """A value other than error / remove is a ValueError naming outflow and the value; remove
    with rigid bodies (whose energy the bound does not count) too. Catches a silent fallback."""
    with pytest.raises(ValueError, match=r"outflow must be 'error' or 'remove', got 'drain'"):
        itsph.Simulation(itsph.Scene.builtin("dam-break", 500), outflow="drain")
    with pytest.raises(ValueError, match=r"outflow = 'remove' must not be used with rigid bodies"):
        itsph.Simulation(itsph.Scene.builtin("floating-box", 3000), outflow="remove")
    assert itsph.Simulation(itsph.Scene.builtin("dam-break", 500)).params.outflow == "error"


@pytest.mark.parametrize("scheme", ["global", "individual"])
def test_removal_under_a_verlet_skin_rebuilds_the_candidates(scheme):
    """With neighbor_skin the Verlet candidates hold fluid indices: a removal must rebuild them
    (the reference, restored from the state before with the particle dropped by hand, rebuilds
    them from their build positions instead, so equal only to rounding and its growth: 1e-15 m
    under global, 2e-6 m under individual measured after 0.05 s, against a spacing of 12.5 mm).
    Catches a removal that leaves the skin's state out of line with the shrunk arrays in a way
    the next steps see (neighbours of the wrong particles, a crash). Checked by mutation: leaving
    out the candidates' reset alone is not seen here, because the reference positions, shifted
    by the removal, make the next step rebuild them anyway; the reset is kept so as not to rely
    on that."""
    def skinned():
        return itsph.Simulation(itsph.Scene.builtin("dam-break", 500, scheme=scheme), outflow="remove",
                                neighbor_skin=1.0)
    kick, pid = kicked(scheme)
    sim = skinned()
    sim.world.restore_checkpoint(kick.world.save_checkpoint())
    while sim.stats["escaped"] == 0:
        before = sim.world.save_checkpoint()
        sim.step()
    ref = skinned()
    dropped = drop_row(before, int(np.flatnonzero(before["id"] == pid)[0]))
    dropped["stats_int"] = before["stats_int"].copy()
    dropped["stats_int"][3] = 1
    ref.world.restore_checkpoint(dropped)
    ref.step()
    until = sim.time + 0.05
    sim.advance(until)
    ref.advance(until)
    a, b = (s.positions[np.argsort(s.ids)] for s in (sim, ref))
    assert np.abs(a - b).max() < 1e-5
