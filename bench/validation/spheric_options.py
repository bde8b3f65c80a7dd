"""SPHERIC Test 2's first half second under each accuracy option (issue 15, items 1–3, 5).

    python bench/validation/spheric_options.py [--particles 6000] [--until 0.5] [--options ...]

The built-in dam-break-obstacle (global stepping) to `until`, sampled every 2.5 ms: the H3 and H2
arrivals (first sample above validation.ARRIVAL_M) and P1's (first above ARRIVAL_PA) against the
experiment's, and the cost: wall seconds per particle-step of the run (the machine is shared).

Every option is a change to the engine's defaults, as when the study was made: the scene now
brings the set the study chose (README, "Built-in scenes and their settings"), so `scene()`
first gives back the engine's defaults of those settings (ENGINE). "today" is therefore the
engine's defaults, and "+ adami walls, α 0.02, σ 0.1 normal" with outflow = remove is the
scene's own set.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from itsph.scene import Scene, engine_defaults_for

SCENE = "dam-break-obstacle"
#: The engine's defaults of the settings the scene brings: the base of every option here.
ENGINE = engine_defaults_for(SCENE)
CONTINUITY = dict(density_model="continuity", density_diffusion="fourtakas", delta=0.1)
OPTIONS = {
    "today": {},
    "continuity+fourtakas": CONTINUITY,
    "continuity+fourtakas, hydrostatic start": dict(CONTINUITY, initial_pressure="hydrostatic"),
    "+ adami walls": dict(CONTINUITY, wall_pressure="extrapolated"),
    "+ adami walls, α 0.02, σ 0": dict(CONTINUITY, wall_pressure="extrapolated", viscosity=0.02, boundary_friction=0.0),
    "continuity+fourtakas, α 0.02, σ 0": dict(CONTINUITY, viscosity=0.02, boundary_friction=0.0),
    "today, α 0.02, σ 0": dict(viscosity=0.02, boundary_friction=0.0),
    "laminar, water's ν, α 0": dict(viscosity_model="laminar", kinematic_viscosity=1.0e-6, viscosity=0.0),
    "laminar, water's ν, α 0, σ 0": dict(viscosity_model="laminar", kinematic_viscosity=1.0e-6, viscosity=0.0,
                                         boundary_friction=0.0),
    "continuity+fourtakas, laminar, water's ν, α 0": dict(CONTINUITY, viscosity_model="laminar",
                                                         kinematic_viscosity=1.0e-6, viscosity=0.0),
    "continuity+fourtakas, laminar, water's ν, α 0, σ 0": dict(CONTINUITY, viscosity_model="laminar",
                                                              kinematic_viscosity=1.0e-6, viscosity=0.0,
                                                              boundary_friction=0.0),
}
OPTIONS["dfsph"] = dict(pressure_solver="dfsph")  # issue 28: the solver with the settings it brings
OPTIONS["dfsph, plain jacobi"] = dict(pressure_solver="dfsph", dfsph_chebyshev=0.0)  # no Chebyshev weights
FREE_SLIP = dict(boundary_friction_model="normal")  # σ's Π_ik on the wall-normal approach only (issue 15)
for _sigma in (0.1, 0.3):
    OPTIONS[f"+ adami walls, α 0.02, σ {_sigma}"] = dict(OPTIONS["+ adami walls, α 0.02, σ 0"], boundary_friction=_sigma)
    OPTIONS[f"+ adami walls, α 0.02, σ {_sigma} normal"] = dict(OPTIONS[f"+ adami walls, α 0.02, σ {_sigma}"], **FREE_SLIP)
    OPTIONS[f"continuity+fourtakas, α 0.02, σ {_sigma} normal"] = dict(
        OPTIONS["continuity+fourtakas, α 0.02, σ 0"], boundary_friction=_sigma, **FREE_SLIP)
#: one change at a time to the free-slip best set (sixth session): does anything still move the front?
_SLIP = "+ adami walls, α 0.02, σ 0.1 normal"
for _name, _change in (("laminar water, α 0", dict(viscosity_model="laminar", kinematic_viscosity=1.0e-6, viscosity=0.0)),
                       ("δ 0.05", dict(delta=0.05)), ("wendland", dict(kernel="wendland")),
                       ("molteni", dict(density_diffusion="molteni")), ("α 0.01", dict(viscosity=0.01))):
    OPTIONS[f"{_SLIP}, {_name}"] = dict(OPTIONS[_SLIP], **_change)

#: The best set at 15K (REPORT.md, issue 15 section): continuity + Fourtakas, Adami walls, α 0.02, σ 0.
BEST = "+ adami walls, α 0.02, σ 0"


def scene(particles: int, scheme: str = "global", **settings) -> Scene:
    """dam-break-obstacle at `particles` on the engine's defaults, with `settings` on top."""
    return Scene.builtin(SCENE, particles=particles, scheme=scheme, **dict(ENGINE, **settings))


def run(particles: int, until: float, settings: dict) -> dict:
    import itsph
    from itsph import validation
    sim = itsph.Simulation(scene(particles, **settings))
    rows, times = [sim.sample_probes()], [0.0]

    def sample(s):
        rows.append(s.sample_probes())
        times.append(s.time)
    start = time.perf_counter()
    sim.advance(until, sample, every=0.0025)
    wall = time.perf_counter() - start
    t = np.array(times)
    data = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    exp = validation.spheric_experiment()
    out = {"fluid": sim.world.fluid_count, "steps": int(sim.stats["steps"]),
           "us_per_particle_step": 1e6 * wall / (sim.stats["steps"] * sim.world.fluid_count)}
    for key, threshold in (("H3", validation.ARRIVAL_M), ("H2", validation.ARRIVAL_M), ("P1", validation.ARRIVAL_PA)):
        sim_t = validation.arrival(t, data[key], threshold)
        exp_t = validation.arrival(exp["time"], exp[key], threshold)
        out[key] = {"simulated": sim_t, "measured": exp_t, "lag": sim_t / exp_t - 1}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=6000)
    ap.add_argument("--until", type=float, default=0.5)
    ap.add_argument("--options", nargs="*", default=list(OPTIONS))
    ap.add_argument("--json", help="write the results here")
    a = ap.parse_args(argv)
    out = {}
    for name in a.options:
        r = run(a.particles, a.until, OPTIONS[name])
        out[name] = r
        print(f"{name:40s} N={r['fluid']} " + ", ".join(
            f"{k} {r[k]['simulated']:.3f} s ({r[k]['lag']:+.1%})" for k in ("H3", "H2", "P1"))
            + f", {r['steps']} steps, {r['us_per_particle_step']:.2f} us/particle-step", flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
