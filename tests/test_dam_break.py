"""Dam break, column twice as high as wide: surge front against Martin & Moyce (1952).

Data: itsph/data/martin_moyce_n2_2.csv (package data, read by itsph.validation; provenance in
its header: three digitisations of M&M's n^2 = 2 curve). T = t sqrt(2 g / a), Z = z / a.
"""
import numpy as np

import itsph
from itsph.validation import MARTIN_MOYCE_SHIFTS, front_error, front_speed, martin_moyce

G = 9.81


def surge_front(particles=5000, until_T=3.6, **settings):
    """Simulated (T, Z): front = the largest x of the fluid plus r, from the back wall."""
    scene = itsph.Scene.builtin("dam-break", particles=particles, **settings)
    a = scene.fluid_blocks[0].hi[0] - scene.fluid_blocks[0].lo[0]
    x0 = scene.container.lo[0]
    sim = itsph.Simulation(scene)
    scale = np.sqrt(2 * G / a)
    T, Z = [0.0], [1.0]
    while T[-1] < until_T:
        sim.advance(sim.time + 0.02 / scale)
        T.append(sim.time * scale)
        Z.append((np.max(sim.positions[:, 0]) + sim.params.particle_radius - x0) / a)
    return np.array(T), np.array(Z), sim


def test_surge_front_matches_martin_moyce():
    T, Z, sim = surge_front()
    errors = {s: front_error(T, Z, s) for s in MARTIN_MOYCE_SHIFTS}
    best = min(errors, key=errors.get)
    print(f"dam break, {sim.world.fluid_count} particles: RMS relative front error {errors[0.0]:.3f} unshifted, "
          f"{errors[best]:.3f} with the data shifted by T = {best} (gate release); all: "
          + ", ".join(f"{s}: {e:.3f}" for s, e in errors.items()))
    assert errors[best] <= 0.10
    assert Z[-1] > 4  # the front did get past Z = 4


def test_free_slip_walls_keep_the_front_at_the_measured_speed():
    """With free-slip walls (`boundary_friction_model = "normal"`, today's α 0.05 and σ 0.3) the front
    runs at Martin & Moyce's speed: dZ/dT over 2 <= T <= 3.4 within 5% of the data's (1.395, the
    oracle; shallow water gives sqrt(2) = 1.41). Measured at 2.7K particles 1.402 (20K: 1.42), no
    guard correction; under today's Eq. 11 walls 1.188 (15% slow; 20K: 1.20), which fails. Catches a wall viscosity that
    brakes the slip along the floor the front runs on (Eq. 11's v_ik·x_ik, or normals tilted
    off the floor's), and a front that accelerates past the data (an energy gain at the toe)."""
    T, Z, sim = surge_front(particles=2500, boundary_friction_model="normal")
    Te, Ze = martin_moyce()
    measured = front_speed(Te, Ze)
    speed = front_speed(T, Z)
    print(f"dam break, {sim.world.fluid_count} particles, free-slip walls: dZ/dT {speed:.3f}, data {measured:.3f}")
    assert abs(speed / measured - 1) <= 0.05
