"""Scene checks at build time (cpp/scenes/scene_setup.cpp, build_scene): every overlap of
solids is a ValueError naming both objects, with bodies in their orientation (separating
axes of two boxes); solids that only touch are accepted, and fluid blocks may overlap
solids (their particles there are dropped). The oracle for the oriented cases is a
sampling of the two boxes, independent of the engine's separating-axis test."""
import math
import re

import numpy as np
import pytest

import itsph
from itsph import _core


def build(scene):
    """The engine's World for the scene (build_scene runs in its constructor)."""
    return _core.World(scene.params, scene.setup())


def tank(hi=(1.0, 1.0, 1.0), open_top=True):
    return itsph.Scene.box_tank((0, 0, 0), hi, particle_radius=0.02, open_top=open_top)


def about_z(angle):
    """The unit quaternion (w, x, y, z) of a rotation by `angle` about z."""
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))


def rotation(q):
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def sampled_overlap(size, position, q, lo, hi, n=41):
    """Whether a lattice of n^3 points of the body box falls inside the obstacle [lo, hi], or
    one of the obstacle's inside the body: the oracle of the oriented cases."""
    g = np.linspace(-0.5, 0.5, n)
    unit = np.stack(np.meshgrid(g, g, g), -1).reshape(-1, 3)
    r = rotation(q)
    lo, hi = np.asarray(lo), np.asarray(hi)
    body_points = np.asarray(position) + (unit * size) @ r.T
    obstacle_points = (lo + hi) / 2 + unit * (hi - lo)
    body_in = np.all((body_points > lo) & (body_points < hi), axis=1).any()
    obstacle_in = np.all(np.abs((obstacle_points - position) @ r) < np.asarray(size) / 2, axis=1).any()
    return bool(body_in or obstacle_in)


# --- each overlap kind is rejected, naming both objects -------------------------------

def test_body_overlapping_an_obstacle_is_rejected():
    """The new user's case (issue 13): a box dropped into the SPHERIC obstacle was accepted and
    the run blew up at t = 0.027 s. Catches build_scene without a body-obstacle check."""
    scene = itsph.Scene.builtin("dam-break-obstacle", particles=2000)
    o = scene.obstacles[0]
    centre = [(a + b) / 2 for a, b in zip(o.lo, o.hi)]
    scene.add_body((0.1, 0.1, 0.1), 500, (centre[0], o.hi[1], centre[2]))  # its lower half in the obstacle
    lo, hi = [f"{v:.9g}" for v in o.lo], [f"{v:.9g}" for v in o.hi]
    with pytest.raises(ValueError, match=r"^bodies\[0\] overlaps obstacles\[0\] by 0\.05 m: bodies\[0\] = box of size "
                                         r"\(0\.1, 0\.1, 0\.1\) at .*, obstacles\[0\] = " +
                                         re.escape(f"[({', '.join(lo)}), ({', '.join(hi)})]") + r"; solids must not overlap"):
        build(scene)


def test_bodies_overlapping_each_other_are_rejected():
    """Catches a check of bodies against obstacles only."""
    scene = tank()
    scene.add_body((0.2, 0.2, 0.2), 500, (0.3, 0.5, 0.5))
    scene.add_body((0.2, 0.2, 0.2), 500, (0.45, 0.55, 0.5))  # 5 cm into the first along x
    with pytest.raises(ValueError, match=r"^bodies\[1\] overlaps bodies\[0\] by 0\.05 m: bodies\[1\] = box of size "
                                         r"\(0\.2, 0\.2, 0\.2\) at \(0\.45, 0\.55, 0\.5\).*bodies\[0\] = box of size "
                                         r"\(0\.2, 0\.2, 0\.2\) at \(0\.3, 0\.5, 0\.5\)"):
        build(scene)


@pytest.mark.parametrize("position,open_top,face", [
    ((0.95, 0.5, 0.5), True, "x = 1"),      # through the wall x = 1
    ((0.5, 0.08, 0.5), True, "y = 0"),      # through the floor
    ((0.5, 0.5, 0.02), True, "z = 0"),      # through the wall z = 0
    ((0.5, 0.95, 0.5), False, "y = 1"),     # through the lid of a closed tank
], ids=["wall", "floor", "back-wall", "lid"])
def test_body_poking_out_of_the_container_is_rejected(position, open_top, face):
    """A body whose centre is inside the container but which reaches through a wall. Catches
    a check of the body's centre alone (the check that was there before)."""
    scene = tank(open_top=open_top)
    scene.add_body((0.2, 0.2, 0.2), 500, position)
    with pytest.raises(ValueError, match=r"^bodies\[0\] = box of size \(0\.2, 0\.2, 0\.2\) at .* pokes [0-9.e-]+ m out of "
                                         r"the container \[\(0, 0, 0\), \(1, 1, 1\)\] through its face " + face):
        build(scene)


def test_rotated_body_poking_through_the_floor_is_rejected():
    """A cube turned 45 degrees about z reaches √2/2 of its edge below its centre: at a
    height of half its edge it pokes through the floor. Catches a containment check that
    ignores the orientation."""
    scene = tank()
    scene.add_body((0.2, 0.2, 0.2), 500, (0.5, 0.1, 0.5), orientation=about_z(math.pi / 4))
    with pytest.raises(ValueError, match=r"^bodies\[0\] .* pokes 0\.0414213\d* m out of the container .* face y = 0"):
        build(scene)


def test_obstacle_poking_out_of_the_container_is_rejected():
    """An obstacle through a wall would let the non-penetration guard push fluid out of it
    beyond the wall. Catches obstacles left unchecked against the container."""
    scene = tank()
    scene.add_obstacle((0.9, 0, 0.4), (1.1, 0.2, 0.6))
    with pytest.raises(ValueError, match=r"^obstacles\[0\] = \[\(0\.9, 0, 0\.4\), \(1\.1, 0\.2, 0\.6\)\] pokes 0\.1 m out "
                                         r"of the container \[\(0, 0, 0\), \(1, 1, 1\)\] through its face x = 1"):
        build(scene)


def test_obstacles_overlapping_each_other_are_rejected():
    """The guard could push a particle out of one into the other. Catches obstacles not
    checked against each other."""
    scene = tank()
    scene.add_obstacle((0.1, 0, 0.1), (0.4, 0.2, 0.4)).add_obstacle((0.3, 0, 0.3), (0.6, 0.1, 0.6))
    with pytest.raises(ValueError, match=r"^obstacles\[1\] overlaps obstacles\[0\] by 0\.1 m: obstacles\[1\] = "
                                         r"\[\(0\.3, 0, 0\.3\), \(0\.6, 0\.1, 0\.6\)\], obstacles\[0\] = "
                                         r"\[\(0\.1, 0, 0\.1\), \(0\.4, 0\.2, 0\.4\)\]"):
        build(scene)


def test_fluid_blocks_overlapping_each_other_are_rejected():
    """Their particles would coincide (twice the density there). Catches fluid blocks not
    checked against each other."""
    scene = tank()
    scene.add_fluid_block((0, 0, 0), (0.2, 0.2, 0.2)).add_fluid_block((0.1, 0, 0), (0.3, 0.2, 0.2))
    with pytest.raises(ValueError, match=r"^fluid_blocks\[1\] overlaps fluid_blocks\[0\] by 0\.1 m: .*their particles "
                                         r"would coincide"):
        build(scene)


# --- what is accepted ------------------------------------------------------------------

def test_touching_solids_are_accepted():
    """Faces in contact, with coordinates that are not exact in binary (0.161 + 0.025): a body
    on an obstacle, on the floor, against a wall, on another body; a 45-degree cube on its
    edge on the floor; obstacles touching each other, the floor and two walls; fluid blocks
    side by side; a body sticking out above the open top. Catches a comparison without
    tolerance (the body on the obstacle overlaps it by 1.4e-17 m in double precision) and the
    open top treated as a wall."""
    scene = tank((1.0, 0.5, 0.6))
    scene.add_obstacle((0.0, 0.0, 0.0), (0.3, 0.161, 0.6))             # floor and three walls
    scene.add_obstacle((0.3, 0.0, 0.2), (0.5, 0.1, 0.4))               # beside the first
    # on the first obstacle: rounding puts it 1.4e-17 m into the obstacle
    scene.add_body((0.05, 0.05, 0.05), 500, (0.1, 0.161 + 0.025, 0.3))
    scene.add_body((0.05, 0.05, 0.05), 500, (0.1, 0.161 + 0.025 + 0.05, 0.3))  # on that body
    scene.add_body((0.1, 0.1, 0.1), 500, (0.95, 0.05, 0.05))           # in a corner
    side = 0.1
    scene.add_body((side, side, side), 500, (0.7, side * math.sqrt(0.5), 0.5), orientation=about_z(math.pi / 4))
    scene.add_body((0.2, 0.3, 0.2), 500, (0.6, 0.45, 0.15))          # 0.1 m above the open top
    scene.add_fluid_block((0.5, 0, 0), (0.8, 0.1, 0.2)).add_fluid_block((0.8, 0, 0), (1.0, 0.1, 0.2))
    build(scene)


def test_fluid_blocks_may_overlap_solids():
    """Documented behaviour: the fluid particles inside (or within r of) a solid are dropped,
    not an error. Catches the fluid-block check applied to solids."""
    scene = tank((0.4, 0.4, 0.4))
    scene.add_fluid_block((0, 0, 0), (0.4, 0.2, 0.4))
    full = build(scene).fluid_count
    scene.add_obstacle((0.1, 0, 0.1), (0.2, 0.1, 0.2)).add_body((0.08, 0.08, 0.08), 500, (0.3, 0.1, 0.3))
    assert build(scene).fluid_count < full


def test_builtin_scenes_are_accepted():
    """Catches a check that rejects a scene the command line ships."""
    for name in itsph.builtin_scene_names():
        build(itsph.Scene.builtin(name, particles=1000))


# --- the orientation decides ---------------------------------------------------------------

OBSTACLE = ((0.42, 0.0, 0.4), (0.6, 0.3, 0.6))
PLANK = (0.4, 0.04, 0.1)


def test_rotated_plank_clears_the_obstacle_only_because_of_its_rotation():
    """A plank whose right end, level, would dip 1 cm into the obstacle top; tilted 30 degrees
    up it clears it, though its bounding box still overlaps the obstacle. Catches the
    rotation ignored and a test of the rotated body's bounding box."""
    centre = (0.3, 0.31, 0.5)
    tilted = about_z(math.radians(30))
    assert sampled_overlap(PLANK, centre, (1, 0, 0, 0), *OBSTACLE)
    assert not sampled_overlap(PLANK, centre, tilted, *OBSTACLE)
    scene = tank().add_obstacle(*OBSTACLE).add_body(PLANK, 500, centre, orientation=tilted)
    build(scene)
    scene.bodies[0].orientation = (1.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match=r"^bodies\[0\] overlaps obstacles\[0\] by 0\.01 m"):
        build(scene)


def test_rotated_plank_overlaps_the_obstacle_only_because_of_its_rotation():
    """The plank 1 cm above the obstacle top, level, is accepted; tilted 30 degrees down its
    right end is in the obstacle. Catches the rotation ignored."""
    centre = (0.3, 0.33, 0.5)
    tilted = about_z(math.radians(-30))
    assert not sampled_overlap(PLANK, centre, (1, 0, 0, 0), *OBSTACLE)
    assert sampled_overlap(PLANK, centre, tilted, *OBSTACLE)
    scene = tank().add_obstacle(*OBSTACLE).add_body(PLANK, 500, centre)
    build(scene)
    scene.bodies[0].orientation = tilted
    with pytest.raises(ValueError, match=r"^bodies\[0\] overlaps obstacles\[0\]"):
        build(scene)


def test_only_an_edge_edge_axis_separates():
    """A cube in a general orientation off an edge of a cubic obstacle, found by search: the
    projections on all six face normals overlap (by 14 mm or more) and only the cross
    product of an edge of each separates them (by 12 mm). Catches a separating-axis test with
    the face normals only; moved 3 cm closer along the diagonal it overlaps."""
    q = tuple(np.array([0.708, -0.265, 0.555, -0.347]) / np.linalg.norm([0.708, -0.265, 0.555, -0.347]))
    lo, hi = (0.3, 0.3, 0.3), (0.5, 0.5, 0.5)
    apart, closer = (0.527, 0.549, 0.549), (0.497, 0.519, 0.519)
    assert not sampled_overlap((0.1, 0.1, 0.1), apart, q, lo, hi)
    assert sampled_overlap((0.1, 0.1, 0.1), closer, q, lo, hi)
    scene = tank().add_obstacle(lo, hi).add_body((0.1, 0.1, 0.1), 500, apart, orientation=q)
    build(scene)
    scene.bodies[0].position = closer
    with pytest.raises(ValueError, match=r"^bodies\[0\] overlaps obstacles\[0\]"):
        build(scene)


def test_scene_file_bodies_are_judged_by_the_exact_check():
    """Two cubes of 0.1 m stacked 0.11 m apart: their bounding spheres (radius 0.087 m) overlap,
    their boxes do not. The scene-file reader used to refuse them on the spheres; now it runs
    the engine's exact check (_core.check_scene), which refuses the same file with the cubes
    0.09 m apart at read time, naming both. Catches a reader stricter than the engine, and
    overlapping bodies let through."""
    def data(gap):
        body = lambda y: {"size": [0.1, 0.1, 0.1], "density": 500, "position": [0.5, y, 0.5]}  # noqa: E731
        return {"particle_radius": 0.02, "container": {"lo": [0, 0, 0], "hi": [1, 1, 1]},
                "fluid_blocks": [{"lo": [0, 0, 0], "hi": [1, 0.2, 1]}], "bodies": [body(0.5), body(0.5 + gap)]}

    scene, _ = itsph.scenefile.scene_from_dict(data(0.11))
    build(scene)  # accepted
    with pytest.raises(ValueError, match=r"bodies\[1\] overlaps bodies\[0\] by 0\.01 m"):
        itsph.scenefile.scene_from_dict(data(0.09))
