"""The measurements behind outflow = "remove"'s explosion detectors (cpp/world/outflow.hpp).

For each case: c, the largest fluid speed of any step (as Mach), the largest gain of the fluid's
mechanical energy over its start in units of the initial potential range (itsph.metrics), the
first time the gain passed 0.05 ... 1, and the blow-up (outflow = "error", so the domain's top
still catches runaways). Cases: the 500-particle dam break of tests/test_extremes.py at 10 and
100 x the step factors, with and without the acoustic cap; the same at the defaults to 1 s;
SPHERIC Test 2 (dam-break-obstacle) at 4000 particles, default set and the laminar set
(water's nu, alpha 0, sigma 0), to 1 s. Steps one at a time (World.step), so the step sequence
differs from the test's 0.01 s chunks in its last steps.

    OMP_NUM_THREADS=1 python bench/trade/outflow_detectors.py
"""
import numpy as np

import itsph
from itsph import metrics
from itsph.scene import engine_defaults_for

LAMINAR = dict(viscosity_model="laminar", kinematic_viscosity=1e-6, viscosity=0.0, boundary_friction=0.0)


def trace(label, sim, until):
    m, g = sim.world.mass, np.array(sim.params.gravity)
    e0 = metrics.energy(sim.positions, sim.velocities, m, g)["total"]
    scale = metrics.potential_range(sim.positions, m, g)
    c = sim.params.speed_of_sound
    gain, mach, err, first = -np.inf, 0.0, None, {}
    try:
        while sim.time < until - 1e-12:
            sim.world.step(until - sim.time)
            x, v = np.array(sim.positions), np.array(sim.velocities)
            gi = (metrics.energy(x, v, m, g)["total"] - e0) / scale
            gain, mach = max(gain, gi), max(mach, np.linalg.norm(v, axis=1).max() / c)
            for thr in (0.05, 0.1, 0.2, 0.5, 1.0):
                first.setdefault(thr, sim.time) if gi > thr else None
    except itsph.BlowUpError as e:
        err = str(e)[:110]
    firsts = ", ".join(f"{k}: {v:.4f} s" for k, v in first.items()) or "never"
    print(f"| {label} | {c:.2f} | {sim.time:.4f} | {sim.stats['steps']} | {mach:.3f} | {gain:+.4f} | {firsts} | "
          f"{err or 'none'} |", flush=True)


def main():
    print("| case | c [m/s] | to t [s] | steps | max Mach | max gain | gain first above | blow-up |")
    print("|---|---|---|---|---|---|---|---|")
    for scheme in ["global", "individual"]:
        for factor in [10, 100]:
            for cap in [True, False]:
                scene = itsph.Scene.builtin("dam-break", particles=500, scheme=scheme)
                p = scene.params
                sim = itsph.Simulation(scene, lambda_v=factor * p.lambda_v, lambda_f=factor * p.lambda_f,
                                       lambda_c=0.2 if cap else 0.0)
                trace(f"dam-break 500, {scheme}, x{factor}, {'capped' if cap else 'uncapped'}", sim, 0.15)
    for scheme in ["global", "individual"]:
        trace(f"dam-break 500, {scheme}, defaults", itsph.Simulation(itsph.Scene.builtin("dam-break", 500, scheme=scheme)), 1.0)
    for name, settings in [("default set", {}), ("laminar set", LAMINAR)]:
        # on the engine's defaults (outflow = "error" among them), as measured before the scene had its own
        sim = itsph.Simulation(itsph.Scene.builtin("dam-break-obstacle", 4000), **dict(engine_defaults_for("dam-break-obstacle"), **settings))
        trace(f"SPHERIC 4000, global, {name}", sim, 1.0)


if __name__ == "__main__":
    main()
