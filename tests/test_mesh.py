"""Bodies and obstacles from triangle meshes: mass properties against analytic values, the
winding number and distance against NumPy, fluid kept out at build, even surface sampling,
bad meshes refused, contacts of a concave body, floating, scene files and frames."""
import math

import numpy as np
import pytest

import itsph
from itsph import mesh, output, scenefile
import reference as ref

CUBE, SPHERE, BOWL, DUCK = (mesh.DATA_DIR / n for n in ("cube.obj", "sphere.obj", "bowl.obj", "duck.obj"))


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    q = np.r_[math.cos(angle / 2), math.sin(angle / 2) * axis]
    return q, mesh.quat_matrix(q)


def test_mass_properties_of_a_turned_box_and_a_sphere():
    """A box 0.2 x 0.1 x 0.3 turned and moved: volume, centre and the full inertia tensor
    R diag(m/12 (b^2 + c^2), ...) R^T exactly; the icosphere within its facets' volume deficit of
    a sphere's 4/3 pi R^3 and 2/5 m R^2. Catches a wrong divergence-theorem sum (a missing factor,
    the inertia about the origin instead of the centre of mass, a transposed rotation)."""
    v, f = mesh.read_mesh(CUBE, (0.2, 0.1, 0.3))
    _, rot = rotation((1, 2, 3), 0.7)
    shift = np.array([0.4, -1.0, 2.5])
    volume, com, inertia = mesh.mass_properties(v @ rot.T + shift, f)
    a, b, c = 0.2, 0.1, 0.3
    local = volume / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    assert volume == pytest.approx(a * b * c, rel=1e-12)
    assert np.allclose(com, shift, atol=1e-12)
    assert np.allclose(inertia, rot @ local @ rot.T, rtol=0, atol=1e-12 * np.abs(local).max())
    v, f = mesh.read_mesh(SPHERE, 0.5)
    volume, com, inertia = mesh.mass_properties(v, f)
    sphere = 4 / 3 * math.pi * 0.5**3
    assert 0.97 < volume / sphere < 1.0  # inscribed facets: a little less than the sphere
    assert np.allclose(com, 0, atol=1e-12)
    assert np.allclose(inertia, np.eye(3) * inertia[0, 0], atol=1e-6 * inertia[0, 0])
    assert 0.96 < inertia[0, 0] / (0.4 * volume * 0.5**2) < 1.0


def test_body_frame_is_the_principal_frame():
    """The duck's body frame: vertices about the centre of mass with a diagonal inertia tensor;
    the placement (position of the file's origin, orientation) gives back the file's vertices.
    Catches Bullet's diagonal inertia applied in the file's axes."""
    q, rot = rotation((0, 1, 1), 0.4)
    body = mesh.MeshBody(DUCK, scale=0.05, position=(0.3, 0.2, 0.1), orientation=tuple(q), density=400)
    _, com, inertia = mesh.mass_properties(body.vertices, body.triangles)
    assert np.allclose(com, 0, atol=1e-12)
    assert np.allclose(inertia - np.diag(np.diag(inertia)), 0, atol=1e-10 * inertia.max())
    v, _ = mesh.read_mesh(DUCK, 0.05)
    placed = v @ rot.T + np.array([0.3, 0.2, 0.1])
    assert np.allclose(body.world_vertices(body.centre_of_mass, body.body_orientation), placed, atol=1e-12)


def test_winding_number_and_distance_match_numpy():
    """The engine's generalised winding number and distance to the nearest triangle (MeshShape)
    against tests/reference.py at points inside, outside and near the concave bowl, to 1e-10;
    the winding number is 1 inside and 0 outside. Catches a wrong solid-angle sum or a
    closest-point region that misses an edge or a vertex."""
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 1, 1), particle_radius=0.01)
    scene.add_mesh_body(BOWL, scale=0.2, position=(0.5, 0.3, 0.5))
    shape = scene.setup().bodies[0].mesh
    v, f = shape.vertices, shape.triangles
    rng = np.random.default_rng(1)
    points = rng.uniform(v.min(0) - 0.03, v.max(0) + 0.03, (300, 3))
    w = np.array(shape.winding_numbers(points))
    assert np.allclose(w, ref.winding_numbers(points, v, f), rtol=0, atol=1e-10)
    assert np.all((np.abs(w) < 1e-9) | (np.abs(w - 1) < 1e-9))
    assert 0 < np.sum(w > 0.5) < len(points)
    dist = np.array(shape.distances(points))
    assert np.allclose(dist, ref.mesh_distances(points, v, f), rtol=1e-10, atol=1e-14)


def test_submerged_volume_matches_the_clipped_triangles_and_a_turned_cube():
    """mesh.submerged_volume (vectorised: the floating-body tests and studies call it some 120 times per
    sample) against tests/reference.py's triangle-by-triangle clipping on the sphere, the bowl and the
    duck, turned and cut at planes through them, to 1e-12 of the volume; and against geometry: a unit
    cube turned 45 deg about z holds below y = c the diamond's area below c times its depth, and the
    whole sphere mesh below a plane above it is its volume. Catches a cut triangle rotated out of its
    vertex order (the sign of its cone flips), a crossing interpolated from the wrong end, and the
    one-below and two-below cases swapped."""
    rng = np.random.default_rng(3)
    for path in (SPHERE, BOWL, DUCK):
        v, f = mesh.read_mesh(path)
        q = rng.normal(size=4)
        v = v @ mesh.quat_matrix(q / np.linalg.norm(q)).T
        size = np.ptp(v[:, 1])
        for level in v[:, 1].min() + size * np.array([0.13, 0.5, 0.87]):
            got, want = mesh.submerged_volume(v, f, level), ref.submerged_volume(v, f, level)
            assert abs(got - want) < 1e-12 * abs(ref.submerged_volume(v, f, v[:, 1].max() + 1)), (path.name, level)
    v, f = mesh.read_mesh(SPHERE)
    assert mesh.submerged_volume(v, f, v[:, 1].max() + 0.1) == pytest.approx(mesh.mass_properties(v, f)[0], rel=1e-12)
    v, f = mesh.read_mesh(CUBE)
    v = (v - v.mean(0)) / np.ptp(v[:, 0])  # the unit cube about the origin
    c = np.cos(np.pi / 4)
    v = v @ np.array([[c, -c, 0], [c, c, 0], [0, 0, 1]]).T
    half = np.sqrt(0.5)  # the diamond's half-diagonal
    for level in (-0.5, 0.0, 0.3):
        a = level + half
        below = a * a if a <= half else 1 - (2 * half - a) ** 2  # the diamond's area below the level
        assert mesh.submerged_volume(v, f, level) == pytest.approx(below, rel=1e-12, abs=1e-15), level


def test_fluid_inside_a_static_mesh_is_not_created():
    """A static duck in a fluid block: exactly the lattice points outside the mesh (winding
    number < 1/2) and at least r from it are fluid particles (NumPy reference). Catches a
    containment test by bounding box or convex hull, or a missing margin."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.2, 0.2, 0.2), particle_radius=0.004)
    scene.add_fluid_block((0, 0, 0), (0.2, 0.2, 0.2))
    scene.add_mesh_body(DUCK, scale=0.05, position=(0.1, 0.08, 0.1))  # static: no density
    sim = itsph.Simulation(scene)
    d, r = 0.008, 0.004
    g = (np.arange(25) + 0.5) * d
    lattice = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    body, _ = scene.meshes[0]
    v = body.world_vertices(body.centre_of_mass, body.body_orientation)
    near = np.all((lattice > v.min(0) - d) & (lattice < v.max(0) + d), axis=1)
    out = np.ones(len(lattice), bool)
    out[near] = (ref.winding_numbers(lattice[near], v, body.triangles) < 0.5) & \
        (ref.mesh_distances(lattice[near], v, body.triangles) >= r)
    got = {tuple(np.round(p / d - 0.5).astype(int)) for p in sim.positions}
    want = {tuple(np.round(p / d - 0.5).astype(int)) for p in lattice[out]}
    assert got == want
    assert sim.world.has_bullet_world and sim.bodies[0]["mass"] == 0  # static


def test_surface_sampling_is_even_and_one_layer_deep():
    """Boundary particles of the sphere and cube meshes: no two closer than POISSON_DISTANCE d (0.65),
    1.3-1.55 per d^2 of the layer's area (measured 1.39-1.45), no point of the layer (20000 random ones)
    farther than 0.75 d from a particle (measured 0.74 d at most; the holes through which fluid leaked
    into a floating sphere's layer were 0.64-0.72 d wide at 0.78 d), and all body_layer_depth r behind
    the surface (the cube's exactly on its inset faces). Catches vertex-based or clumped sampling, a
    layer with holes, and a layer at the surface or pushed through it."""
    d, depth = 0.01, 0.005
    for file, scale in ((SPHERE, 0.05), (CUBE, 0.1)):
        body = mesh.MeshBody(file, scale=scale, density=500)
        s = body.surface(d, depth)
        gap = np.sqrt(np.sort(np.sum(ref.pair_offsets(s, s) ** 2, axis=2), axis=1)[:, 1])
        assert gap.min() >= mesh.POISSON_DISTANCE * d * (1 - 1e-9)
        inset = mesh.inset_vertices(body.vertices, body.triangles, depth)
        t = inset[body.triangles]
        area = np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1).sum() / 2
        assert 1.3 < len(s) * d * d / area < 1.55, (file.name, len(s) * d * d / area)
        a, b, c = (t[:, k] for k in range(3))
        rng = np.random.default_rng(0)
        tri = rng.choice(len(t), 20000, p=np.linalg.norm(np.cross(b - a, c - a), axis=1) / (2 * area))
        r1, r2 = np.sqrt(rng.random(20000)), rng.random(20000)
        points = (1 - r1)[:, None] * a[tri] + (r1 * (1 - r2))[:, None] * b[tri] + (r1 * r2)[:, None] * c[tri]
        hole = max(np.sqrt(np.min(np.sum(ref.pair_offsets(chunk, s) ** 2, axis=2), axis=1)).max()
                   for chunk in np.array_split(points, 20))
        assert hole < 0.75 * d, (file.name, hole / d)
        dist = ref.mesh_distances(s, body.vertices, body.triangles)
        w = ref.winding_numbers(s, body.vertices, body.triangles)
        assert np.all(w > 0.5)
        tol = 1e-9 if file == CUBE else 0.05 * depth  # the sphere's facets bend between vertices
        assert np.all(np.abs(dist - depth) < tol), (file.name, dist.min(), dist.max())


def write_obj(path, v, f):
    path.write_text("".join(f"v {x} {y} {z}\n" for x, y, z in v) + "".join(f"f {a + 1} {b + 1} {c + 1}\n"
                                                                         for a, b, c in f))
    return path


@pytest.mark.parametrize("kind", ["missing", "open", "degenerate", "self-intersecting", "zero volume",
                                  "inconsistent"])
def test_bad_meshes_are_refused_naming_the_file(tmp_path, kind):
    """Each bad mesh gives a ValueError naming the file and what is wrong with it, from the Python
    API and from a scene file. Catches a mesh accepted into Bullet and the fluid build that has no
    inside (open, flat) or a wrong one (crossing, flipped triangles)."""
    v, f = mesh.read_mesh(CUBE)
    path = tmp_path / f"{kind.replace(' ', '_')}.obj"
    if kind == "open":
        write_obj(path, v, f[1:])
    elif kind == "degenerate":
        write_obj(path, v, np.vstack([f, [[0, 0, 1]]]))
    elif kind == "self-intersecting":
        write_obj(path, np.vstack([v, v + (0.3, 0.2, 0.1)]), np.vstack([f, f + len(v)]))
    elif kind == "zero volume":
        flat = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]])
        write_obj(path, flat, np.array([[0, 1, 2], [1, 3, 2], [0, 2, 3], [0, 3, 1]]))
    elif kind == "inconsistent":
        write_obj(path, v, np.vstack([f[:1, ::-1], f[1:]]))
    words = {"missing": "does not exist", "open": "open", "degenerate": "degenerate",
             "self-intersecting": "self-intersecting", "zero volume": "zero volume",
             "inconsistent": "not consistently oriented"}[kind]
    scene = itsph.Scene.box_tank((0, 0, 0), (1, 1, 1), particle_radius=0.02)
    with pytest.raises(ValueError, match=words) as err:
        scene.add_mesh_body(path, density=500, scale=0.1, position=(0.5, 0.5, 0.5))
    assert path.name in str(err.value) and "bodies[0]" in str(err.value)
    data = {"particle_radius": 0.02, "container": {"lo": [0, 0, 0], "hi": [1, 1, 1]},
            "bodies": [{"mesh": path.name, "scale": 0.1, "position": [0.5, 0.5, 0.5], "density": 500}]}
    with pytest.raises(ValueError, match=words):
        scenefile.scene_from_dict(data, base_dir=tmp_path)
    assert scene.bodies == []


def drop(decomposition, extra_body=None):
    """A bowl of 700 kg/m^3 (0.2 m wide) dropped tilted onto the floor, no fluid; optionally a
    small cube dropped into it."""
    scene = itsph.Scene.box_tank((0, 0, 0), (0.6, 0.6, 0.6), particle_radius=0.01)
    q, _ = rotation((1, 0, 0.3), 0.3)
    scene.add_mesh_body(BOWL, density=700, scale=0.1, position=(0.3, 0.1, 0.3), orientation=tuple(q),
                        decomposition=decomposition)
    if extra_body:
        scene.add_body((0.03, 0.03, 0.03), 500, (0.3, 0.26, 0.3))
    sim = itsph.Simulation(scene)
    sim.advance(1.5)
    return scene, sim


def test_a_bowl_comes_to_rest_on_its_base_and_holds_what_falls_in():
    """Bullet alone: the bowl (CoACD's convex pieces as a compound) dropped tilted comes to rest
    upright on its foot (its axis within 2 degrees of vertical, the foot on the floor); a small
    cube dropped into it comes to rest on the bowl's inner floor (0.02 m above the ground), not on
    the convex hull's lid at the rim (0.06 m), where it rests when the bowl's shape is its hull
    (measured here too). Catches a concave body given its convex hull, a centre of mass or inertia
    in the wrong frame (the bowl would not right itself)."""
    scene, sim = drop("auto", extra_body=True)
    body, _ = scene.meshes[0]
    assert len(body.pieces) > 10
    b, cube = sim.bodies
    axis = mesh.quat_matrix(b["orientation"]) @ body.axes.T @ [0, 1, 0]  # the file's y axis, now
    lowest = body.world_vertices(b["position"], b["orientation"])[:, 1].min()
    inner_floor, rim = 0.02, 0.06
    print(f"bowl: axis tilt {math.degrees(math.acos(min(1, axis[1] / np.linalg.norm(axis)))):.2f} deg, lowest point "
          f"{lowest:.4f} m; cube on top of the bowl's floor at {cube['position'][1] - 0.015:.4f} m (CoACD)")
    assert axis[1] / np.linalg.norm(axis) > math.cos(math.radians(2))
    assert abs(lowest) < 2e-3 and np.linalg.norm(b["velocity"]) < 0.02
    assert cube["position"][1] - 0.015 < inner_floor + 0.005
    assert np.hypot(*(np.subtract(cube["position"], b["position"])[[0, 2]])) < 0.05  # inside the rim
    _, hull = drop("hull", extra_body=True)
    bowl, c = hull.bodies
    off_axis = np.hypot(*(np.subtract(c["position"], bowl["position"])[[0, 2]]))
    print(f"with the convex hull: the cube's bottom at {c['position'][1] - 0.015:.4f} m, {off_axis:.3f} m off the "
          "bowl's axis")
    assert c["position"][1] - 0.015 > rim - 0.005 or off_axis > 0.1  # on the lid, or beside the bowl


def test_scene_file_round_trip_copies_the_mesh_and_writes_its_triangles(tmp_path):
    """A scene file with a mesh body (path relative to the file) reads back to the same body; a run
    copies the mesh into its folder and writes the body per frame as its triangles at its pose.
    Catches a path resolved against the working directory, a lost scale or orientation, and body
    frames written as bounding boxes."""
    import meshio
    import shutil
    shutil.copy(DUCK, tmp_path / "duck.obj")
    q, rot = rotation((0, 0, 1), 0.2)
    scene = itsph.Scene.box_tank((0, 0, 0), (0.4, 0.4, 0.4), particle_radius=0.01)
    scene.add_mesh_body(tmp_path / "duck.obj", density=400, scale=0.05, position=(0.2, 0.2, 0.2),
                        orientation=tuple(q))
    scenefile.write_scene(tmp_path / "s.toml", scene)
    assert 'mesh = "duck.obj"' in (tmp_path / "s.toml").read_text()
    again, _ = scenefile.read_scene(tmp_path / "s.toml")
    b0, b1 = scene.setup().bodies[0], again.setup().bodies[0]
    assert np.allclose(b0.position, b1.position) and np.allclose(b0.orientation, b1.orientation)
    assert b0.mass == pytest.approx(b1.mass, rel=1e-12)
    sim = itsph.Simulation(again)
    writer = output.FrameWriter(tmp_path / "run", sim)
    writer.write_frame()  # at t = 0: the pose as placed
    assert (tmp_path / "run" / "meshes" / "0_duck.obj").is_file()
    m = meshio.read(tmp_path / "run" / "bodies_00000.vtu")
    v, _ = mesh.read_mesh(DUCK, 0.05)
    assert m.cells[0].type == "triangle" and len(m.cells[0].data) == len(again.meshes[0][0].triangles)
    assert np.allclose(m.points, v @ rot.T + [0.2, 0.2, 0.2], atol=1e-12)


def test_sphere_mesh_floats_at_its_archimedes_draft():
    """A sphere mesh of 500 kg/m^3, 10 spacings across, released with its centre at the surface of a
    tank 1.6 diameters wide: its submerged volume over 0.1-0.25 s within 3% of rho_b / rho0 of its
    volume, the water level from mass conservation (bench/mesh/floating_sphere.py; measured +1.39%,
    +1.00% with the old 0.78 d layer). The guard's corrections are printed, not asserted: none since
    the layer is sampled at 0.65 d (72 at 0.78 d; bench/mesh/REPORT.md, the layer leak).
    Catches a wrong mass or volume of the mesh, boundary particles at the surface (the body would
    displace a layer r too little), and wrong forces on an unevenly sampled body (Eqs. 12-14)."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench" / "mesh"))
    from floating_sphere import floating_sphere, submerged_fraction

    scene, width = floating_sphere(10, 500.0, width=1.6, depth=0.8)
    sim = itsph.Simulation(scene)
    frac = submerged_fraction(sim, width, 0.25, every=0.025, after=0.1)
    print(f"sphere mesh, rho_b = 500, 10 spacings: submerged fraction {frac:.4f} ({100 * (frac / 0.5 - 1):+.2f}%), "
          f"{sim.world.fluid_count} fluid particles, corrections {sim.stats['boundary_corrections']}")
    assert abs(frac / 0.5 - 1) < 0.03


@pytest.mark.parametrize("density", [300.0, 900.0])
def test_sphere_meshes_of_300_and_900_come_to_rest_at_their_archimedes_draft(density):
    """A sphere mesh of 300 or 900 kg/m^3, 10 spacings across, released at its draft (a cap of rho_b / rho0
    of its volume below the surface) in a tank 1.6 diameters wide and 1 deep: the heave the release
    excites decays (the fraction's spread over (0.25, 0.4] s less than half that over the first 0.25 s) and
    the submerged volume's mean over (0.25, 0.4] s is within 3% of rho_b / rho0 of the volume, the water
    level from mass conservation (bench/mesh/floating_rest.py; measured +0.82% and +1.08%, spreads 0.0058
    and 0.0031 against 0.0190 and 0.0265; to 0.8 s: -0.83% and +0.23%, bench/mesh/REPORT.md). Catches
    a layer through which fluid leaks (the body then sinks deeper, 6% at 500 kg/m^3 with the old 0.78 d
    sampling), a buoyancy off for a small or a deep cap (the boundary particles at the surface instead of
    r behind it, wrong Akinci volumes of a curved layer), and a body that never settles."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "bench" / "mesh"))
    from floating_rest import fraction_series

    t, frac, corrections, n = fraction_series(density, 0.4, width=1.6, depth=1.0)
    early, late = frac[t <= 0.25 + 1e-9], frac[t > 0.25 + 1e-9]
    expected = density / 1000
    print(f"sphere mesh, rho_b = {density:g}: fractions {np.round(frac, 4)}; mean over (0.25, 0.4] s "
          f"{np.mean(late):.4f} ({100 * (np.mean(late) / expected - 1):+.2f}%), spread {np.ptp(late):.4f} against "
          f"{np.ptp(early):.4f}; {n} fluid particles, corrections {corrections}")
    assert np.ptp(late) < 0.5 * np.ptp(early)
    assert abs(np.mean(late) / expected - 1) < 0.03


def test_cube_mesh_moves_as_the_box_primitive():
    """A cube mesh and the box primitive (500 kg/m^3, 8 spacings, released with their bottom 0.3 of
    their side below the surface) in the same small tank: their masses agree exactly and their heights
    within r at every 0.025 s over 0.15 s while they sink by 1.5 r (measured: the mesh cube 0.46 r
    deeper at 0.15 s, 0.54 r with the old 0.78 d layer; its Poisson-disk layer is not the box's
    lattice, and the fluid is cut at r
    around its rounded edges). Catches a mesh body given another mass or volume, or its layer at
    the surface (2r more buoyancy per face) instead of r behind it."""
    side, d = 0.08, 0.01
    w, h = 13 * d, 6 * d
    heights = []
    for as_mesh in (False, True):
        scene = itsph.Scene.box_tank((0, 0, 0), (w, h + 0.1, w), particle_radius=d / 2, scheme="global")
        scene.add_fluid_block((0, 0, 0), (w, h, w))
        scene.auto_speed_of_sound()
        centre = (w / 2, h + side / 2 - 0.3 * side, w / 2)
        if as_mesh:
            scene.add_mesh_body(CUBE, density=500, scale=side, position=centre)
        else:
            scene.add_body((side,) * 3, 500, centre)
        sim = itsph.Simulation(scene)
        ys = []
        for _ in range(6):
            sim.advance(sim.time + 0.025)
            ys.append(sim.bodies[0]["position"][1])
        heights.append((np.array(ys), sim.bodies[0]["mass"]))
    (box, m_box), (cube, m_cube) = heights
    print("box", np.round(box, 5), "mesh", np.round(cube, 5), "max diff / r", np.abs(box - cube).max() / (d / 2))
    assert m_cube == pytest.approx(m_box, rel=1e-12)
    assert np.abs(box - cube).max() < d / 2
    assert box[0] - box[-1] > 1.5 * d / 2  # it sank: the comparison saw motion


def test_mesh_scene_continues_bit_exactly_from_a_checkpoint(tmp_path):
    """The built-in sphere-drop scene saved after 0.01 s and restored continues to the same state
    bit for bit (the mesh read again from the scene in the checkpoint, sampled again into the same
    boundary particles). Catches a sampling that is not reproducible, or a mesh body lost from the
    checkpoint's scene."""
    sim = itsph.Simulation(itsph.Scene.builtin("sphere-drop", particles=800))
    sim.advance(0.01)
    sim.save_checkpoint(tmp_path / "ck.npz")
    again = itsph.Simulation.from_checkpoint(tmp_path / "ck.npz")
    assert 0 in again.scene.meshes
    sim.advance(0.02)
    again.advance(0.02)
    assert np.array_equal(sim.positions, again.positions)
    assert sim.bodies[0]["position"] == again.bodies[0]["position"]


def bowl_inner_radius(y):
    """Radius of bowl.obj's inner wall at height y (file frame, unscaled; scripts/make_meshes.py)."""
    return 0.45 + 0.4 * np.sin(np.arccos(np.clip((0.6 - y) / 0.4, -1, 1)))


def in_bowl_cavity(x_file):
    """Points (file frame of bowl.obj, unscaled) in the bowl's hollow: above its inner floor (y = 0.2), below
    its rim (0.6) and inside its inner wall."""
    y, radius = x_file[:, 1], np.hypot(x_file[:, 0], x_file[:, 2])
    return (y > 0.2) & (y < 0.6) & (radius < bowl_inner_radius(y))


def bowl_pool_level(volume):
    """Height (file frame, unscaled) up to which `volume` (unscaled units) fills the bowl's hollow from its floor."""
    y = np.linspace(0.2, 0.6, 4001)
    filled = np.concatenate([[0], np.cumsum(np.pi * bowl_inner_radius((y[1:] + y[:-1]) / 2) ** 2 * np.diff(y))])
    return float(np.interp(volume, filled, y))


def test_a_bowl_on_the_floor_holds_water_poured_into_it():
    """A bowl mesh (700 kg/m^3, 0.2 m wide, CoACD's pieces) standing on the floor as a dynamic body, and a
    block of 256 fluid particles released 2 cm above its rim: after the splash (0.3 s) and at 0.8 s nearly
    all of the fluid is in the bowl's hollow (analytic profile; measured 248 and 249 of 256), what was in at
    0.3 s is still in (3 left), no fluid particle is past the middle of the bowl's wall (winding number and
    distance, NumPy reference; those in the material are on the guard's pieces, at most 1.30 r below the
    surface, the layer being r), and the bowl stands upright on its base under the water's weight. Dynamic rather than a
    static obstacle: the water then loads the body through Eqs. 12-14, and standing upright is a claim.
    The water pools: 90% of it below the level its volume fills the hollow to, + d (the profile's volume).
    Catches a guard at the convex hull (it holds the water on the hull's faces, the lid across the rim,
    instead of letting it pool), one that lets fluid through the thin wall or between CoACD's pieces, and
    a bowl that tips under the water (wrong inertia frame)."""
    d, w, scale = 0.01, 0.3, 0.1
    scene = itsph.Scene.box_tank((0, 0, 0), (w, 0.25, w), particle_radius=d / 2, scheme="global")
    scene.add_fluid_block((w / 2 - 0.04, 0.08, w / 2 - 0.04), (w / 2 + 0.04, 0.12, w / 2 + 0.04))
    scene.auto_speed_of_sound()
    scene.add_mesh_body(BOWL, density=700, scale=scale, position=(w / 2, 0.0005, w / 2))
    sim = itsph.Simulation(scene)
    body, _ = scene.meshes[0]
    n = sim.world.fluid_count

    def observe():
        b = sim.bodies[0]
        x = sim.positions
        x_file = (((x - b["position"]) @ mesh.quat_matrix(b["orientation"])) @ body.axes.T + body.com) / scale
        v = body.world_vertices(b["position"], b["orientation"])
        near = np.flatnonzero(np.all((x > v.min(0) - d) & (x < v.max(0) + d), axis=1))
        inside = near[ref.winding_numbers(x[near], v, body.triangles) > 0.5]
        depth = ref.mesh_distances(x[inside], v, body.triangles)
        axis = mesh.quat_matrix(b["orientation"]) @ body.axes.T @ [0, 1, 0]  # the file's y axis, now
        hollow = in_bowl_cavity(x_file)
        return (set(sim.ids[hollow].tolist()), depth, axis[1] / np.linalg.norm(axis), v[:, 1].min(),
                np.mean(x_file[hollow, 1] < bowl_pool_level(hollow.sum() * (d / scale) ** 3) + d / scale))

    sim.advance(0.3)
    held, depth, _, _, _ = observe()
    sim.advance(0.8)
    still, depth_end, up, lowest, pooled = observe()
    deepest = max(depth.max(initial=0), depth_end.max(initial=0)) / (d / 2)
    print(f"bowl: {len(held)}/{n} in the hollow at 0.3 s, {len(still)} at 0.8 s ({len(held - still)} of those left); "
          f"{len(depth_end)} in the material, the deepest {deepest:.3f} r below the surface; tilt "
          f"{math.degrees(math.acos(min(1, up))):.2f} deg, lowest point {lowest:.4f} m; {100 * pooled:.0f}% of the "
          f"hollow's fluid below the level its volume fills the hollow to (+ d); corrections "
          f"{sim.stats['boundary_corrections']}")
    assert len(held) > 0.9 * n and len(still) > 0.9 * n
    assert len(held - still) < 0.03 * n
    assert pooled > 0.9  # a pool on the bowl's floor
    assert deepest < 1.5  # none past the middle of the wall (0.15 x 0.1 m = 3 r thick); measured 1.30 r
    assert up > math.cos(math.radians(2)) and abs(lowest) < 2e-3
