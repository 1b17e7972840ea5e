#!/usr/bin/env python3
"""Writes per_pixel_floor.gltf: a large floor of two triangles under a small, low area light (README.md here).

Run from this folder: python3 make_floor_gltf.py. The output is committed; this script records how
it was made. Units are metres. The floor's material has extras.pbgi_per_pixel (slide 19): the
light's pool on it is much smaller than the floor's sample spacing, so vertex interpolation draws
it as a coarse, blocky patch, and per-pixel GI as a round pool (pbgi --no-per-pixel shows the first).
"""
import os, sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_writer import GltfWriter, material, write_gltf  # noqa: E402

FLOOR = 2.0          # half size of the floor square, in x and z
LIGHT_HEIGHT = 0.15  # of the emitting square above the floor
LIGHT_SIZE = 0.08    # its half size
BLOCK = (0.35, 0.0, 0.1, 0.12)  # a red block beside the light: centre x, z, half size, height


def box(cx, cz, h, height):
    """An open-bottomed box, faces wound outwards."""
    x0, x1, z0, z1, y1 = cx - h, cx + h, cz - h, cz + h, height
    return [[(x0, y1, z1), (x1, y1, z1), (x1, y1, z0), (x0, y1, z0)],   # top, +y
            [(x0, 0, z1), (x1, 0, z1), (x1, y1, z1), (x0, y1, z1)],     # +z
            [(x1, 0, z0), (x0, 0, z0), (x0, y1, z0), (x1, y1, z0)],     # -z
            [(x0, 0, z0), (x0, 0, z1), (x0, y1, z1), (x0, y1, z0)],     # -x
            [(x1, 0, z1), (x1, 0, z0), (x1, y1, z0), (x1, y1, z1)]]     # +x


writer = GltfWriter()
materials = [
    material("floor", [0.8, 0.8, 0.8], extras={"pbgi_per_pixel": True}),
    material("red", [0.8, 0.1, 0.1]),
    material("light", [0.0, 0.0, 0.0], [1.0, 0.9, 0.7], 6.0),
]
writer.add_mesh("floor", [[(-FLOOR, 0, FLOOR), (FLOOR, 0, FLOOR), (FLOOR, 0, -FLOOR), (-FLOOR, 0, -FLOOR)]], 0)
writer.add_mesh("block", box(*BLOCK), 1)
# Facing down (-y), split into 4 x 4 quads: samples sit at vertices, and a single quad's four
# corner samples would stand far from the middle of so small and close a light.
s, y, k = LIGHT_SIZE, LIGHT_HEIGHT, 4
cells = [(-s + 2 * s * i / k, -s + 2 * s * j / k) for j in range(k) for i in range(k)]
d = 2 * s / k
writer.add_mesh("light", [[(x, y, z), (x + d, y, z), (x + d, y, z + d), (x, y, z + d)] for x, z in cells], 2)
# The camera: above and in front, looking down at about 50 degrees towards the light.
writer.nodes.append({"name": "camera", "camera": 0, "translation": [0.0, 0.9, 0.75],
                     "rotation": [-0.4226183, 0.0, 0.0, 0.9063078]})

write_gltf("per_pixel_floor.gltf", "scenes/per_pixel_floor/make_floor_gltf.py", writer, materials,
           [{"name": "above", "type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.05}}])
