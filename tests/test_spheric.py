"""SPHERIC Test 2 (breaking dam with obstacle): the built-in scene's probes against the experiment.

CI-sized: ~5.5K fluid particles (11 over the 0.55 m depth) to 1.2 s. Data:
itsph/data/spheric_test2_exp.csv, read by itsph.validation (provenance, column fix and sensor
positions in its header; its coordinates are z-up, the scene's probes are mapped to itsph's
y-up frame). Arrival =
first sample above 0.01 m, as in spheric_test2_features.csv. The full comparison at two
resolutions is bench/validation/spheric.py (results in bench/validation/REPORT.md).
"""
import math

import numpy as np
import pytest

import itsph
from itsph import validation


def arrival(t, h):
    """First time above validation.ARRIVAL_M; inf when never (so "H2 before H1" holds when H1 stays dry)."""
    return validation.arrival(t, h, validation.ARRIVAL_M, never=math.inf)


@pytest.fixture(scope="module")
def run():
    scene = itsph.Scene.builtin("dam-break-obstacle", particles=6000)
    sim = itsph.Simulation(scene)
    rows = [sim.sample_probes()]
    times = [0.0]

    def sample(s):
        rows.append(s.sample_probes())
        times.append(s.time)
    sim.advance(1.2, sample, every=0.005)
    data = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    data["time"] = np.array(times)
    exp = validation.spheric_experiment()
    measured = {h: arrival(exp["time"], exp[h]) for h in ("H2", "H3")}
    simulated = {h: arrival(data["time"], data[h]) for h in ("H1", "H2", "H3")}
    measured["P1"] = validation.arrival(exp["time"], exp["P1"], validation.ARRIVAL_PA, never=math.inf)
    simulated["P1"] = validation.arrival(data["time"], data["P1"], validation.ARRIVAL_PA, never=math.inf)
    print(f"SPHERIC, {sim.world.fluid_count} particles: arrival simulated {simulated}, measured {measured}")
    return data, simulated, measured, exp


def test_front_reaches_h3_then_h2_then_h1(run):
    data, simulated, measured, _ = run
    assert measured["H3"] < measured["H2"]  # the data's columns are in the fixed order
    assert simulated["H3"] < simulated["H2"] < simulated["H1"]
    # the front probe (smallest x of the water) passes the gauges in the same order, near the same times
    for h, x in (("H3", 1.488), ("H2", 0.992)):
        t_front = data["time"][np.nonzero(data["front"] < x)[0][0]]
        assert abs(t_front - simulated[h]) <= 0.03, h


def test_arrival_times_not_far_behind_the_experiment(run):
    """A regression guard on the scene's own settings (continuity + Fourtakas, extrapolated and
    free-slip walls, α 0.02): at this resolution H3 +34%, H2 +13%, P1 +12% late (0.260, 0.405,
    0.440 s). Catches the scene losing its settings (the paper's summation set, the default of
    the other scenes, is +47%, +31%, +40% here) and anything that slows the front by more than a few
    samples."""
    _, simulated, measured, _ = run
    for h, bound in (("H3", 1.40), ("H2", 1.20), ("P1", 1.20)):
        assert measured[h] <= simulated[h] <= bound * measured[h], h


@pytest.mark.xfail(strict=True, reason="the front reaches H3 +34% late at 5.5K and +22.7% at 110K and 250K with the "
                   "scene's settings: every instantaneous-release model found is +20…+25% late there (the measured "
                   "front is fast only near the gate): see bench/validation/REPORT.md. Strict: passes -> XPASS "
                   "fails, then drop this mark.")
def test_h3_arrival_within_25_percent_of_the_experiment(run):
    _, simulated, measured, _ = run
    assert simulated["H3"] == pytest.approx(measured["H3"], rel=0.25)


def test_reservoir_level_h4_falls_below_0p3_between_0p7_and_1p2_s(run):
    data, _, _, exp = run
    t, h4 = data["time"], data["H4"]
    assert h4[0] == pytest.approx(0.55, abs=0.03)  # starts at the reservoir depth
    below = t[np.nonzero(h4 < 0.3)[0]]
    assert len(below) and 0.7 <= below[0] <= 1.2
    t_exp = exp["time"][np.nonzero(exp["H4"] < 0.3)[0][0]]
    assert 0.7 <= t_exp <= 1.2  # the oracle itself
