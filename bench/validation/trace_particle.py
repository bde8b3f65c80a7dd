"""Follow particles of a stored run from its checkpoint: where a run went wrong, and how.

    python bench/validation/trace_particle.py RUN_DIR/checkpoint.npz --until T [--every 0.002] [--id ID]

Without --id it prints, every `every` simulated seconds, the fastest particle (id, x, v, ρ): the
way to find which particle a blow-up starts from. With --id it prints that particle's ρ, p, x, v
and its fluid neighbours' count and densities: the way to see how it got there. A checkpoint
restarts bit for bit, but sampling at another interval splits the steps differently, so the
trace follows the same flow, not the same digits, as the run that wrote the checkpoint.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--until", type=float, required=True, help="simulated time to stop at [s]")
    ap.add_argument("--every", type=float, default=0.002, help="print interval [s]")
    ap.add_argument("--id", type=int, help="the particle to follow (default: the fastest, each time)")
    a = ap.parse_args(argv)
    import itsph
    sim = itsph.Simulation.from_checkpoint(a.checkpoint)
    h = sim.params.support

    def show(s):
        x, v, rho = np.array(s.positions), np.array(s.velocities), np.array(s.densities)
        ids = np.array(s.ids)
        speed = np.linalg.norm(v, axis=1)
        if a.id is None:
            i = int(np.argmax(speed))
        else:
            rows = np.flatnonzero(ids == a.id)
            if rows.size == 0:
                print(f"t = {s.time:.4f} s: particle {a.id} is gone (outflow)", flush=True)
                return
            i = int(rows[0])
        near = np.linalg.norm(x - x[i], axis=1) < h
        near[i] = False
        print(f"t = {s.time:.4f} s  id {ids[i]}  |v| {speed[i]:.2f} m/s  rho {rho[i]:.1f}  "
              f"p {np.array(s.pressures)[i]:.1f}  x {np.round(x[i], 4)}  v {np.round(v[i], 2)}  "
              f"{near.sum()} fluid neighbours, rho {np.round(np.sort(rho[near])[:6], 0)}", flush=True)

    try:
        sim.advance(a.until, show, every=a.every)
    except itsph.BlowUpError as e:
        print(f"blew up: {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
