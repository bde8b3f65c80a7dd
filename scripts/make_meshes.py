"""Generate the meshes of the built-in mesh scenes into python/itsph/data/meshes/ (OBJ).

    python scripts/make_meshes.py

- sphere.obj: an icosphere of radius 1 (3 subdivisions, 1280 triangles);
- bowl.obj: a closed bowl of revolution (outer radius 1, wall 0.15, a flat foot), axis y, opening up;
- duck.obj: a duck-like body: an ellipsoid body, a spherical head and a flattened beak (the union of
  three star-shaped surfaces evaluated as one radial function around the body's centre, so the
  mesh stays closed and free of self-intersections);
- cube.obj: the unit cube [-0.5, 0.5]^3, 2 triangles per face (for tests).
All are closed and oriented outwards. Nothing is downloaded. The concave ones' convex
pieces (CoACD, itsph.mesh.convex_pieces) are written beside them (NAME.obj.auto.npz).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent.parent / "python" / "itsph" / "data" / "meshes"


def icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray]:
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    faces = list(f)
    for _ in range(subdivisions):
        cache: dict[tuple[int, int], int] = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]
        new = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return np.array(verts), np.array(faces)


def revolve(profile: np.ndarray, segments: int) -> tuple[np.ndarray, np.ndarray]:
    """A closed surface of revolution about y from a profile (radius, y) that starts and ends on the
    axis (radius 0), walked so that the surface's outside is on its right when looking along +z."""
    inner = profile[1:-1]
    n = len(inner)
    phi = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack([inner[:, 0, None] * np.cos(phi), np.repeat(inner[:, 1, None], segments, 1),
                     inner[:, 0, None] * np.sin(phi)], -1).reshape(-1, 3)
    verts = np.vstack([ring, [0, profile[0, 1], 0], [0, profile[-1, 1], 0]])
    first, last = n * segments, n * segments + 1
    faces = []
    for j in range(segments):
        k = (j + 1) % segments
        faces.append((first, k, j))
        for i in range(n - 1):
            a, b, c, d = i * segments + j, i * segments + k, (i + 1) * segments + k, (i + 1) * segments + j
            faces += [(a, b, c), (a, c, d)]
        faces.append((last, (n - 1) * segments + j, (n - 1) * segments + k))
    return verts, np.array(faces)


def bowl(segments: int = 48) -> tuple[np.ndarray, np.ndarray]:
    # (radius, y): the foot's underside from the axis, up the outside, over the rim, down the inside
    out = [(0.0, 0.0), (0.45, 0.0)]
    out += [(0.45 + 0.55 * np.sin(a), 0.55 - 0.55 * np.cos(a)) for a in np.linspace(0.2, np.pi / 2, 10)]
    inside = [(0.45 + 0.4 * np.sin(a), 0.6 - 0.4 * np.cos(a)) for a in np.linspace(np.pi / 2, 0.2, 10)]
    profile = np.array(out + [(1.0, 0.6)] + inside + [(0.3, 0.2), (0.0, 0.2)])
    v, f = revolve(profile, segments)
    return v, f[:, ::-1]  # walked from the underside outwards: flip to outward normals


def duck(subdivisions: int = 3) -> tuple[np.ndarray, np.ndarray]:
    d, f = icosphere(subdivisions)

    def ray_ellipsoid(centre, radii):
        # largest t with |(t d - centre) / radii| = 1 (the origin inside the ellipsoid: one positive root)
        a = np.sum((d / radii) ** 2, 1)
        b = -2 * np.sum(d * centre / radii**2, 1)
        c = np.sum((centre / radii) ** 2) - 1
        disc = b * b - 4 * a * c
        return np.where(disc > 0, (-b + np.sqrt(np.maximum(disc, 0))) / (2 * a), 0.0)
    body = ray_ellipsoid(np.zeros(3), np.array([1.0, 0.55, 0.65]))
    head = ray_ellipsoid(np.array([0.7, 0.55, 0.0]), np.array([0.45, 0.45, 0.45]))
    beak = ray_ellipsoid(np.array([1.1, 0.55, 0.0]), np.array([0.35, 0.08, 0.2]))
    # a smooth maximum of the three radii: one star-shaped, closed surface
    k = 12.0
    r = np.log(np.exp(k * body) + np.exp(k * head) + np.exp(k * beak)) / k
    return d * r[:, None], f


def cube() -> tuple[np.ndarray, np.ndarray]:
    v = np.array([(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return v, np.array([t for a, b, c, e in quads for t in ((a, b, c), (a, c, e))])


def write_obj(path: Path, v: np.ndarray, f: np.ndarray, comment: str) -> None:
    lines = [f"# {comment}", "# generated by scripts/make_meshes.py"]
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in v]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in f]
    path.write_text("\n".join(lines) + "\n")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    write_obj(OUT / "sphere.obj", *icosphere(3), "icosphere, radius 1")
    write_obj(OUT / "bowl.obj", *bowl(), "bowl of revolution about y, outer radius 1, height 0.6")
    write_obj(OUT / "duck.obj", *duck(), "duck-like body, length about 2.4")
    write_obj(OUT / "cube.obj", *cube(), "unit cube")
    # the convex pieces of the concave ones (CoACD, tens of seconds), kept beside them
    from itsph import mesh
    for name in ("bowl.obj", "duck.obj"):
        v, f = mesh.read_mesh(OUT / name)
        cache = OUT / f"{name}.auto.npz"
        cache.unlink(missing_ok=True)
        print(name, len(mesh.convex_pieces(v, f, "auto", name, cache)), "convex pieces")


if __name__ == "__main__":
    main()
