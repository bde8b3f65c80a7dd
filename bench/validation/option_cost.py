"""The cost of each accuracy option per particle-step (issue 15: "the cost of each option").

    OMP_NUM_THREADS=1 python bench/validation/option_cost.py [--particles 6000] [--steps 60] [--rounds 3]
        [--options NAME ...]   # default: all; today's is always measured (the ratios' base)

dam-break-obstacle under the constant scheme (the same Δt, so the same steps, for every
option), `steps` steps from a state advanced 0.02 s; the options interleaved round by round
in one invocation; the median over rounds of the engine's own stage timers (World stats,
all stages) per particle-step, and each option's ratio to today's.
"""
from __future__ import annotations

import argparse
import statistics
import sys

from spheric_options import scene  # every option on the engine's defaults, as measured

OPTIONS = {
    "today (summation)": {},
    "continuity": dict(density_model="continuity"),
    "continuity+fourtakas": dict(density_model="continuity", density_diffusion="fourtakas"),
    "continuity+molteni": dict(density_model="continuity", density_diffusion="molteni"),
    "summation+adami walls": dict(wall_pressure="extrapolated"),
    "continuity+fourtakas+adami walls": dict(density_model="continuity", density_diffusion="fourtakas",
                                             wall_pressure="extrapolated"),
    "wendland": dict(kernel="wendland"),
    "wendland, support 3d": dict(kernel="wendland", support_factor=3),
    "continuity+fourtakas, wendland": dict(density_model="continuity", density_diffusion="fourtakas",
                                           kernel="wendland"),
    "laminar viscosity (+ α)": dict(viscosity_model="laminar"),
    "free-slip walls (σ normal)": dict(boundary_friction_model="normal"),
}


def cost(particles: int, steps: int, settings: dict) -> float:
    import itsph
    sim = itsph.Simulation(scene(particles, scheme="constant", dt_fixed=1e-4, **settings))
    sim.advance(0.02)
    before = sim.world.stats["wall_s"]
    for _ in range(steps):
        sim.step()
    after = sim.world.stats["wall_s"]
    return 1e9 * (after - before) / (steps * sim.world.fluid_count)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=6000)
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--options", nargs="*", default=list(OPTIONS), choices=list(OPTIONS))
    a = ap.parse_args(argv)
    names = ["today (summation)"] + [n for n in a.options if n != "today (summation)"]
    samples = {k: [] for k in names}
    for _ in range(a.rounds):
        for name in names:
            samples[name].append(cost(a.particles, a.steps, OPTIONS[name]))
    base = statistics.median(samples["today (summation)"])
    for name, s in samples.items():
        m = statistics.median(s)
        print(f"{name:34s} {m:8.0f} ns/particle-step  x{m / base:.2f}  (rounds: {', '.join(f'{x:.0f}' for x in s)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
