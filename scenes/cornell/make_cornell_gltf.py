#!/usr/bin/env python3
"""Writes cornell_box.gltf: the Cornell box from the published measurements (see README.md here).

Run from this folder: python3 make_cornell_gltf.py. The output is committed; this script records
how it was made. Positions are the Cornell data in millimetres, converted to metres (glTF's unit).
Each quad becomes two triangles (0,1,2), (0,2,3), wound counter-clockwise seen from the side its
normal points to (into the room for walls, out of the blocks for blocks), with flat normals.
"""
import base64, json, os, struct, sys

MM = 0.001

# Cornell University Program of Computer Graphics, "Cornell Box Data" (millimetres).
LIGHT = [(343.0, 548.7, 227.0), (343.0, 548.7, 332.0), (213.0, 548.7, 332.0), (213.0, 548.7, 227.0)]
FLOOR = [(552.8, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 559.2), (549.6, 0.0, 559.2)]
CEILING = [(556.0, 548.8, 0.0), (556.0, 548.8, 559.2), (0.0, 548.8, 559.2), (0.0, 548.8, 0.0)]
BACK = [(549.6, 0.0, 559.2), (0.0, 0.0, 559.2), (0.0, 548.8, 559.2), (556.0, 548.8, 559.2)]
GREEN = [(0.0, 0.0, 559.2), (0.0, 0.0, 0.0), (0.0, 548.8, 0.0), (0.0, 548.8, 559.2)]
RED = [(552.8, 0.0, 0.0), (549.6, 0.0, 559.2), (556.0, 548.8, 559.2), (556.0, 548.8, 0.0)]
SHORT_BLOCK = [
    [(130.0, 165.0, 65.0), (82.0, 165.0, 225.0), (240.0, 165.0, 272.0), (290.0, 165.0, 114.0)],
    [(290.0, 0.0, 114.0), (290.0, 165.0, 114.0), (240.0, 165.0, 272.0), (240.0, 0.0, 272.0)],
    [(130.0, 0.0, 65.0), (130.0, 165.0, 65.0), (290.0, 165.0, 114.0), (290.0, 0.0, 114.0)],
    [(82.0, 0.0, 225.0), (82.0, 165.0, 225.0), (130.0, 165.0, 65.0), (130.0, 0.0, 65.0)],
    [(240.0, 0.0, 272.0), (240.0, 165.0, 272.0), (82.0, 165.0, 225.0), (82.0, 0.0, 225.0)],
]
TALL_BLOCK = [
    [(423.0, 330.0, 247.0), (265.0, 330.0, 296.0), (314.0, 330.0, 456.0), (472.0, 330.0, 406.0)],
    [(423.0, 0.0, 247.0), (423.0, 330.0, 247.0), (472.0, 330.0, 406.0), (472.0, 0.0, 406.0)],
    [(472.0, 0.0, 406.0), (472.0, 330.0, 406.0), (314.0, 330.0, 456.0), (314.0, 0.0, 456.0)],
    [(314.0, 0.0, 456.0), (314.0, 330.0, 456.0), (265.0, 330.0, 296.0), (265.0, 0.0, 296.0)],
    [(265.0, 0.0, 296.0), (265.0, 330.0, 296.0), (423.0, 330.0, 247.0), (423.0, 0.0, 247.0)],
]
ROOM_CENTRE = (278.0, 274.4, 279.6)


sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from vec3 import sub, cross, dot, normalize  # noqa: E402  (scenes/vec3.py)


def oriented(quad, towards=None, away_from=None):
    """Returns the quad wound so that its normal points towards / away from a point."""
    n = cross(sub(quad[1], quad[0]), sub(quad[2], quad[0]))
    c = tuple(sum(p[i] for p in quad) / 4 for i in range(3))
    if towards is not None and dot(n, sub(towards, c)) < 0: quad = quad[::-1]
    if away_from is not None and dot(n, sub(c, away_from)) < 0: quad = quad[::-1]
    return quad


def block_centre(faces):
    pts = [p for f in faces for p in f]
    return tuple(sum(p[i] for p in pts) / len(pts) for i in range(3))


buffer = bytearray()
buffer_views, accessors, meshes, nodes = [], [], [], []


def add_view(data, target):
    while len(buffer) % 4: buffer.append(0)
    buffer_views.append({"buffer": 0, "byteOffset": len(buffer), "byteLength": len(data), "target": target})
    buffer.extend(data)
    return len(buffer_views) - 1


def add_mesh(name, quads, material):
    positions, normals, tangents, indices = [], [], [], []
    for q in quads:
        n = normalize(cross(sub(q[1], q[0]), sub(q[2], q[0])))
        t = normalize(sub(q[1], q[0]))
        t = normalize(sub(t, tuple(dot(t, n) * x for x in n)))
        base = len(positions)
        for p in q:
            positions.append(tuple(x * MM for x in p)); normals.append(n); tangents.append(t + (1.0,))
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    pos_view = add_view(b"".join(struct.pack("<3f", *p) for p in positions), 34962)
    nrm_view = add_view(b"".join(struct.pack("<3f", *p) for p in normals), 34962)
    tan_view = add_view(b"".join(struct.pack("<4f", *p) for p in tangents), 34962)
    idx_view = add_view(b"".join(struct.pack("<H", i) for i in indices), 34963)
    lo = [min(p[i] for p in positions) for i in range(3)]
    hi = [max(p[i] for p in positions) for i in range(3)]
    a = len(accessors)
    accessors.extend([
        {"bufferView": pos_view, "componentType": 5126, "count": len(positions), "type": "VEC3", "min": lo, "max": hi},
        {"bufferView": nrm_view, "componentType": 5126, "count": len(normals), "type": "VEC3"},
        {"bufferView": tan_view, "componentType": 5126, "count": len(tangents), "type": "VEC4"},
        {"bufferView": idx_view, "componentType": 5123, "count": len(indices), "type": "SCALAR"},
    ])
    meshes.append({"name": name, "primitives": [{
        "attributes": {"POSITION": a, "NORMAL": a + 1, "TANGENT": a + 2}, "indices": a + 3, "material": material}]})
    nodes.append({"name": name, "mesh": len(meshes) - 1})


# Materials 0 white, 1 red, 2 green, 3 light (see README.md for the sources of the numbers).
add_mesh("floor", [oriented(FLOOR, towards=ROOM_CENTRE)], 0)
add_mesh("ceiling", [oriented(CEILING, towards=ROOM_CENTRE)], 0)
add_mesh("back_wall", [oriented(BACK, towards=ROOM_CENTRE)], 0)
add_mesh("red_wall", [oriented(RED, towards=ROOM_CENTRE)], 1)
add_mesh("green_wall", [oriented(GREEN, towards=ROOM_CENTRE)], 2)
add_mesh("short_block", [oriented(f, away_from=block_centre(SHORT_BLOCK)) for f in SHORT_BLOCK], 0)
add_mesh("tall_block", [oriented(f, away_from=block_centre(TALL_BLOCK)) for f in TALL_BLOCK], 0)
add_mesh("light", [oriented(LIGHT, towards=(278.0, 0.0, 279.6))], 3)

# The camera: at (278, 273, -800) mm looking along +z with +y up. glTF cameras look along their
# local -z, so the node turns 180 degrees about y. 35 mm lens on a 25 mm film: yfov = 2 atan(12.5/35).
nodes.append({"name": "camera", "camera": 0, "translation": [0.278, 0.273, -0.800], "rotation": [0.0, 1.0, 0.0, 0.0]})
import math
yfov = 2.0 * math.atan(12.5 / 35.0)


def material(name, rgb, emission=None):
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}}
    if emission:
        peak = max(emission)
        m["emissiveFactor"] = [e / peak for e in emission]
        m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": peak}}
    return m


gltf = {
    "asset": {"version": "2.0", "generator": "pbgi scenes/cornell/make_cornell_gltf.py",
              "copyright": "Geometry and camera: Cornell University Program of Computer Graphics, Cornell Box Data"},
    "extensionsUsed": ["KHR_materials_emissive_strength"],
    "scene": 0,
    "scenes": [{"name": "cornell_box", "nodes": list(range(len(nodes)))}],
    "nodes": nodes,
    "meshes": meshes,
    "cameras": [{"name": "cornell_camera", "type": "perspective",
                 "perspective": {"yfov": yfov, "aspectRatio": 1.0, "znear": 0.01}}],
    "materials": [
        material("white", (0.725, 0.71, 0.68)),
        material("red", (0.63, 0.065, 0.05)),
        material("green", (0.14, 0.45, 0.091)),
        material("light", (0.78, 0.78, 0.78), emission=(17.0, 12.0, 4.0)),
    ],
    "accessors": accessors,
    "bufferViews": buffer_views,
    "buffers": [{"byteLength": len(buffer),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buffer)).decode()}],
}
with open("cornell_box.gltf", "w") as f:
    json.dump(gltf, f, indent=1)
    f.write("\n")
