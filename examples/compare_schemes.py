"""The same scene under each stepping scheme: what each costs (steps, evaluations, wall time) and
how far its result moves (the dam-break front, against the global scheme's).

    python examples/compare_schemes.py                 # dam break, 4,000 particles, 0.3 s
    python examples/compare_schemes.py --scene dam-break-obstacle --particles 8000

`evaluations` counts density and force evaluations: every particle every step under constant
and global; only the active ones under individual and individual-binned.
"""
import argparse
import time

import itsph


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="dam-break")
    parser.add_argument("--particles", type=int, default=4000)
    parser.add_argument("--until", type=float, default=0.3, help="simulated time [s]")
    parser.add_argument("--schemes", default="global,individual,individual-binned,constant")
    args = parser.parse_args(argv)

    fronts = {}
    print(f"{'scheme':18s} {'steps':>7s} {'evaluations':>12s} {'active':>7s} {'wall [s]':>9s} {'front [m]':>10s}")
    for scheme in args.schemes.split(","):
        sim = itsph.Simulation(itsph.Scene.builtin(args.scene, particles=args.particles, scheme=scheme))
        start = time.perf_counter()
        sim.advance(args.until)
        wall = time.perf_counter() - start
        s = sim.stats
        fronts[scheme] = sim.positions[:, 0].max()
        print(f"{scheme:18s} {s['steps']:7d} {s['evaluations']:12,d} {100 * s['avg_active_fraction']:6.0f}% "
              f"{wall:9.2f} {fronts[scheme]:10.4f}")
    if "global" in fronts:
        for scheme, x in fronts.items():
            print(f"front under {scheme}: {x - fronts['global']:+.4f} m from global's")


if __name__ == "__main__":
    main()
