"""What P1's first impact is made of: the pulse, its impulse, and the water-hammer pressure.

For each run folder (spheric.py's probes.csv and summary.json) and for the experiment: the
arrival at P1 (first sample over 500 Pa after 0.3 s), the first pulse (from the arrival until
P1 falls under 500 Pa again): its length, raw peak and impulse ∫p dt, and the impulse over the
50 ms after the arrival with its raw and filtered (spheric.py's filter) peaks; beside them ρ0 c v and ρ0 v² for the front speed v given (the
acoustic jump of a weakly compressible fluid stopped by a wall, and the stagnation pressure).

    python bench/validation/impact.py bench/validation/results/spheric-15000-best-normal-s01-remove ...
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from spheric import FILTER_WIDTH, smooth  # noqa: E402  (the study's own filter)

THRESHOLD_PA = 500.0
WINDOW_S = 0.050


def first_impact(t: np.ndarray, p: np.ndarray) -> dict:
    on = int(np.flatnonzero((t > 0.3) & (p > THRESHOLD_PA))[0])
    k = on
    while k < len(p) - 1 and p[k] > THRESHOLD_PA:
        k += 1
    w = (t >= t[on]) & (t < t[on] + WINDOW_S)
    filtered = smooth(t, p)
    return {"filtered_peak_pa": float(filtered[w].max()), "arrival_s": float(t[on]), "pulse_ms": float(1e3 * (t[k] - t[on])), "pulse_peak_pa": float(p[on:k].max()),
            "pulse_impulse_pa_s": float(np.trapezoid(p[on - 1:k + 1], t[on - 1:k + 1])),
            "impulse_50ms_pa_s": float(np.trapezoid(p[w], t[w])), "peak_50ms_pa": float(p[w].max())}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", help="spheric.py run folders")
    ap.add_argument("--front-speed", type=float, default=3.0, help="front speed at the box [m/s]")
    a = ap.parse_args(argv)
    import itsph
    from itsph import validation
    e = validation.spheric_experiment()
    te, pe = e["time"], e["P1"] - e["P1"][e["time"] < 0.3].mean()
    rows = [("experiment", None, first_impact(te, pe))]
    for run in a.runs:
        d = np.genfromtxt(Path(run) / "probes.csv", delimiter=",", names=True)
        summary = json.load(open(Path(run) / "summary.json"))
        c = summary.get("settings", {}).get("speed_of_sound")
        if c is None:  # the scene's own: 10 sqrt(2 g H)
            c = itsph.Scene.builtin(summary["scene"], particles=summary["requested_particles"]).params.speed_of_sound
        rows.append((Path(run).name, c, first_impact(d["time"], d["P1"])))
    v = a.front_speed
    print(f"front speed {v} m/s: rho0 v^2 = {1000 * v * v:.0f} Pa")
    for name, c, f in rows:
        hammer = f"; rho0 c v = {1000 * c * v:.0f} Pa (c {c:.1f} m/s)" if c else ""
        print(f"{name}: arrival {f['arrival_s']:.3f} s, first pulse {f['pulse_ms']:.0f} ms, raw peak "
              f"{f['pulse_peak_pa']:.0f} Pa, impulse {f['pulse_impulse_pa_s']:.0f} Pa s; over 50 ms: impulse "
              f"{f['impulse_50ms_pa_s']:.0f} Pa s, raw peak {f['peak_50ms_pa']:.0f} Pa, "
              f"{1e3 * FILTER_WIDTH:.0f} ms filtered peak {f['filtered_peak_pa']:.0f} Pa{hammer}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
