"""SPHERIC Test 2 (breaking dam with obstacle, MARIN): runs and comparison with the experiment.

    python bench/validation/spheric.py run --particles 110000 --scheme global [--until 6] [--rate 500]
    python bench/validation/spheric.py run ... --set density_model=continuity --set viscosity=0.02
    python bench/validation/spheric.py run ... --engine-defaults   # the runs made before the scene had its own settings
    python bench/validation/spheric.py run ... --checkpoint-every 0.25   # then, after a stop:
    python bench/validation/spheric.py resume RUN_DIR [--until 6]
    python bench/validation/spheric.py compare RUN_DIR [RUN_DIR ...] [--plots DIR]

`run` runs the built-in scene `dam-break-obstacle` through the itsph Python API, on the
scene's own settings (README, "Built-in scenes and their settings") or, with
`--engine-defaults`, on the engine's defaults of those (how every run recorded here without
that set was made: summation density, mirrored walls, α 0.05, σ 0.3 eq11, outflow error), with
`--set` on top; summary.json records every setting that departs from the scene's. With its
predefined probes (H1-H4, P1-P8, front) plus P1-P4 read 2r into the fluid (P1@2r ...,
to show how much the sensor offset matters) and writes RUN_DIR = runs/spheric-N-SCHEME/
with probes.csv (sampled RATE times per simulated second, whole lines, valid after an
interrupt) and summary.json (particles, wall time, machine; rewritten every 0.1 s).

`compare` reads itsph/data/spheric_test2_exp.csv (itsph.validation; see its header for provenance, the column
fix and the sensor positions; its coordinates are z-up, itsph's y-up) and prints, per
run: H1-H4 normalised mean absolute error over 0-6 s, P1-P4 arrival time and peak after
a low-pass filter, the H4 minimum and its time, and H3/H2 arrival times.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

# the data and the arrival rule (first sample above ARRIVAL_PA / ARRIVAL_M), shared with tests/test_spheric.py
from itsph.validation import ARRIVAL_M, ARRIVAL_PA, arrival, spheric_experiment

HERE = Path(__file__).resolve().parent
HEIGHTS = ("H1", "H2", "H3", "H4")
PRESSURES = ("P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8")
#: low-pass filter of every pressure signal before arrival and peak: centred moving average [s]
FILTER_WIDTH = 0.010


def smooth(t: np.ndarray, y: np.ndarray, width: float = FILTER_WIDTH) -> np.ndarray:
    """Centred moving average over `width` seconds (a box low-pass filter; cut-off ~ 0.44/width)."""
    dt = np.median(np.diff(t))
    k = max(1, int(round(width / dt)))
    if k <= 1:
        return y.copy()
    kernel = np.ones(k) / k
    pad = np.pad(y, (k // 2, k - 1 - k // 2), mode="edge")
    return np.convolve(pad, kernel, mode="valid")


def nmae(t_sim, y_sim, t_exp, y_exp, t0=0.0, t1=6.0):
    """Mean |sim - exp| over [t0, t1] on the experiment's samples, divided by the mean |exp|."""
    sel = (t_exp >= t0) & (t_exp <= min(t1, t_sim[-1]))
    ys = np.interp(t_exp[sel], t_sim, y_sim)
    return float(np.mean(np.abs(ys - y_exp[sel])) / np.mean(np.abs(y_exp[sel])))


def features(t, data, baseline=None) -> dict:
    """The compared numbers of one signal set (experiment or run)."""
    f = {}
    for p in ("P1", "P2", "P3", "P4"):
        if p not in data:
            continue
        y = data[p] - (baseline.get(p, 0.0) if baseline else 0.0)
        ys = smooth(t, y)
        win = (t >= 0.3) & (t <= 0.7)
        i = np.argmax(np.where(win, ys, -np.inf))
        done = t[-1] >= 0.7  # the first-impact window is complete
        f[p] = {"arrival_s": arrival(t, ys, ARRIVAL_PA), "peak_pa": float(ys[i]) if done else float("nan"),
                "t_peak_s": float(t[i]) if done else float("nan")}
    for hname in ("H2", "H3"):
        f[hname] = {"arrival_s": arrival(t, data[hname], ARRIVAL_M)}
    sel = (t >= 0.5) & (t <= 6.0)
    i = np.argmin(np.where(sel, data["H4"], np.inf))
    done = t[-1] >= 6.0 - 1e-9
    f["H4"] = {"min_m": float(data["H4"][i]) if done else float("nan"), "t_min_s": float(t[i]) if done else float("nan"),
               "t_below_0.3_s": arrival(t, -data["H4"], -0.3)}
    return f


def best_shift(ts, ys, te, ye, window=(0.0, 0.4), shifts=np.arange(-0.05, 0.2, 0.002)) -> dict:
    """The delay of a simulated signal against the measured one: the shift s [s] that minimises
    mean |y_sim(t + s) - y_exp(t)| over the experiment's samples in `window`, and that error
    before and after [same unit as y]."""
    m = (te >= window[0]) & (te <= window[1])
    errors = [float(np.mean(np.abs(np.interp(te[m] + sh, ts, ys) - ye[m]))) for sh in shifts]
    k = int(np.argmin(errors))
    return {"shift_s": float(shifts[k]), "mae_before": float(np.mean(np.abs(np.interp(te[m], ts, ys) - ye[m]))),
            "mae_after": errors[k], "window_s": list(window)}


def compare(run_dirs: list[str], plots: str | None = None) -> dict:
    from itsph.output import read_probes

    exp = spheric_experiment()
    te = exp["time"]
    base = {p: float(np.mean(exp[p][te < 0.15])) for p in PRESSURES}  # sensor offsets before any water
    result = {"experiment": features(te, exp, base), "runs": {}}
    sims = {}
    for d in run_dirs:
        d = Path(d)
        sim = read_probes(d / "probes.csv")
        summary = json.loads((d / "summary.json").read_text()) if (d / "summary.json").exists() else {}
        ts = sim["time"]
        r = {"summary": summary, "sim_time": float(ts[-1]), "nmae_window_s": [0.0, min(6.0, float(ts[-1]))],
             "nmae": {h: nmae(ts, sim[h], te, exp[h]) for h in HEIGHTS}, "features": features(ts, sim),
             "h4_delay": best_shift(ts, sim["H4"], te, exp["H4"])}
        if all(f"{p}@2r" in sim for p in ("P1",)):
            r["features_2r"] = features(ts, {**sim, **{p: sim[f"{p}@2r"] for p in ("P1", "P2", "P3", "P4")}})
        result["runs"][d.name] = r
        sims[d.name] = sim
    if plots:
        plot(exp, base, sims, Path(plots))
    return result


def plot(exp, base, sims, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    te = exp["time"]
    for name in ("H2", "H4"):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        ax.plot(te, exp[name], "k", lw=1.2, label="experiment (MARIN)")
        for run, s in sims.items():
            ax.plot(s["time"], s[name], lw=1, label=run)
        ax.set(xlabel="t [s]", ylabel=f"{name} water height [m]", xlim=(0, 6))
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / f"{name}.png", dpi=110)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(te, smooth(te, exp["P1"] - base["P1"]), "k", lw=1.2, label=f"experiment, {FILTER_WIDTH * 1e3:.0f} ms average")
    for run, s in sims.items():
        ax.plot(s["time"], smooth(s["time"], s["P1"]), lw=1, label=f"{run}, same filter")
    ax.set(xlabel="t [s]", ylabel="P1 pressure [Pa]", xlim=(0, 6))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "P1.png", dpi=110)
    ax.set_xlim(0.3, 0.9)
    fig.savefig(out / "P1_impact.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for run, s in sims.items():
        ax.plot(s["time"], s["front"], lw=1, label=run)
    for k, x in enumerate((0.496, 0.992, 1.488)):
        ax.axhline(x, color="grey", lw=0.5, ls=":")
    for name, x in (("H3", 1.488), ("H2", 0.992)):
        ta = arrival(te, exp[name], ARRIVAL_M)
        ax.plot([ta], [x], "ks", ms=5, label=f"experiment: {name} wets (x = {x} m)")
    ax.axhline(0.8245, color="brown", lw=0.8, ls="--", label="obstacle face x = 0.8245 m")
    ax.set(xlabel="t [s]", ylabel="surge front x [m] (smallest x of the water)", xlim=(0, 1.2), ylim=(0, 2.1))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "front.png", dpi=110)
    plt.close(fig)


def _extra_probes(scene) -> None:
    """P1-P4 read 2r into the fluid as well (P1@2r ...), to show how much the sensor offset matters."""
    r = scene.params.particle_radius
    for p in list(scene.probes):
        if p.name in ("P1", "P2", "P3", "P4"):
            scene.add_probe("pressure", f"{p.name}@2r", position=p.position, normal=p.normal, offset=2 * r)


def parse_settings(pairs: list[str]) -> dict:
    """`--set KEY=VALUE` pairs as scene parameters: VALUE as a number where it reads as one."""
    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise SystemExit(f"--set {pair!r}: expected KEY=VALUE")
        try:
            out[key] = float(value) if any(c in value for c in ".eE") else int(value)
        except ValueError:
            out[key] = value
    return out


def run(particles: int, scheme: str, until: float, rate: float, out: str | None,
        checkpoint_every: float | None = None, settings: dict | None = None, engine_defaults: bool = False) -> Path:
    import itsph
    from itsph.scene import engine_defaults_for
    settings = dict(engine_defaults_for("dam-break-obstacle") if engine_defaults else {}, **(settings or {}))
    scene = itsph.Scene.builtin("dam-break-obstacle", particles=particles, scheme=scheme, **settings)
    _extra_probes(scene)
    sim = itsph.Simulation(scene)
    d = Path(out or HERE / "runs" / f"spheric-{particles}-{scheme}")
    d.mkdir(parents=True, exist_ok=True)
    log = sim.record_probes(d / "probes.csv", rate)
    _drive(sim, d, {"scheme": scheme, "requested_particles": particles, "until": until, "probe_rate_hz": rate,
                    "checkpoint_every": checkpoint_every, "settings": settings}, log, 0.0)
    return d


def resume(run_dir: str, until: float | None) -> Path:
    """Continue a run from RUN_DIR/checkpoint.npz: probes.csv is cut back to the samples the
    checkpoint had seen and continued; the wall time adds up."""
    import itsph
    d = Path(run_dir)
    sim = itsph.Simulation.from_checkpoint(d / "checkpoint.npz")
    meta = json.loads((d / "checkpoint.json").read_text())
    if meta["sim_time"] != sim.time:
        raise ValueError(f"{d}/checkpoint.json: sim_time = {meta['sim_time']} but the checkpoint is at {sim.time}")
    run = meta["run"]
    if until is not None:
        run["until"] = until
    log = sim.record_probes(d / "probes.csv", run["probe_rate_hz"], continue_after=meta["probe_rows"])
    _drive(sim, d, run, log, meta["wall_s"])
    return d


def _drive(sim, d: Path, run: dict, log, wall0: float) -> None:
    """Advance to run["until"], rewriting summary.json every 0.1 s and a checkpoint every
    run["checkpoint_every"] s (checkpoint.npz, then checkpoint.json naming it)."""
    from itsph.output import machine, write_json
    scene, r = sim.scene, sim.scene.params.particle_radius
    start = time.monotonic() - wall0
    every = run.get("checkpoint_every")
    next_ckpt = [(np.floor(sim.time / every + 1e-9) + 1) * every if every else np.inf]

    def summary(status):
        write_json(d / "summary.json", {
            "scene": scene.name,
            "fluid_particles": sim.world.fluid_count, "boundary_particles": sim.world.boundary_count,
            "particle_radius": r, "layers_over_depth": int(0.55 / (2 * r) + 1e-6),
            "water_depth_m": int(0.55 / (2 * r) + 1e-6) * 2 * r, "sim_time": sim.time,
            "status": status, "wall_s": time.monotonic() - start, "stats": sim.stats,
            "machine": machine(), **run})

    def tick(s):
        summary("running")
        if s.time >= next_ckpt[0] - 1e-9:
            s.save_checkpoint(d / "checkpoint.npz")
            write_json(d / "checkpoint.json", {"sim_time": s.time, "probe_rows": log.count,
                                               "wall_s": time.monotonic() - start, "run": run})
            next_ckpt[0] += every
        print(f"t = {s.time:.2f} s, wall {time.monotonic() - start:.0f} s", file=sys.stderr, flush=True)

    print(f"{d.name}: {sim.world.fluid_count} fluid particles, r = {r:.5f} m ({int(0.55 / (2 * r) + 1e-6)} layers "
          f"over the depth), from t = {sim.time:.3f} s", file=sys.stderr, flush=True)
    import itsph
    try:
        sim.advance(run["until"], tick, every=0.1)
    except KeyboardInterrupt:
        summary("interrupted")
        raise
    except itsph.BlowUpError as e:
        summary(f"blew up: {e}")
        raise
    summary("completed")


def markdown(res: dict) -> str:
    """The comparison as Markdown tables."""
    f = lambda v, fmt: "n/a" if v is None or (isinstance(v, float) and not np.isfinite(v)) else format(v, fmt)  # noqa: E731
    rows = ["| run | particles | layers / 0.55 m | simulated to [s] | wall [s] | NMAE H1 | H2 | H3 | H4 (window) |",
            "|---|---|---|---|---|---|---|---|---|"]
    for name, r in res["runs"].items():
        s = r["summary"]
        rows.append(f"| {name} | {s.get('fluid_particles', '?')} | {int(0.55 / (2 * s['particle_radius']) + 1e-6) if s else '?'} | "
                    f"{r['sim_time']:.2f} | {f(s.get('wall_s'), '.0f')} | "
                    + " | ".join(f(r["nmae"][h], ".3f") for h in HEIGHTS)
                    + f" (0-{r['nmae_window_s'][1]:.2f} s) |")
    rows += ["", "| signal | experiment | " + " | ".join(res["runs"]) + " |", "|---|---|" + "---|" * len(res["runs"])]
    e = res["experiment"]
    def line(label, get):
        vals = [get(e)] + [get(r["features"]) for r in res["runs"].values()]
        rows.append(f"| {label} | " + " | ".join(vals) + " |")
    for h in ("H3", "H2"):
        line(f"{h} arrival (> {ARRIVAL_M} m) [s]", lambda d, h=h: f(d[h]["arrival_s"], ".3f"))
    for p in ("P1", "P2", "P3", "P4"):
        line(f"{p} arrival (> {ARRIVAL_PA:.0f} Pa, filtered) [s]", lambda d, p=p: f(d[p]["arrival_s"], ".3f"))
        line(f"{p} first-impact peak (0.3-0.7 s, filtered) [Pa]", lambda d, p=p: f(d[p]["peak_pa"], ".0f"))
        line(f"{p} time of that peak [s]", lambda d, p=p: f(d[p]["t_peak_s"], ".3f"))
    line("H4 minimum over 0.5-6 s [m]", lambda d: f(d["H4"]["min_m"], ".3f"))
    line("H4 minimum time [s]", lambda d: f(d["H4"]["t_min_s"], ".2f"))
    line("H4 first below 0.3 m [s]", lambda d: f(d["H4"]["t_below_0.3_s"], ".3f"))
    delays = [f(r["h4_delay"]["shift_s"], ".3f") for r in res["runs"].values()]
    rows.append("| H4 delay against the experiment, best shift over 0-0.4 s [s] | 0 | " + " | ".join(delays) + " |")
    return "\n".join(rows) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--particles", type=int, required=True)
    r.add_argument("--scheme", choices=["global", "individual", "individual-binned", "constant"], default="global")
    r.add_argument("--until", type=float, default=6.0)
    r.add_argument("--rate", type=float, default=500.0)
    r.add_argument("--out")
    r.add_argument("--checkpoint-every", type=float, help="write RUN_DIR/checkpoint.npz every T simulated seconds")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a scene parameter other than the built-in's default (repeatable)")
    r.add_argument("--engine-defaults", action="store_true",
                   help="start from the engine's defaults instead of the scene's own settings")
    rs = sub.add_parser("resume")
    rs.add_argument("run_dir")
    rs.add_argument("--until", type=float)
    c = sub.add_parser("compare")
    c.add_argument("runs", nargs="+")
    c.add_argument("--plots")
    c.add_argument("--json")
    c.add_argument("--markdown")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        run(a.particles, a.scheme, a.until, a.rate, a.out, a.checkpoint_every, parse_settings(a.set), a.engine_defaults)
        return 0
    if a.cmd == "resume":
        resume(a.run_dir, a.until)
        return 0
    res = compare(a.runs, a.plots)
    text = json.dumps(res, indent=2)
    if a.json:
        Path(a.json).write_text(text + "\n")
    if a.markdown:
        Path(a.markdown).write_text(markdown(res))
    print(markdown(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
