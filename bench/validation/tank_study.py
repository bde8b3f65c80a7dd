"""The hydrostatic tank under each density model and wall option (issue 15, target 3).

    python bench/validation/tank_study.py [--particles 3000] [--until 3] [--window 1] [--margin-spacings M]
    python bench/validation/tank_study.py ... --balance    # and where the bias comes from

A tank of water at rest (the built-in hydrostatic-tank), per option and scheme: the pressure
averaged over the last second in three depth bins away from the walls against ρ0 g d, with d
measured from the level that mass conservation gives (N m / (ρ0 A), A the tank's area), and
against the model's own compressible fluid at rest (`itsph.validation.CompressibleColumn`: the
Tait fluid of the run's c holding the same mass, which stands 0.74 mm lower in this tank); and
the kinetic energy per particle in each 0.5 s window (decaying, or a limit cycle).

`--balance` adds, for the bulk (farther than the margin from walls, floor and surface): the
least-squares slope of p against y over the window in units of ρ0 g, and where that line
reaches p = 0 against the mass-conservation level (in spacings); and, on the last snapshot,
the two parts of the symmetric pressure acceleration −Σ_j m (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij:
the zeroth-order part −2 (p_i/ρ_i²) Σ_j m ∇W_ij (zero when the neighbours sit evenly around
i) and the rest, with the gradient normalisation Σ_j V_j (y_j − y_i) ∂_y W_ij (1 when exact).
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

OPTIONS = {
    "summation": {},
    "continuity": dict(density_model="continuity", initial_pressure="hydrostatic"),
    "continuity+fourtakas": dict(density_model="continuity", density_diffusion="fourtakas",
                                 initial_pressure="hydrostatic"),
    "continuity+fourtakas, zero start": dict(density_model="continuity", density_diffusion="fourtakas"),
    "continuity+molteni": dict(density_model="continuity", density_diffusion="molteni",
                               initial_pressure="hydrostatic"),
    "summation+adami walls": dict(wall_pressure="extrapolated"),
    "continuity+fourtakas+adami walls": dict(density_model="continuity", density_diffusion="fourtakas",
                                             initial_pressure="hydrostatic", wall_pressure="extrapolated"),
    "wendland": dict(kernel="wendland"),
    "continuity+fourtakas, wendland": dict(density_model="continuity", density_diffusion="fourtakas",
                                           initial_pressure="hydrostatic", kernel="wendland"),
    "continuity+fourtakas, individual acoustic cap": dict(density_model="continuity", density_diffusion="fourtakas",
                                                          initial_pressure="hydrostatic", lambda_c=0.2),
    "summation, individual acoustic cap": dict(lambda_c=0.2),
    "wendland, support 3d": dict(kernel="wendland", support_factor=3),
    "continuity+fourtakas, wendland, support 3d": dict(density_model="continuity", density_diffusion="fourtakas",
                                                       initial_pressure="hydrostatic", kernel="wendland",
                                                       support_factor=3),
    "continuity+fourtakas, gamma_b 1.0": dict(density_model="continuity", density_diffusion="fourtakas",
                                              initial_pressure="hydrostatic", boundary_volume_factor=1.0),
    "continuity+fourtakas, gamma_b 0.5": dict(density_model="continuity", density_diffusion="fourtakas",
                                              initial_pressure="hydrostatic", boundary_volume_factor=0.5),
    "summation, laminar water, α 0": dict(viscosity_model="laminar", kinematic_viscosity=1.0e-6, viscosity=0.0),
    "summation, laminar water, α 0, σ 0": dict(viscosity_model="laminar", kinematic_viscosity=1.0e-6, viscosity=0.0,
                                               boundary_friction=0.0),
    "continuity+fourtakas, laminar water, α 0": dict(density_model="continuity", density_diffusion="fourtakas",
                                                     initial_pressure="hydrostatic", viscosity_model="laminar",
                                                     kinematic_viscosity=1.0e-6, viscosity=0.0),
    "continuity+fourtakas, laminar water, α 0, σ 0": dict(density_model="continuity", density_diffusion="fourtakas",
                                                          initial_pressure="hydrostatic", viscosity_model="laminar",
                                                          kinematic_viscosity=1.0e-6, viscosity=0.0,
                                                          boundary_friction=0.0),
    # the free-slip wall friction (issue 15): σ's Π_ik on the approach to a static wall only
    "summation, free-slip walls": dict(boundary_friction_model="normal"),
    # DFSPH (pressure_solver = dfsph; the global scheme: --schemes global): its oracle is the
    # incompressible level ("issue's level"); at the peer's tolerance and at SPlisHSPlasH's default
    "dfsph": dict(pressure_solver="dfsph"),
    "dfsph, max error 0.01%": dict(pressure_solver="dfsph", dfsph_max_error=0.01),
    "dfsph, max error 0.001%": dict(pressure_solver="dfsph", dfsph_max_error=0.001),
    "dfsph, plain jacobi": dict(pressure_solver="dfsph", dfsph_chebyshev=0.0),
}
#: SPHERIC's best set (spheric_options.BEST, zero start) at σ 0.1, with Eq. 11 and with the free-slip form
_BEST = dict(density_model="continuity", density_diffusion="fourtakas", wall_pressure="extrapolated", viscosity=0.02,
             boundary_friction=0.1)
OPTIONS["continuity+fourtakas+adami walls, α 0.02, σ 0.1"] = _BEST
OPTIONS["continuity+fourtakas+adami walls, α 0.02, σ 0.1 normal"] = dict(_BEST, boundary_friction_model="normal")
#: the continuity set with twice the scene's sound speed (10 √(2 g 0.3) = 24.26 m/s): a quarter of its compression
OPTIONS["continuity+fourtakas+adami walls, c ×2"] = dict(OPTIONS["continuity+fourtakas+adami walls"],
                                                          speed_of_sound=2 * 10 * (2 * 9.81 * 0.3) ** 0.5)
#: today's model with only the order of the sums changed (issue 14's fifth round: how far rounding moves the tank)
OPTIONS.update({"summation, reorder every 31": dict(reorder_every=31), "summation, reorder every 33": dict(reorder_every=33),
                "summation, skin 0.5 r": dict(neighbor_skin=0.5), "summation, skin 1 r": dict(neighbor_skin=1.0),
                "summation, skin 1.5 r": dict(neighbor_skin=1.5)})


def pressure_balance(sim, bulk: np.ndarray) -> dict:
    """The symmetric pressure acceleration's vertical parts at the bulk rows (fluid neighbours
    only: the rows are farther than h from every wall), in units of g."""
    from itsph import _core
    p = sim.params
    h, g, m = p.support, float(np.linalg.norm(p.gravity)), sim.world.mass
    x, rho, pr = np.array(sim.positions), np.array(sim.densities), np.array(sim.pressures)
    total, zeroth, norm = [], [], []
    for i in np.flatnonzero(bulk):
        xij = x[i] - x
        near = np.sum(xij * xij, axis=1) < h * h
        near[i] = False
        dw = np.asarray(_core.kernel_grad_w(xij[near], h, p.kernel))[:, 1]
        total.append(-m * np.sum((pr[i] / rho[i] ** 2 + pr[near] / rho[near] ** 2) * dw))
        zeroth.append(-2 * m * pr[i] / rho[i] ** 2 * np.sum(dw))
        norm.append(np.sum(m / rho[near] * (x[near, 1] - x[i, 1]) * dw))
    total, zeroth = np.mean(total) / g, np.mean(zeroth) / g
    return {"acceleration_g": round(total, 4), "zeroth_order_g": round(zeroth, 4),
            "gradient_part_g": round(total - zeroth, 4), "normalisation_yy": round(float(np.mean(norm)), 4)}


def run(particles: int, until: float, scheme: str, settings: dict, window: float = 1.0,
        margin_spacings: float | None = None, balance: bool = False) -> dict:
    """The pressure is averaged over the last `window` seconds, in bins `margin` from the walls,
    the floor and the surface: 2h, or margin_spacings d (for kernels of another support)."""
    import itsph
    from itsph.validation import CompressibleColumn
    scene = itsph.Scene.builtin("hydrostatic-tank", particles=particles, scheme=scheme, **settings)
    sim = itsph.Simulation(scene)
    p = sim.params
    h, g = p.support, float(np.linalg.norm(p.gravity))
    lo, hi = np.array(scene.container.lo), np.array(scene.container.hi)
    area = (hi[0] - lo[0]) * (hi[2] - lo[2])
    surface = lo[1] + sim.world.total_mass / (p.rest_density * area)
    # the model's own fluid at rest (Tait, c): it stands lower than `surface` by its compression
    column = CompressibleColumn(sim.world.total_mass / area, p.rest_density, p.speed_of_sound, p.gamma, g)
    surface_c = lo[1] + column.height
    margin = 2 * h if margin_spacings is None else margin_spacings * 2 * p.particle_radius
    edges = np.linspace(margin, surface - lo[1] - margin, 4)
    sums, refs, refs_c = np.zeros(3), np.zeros(3), np.zeros(3)
    ke, windows = [], []
    fit = np.zeros(5)  # Σ 1, Σ y, Σ y², Σ p, Σ y p over the bulk rows of the window's snapshots
    start = time.perf_counter()
    while sim.time < until - 1e-9:
        sim.advance(min(until, sim.time + 0.01))
        x, v = np.array(sim.positions), np.array(sim.velocities)
        ke.append((sim.time, 0.5 * float(np.mean(np.sum(v * v, axis=1)))))
        if sim.time > until - window - 1e-9:
            depth = surface - x[:, 1]
            away = np.all((x[:, [0, 2]] > lo[[0, 2]] + margin) & (x[:, [0, 2]] < hi[[0, 2]] - margin), axis=1)
            pr = np.array(sim.pressures)
            for k in range(3):
                sel = away & (depth >= edges[k]) & (depth < edges[k + 1])
                sums[k] += pr[sel].sum()
                refs[k] += (p.rest_density * g * depth[sel]).sum()
                refs_c[k] += column.pressure(surface_c - x[sel, 1]).sum()
            bulk = away & (depth >= edges[0]) & (depth < edges[-1])
            y, q = x[bulk, 1] - lo[1], pr[bulk]
            fit += [y.size, y.sum(), (y * y).sum(), q.sum(), (y * q).sum()]
    out = {}
    if balance:
        n, sy, syy, sp, syp = fit
        slope = (n * syp - sy * sp) / (n * syy - sy * sy)
        zero = -(sp - slope * sy) / n / slope  # y - lo where the line reaches p = 0
        out = {"slope_rho0_g": round(-slope / (p.rest_density * g), 4),
               "p_zero_above_mass_level_spacings": round((zero - (surface - lo[1])) / (2 * p.particle_radius), 3),
               "p_zero_above_compressible_level_spacings": round((zero - column.height) / (2 * p.particle_radius), 3),
               **pressure_balance(sim, bulk)}
    ke = np.array(ke)
    for a in np.arange(0, until, 0.5):
        sel = (ke[:, 0] > a) & (ke[:, 0] <= a + 0.5)
        windows.append(float(ke[sel, 1].mean()))
    return {"fluid": sim.world.fluid_count, "bins_m": edges.round(4).tolist(),
            "pressure_error": (sums / refs - 1).round(4).tolist(),
            "pressure_error_compressible": (sums / refs_c - 1).round(4).tolist(),
            "compressible_level_below_mass_level_mm": round((surface - surface_c) * 1e3, 4),
            "ke_per_particle_J_per_kg": windows,
            "corrections": int(sim.stats["boundary_corrections"]), "wall_s": time.perf_counter() - start,
            "steps": int(sim.stats["steps"]), **out}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=3000)
    ap.add_argument("--until", type=float, default=3.0)
    ap.add_argument("--options", nargs="*", default=list(OPTIONS))
    ap.add_argument("--schemes", nargs="*", default=["global", "individual"])
    ap.add_argument("--window", type=float, default=1.0, help="seconds at the end the pressure is averaged over")
    ap.add_argument("--margin-spacings", type=float, help="bins this many spacings d from walls, floor and "
                    "surface (default 2h)")
    ap.add_argument("--balance", action="store_true", help="also the bulk's pressure slope and the parts of "
                    "its pressure acceleration (module docstring)")
    ap.add_argument("--json", help="write the results here")
    a = ap.parse_args(argv)
    out = {}
    for name in a.options:
        for scheme in a.schemes:
            r = run(a.particles, a.until, scheme, OPTIONS[name], a.window, a.margin_spacings, a.balance)
            out[f"{name} / {scheme}"] = r
            print(f"{name:34s} {scheme:10s} N={r['fluid']} p/(rho0 g d)-1 = {r['pressure_error']} "
                  f"(against the compressible column: {r['pressure_error_compressible']}), "
                  f"KE per 0.5 s [J/kg] = {' '.join(f'{k:.2e}' for k in r['ke_per_particle_J_per_kg'])}, "
                  f"corrections {r['corrections']}, {r['steps']} steps, {r['wall_s']:.0f} s", flush=True)
            if a.balance:
                print(f"{'':45s} bulk: dp/dy = {r['slope_rho0_g']} rho0 g, p = 0 at "
                      f"{r['p_zero_above_mass_level_spacings']:+} d from the mass level "
                      f"({r['p_zero_above_compressible_level_spacings']:+} d from the compressible column's); "
                      f"pressure acceleration "
                      f"{r['acceleration_g']} g = {r['gradient_part_g']} (gradient, normalisation "
                      f"{r['normalisation_yy']}) {r['zeroth_order_g']:+} (zeroth order)", flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
