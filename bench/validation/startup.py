"""The start-up of SPHERIC Test 2 measured (issue 15, Targets: "the start-up, measured").

    python bench/validation/startup.py [--particles 15000] [--until 0.5] [--options today best]
        [--starts zero hydrostatic released] [--json OUT]
    python bench/validation/startup.py --table OUT   # the REPORT.md tables from those JSON lines

The built-in dam-break-obstacle (global stepping) under each option set of spheric_options.py
("best" is "+ adami walls, α 0.02, σ 0") and each initial state:

- zero: the lattice at ρ0, p = 0 (the built-in start of every model);
- released (continuity only): the engine's `initial_pressure = "released"`, the pressure at
  the instant of release (Laplace's equation: hydrostatic behind, zero on the open face and the
  top; sph/released_pressure.hpp);
- hydrostatic: under the continuity model the engine's `initial_pressure = "hydrostatic"`
  (ρ from Tait with p = ρ0 |g| × the depth below its column's top); under summation, whose ρ
  comes from the particles' positions, the lattice pre-compressed to that density instead,
  y' = y − (g/c²)(H y − y²/2) (as hydrostatic_start.py).

Measured, in the first fluid layer (centres within one spacing d) beside the back wall
(x = 3.22 m), the floor and the open face (x = 1.992 m), and in the bulk (x 2.4–2.8 m), each
away from the other walls (0.15 m < y < 0.40 m except at the floor, 0.25 m < z < 0.75 m):
ρ/ρ0 − 1 and p [Pa] (mean over the particles, picked by their ids at t = 0) after the first
step (t = 0+), at 0.01 s and at 0.05 s, beside ρ0 |g| (H − y) at the same particles (H the
column's top particle + r). Then over the run: H4 against the experiment over 0–0.2 s (mean
|error| and the offset at t = 0), the constant lag of H4 fitted over 0–0.2 s (spheric.py's
best_shift) for H4 itself and for its drop H4(t) − H4(0) (which takes out the 15K column's
shallower start, REPORT.md item 4), the same over 0–0.4 s when the run is long enough, and the front (smallest x of the water) at 0–0.1 s and when it passes x = 1.9, 1.7 and 1.488 m (H3),
with the H3 and H2 arrivals against the experiment's 0.194 and 0.358 s.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from spheric import best_shift  # noqa: E402  (the coordinator's comparison, read only)
from spheric_options import BEST, OPTIONS, scene as spheric_scene  # noqa: E402

OPTIONS = dict(OPTIONS, best=OPTIONS[BEST])
REGIONS = ("bulk", "back wall", "floor", "open face")
SNAPSHOTS = (0.01, 0.05)  # [s], besides the first step
SHIFTS = np.arange(-0.05, 0.0801, 0.002)  # [s]; the run must reach the window's end + the largest
WINDOWS = (0.2, 0.4)  # [s], ends of the windows the lag of H4 is fitted over


def regions(x: np.ndarray, block, d: float) -> dict[str, np.ndarray]:
    """Masks of the fluid particles at positions x in each region (see the module's docstring)."""
    (x0, _, _), (x1, _, _) = block
    mid_y = (x[:, 1] > 0.15) & (x[:, 1] < 0.40)
    mid_z = (x[:, 2] > 0.25) & (x[:, 2] < 0.75)
    return {"bulk": mid_y & mid_z & (x[:, 0] > 2.4) & (x[:, 0] < 2.8),
            "back wall": mid_y & mid_z & (x[:, 0] > x1 - d),
            "floor": mid_z & (x[:, 1] < d) & (x[:, 0] > 2.3) & (x[:, 0] < 2.9),
            "open face": mid_y & mid_z & (x[:, 0] < x0 + d)}


def snapshot(sim, picked: dict[str, np.ndarray], top: float) -> dict:
    """ρ/ρ0 − 1 and p of the picked ids, and the hydrostatic p of the same particles."""
    rho0, g = sim.params.rest_density, abs(sim.params.gravity[1])
    order = np.argsort(np.asarray(sim.ids))
    x, rho, p = (np.asarray(a)[order] for a in (sim.positions, sim.densities, sim.pressures))
    out = {"t": sim.time}
    for name, ids in picked.items():
        out[name] = {"rho_rel": float(np.mean(rho[ids] / rho0 - 1)), "p": float(np.mean(p[ids])),
                     "p_hydrostatic": float(np.mean(rho0 * g * (top - x[ids, 1]))), "count": int(len(ids))}
    return out


def run(particles: int, until: float, settings: dict, start: str) -> dict:
    import itsph
    from itsph import validation
    summation = settings.get("density_model", "summation") == "summation"
    if summation and start == "released":
        raise SystemExit("--starts released: the engine's released start is a continuity-model state "
                         "(summation's ρ comes from the positions)")
    extra = {} if summation or start == "zero" else {"initial_pressure": start}
    scene = spheric_scene(particles, **settings, **extra)
    sim = itsph.Simulation(scene)
    r = sim.params.particle_radius
    x = sim.positions
    top = float(x[:, 1].max()) + r
    if summation and start == "hydrostatic":
        c, g = sim.params.speed_of_sound, abs(sim.params.gravity[1])
        y = x[:, 1].copy()
        x[:, 1] = y - (g / c ** 2) * (top * y - y ** 2 / 2)
    block = (scene.fluid_blocks[0].lo, scene.fluid_blocks[0].hi)
    ids = np.asarray(sim.ids)
    masks = regions(np.asarray(sim.positions), block, 2 * r)
    picked = {k: np.sort(ids[m]) for k, m in masks.items()}
    wall = time.perf_counter()
    rows, times = [sim.sample_probes()], [0.0]
    sim.step()
    snaps, pending = [snapshot(sim, picked, top)], list(SNAPSHOTS)

    def sample(s):
        rows.append(s.sample_probes())
        times.append(s.time)
        if pending and abs(s.time - pending[0]) < 1e-9:
            pending.pop(0)
            snaps.append(snapshot(s, picked, top))
    sim.advance(0.0025, sample)  # back on the grid k * 2.5 ms (the first step ended off it)
    sim.advance(until, sample, every=0.0025)
    wall = time.perf_counter() - wall
    t = np.array(times)
    data = {k: np.array([row[k] for row in rows]) for k in rows[0]}
    exp = validation.spheric_experiment()
    te, h4e = exp["time"], exp["H4"]
    w = te <= 0.2
    h4 = np.interp(te[w], t, data["H4"])
    passes = {str(X): float(t[np.argmax(data["front"] <= X)]) if np.any(data["front"] <= X) else float("nan")
              for X in (1.9, 1.7, 1.488)}
    arrivals = {h: [validation.arrival(t, data[h], validation.ARRIVAL_M),
                    validation.arrival(te, exp[h], validation.ARRIVAL_M)] for h in ("H3", "H2")}
    h4_0 = float(data["H4"][0])
    return {"fluid": sim.world.fluid_count, "steps": int(sim.stats["steps"]), "wall_s": wall,
            "column_top": top, "snapshots": snaps,
            "h4_start": h4_0, "h4_start_exp": float(h4e[0]),
            "h4_mae_0_0.2": float(np.mean(np.abs(h4 - h4e[w]))),
            "h4_shift": {str(e): best_shift(t, data["H4"], te, h4e, window=(0.0, e), shifts=SHIFTS)
                         for e in WINDOWS if until >= e + SHIFTS[-1]},
            "h4_drop_shift": {str(e): best_shift(t, data["H4"] - h4_0, te, h4e - float(h4e[0]), window=(0.0, e),
                                                 shifts=SHIFTS) for e in WINDOWS if until >= e + SHIFTS[-1]},
            "front_passes": passes, "arrivals": arrivals,
            "front_at": {str(tt): float(np.interp(tt, t, data["front"])) for tt in (0.0, 0.025, 0.05, 0.075, 0.1)},
            "guard_corrections": int(sim.stats["boundary_corrections"])}


def tables(path: str) -> str:
    """Markdown: the state per region at each snapshot, then the run's H4, lags and front."""
    rows = [json.loads(line) for line in Path(path).read_text().splitlines() if line]
    out = ["| N, option, start | t [s] | " + " | ".join(f"{k}: ρ/ρ0 − 1, p [Pa] (ρ0 g (H − y))" for k in REGIONS) + " |",
           "|---|---|" + "---|" * len(REGIONS)]
    for r in rows:
        for s in r["snapshots"]:
            out.append(f"| {r['fluid']}, {r['option']}, {r['start']} | {s['t']:.5f} | " + " | ".join(
                f"{100 * s[k]['rho_rel']:+.2f}%, {s[k]['p']:.0f} ({s[k]['p_hydrostatic']:.0f})" for k in REGIONS) + " |")
    out += ["", "| N, option, start | H4(0) [m] | H4 MAE 0–0.2 s [mm] | lag of H4's drop, 0–0.2 s [s] (MAE [mm]) | "
            "same, 0–0.4 s | front at 0.05 / 0.1 s [m] | passes 1.9 / 1.7 / 1.488 m [s] | H3, H2 arrival [s] | guard corr. |",
            "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lag = {e: f"{v['shift_s']:+.3f} ({1000 * v['mae_before']:.1f} → {1000 * v['mae_after']:.1f})"
               for e, v in r["h4_drop_shift"].items()}
        fp, fa = r["front_passes"], r["front_at"]
        arr = ", ".join(f"{sim_t:.4f} ({sim_t / exp_t - 1:+.1%})" for sim_t, exp_t in r["arrivals"].values())
        out.append(f"| {r['fluid']}, {r['option']}, {r['start']} | {r['h4_start']:.4f} | {1000 * r['h4_mae_0_0.2']:.1f} | "
                   f"{lag.get('0.2', '')} | {lag.get('0.4', '')} | {fa['0.05']:.3f} / {fa['0.1']:.3f} | "
                   f"{fp['1.9']:.4f} / {fp['1.7']:.4f} / {fp['1.488']:.4f} | {arr} | {r['guard_corrections']} |")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=15000)
    ap.add_argument("--until", type=float, default=0.5)
    ap.add_argument("--options", nargs="+", default=["today", "best"])
    ap.add_argument("--starts", nargs="+", default=["zero", "hydrostatic"])
    ap.add_argument("--json", help="append one JSON line per case")
    ap.add_argument("--table", metavar="JSONL", help="print the tables of REPORT.md from these JSON lines, run nothing")
    a = ap.parse_args(argv)
    if a.table:
        print(tables(a.table))
        return 0
    if a.until < WINDOWS[0] + SHIFTS[-1]:
        raise ValueError(f"until must be >= {WINDOWS[0] + SHIFTS[-1]:.2f} s (the lag is fitted over 0-0.2 s), "
                         f"got {a.until}")
    log = Path(a.json).open("a") if a.json else None
    for name in a.options:
        for start in a.starts:
            res = run(a.particles, a.until, OPTIONS[name], start)
            res.update(option=name, start=start, settings=OPTIONS[name])
            if log:
                print(json.dumps(res), file=log, flush=True)
            for s in res["snapshots"]:
                print(f"{name:5s} {start:11s} t = {s['t']:.5f} s: " + "; ".join(
                    f"{k} ρ/ρ0-1 {100 * s[k]['rho_rel']:+.2f}% p {s[k]['p']:.0f} Pa (hydrostatic {s[k]['p_hydrostatic']:.0f})"
                    for k in REGIONS), flush=True)
            print(f"{name:5s} {start:11s} H4 start {res['h4_start']:.4f} m (exp {res['h4_start_exp']:.4f}), "
                  f"MAE 0-0.2 s {1000 * res['h4_mae_0_0.2']:.1f} mm; " + "; ".join(
                      f"over 0-{e} s lag of H4 {res['h4_shift'][e]['shift_s']:+.3f} s (MAE "
                      f"{1000 * res['h4_shift'][e]['mae_after']:.1f} mm), of its drop {res['h4_drop_shift'][e]['shift_s']:+.3f} s "
                      f"({1000 * res['h4_drop_shift'][e]['mae_before']:.1f} -> "
                      f"{1000 * res['h4_drop_shift'][e]['mae_after']:.1f} mm)" for e in res["h4_shift"])
                  + "; front at " + ", ".join(f"{tt} s {v:.4f} m" for tt, v in res["front_at"].items())
                  + "; front passes " + ", ".join(f"{X} m at {v:.4f} s" for X, v in res["front_passes"].items())
                  + "".join(f"; {h} arrival {sim_t:.4f} s ({sim_t / exp_t - 1:+.1%})" for h, (sim_t, exp_t) in
                            res["arrivals"].items()) + "; "
                  f"{res['fluid']} fluid, {res['steps']} steps, {res['wall_s']:.0f} s, "
                  f"{res['guard_corrections']} guard corrections", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
