"""Where the fluid's lift on a floating cube comes from: the vertical force on its boundary particles,
face by face, averaged over every step of 1.5-2 s (bench/rigid/REPORT.md).

    python bench/rigid/faces.py RHO_B N     # e.g. 500 8; tank 2.5 x 1.25 sides, global stepping
"""
import sys

import numpy as np

import itsph
from itsph.validation import FLOATING_BOX_SIDE as SIDE, floating_box
rho_b = float(sys.argv[1]); N = int(sys.argv[2])
scene, w, h = floating_box(N, rho_b, "global", 2.5, 1.25)
sim = itsph.Simulation(scene)
sim.advance(1.5)
W = sim.world
dyn = np.array(W.boundary_body) >= 0
half = SIDE / 2 - W.params.body_layer_depth * W.params.particle_radius
acc = {}; total = 0.0; n = 0; levels = []; bottoms = []; dts = []
while sim.time < 2.0:
    sim.step()
    dt = W.last_report["dt"]  # a time average: every step weighted by its length
    b = sim.bodies[0]; c = np.array(b["position"]); q = np.array(b["orientation"]); wq, u = q[0], q[1:]
    rel0 = np.array(W.boundary_positions)[dyn] - c
    rel = rel0 + 2 * np.cross(-u, np.cross(-u, rel0) + wq * rel0)
    F = np.array(W.boundary_forces)
    tol = 1e-4
    on = [np.abs(np.abs(rel[:, a]) - half) < tol for a in range(3)]
    masks = {"bottom face": on[1] & (rel[:, 1] < 0) & ~on[0] & ~on[2],
             "bottom edges": on[1] & (rel[:, 1] < 0) & (on[0] | on[2]),
             "sides": (on[0] | on[2]) & ~on[1],
             "top (face+edges)": on[1] & (rel[:, 1] > 0)}
    for k, m in masks.items():
        acc[k] = acc.get(k, 0.0) + F[m, 1].sum() * dt
    total += F[:, 1].sum() * dt; dts.append(dt)
    if len(dts) % 50 == 0:
        levels.append(np.mean(list(sim.sample_probes().values()))); bottoms.append(c[1] - SIDE / 2)
T = sum(dts)
weight = rho_b * SIDE**3 * 9.81
draft = np.mean(levels) - np.mean(bottoms)
print(f"rho_b {rho_b:.0f} N {N}: probe draft/side {draft/SIDE:.4f} (expected {rho_b/1000:.3f}); mean Fy {total/T:.4f} N, weight {weight:.4f} N, rho0 g s^2 draft {1000*9.81*SIDE**2*draft:.4f} N")
for k, v in acc.items():
    print(f"   {k:18s} {v/T:8.4f} N = {100*v/T/weight:6.1f}% of the weight")
