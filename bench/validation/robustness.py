"""Does SPHERIC Test 2 run to the end under each dissipation setting? (issue 15: stability at the extremes)

    OMP_NUM_THREADS=1 python bench/validation/robustness.py [--particles 6000] [--until 2] [--options ...]

The built-in dam-break-obstacle (global stepping) to `until` under each option set; one line
per set: reached (with the guard's corrections over the run and the largest compression) or
the blow-up message (step, time, particle) the engine raised. The low-dissipation sets that
bring the front closest to the experiment (REPORT.md) are the ones this checks.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

from spheric_options import CONTINUITY, scene

ADAMI = dict(CONTINUITY, wall_pressure="extrapolated")
OPTIONS = {
    "summation, α 0.02, σ 0": dict(viscosity=0.02, boundary_friction=0.0),
    "summation + adami walls, α 0.02, σ 0": dict(wall_pressure="extrapolated", viscosity=0.02, boundary_friction=0.0),
    "continuity+fourtakas, α 0.02, σ 0": dict(CONTINUITY, viscosity=0.02, boundary_friction=0.0),
    "+ adami walls, α 0.02, σ 0": dict(ADAMI, viscosity=0.02, boundary_friction=0.0),
    "+ adami walls, α 0.02, σ 0.1": dict(ADAMI, viscosity=0.02, boundary_friction=0.1),
    "+ adami walls, α 0.02, σ 0.3": dict(ADAMI, viscosity=0.02),
}
# the four σ 0 sets with the free-slip wall friction (boundary_friction_model = normal) at σ 0.1 and 0.3
for _name in [n for n in OPTIONS if n.endswith("σ 0")]:
    for _sigma in (0.1, 0.3):
        OPTIONS[f"{_name[:-1]}{_sigma} normal"] = dict(OPTIONS[_name], boundary_friction=_sigma,
                                                      boundary_friction_model="normal")


def run(particles: int, until: float, settings: dict) -> dict:
    import itsph
    sim = itsph.Simulation(scene(particles, **settings))
    start = time.perf_counter()
    out = {"fluid": sim.world.fluid_count}
    try:
        sim.advance(until)
        out.update(reached=sim.time, corrections=int(sim.stats["boundary_corrections"]),
                   max_density_error=float(sim.stats["max_density_error"]))
    except itsph.BlowUpError as e:
        out.update(reached=sim.time, blew_up=str(e))
    out["wall_s"] = time.perf_counter() - start
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=6000)
    ap.add_argument("--until", type=float, default=2.0)
    ap.add_argument("--options", nargs="*", default=list(OPTIONS))
    ap.add_argument("--json", help="append the results here, one JSON line per option set")
    a = ap.parse_args(argv)
    for name in a.options:
        if name not in OPTIONS:
            raise SystemExit(f"--options: unknown set {name!r} (have: {', '.join(OPTIONS)})")
        r = dict(option=name, particles=a.particles, until=a.until, **run(a.particles, a.until, OPTIONS[name]))
        if "blew_up" in r:
            print(f"{name}: BLEW UP — {r['blew_up']}", flush=True)
        else:
            print(f"{name}: reached {r['reached']:.3f} s, {r['corrections']} guard corrections, "
                  f"max density error {r['max_density_error']:.3f} ({r['wall_s']:.0f} s)", flush=True)
        if a.json:
            with open(a.json, "a") as f:
                f.write(json.dumps(r) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
