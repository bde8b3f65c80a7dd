"""The built-in dam-break to its end time (1 s) under today's walls and free-slip walls.

    python bench/validation/late_state.py PARTICLES SET [SET ...]     # SET: a name of SETS below

Martin & Moyce's comparison ends at T = 3.6 (0.26 s); this runs the scene on through the run-up at
the far wall and the sloshing after it: the kinetic energy per unit mass at 0.25/0.5/0.75/1 s, the
largest density error, the guard's corrections, the particles that left the open top (with
`outflow = "remove"`) and how the run ended (the scene's default `outflow = "error"` stops it when a
particle leaves the domain).
"""
from __future__ import annotations

import sys
import time

import numpy as np

SETS = {"today": {}, "free slip": dict(boundary_friction_model="normal"),
        "today, remove": dict(outflow="remove"),
        "free slip, remove": dict(boundary_friction_model="normal", outflow="remove")}
SAMPLES = (0.25, 0.5, 0.75, 1.0)


def main(argv=None) -> int:
    import itsph
    argv = sys.argv[1:] if argv is None else argv
    particles, names = int(argv[0]), argv[1:]
    for name in names:
        sim = itsph.Simulation(itsph.Scene.builtin("dam-break", particles=particles, **SETS[name]))
        start, ke = time.monotonic(), []
        try:
            for t in SAMPLES:
                sim.advance(t)
                ke.append(0.5 * float(np.mean(np.sum(sim.velocities ** 2, axis=1))))
            end = f"reached {SAMPLES[-1]} s"
        except itsph.BlowUpError as e:
            end = "blew up: " + str(e)[:120]
        s = sim.stats
        print(f"{name:18s} N={sim.world.fluid_count}: KE/m at " + "/".join(f"{t}" for t in SAMPLES) + " s [J/kg] "
              + " ".join(f"{k:.3e}" for k in ke) + f", max density error {s['max_density_error']:.4f}, guard "
              f"corrections {s['boundary_corrections']}, escaped {s['escaped']}, max y {np.max(sim.positions[:, 1]):.3f} m, "
              f"{s['steps']} steps, wall {time.monotonic() - start:.0f} s; {end}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
