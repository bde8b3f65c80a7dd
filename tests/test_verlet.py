"""Verlet lists (neighbor_skin): candidates within h + skin reused until a particle moved
half the skin, each step's lists the candidates within h.

Oracles: brute-force pairs within h (NumPy) at every step of a splashing flow, the run
without a skin (the same pairs, so the same flow up to summation order), and the
scheme's own invariants (forced-active individual = global, checkpoints bit for bit)."""
import numpy as np
import pytest

import itsph
import reference as ref
from itsph import _core
from test_checkpoint import equal, halves

SKIN = 2.0  # particle radii


def sorted_rows(offsets, indices):
    """CSR lists as (row, index) pairs in sorted order: equal for equal sets per row."""
    rows = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))
    order = np.lexsort((indices, rows))
    return np.c_[rows[order], np.asarray(indices)[order]]


def lists_at(sim, x_before, ids_before):
    """The step's fluid positions when its lists were made (before it moved them), in the
    rows after the step (a reordering at the start of the step renumbers them)."""
    row_of_id = np.empty_like(ids_before)
    row_of_id[ids_before] = np.arange(len(ids_before))
    return x_before[row_of_id[np.asarray(sim.ids)]]


def test_lists_hold_exactly_the_pairs_within_the_support_while_reused():
    """Catches a rebuild rule that lets particles move more than half the skin (pairs
    missing from the candidates), lists that keep candidates beyond h or are taken from the
    candidates without the filter, candidates left in the old rows after a reordering, and a
    skin that rebuilds every step anyway."""
    sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=1000), neighbor_skin=1.0, reorder_every=16)
    h = 4 * sim.params.particle_radius
    xb = np.asarray(sim.world.boundary_positions)
    steps = 200
    for step in range(steps):
        x0, ids0 = np.array(sim.positions), np.array(sim.ids)
        sim.step()
        x = lists_at(sim, x0, ids0)
        for got, points in ((sim.world.fluid_neighbors(), x), (sim.world.boundary_neighbors(), xb)):
            # a fresh grid search of cell h (tested against brute force in test_neighbors.py) ...
            want = _core.find_neighbors(x, points, h, sim.world.domain)
            assert np.array_equal(sorted_rows(*got), sorted_rows(*want)), step
        if step % 20 == 0:  # ... and brute force itself now and then
            for (offsets, indices), points in ((sim.world.fluid_neighbors(), x), (sim.world.boundary_neighbors(), xb)):
                mask = np.zeros((len(x), len(points)), dtype=bool)
                mask[np.repeat(np.arange(len(x)), np.diff(offsets)), indices] = True
                assert len(indices) == mask.sum() and np.array_equal(mask, ref.within_support(x, points, h))
    builds = sim.world.list_builds
    print(f"{builds} list builds in {steps} steps")
    assert 5 <= builds <= steps / 4, builds  # reused for several steps, rebuilt as the column collapses


def run(scheme, steps, **settings):
    scene = itsph.Scene.builtin("dam-break", particles=1500)
    lam = {k: getattr(scene.params, k) for k in ("lambda_v", "lambda_f", "lambda_c")}  # the global rule
    sim = itsph.Simulation(scene, scheme=scheme, **lam, **settings)
    for _ in range(steps):
        sim.step()
    order = np.argsort(sim.ids)
    return sim, {k: np.array(getattr(sim, k))[order] for k in ("positions", "velocities", "densities")}


@pytest.mark.parametrize("model", [{}, {"density_model": "continuity", "density_diffusion": "fourtakas",
                                        "wall_pressure": "extrapolated"}], ids=["summation", "continuity-adami"])
def test_a_skin_changes_the_flow_only_by_summation_order(model):
    """The run without a skin is the oracle: the same pairs, summed in another order.
    Catches a pair missed or one beyond the support (either moves the flow by far more
    than round-off), and a skin whose lists are never rebuilt; under the continuity model
    with extrapolated walls also a dρ/dt summed over the unfiltered candidates, and wall
    neighbours missed on the fluid grid that is reused between list builds (correct only
    because its cells are h + skin: a moved particle stays within the 27 cells searched)."""
    a_sim, a = run("global", 200, neighbor_skin=0.0, **model)
    b_sim, b = run("global", 200, neighbor_skin=SKIN, **model)
    assert b_sim.world.list_builds < 200 / 4 and a_sim.time == b_sim.time
    dev = {k: np.abs(a[k] - b[k]).max() / np.abs(a[k]).max() for k in a}
    print("relative deviation with a skin:", dev)
    assert all(d < 1e-9 for d in dev.values()), dev
    assert np.abs(a["velocities"]).max() > 0.1  # the column is collapsing


def test_forced_active_individual_equals_global_under_a_skin():
    """Catches an individual scheme whose persistent lists come from another source than the
    step's (e.g. the candidates within h + skin, or a grid search of the wider cells)."""
    g_sim, g = run("global", 200, neighbor_skin=SKIN)
    i_sim, i = run("individual", 200, neighbor_skin=SKIN, force_all_active=True)
    assert i_sim.time == g_sim.time and i_sim.world.list_builds == g_sim.world.list_builds < 50
    for key in g:
        assert np.abs(g[key] - i[key]).max() <= 1e-12 * np.abs(g[key]).max(), key


def skin_scene(name, particles, scheme):
    scene = itsph.Scene.builtin(name, particles, scheme=scheme)
    scene.params.neighbor_skin = SKIN
    return scene


@pytest.mark.parametrize("scheme", ["global", "individual", "individual-binned"])
def test_restored_run_under_a_skin_is_bit_exact(scheme):
    """Catches a restore that rebuilds the candidates from the current positions instead
    of those they were built at, or loses the reordering clock."""
    a, b, _ = halves(skin_scene("dam-break", 1000, scheme), 0.2)
    assert a.world.list_builds < a.world.step_count / 4
    assert equal(a, b)


def test_restored_floating_box_under_a_skin_is_bit_exact():
    """Moving boundary particles count in the rebuild rule; their reference positions are restored."""
    a, b, contacts = halves(skin_scene("floating-box", 3000, "individual"), 0.1)
    assert contacts == 0 and equal(a, b)


def test_restore_needs_the_saved_reference_positions():
    """The comparison above is sharp: without the saved positions of the last build the
    candidates are rebuilt at once, which reorders sums and changes the run."""
    def drop(state):
        state["verlet_x_ref"] = state["verlet_x_ref"][:0]
        state["verlet_body_x_ref"] = state["verlet_body_x_ref"][:0]
    a, b, _ = halves(skin_scene("dam-break", 1000, "global"), 0.2, drop)
    assert not equal(a, b)
