"""How much friction and viscosity move the SPHERIC front (coarse, 0.5 s): when the front probe
first passes x and when H3 first reads > 0.01 m.

    python bench/validation/sensitivity.py [--particles 6000] '{}' '{"boundary_friction": 0.02}' '{"viscosity": 0.01}'

Each set is a change to the engine's defaults (spheric_options.ENGINE), as when this was measured.
"""
import argparse
import json

import numpy as np

import itsph
from spheric_options import scene


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--particles", type=int, default=6000)
    ap.add_argument("settings", nargs="+", help="JSON dicts of settings, e.g. '{\"viscosity\": 0.01}'")
    a = ap.parse_args(argv)
    for text in a.settings:
        kw = json.loads(text)
        sim = itsph.Simulation(scene(a.particles, **kw))
        rows = []
        sim.advance(0.5, lambda s: rows.append((s.time, *[s.sample_probes()[k] for k in ("front", "H3")])), every=0.01)
        t, front, h3 = np.array(rows).T
        first = lambda sel: float(t[np.nonzero(sel)[0][0]]) if sel.any() else float("nan")  # noqa: E731
        print(kw, " ".join(f"front<{x}: {first(front < x):.2f} s" for x in (1.9, 1.7, 1.488, 0.992)),
              f"H3 arrival {first(h3 > 0.01):.2f} s", flush=True)


if __name__ == "__main__":
    main()
