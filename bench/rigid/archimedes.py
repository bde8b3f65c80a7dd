"""Archimedes study: the draft of a floating cube against resolution, density and stepping scheme.

    python bench/rigid/archimedes.py --spacings 8 12 --density 300 500 700 900 --scheme global individual \
        [--width 2.5] [--depth 1.25] [--until 2] [--json results/archimedes.jsonl]

A cube of side 0.08 m spanning N particle spacings is released at the surface of a square
tank (width = WIDTH x side, water DEPTH x side deep) and left to settle; the submerged fraction
is averaged over the last quarter of the run and
compared with rho_b / rho0. The fraction is that of the cube's volume below each level
(itsph.validation.submerged_fraction, from the cube's pose: a cube of 0.21 < rho_b/rho0 < 0.79
is unstable face-down and may tilt; the tilt is recorded). Four water levels are reported:

- measured: itsph.metrics.water_level, the mean over lattice columns away from the cube and
  the walls of the highest particle, plus r (tests/test_rigid.py uses this one);
- nominal: the level that mass conservation gives (issue 15's Buoyancy target): the fluid's
  volume at rest density plus the cube's submerged volume, over the tank's area,
  level = (N_f d^3 + fraction * side^3) / width^2, solved for the fraction
  (itsph.validation.conserved_fraction; upright: draft = (N_f d^3 / width^2 - bottom) / (1 - side^2 / width^2));
- p = 0 level: where the fluid's own pressure, fitted linearly in y away from the cube and the
  walls, vanishes (buoyancy is the pressure on the cube's bottom, so against this level the
  draft tests the coupling alone, not where WCSPH puts its free surface); fitted over a band of the
  pressure (the older fit, whose slope noisy pressures flatten) and over a band of y (the
  `_y` fields), with the pressures' scatter about the line;
- probe level: the mean of 8 height probes (Shepard sum >= 1/2, as the SPHERIC gauges) on
  vertical lines half way between the cube and the walls: an interpolated field, which a
  single particle above the surface does not move.

One JSON line per case (appended): case, fractions, errors, draft time series, the fluid's
vertical force on the cube step by step over the same window (mean and standard deviation
over its weight), the tilt (mean over the window, largest over the run), wall time.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

import itsph
from itsph import metrics
from itsph.validation import FLOATING_BOX_SIDE as SIDE, floating_box  # the scene, shared with tests/test_rigid.py
from itsph.validation import conserved_fraction, submerged_fraction, tilt_deg


def pressure_level(x, p, centre, side, width, r, level=None):
    """The height where the fluid's pressure, fitted linearly in y over the particles away from
    the cube and the walls, is zero; and the fitted slope over rho0 g (1 for exact hydrostatics).
    The particles fitted are those between 20% and 80% of the largest pressure there (level None:
    a band of the dependent variable, which biases the slope toward zero when the pressures are
    noisy) or, given a water level, those between 20% and 80% of its height (a band of y); and the
    scatter of the fitted particles' pressures about the line, over rho0 g r: the standard deviation
    and 1.4826 x the median absolute deviation (the same for Gaussian noise, smaller for heavy tails)."""
    keep = (np.abs(x[:, [0, 2]] - centre[[0, 2]]).max(axis=1) > side / 2 + 4 * r) & \
           (np.minimum(x[:, [0, 2]], width - x[:, [0, 2]]).min(axis=1) > 4 * r)
    y, q = x[keep, 1], p[keep]
    if level is None:
        band = (q > 0.2 * q.max()) & (q < 0.8 * q.max())
    else:
        band = (y > 0.2 * level) & (y < 0.8 * level)
    slope, intercept = np.polyfit(y[band], q[band], 1)
    residual = (q[band] - (slope * y[band] + intercept)) / (1000.0 * 9.81 * r)
    scatter = (np.std(residual), 1.4826 * np.median(np.abs(residual - np.median(residual))))
    return -intercept / slope, -slope / (1000.0 * 9.81), scatter


def run_case(spacings, density, scheme, width, depth, until, sample=0.05, sound_factor=1.0, settings=None, tilt=0.0):
    scene, w, h = floating_box(spacings, density, scheme, width, depth, sound_factor, settings, tilt=tilt)
    sim = itsph.Simulation(scene)
    r = scene.params.particle_radius
    d = 2 * r
    fluid_volume = sim.world.fluid_count * d ** 3
    start = time.monotonic()
    series = []
    while sim.time < until - 1e-9:
        sim.advance(sim.time + sample)
        c, q = np.array(sim.bodies[0]["position"]), sim.bodies[0]["orientation"]

        def fraction(level):
            return submerged_fraction(level, c, q, (SIDE,) * 3)
        level = metrics.water_level(sim.positions, r, tank=((0, 0), (w, w)), around=(c, (SIDE,) * 3))
        level_probe = float(np.mean(list(sim.sample_probes().values())))
        x, p = np.array(sim.positions), np.array(sim.pressures)
        level_p, slope, _ = pressure_level(x, p, c, SIDE, w, r)
        level_py, slope_y, scatter = pressure_level(x, p, c, SIDE, w, r, level=level_probe)
        # water lying on the cube's top face (after a plunge), as a fraction of the cube's mass
        on_top = (np.abs(x[:, [0, 2]] - c[[0, 2]]).max(axis=1) < SIDE / 2) & (x[:, 1] > c[1] + SIDE / 2)
        water_on_top = on_top.sum() * 1000.0 * d ** 3 / (density * SIDE ** 3)
        series.append((sim.time, fraction(level), conserved_fraction(fluid_volume, w, c, q, (SIDE,) * 3), c[1],
                       fraction(level_p), slope, fraction(level_probe), water_on_top, tilt_deg(q),
                       fraction(level_py), slope_y, *scatter))
    s = np.array(series)
    late = s[:, 0] > 0.75 * until
    # the fluid's vertical force on the cube, step by step over the same window, against its weight
    hist = sim.body_history()
    cols = list(itsph.BODY_COLUMNS)
    window = hist[:, cols.index("time")] > 0.75 * until
    fy = hist[window, cols.index("fy")] / (density * SIDE ** 3 * abs(sim.params.gravity[1]))
    expected = density / 1000.0
    out = {
        "spacings": spacings, "density": density, "scheme": scheme, "width_sides": width,
        "depth_sides": depth, "until": until, "sound_factor": sound_factor, "release_tilt_deg": tilt, "settings": settings or {},
        "speed_of_sound": sim.params.speed_of_sound, "fluid_particles": sim.world.fluid_count,
        "extrapolate_body_pressure": sim.params.extrapolate_body_pressure, "body_layer_depth": sim.params.body_layer_depth,
        "particle_radius": r, "fraction_measured": float(s[late, 1].mean()),
        "fraction_nominal": float(s[late, 2].mean()), "fraction_spread": float(np.ptp(s[late, 1])),
        "fraction_pressure": float(s[late, 4].mean()), "hydrostatic_slope": float(s[late, 5].mean()),
        "fraction_pressure_y": float(s[late, 9].mean()), "hydrostatic_slope_y": float(s[late, 10].mean()),
        "pressure_scatter": float(s[late, 11].mean()), "pressure_scatter_mad": float(s[late, 12].mean()),
        "fraction_probe": float(s[late, 6].mean()), "water_on_top": float(s[late, 7].mean()),
        "tilt_deg_mean": float(s[late, 8].mean()), "tilt_deg_max": float(s[:, 8].max()),
        "force_mean_over_weight": float(fy.mean()), "force_std_over_weight": float(fy.std()),
        "expected": expected, "wall_s": time.monotonic() - start, "steps": sim.stats["steps"],
        "avg_active_fraction": sim.stats["avg_active_fraction"], "evaluations": sim.stats["evaluations"],
        "evaluations_per_particle": sim.stats["evaluations"] / sim.world.fluid_count, "series": s.tolist(),
    }
    out["error_measured"] = out["fraction_measured"] / expected - 1
    out["error_nominal"] = out["fraction_nominal"] / expected - 1
    out["error_pressure"] = out["fraction_pressure"] / expected - 1
    out["error_probe"] = out["fraction_probe"] / expected - 1
    return out


def table(path: str) -> str:
    """Markdown: one row per case of the JSON lines at `path` (the errors against rho_b / rho0)."""
    rows = [json.loads(line) for line in Path(path).read_text().splitlines() if line]
    out = ["| N | scheme, settings | ρ_b [kg/m³] | released | mass-conservation level | probe level | highest particles | "
           "tilt [deg], mean (max) | fluid | wall [s] |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        settings = ", ".join(f"{k} {v}" for k, v in r["settings"].items()) or "defaults"
        tilt = r.get("release_tilt_deg", 0.0)
        released = f"turned {tilt:.0f} deg" if tilt else "face down"
        out.append(f"| {r['spacings']} | {r['scheme']}, {settings} | {r['density']:.0f} | "
                   f"{released} | "
                   f"{100 * r['error_nominal']:+.1f}% | {100 * r['error_probe']:+.1f}% | {100 * r['error_measured']:+.1f}% | "
                   f"{r['tilt_deg_mean']:.1f} ({r['tilt_deg_max']:.1f}) | {r['fluid_particles']} | {r['wall_s']:.0f} |")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacings", type=int, nargs="+", default=[8, 12])
    ap.add_argument("--density", type=float, nargs="+", default=[300.0, 500.0, 700.0, 900.0])
    ap.add_argument("--scheme", nargs="+", default=["global"])
    ap.add_argument("--width", type=float, default=2.5, help="tank width in cube sides")
    ap.add_argument("--depth", type=float, default=1.25, help="water depth in cube sides")
    ap.add_argument("--until", type=float, default=2.0)
    ap.add_argument("--sound-factor", type=float, default=1.0, help="speed of sound x the scene's automatic one")
    ap.add_argument("--set", type=json.loads, default={}, metavar="JSON",
                    help="further scene settings, e.g. '{\"body_layer_depth\": 1.0}'")
    ap.add_argument("--tilt", type=float, default=0.0, help="release the cube turned about z by this [deg], lowest edge at the surface")
    ap.add_argument("--json", help="append one JSON line per case")
    ap.add_argument("--table", metavar="JSONL", help="print REPORT.md's table from these JSON lines, run nothing")
    a = ap.parse_args(argv)
    if a.table:
        print(table(a.table))
        return 0
    for n in a.spacings:
        for scheme in a.scheme:
            for rho in a.density:
                res = run_case(n, rho, scheme, a.width, a.depth, a.until, sound_factor=a.sound_factor, settings=a.set,
                               tilt=a.tilt)
                print(f"N = {n:2d} {scheme:10s} rho_b = {rho:4.0f}: fraction {res['fraction_measured']:.4f} "
                      f"({100 * res['error_measured']:+.1f}%) measured level, {res['fraction_nominal']:.4f} "
                      f"({100 * res['error_nominal']:+.1f}%) nominal, {res['fraction_pressure']:.4f} "
                      f"({100 * res['error_pressure']:+.1f}%) p = 0 level (slope {res['hydrostatic_slope']:.3f}; "
                      f"fitted on a band of y: {100 * res['fraction_pressure_y'] / res['expected'] - 100:+.1f}%, "
                      f"slope {res['hydrostatic_slope_y']:.3f}, scatter {res['pressure_scatter']:.2f} rho0 g r, "
                      f"from the MAD {res['pressure_scatter_mad']:.2f}), "
                      f"{res['fraction_probe']:.4f} ({100 * res['error_probe']:+.1f}%) probe level; "
                      f"water on top {100 * res['water_on_top']:.1f}% of the cube's mass; tilt {res['tilt_deg_mean']:.1f} deg "
                      f"(max {res['tilt_deg_max']:.1f}); "
                      f"{res['fluid_particles']} fluid, "
                      f"{res['steps']} steps, {res['evaluations_per_particle']:.0f} evaluations per particle, "
                      f"{res['wall_s']:.0f} s", flush=True)
                if a.json:
                    with open(a.json, "a") as f:
                        f.write(json.dumps(res) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
