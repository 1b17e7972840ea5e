#!/usr/bin/env python3
"""Writes artist_proxy.gltf: a dense sphere whose GI is solved on a hand-made low-poly sphere (README.md here).

Run from this folder: python3 make_artist_proxy_gltf.py. The output is committed; this script records
how it was made. Units are metres. The sphere's primitive has extras.pbgi_proxy_mesh naming the
proxy's mesh (scenes/pbgi_extras.h), which no node draws; with proxy meshes on
(pbgi --proxy-ratio 1) GI is solved at the proxy's 42 vertices and up-sampled onto the sphere's
2 145 vertices, while the room keeps its own vertices.
"""
import math, os, struct, sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_writer import GltfWriter, cross, material, normalize, write_gltf  # noqa: E402

ROOM = 1.0           # half size of the room (floor at y = 0, ceiling at y = 2 ROOM)
RADIUS = 0.45        # of the sphere, resting on the floor at the room's centre
SEGMENTS, RINGS = 64, 32
CELLS = 8            # the room's faces are CELLS x CELLS quads, so vertex GI can show the sphere's shadow
LIGHT = 0.3          # half size of the ceiling light


def add_indexed_mesh(writer, name, positions, normals, indices, material_index, extras=None, node=True):
    """A mesh of shared vertices with smooth normals and a tangent around y (u direction)."""
    tangents = []
    for n in normals:
        t = cross((0.0, 1.0, 0.0), n)
        if math.sqrt(sum(x * x for x in t)) < 1e-6: t = (1.0, 0.0, 0.0)
        tangents.append(normalize(t) + (1.0,))
    views = [writer.add_view(b"".join(struct.pack("<3f", *p) for p in positions), 34962),
             writer.add_view(b"".join(struct.pack("<3f", *p) for p in normals), 34962),
             writer.add_view(b"".join(struct.pack("<4f", *p) for p in tangents), 34962),
             writer.add_view(b"".join(struct.pack("<H", i) for i in indices), 34963)]
    a = len(writer.accessors)
    writer.accessors.extend([
        {"bufferView": views[0], "componentType": 5126, "count": len(positions), "type": "VEC3",
         "min": [min(p[i] for p in positions) for i in range(3)], "max": [max(p[i] for p in positions) for i in range(3)]},
        {"bufferView": views[1], "componentType": 5126, "count": len(normals), "type": "VEC3"},
        {"bufferView": views[2], "componentType": 5126, "count": len(tangents), "type": "VEC4"},
        {"bufferView": views[3], "componentType": 5123, "count": len(indices), "type": "SCALAR"},
    ])
    primitive = {"attributes": {"POSITION": a, "NORMAL": a + 1, "TANGENT": a + 2}, "indices": a + 3, "material": material_index}
    if extras: primitive["extras"] = extras
    writer.meshes.append({"name": name, "primitives": [primitive]})
    return len(writer.meshes) - 1


def uv_sphere():
    """The render mesh: a UV sphere of unit radius, counter-clockwise seen from outside."""
    positions = []
    for r in range(RINGS + 1):
        theta = math.pi * r / RINGS
        for s in range(SEGMENTS + 1):
            phi = 2 * math.pi * s / SEGMENTS
            positions.append((math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)))
    indices = []
    row = SEGMENTS + 1
    for r in range(RINGS):
        for s in range(SEGMENTS):
            a, b, c, d = r * row + s, (r + 1) * row + s, (r + 1) * row + s + 1, r * row + s + 1
            if r > 0: indices += [a, b, d]
            if r < RINGS - 1: indices += [d, b, c]
    return positions, indices


def icosphere():
    """The hand-made proxy: a regular icosahedron with each face split in four (edge midpoints pushed
    out to the sphere): 42 vertices, 80 faces, all vertices on the unit sphere. (The icosahedron
    alone, 12 vertices, darkens the sphere's lower half where its big disks face the floor; pushed
    out so its faces touch the sphere, its lowest vertices would sit under the floor.)"""
    g = (1 + math.sqrt(5)) / 2
    v = [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g), (0, -1, -g), (0, 1, -g),
         (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
             (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
             (8, 6, 7), (9, 8, 1)]
    positions = [normalize(p) for p in v]
    midpoint = {}

    def split(a, b):
        key = (min(a, b), max(a, b))
        if key not in midpoint:
            midpoint[key] = len(positions)
            positions.append(normalize(tuple((positions[a][i] + positions[b][i]) / 2 for i in range(3))))
        return midpoint[key]

    indices = []
    for a, b, c in faces:
        ab, bc, ca = split(a, b), split(b, c), split(c, a)
        indices += [a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca]
    return positions, indices


def grid(corner, u, v):
    """A face as CELLS x CELLS quads from `corner` along edge vectors u and v (front: u x v)."""
    quads = []
    for j in range(CELLS):
        for i in range(CELLS):
            p = lambda a, b: tuple(corner[k] + u[k] * a / CELLS + v[k] * b / CELLS for k in range(3))
            quads.append([p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)])
    return quads


writer = GltfWriter()
materials = [
    material("white", [0.75, 0.75, 0.75]),
    material("red", [0.75, 0.1, 0.1]),
    material("green", [0.1, 0.6, 0.15]),
    material("sphere", [0.8, 0.8, 0.8]),
    material("light", [0.0, 0.0, 0.0], [1.0, 0.95, 0.85], 12.0),
]
R, H = ROOM, 2 * ROOM
writer.add_mesh("floor", grid((-R, 0, R), (2 * R, 0, 0), (0, 0, -2 * R)), 0)
writer.add_mesh("ceiling", grid((-R, H, -R), (2 * R, 0, 0), (0, 0, 2 * R)), 0)
writer.add_mesh("back wall", grid((-R, 0, -R), (2 * R, 0, 0), (0, H, 0)), 0)
writer.add_mesh("left wall", grid((-R, 0, R), (0, 0, -2 * R), (0, H, 0)), 1)
writer.add_mesh("right wall", grid((R, 0, -R), (0, 0, 2 * R), (0, H, 0)), 2)
s, y = LIGHT, H - 0.001
writer.add_mesh("light", [[(-s, y, -s), (s, y, -s), (s, y, s), (-s, y, s)]], 4)
# The proxy first, so the sphere's extras can name its index; no node draws it.
sphere_positions, sphere_indices = uv_sphere()
proxy_positions, proxy_indices = icosphere()
proxy = add_indexed_mesh(writer, "sphere proxy", proxy_positions, [normalize(p) for p in proxy_positions], proxy_indices, 3)
sphere = add_indexed_mesh(writer, "sphere", sphere_positions, sphere_positions, sphere_indices, 3,
                          extras={"pbgi_proxy_mesh": proxy})
writer.nodes.append({"name": "sphere", "mesh": sphere, "translation": [0.0, RADIUS, 0.0], "scale": [RADIUS] * 3})
writer.nodes.append({"name": "camera", "camera": 0, "translation": [0.0, 1.0, 3.2]})

write_gltf("artist_proxy.gltf", "scenes/artist_proxy/make_artist_proxy_gltf.py", writer, materials,
           [{"name": "front", "type": "perspective", "perspective": {"yfov": 0.75, "znear": 0.05}}])
