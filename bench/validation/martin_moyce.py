"""Dam break (column twice as high as wide) against Martin & Moyce (1952) at several resolutions.

    python bench/validation/martin_moyce.py [--particles 2500 5000 10000 20000] [--scheme global] [--json OUT]
        [--plot PNG] [--cache DIR] [--options today "+ adami walls, α 0.02, σ 0" ...]

Each run is the built-in scene `dam-break` with its predefined `front` probe (largest x of
the particles with >= 5 fluid neighbours within h, plus r), sampled every dT = 0.02 to
T = 3.6 (T = t sqrt(2 g / a), Z = front / a). As in tests/test_dam_break.py (both use
itsph.validation.front_error) the error is the RMS relative error of Z against the digitised data with Z <= 4, unshifted and with
the data shifted by the best T in {0, 0.05, ..., 0.2} (the experiment's gate release);
convergence is read from the error against resolution and from the differences between
successive resolutions (observed order p from three of them). Each run also gives Z at T = 1, 2, 3,
the front speed dZ/dT (least squares over 2 <= T <= 3.4; the data's 1.40) and the best shift in
0-0.4, which tell a wrong speed from an offset in time. `--options` names option sets of
spheric_options.py (the accuracy options of issue 15; "best" = its BEST), each run at every
resolution.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from spheric_options import BEST, FREE_SLIP, OPTIONS  # noqa: E402  (the option sets, shared with the SPHERIC study)
from itsph.validation import MARTIN_MOYCE_SHIFTS, front_error, front_speed, martin_moyce  # shared with the test

G = 9.81
SHIFTS = MARTIN_MOYCE_SHIFTS


OPTIONS = dict(OPTIONS, best=OPTIONS[BEST])
# Free-slip walls (fifth session): σ's Π_ik at the static walls on the wall-normal approach only, so that it
# no longer brakes the slip along the floor the front runs on; today's summation density and mirrored walls.
for _alpha in (0.05, 0.03):
    for _sigma in (0.3, 0.1):
        OPTIONS[f"today, α {_alpha}, σ {_sigma} normal"] = dict(viscosity=_alpha, boundary_friction=_sigma, **FREE_SLIP)
OPTIONS["today, σ 0.1"] = dict(boundary_friction=0.1)  # the control: σ's size under Eq. 11, not the model
OPTIONS["best, σ 0.1 normal"] = OPTIONS["+ adami walls, α 0.02, σ 0.1 normal"]  # the SPHERIC 6 s set without outflow
#: The data shift scanned to show where the optimum lies (beyond the test's MARTIN_MOYCE_SHIFTS).
WIDE_SHIFTS = np.round(np.arange(0.0, 0.401, 0.01), 2)


def run(particles: int, scheme: str, until_T: float = 3.6, settings: dict | None = None) -> dict:
    import itsph

    scene = itsph.Scene.builtin("dam-break", particles=particles, scheme=scheme, **(settings or {}))
    a = scene.fluid_blocks[0].hi[0] - scene.fluid_blocks[0].lo[0]
    x0 = scene.container.lo[0]
    sim = itsph.Simulation(scene)
    scale = np.sqrt(2 * G / a)
    T, Z, Zall = [0.0], [1.0], [1.0]
    start = time.monotonic()
    while T[-1] < until_T:
        sim.advance(sim.time + 0.02 / scale)
        T.append(sim.time * scale)
        Z.append((sim.sample_probes()["front"] - x0) / a)
        Zall.append((np.max(sim.positions[:, 0]) + sim.params.particle_radius - x0) / a)
    T, Z, Zall = map(np.array, (T, Z, Zall))
    errors = {float(s): front_error(T, Z, s) for s in SHIFTS}
    best = min(errors, key=errors.get)
    return {"particles": sim.world.fluid_count, "particle_radius": sim.params.particle_radius,
            "spacings_per_width": a / (2 * sim.params.particle_radius), "scheme": scheme, "settings": settings or {},
            "wall_s": time.monotonic() - start, "rms_unshifted": errors[0.0], "best_shift": best,
            "rms_best": errors[best], "boundary_corrections": int(sim.stats["boundary_corrections"]),
            "rms_all_particles_unshifted": front_error(T, Zall, 0.0),
            "T": T.tolist(), "Z": Z.tolist()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, nargs="+", default=[2500, 5000, 10000, 20000])
    ap.add_argument("--scheme", default="global")
    ap.add_argument("--json")
    ap.add_argument("--plot")
    ap.add_argument("--cache", help="folder of per-run JSON files: reused when present, written otherwise")
    ap.add_argument("--options", nargs="+", default=["today"], choices=list(OPTIONS), metavar="OPTION",
                    help="option sets of spheric_options.py, or best")
    a = ap.parse_args(argv)
    out = {}
    for option in a.options:
        out[option] = study(a, option)
    if a.json:
        Path(a.json).write_text(json.dumps(out if len(out) > 1 else out[a.options[0]], indent=1) + "\n")
    if a.plot:
        plot([r for o in out.values() for r in o["runs"]], a.plot)
    return 0


def study(a, option: str) -> dict:
    """Every resolution of a.particles under one option set, and their convergence."""
    results = []
    slug = "".join(ch if ch.isalnum() else "-" for ch in option.encode("ascii", "replace").decode())
    for n in a.particles:
        cache = Path(a.cache) / (f"{a.scheme}-{n}.json" if option == "today" else f"{a.scheme}-{slug}-{n}.json") \
            if a.cache else None
        if cache and cache.exists():
            r = json.loads(cache.read_text())
        else:
            r = run(n, a.scheme, settings=OPTIONS[option])
            r["option"] = option
            if cache:
                cache.parent.mkdir(parents=True, exist_ok=True)
                cache.write_text(json.dumps(r) + "\n")
        r.update(front_shape(np.array(r["T"]), np.array(r["Z"])))
        results.append(r)
        print(f"[{option}] {r['particles']:6d} particles ({r['spacings_per_width']:.0f} spacings over a): RMS {r['rms_unshifted']:.4f} "
              f"unshifted, {r['rms_best']:.4f} with shift T = {r['best_shift']} ({r['rms_wide']:.4f} at T = "
              f"{r['wide_shift']} in 0-0.4); all-particle front {r['rms_all_particles_unshifted']:.4f}; Z at T = 1/2/3 "
              + " / ".join(f"{z:.2f}" for z in r["Z_at_T123"]) + f"; dZ/dT {r['speed']:.3f}; wall {r['wall_s']:.0f} s",
              flush=True)
    # convergence: differences of Z between successive resolutions on a common T grid
    Tg = np.linspace(0.2, 3.4, 161)
    Zg = [np.interp(Tg, r["T"], r["Z"]) for r in results]
    diffs = [float(np.sqrt(np.mean((Zg[k + 1] - Zg[k]) ** 2))) for k in range(len(Zg) - 1)]
    ratios = [results[k + 1]["spacings_per_width"] / results[k]["spacings_per_width"] for k in range(len(results) - 1)]
    orders = [float(np.log(diffs[k] / diffs[k + 1]) / np.log(ratios[k + 1])) if diffs[k + 1] > 0 else float("nan")
              for k in range(len(diffs) - 1)]
    print("RMS |Z(n_k+1) - Z(n_k)|:", ", ".join(f"{d:.4f}" for d in diffs), "; observed orders:",
          ", ".join(f"{p:.2f}" for p in orders))
    return {"runs": results, "successive_rms_differences": diffs, "observed_orders": orders}


def front_shape(T: np.ndarray, Z: np.ndarray) -> dict:
    """Z at T = 1, 2, 3, the front speed dZ/dT (validation.front_speed) and the best data shift in
    WIDE_SHIFTS: a wrong speed shows in dZ/dT, an offset in time in the shift."""
    errors = {float(s): front_error(T, Z, s) for s in WIDE_SHIFTS}
    wide = min(errors, key=errors.get)
    return {"Z_at_T123": np.interp([1.0, 2.0, 3.0], T, Z).tolist(), "speed": front_speed(T, Z),
            "wide_shift": wide, "rms_wide": errors[wide]}


def plot(results: list[dict], path: str) -> None:
    """Z(T) of every run over the data."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    Te, Ze = martin_moyce()
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(Te, Ze, "ks", ms=3, label="Martin & Moyce 1952 (n^2 = 2, digitised)")
    for r in results:
        ax.plot(r["T"], r["Z"], lw=1, label=f"itsph {r.get('option', 'today')}, {r['particles']} particles "
                f"({r['spacings_per_width']:.0f}/a)")
    ax.set(xlabel="T = t sqrt(2g/a)", ylabel="Z = front / a", xlim=(0, 3.6), ylim=(1, 5))
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    sys.exit(main())
