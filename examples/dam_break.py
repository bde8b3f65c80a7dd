"""A dam break from Python: run the built-in scene, watch it, and read the state as NumPy arrays.

    python examples/dam_break.py                       # 5,000 particles to 0.5 s
    python examples/dam_break.py --particles 20000 --until 1.0 --out runs/example-dam-break

Without --out nothing is written; with it, the frames go there as ParaView files (fluid.pvd).
"""
import argparse

import numpy as np

import itsph
from itsph.output import FrameWriter


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=5000)
    parser.add_argument("--until", type=float, default=0.5, help="simulated time [s]")
    parser.add_argument("--out", help="folder for ParaView frames (default: write nothing)")
    args = parser.parse_args(argv)

    scene = itsph.Scene.builtin("dam-break", particles=args.particles)
    sim = itsph.Simulation(scene)
    writer = FrameWriter(args.out, sim) if args.out else None
    print(sim)

    def report(sim: itsph.Simulation) -> None:
        x = sim.positions                         # (N, 3) view of engine memory [m]
        front = x[:, 0].max() + sim.params.particle_radius
        speed = np.linalg.norm(sim.velocities, axis=1).max()
        print(f"t = {sim.time:.3f} s  front x = {front:.3f} m  max speed {speed:.2f} m/s  "
              f"density error {100 * sim.report['max_density_error']:.2f}%")
        if writer:
            writer.write_frame()

    if writer:
        writer.write_frame()
    sim.advance(args.until, callback=report, every=args.until / 5)
    s = sim.stats
    print(f"{s['steps']} steps of {s['avg_dt']:.2e} s on average, {s['wall_s']:.1f} s of wall time")
    if writer:
        print(f"frames in {args.out}: open {args.out}/fluid.pvd in ParaView")


if __name__ == "__main__":
    main()
