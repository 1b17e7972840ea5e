#!/usr/bin/env python3
"""A minimal glTF binary of one wavy grid mesh, for measuring the renderer at millions of triangles.

Usage: grid_glb.py QUADS_PER_SIDE OUT.glb   (2 * QUADS_PER_SIDE^2 triangles; 1250 gives 3.1 M)
The grid spans [-1, 1]^2 in x, y with z a small ripple, facing +z; POSITION, NORMAL, 32-bit
indices, the default material.
"""
import json
import math
import struct
import sys


def main():
    n, out = int(sys.argv[1]), sys.argv[2]
    side = n + 1
    positions, normals = bytearray(), bytearray()
    for j in range(side):
        for i in range(side):
            u, v = i / n, j / n
            z = 0.02 * math.sin(u * 40) * math.cos(v * 37)
            # Normal of z(x, y) with x = 2u - 1, y = 2v - 1.
            dzdx = 0.02 * 40 * math.cos(u * 40) * math.cos(v * 37) / 2
            dzdy = -0.02 * 37 * math.sin(u * 40) * math.sin(v * 37) / 2
            length = math.sqrt(dzdx * dzdx + dzdy * dzdy + 1)
            positions += struct.pack("<3f", 2 * u - 1, 2 * v - 1, z)
            normals += struct.pack("<3f", -dzdx / length, -dzdy / length, 1 / length)
    indices = bytearray()
    for j in range(n):
        for i in range(n):
            a = j * side + i
            indices += struct.pack("<6I", a, a + 1, a + side + 1, a, a + side + 1, a + side)
    blob = bytes(positions + normals + indices)
    vertices = side * side
    doc = {
        "asset": {"version": "2.0", "generator": "pbgi bench/grid_glb.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
        "buffers": [{"byteLength": len(blob)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(positions)},
            {"buffer": 0, "byteOffset": len(positions), "byteLength": len(normals)},
            {"buffer": 0, "byteOffset": len(positions) + len(normals), "byteLength": len(indices)},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": vertices, "type": "VEC3",
             "min": [-1, -1, -0.02], "max": [1, 1, 0.02]},
            {"bufferView": 1, "componentType": 5126, "count": vertices, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5125, "count": 6 * n * n, "type": "SCALAR"},
        ],
    }
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = blob + b"\0" * (-len(blob) % 4)
    with open(out, "wb") as f:
        f.write(struct.pack("<3I", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(body)))
        f.write(struct.pack("<2I", len(text), 0x4E4F534A) + text)
        f.write(struct.pack("<2I", len(body), 0x004E4942) + body)


if __name__ == "__main__":
    main()
