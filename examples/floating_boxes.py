"""A tank built in Python: water, an obstacle, two boxes dropped in, and probes that measure.

    python examples/floating_boxes.py                  # particle radius 7.5 mm, 1 s
    python examples/floating_boxes.py --radius 0.005 --until 2

Prints the probes' readings as the run goes and, at the end, where each box came to rest:
a box of density rho_b floats with about rho_b / rho_0 of its height under water (Archimedes).
"""
import argparse

import itsph


def build(radius: float) -> itsph.Scene:
    scene = itsph.Scene.box_tank((0, 0, 0), (0.6, 0.4, 0.3), particle_radius=radius)
    scene.add_fluid_block((0, 0, 0), (0.6, 0.15, 0.3))            # 15 cm of water
    scene.add_obstacle((0.45, 0, 0), (0.5, 0.05, 0.3))            # a sill on the floor
    scene.add_body(size=(0.08, 0.08, 0.08), density=500, position=(0.15, 0.25, 0.15))
    scene.add_body(size=(0.08, 0.08, 0.08), density=800, position=(0.3, 0.3, 0.15), angular_velocity=(0, 0, 2))
    scene.add_probe("height", "level", position=(0.05, 0, 0.05))    # water level [m]
    scene.add_probe("pressure", "floor", position=(0.3, 0, 0.05), normal=(0, 1, 0))  # pressure on the floor [Pa]
    scene.auto_speed_of_sound()                                    # c = 10 sqrt(2 g H)
    return scene


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--radius", type=float, default=0.0075, help="particle radius [m]")
    parser.add_argument("--until", type=float, default=1.0, help="simulated time [s]")
    parser.add_argument("--scheme", default="global", choices=["constant", "global", "individual", "individual-binned"])
    args = parser.parse_args(argv)

    sim = itsph.Simulation(build(args.radius), scheme=args.scheme)
    print(sim)
    sim.advance(args.until, every=args.until / 4,
                callback=lambda s: print(f"t = {s.time:.2f} s  " + "  ".join(f"{k} = {v:.4g}"
                                                                              for k, v in s.sample_probes().items())))
    for k, body in enumerate(sim.bodies):
        x, y, z = body["position"]
        print(f"box {k}: centre at ({x:.3f}, {y:.3f}, {z:.3f}) m, speed "
              f"{sum(v * v for v in body['velocity']) ** 0.5:.3f} m/s")
    history = sim.body_history(body=0)                             # every step: columns itsph.BODY_COLUMNS
    print(f"box 0 moved through {len(history)} steps; its lowest centre was y = {history[:, 4].min():.3f} m")


if __name__ == "__main__":
    main()
