#!/usr/bin/env python3
"""Writes subdivision_box.gltf: a morphing translucent Loop subdivision surface in a lit box (README.md here).

Run from this folder: python3 make_subdivision_box_gltf.py. The output is committed; this script
records how it was made. Units are metres, +y up. The box's quads are wound counter-clockwise seen
from inside (../gltf_writer.py makes them triangles with flat normals). The blob is a subdivided
icosahedron (42 vertices, 80 triangles, welded: one vertex per cage vertex) marked in its mesh's
extras as a Loop subdivision surface of level 2; its one morph target stretches it into a drop,
and the animation "stretch" takes the target's weight from 0 at t = 0 to 1 at t = 1 s.
"""
import math, os, struct, sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_writer import GltfWriter, material, write_gltf  # noqa: E402
from vec3 import normalize  # noqa: E402

HALF, HEIGHT = 1.0, 2.0   # the box: x, z in [-HALF, HALF], y in [0, HEIGHT], open towards +z
RADIUS = 0.45             # of the cage's circumscribed sphere
CENTRE_XZ = (0.0, -0.15)
LIGHT_HALF, LIGHT_STRENGTH = 0.3, 10.0
LEVEL = 2                 # every cage edge cut into 2^LEVEL segments
MEAN_FREE_PATH, ALBEDO, BASE = [0.03, 0.015, 0.008], [0.995, 0.97, 0.9], [0.8, 0.6, 0.4]


def icosahedron():
    """Unit icosahedron with vertices at both poles of y, faces wound outwards."""
    ring = 1 / math.sqrt(5)
    r = 2 / math.sqrt(5)
    v = [(0.0, 1.0, 0.0)]
    v += [(r * math.cos(2 * math.pi * k / 5), ring, r * math.sin(2 * math.pi * k / 5)) for k in range(5)]
    v += [(r * math.cos(2 * math.pi * (k + 0.5) / 5), -ring, r * math.sin(2 * math.pi * (k + 0.5) / 5)) for k in range(5)]
    v.append((0.0, -1.0, 0.0))
    f = []
    for k in range(5):
        a, b = 1 + k, 1 + (k + 1) % 5      # upper ring
        c, d = 6 + k, 6 + (k + 1) % 5      # lower ring, c between a and b
        f += [(0, b, a), (a, b, c), (b, d, c), (11, c, d)]
    return v, f


def subdivided(v, f):
    """Each triangle into four, the new vertices pushed onto the unit sphere (shared by both faces)."""
    v, out, middle = list(v), [], {}
    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in middle:
            middle[key] = len(v)
            v.append(normalize(tuple((p + q) / 2 for p, q in zip(v[a], v[b]))))
        return middle[key]
    for a, b, c in f:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return v, out


def loop_limit_lowest(v, f):
    """The lowest y of the cage's Loop limit points (Loop 1987: v + omega (sum of neighbours - n v))."""
    neighbours = {i: set() for i in range(len(v))}
    for tri in f:
        for i in range(3):
            neighbours[tri[i]] |= {tri[(i + 1) % 3], tri[(i + 2) % 3]}
    lowest = min(range(len(v)), key=lambda i: v[i][1])
    n = len(neighbours[lowest])
    beta = (5 / 8 - (3 / 8 + math.cos(2 * math.pi / n) / 4) ** 2) / n
    omega = 1 / (n + 3 / (8 * beta))
    return (1 - n * omega) * v[lowest][1] + omega * sum(v[j][1] for j in neighbours[lowest])


def stretch(p):
    """The morph target's displacement of unit-sphere point p: the upper part rises and thins."""
    h = ((p[1] + 1) / 2) ** 2
    return (-0.45 * h * p[0], 0.6 * h, -0.45 * h * p[2])


writer = GltfWriter()
materials = [
    material("white", [0.75, 0.75, 0.75]), material("red", [0.75, 0.08, 0.06]), material("green", [0.1, 0.6, 0.12]),
    material("light", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], LIGHT_STRENGTH),
    material("wax", BASE, extras={"pbgi_subsurface": {"mean_free_path": MEAN_FREE_PATH, "albedo": ALBEDO, "ior": 1.3}}),
]
H, Y = HALF, HEIGHT
writer.add_mesh("floor", [[(-H, 0, H), (H, 0, H), (H, 0, -H), (-H, 0, -H)]], 0)
writer.add_mesh("ceiling", [[(-H, Y, -H), (H, Y, -H), (H, Y, H), (-H, Y, H)]], 0)
writer.add_mesh("back_wall", [[(-H, 0, -H), (H, 0, -H), (H, Y, -H), (-H, Y, -H)]], 0)
writer.add_mesh("left_wall", [[(-H, 0, H), (-H, 0, -H), (-H, Y, -H), (-H, Y, H)]], 1)
writer.add_mesh("right_wall", [[(H, 0, -H), (H, 0, H), (H, Y, H), (H, Y, -H)]], 2)
L = LIGHT_HALF
writer.add_mesh("light", [[(-L, Y - 0.01, -L), (L, Y - 0.01, -L), (L, Y - 0.01, L), (-L, Y - 0.01, L)]], 3)  # facing down

# The blob: unit-sphere cage scaled by RADIUS, its Loop limit surface resting on the floor.
unit, faces = subdivided(*icosahedron())
lift = -RADIUS * loop_limit_lowest(unit, faces) + 0.002
positions = [(CENTRE_XZ[0] + RADIUS * p[0], lift + RADIUS * p[1], CENTRE_XZ[1] + RADIUS * p[2]) for p in unit]
displacements = [tuple(RADIUS * d for d in stretch(p)) for p in unit]


def add_accessor(rows, fmt, gltf_type, target=None, bounds=False):
    view = writer.add_view(b"".join(struct.pack("<" + fmt * len(r), *r) for r in rows), target)
    accessor = {"bufferView": view, "componentType": {"f": 5126, "H": 5123}[fmt], "count": len(rows), "type": gltf_type}
    if target is None: del writer.buffer_views[view]["target"]
    if bounds:
        accessor["min"] = [min(r[i] for r in rows) for i in range(len(rows[0]))]
        accessor["max"] = [max(r[i] for r in rows) for i in range(len(rows[0]))]
    writer.accessors.append(accessor)
    return len(writer.accessors) - 1


primitive = {
    "attributes": {"POSITION": add_accessor(positions, "f", "VEC3", 34962, bounds=True),
                   "NORMAL": add_accessor(unit, "f", "VEC3", 34962)},
    "indices": add_accessor([(i,) for tri in faces for i in tri], "H", "SCALAR", 34963),
    "material": 4,
    "targets": [{"POSITION": add_accessor(displacements, "f", "VEC3", 34962, bounds=True)}],
}
writer.meshes.append({"name": "blob", "primitives": [primitive], "weights": [0.0],
                      "extras": {"pbgi_subdivision": {"scheme": "loop", "level": LEVEL}}})
writer.nodes.append({"name": "blob", "mesh": len(writer.meshes) - 1})
blob_node = len(writer.nodes) - 1
times = add_accessor([(0.0,), (1.0,)], "f", "SCALAR", bounds=True)
weights = add_accessor([(0.0,), (1.0,)], "f", "SCALAR")
animations = [{"name": "stretch", "samplers": [{"input": times, "output": weights, "interpolation": "LINEAR"}],
               "channels": [{"sampler": 0, "target": {"node": blob_node, "path": "weights"}}]}]

# The camera: 2.2 m in front of the open side, level with the box's middle, looking along -z;
# its field of view (yfov = 2 atan(0.95 / 2.2)) ends just inside the opening.
writer.nodes.append({"name": "camera", "camera": 0, "translation": [0.0, 1.0, 3.2]})
write_gltf("subdivision_box.gltf", "scenes/subdivision_box/make_subdivision_box_gltf.py", writer, materials,
           [{"name": "front", "type": "perspective", "perspective": {"yfov": 2 * math.atan(0.95 / 2.2), "aspectRatio": 1.0, "znear": 0.05}}],
           animations)
