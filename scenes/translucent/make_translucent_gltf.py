#!/usr/bin/env python3
"""Writes translucent_slabs.gltf: a back-lit translucent slab beside its opaque twin (README.md here).

Run from this folder: python3 make_translucent_gltf.py. The output is committed; this script records
how it was made. Units are metres. Quads are wound counter-clockwise seen from the side their normal
points to (../gltf_writer.py makes them triangles with flat normals); the slabs' thin side faces are
split into squares so that sample placement spends few samples on them.
"""
import os, sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from gltf_writer import GltfWriter, material, write_gltf  # noqa: E402

THICKNESS = 0.06   # of both slabs, along z
SIZE = 0.8         # slab width and height
CENTRES = {"translucent": -0.5, "opaque": 0.5}  # slab centres along x
LIGHT_Z, LIGHT_SIZE = -0.3, 0.7  # one emitting square behind each slab, hidden from the camera by it

# The medium (scenes/subsurface_material.h): mean free path 1/sigma_t' and reduced albedo per channel.
MEAN_FREE_PATH = [0.02, 0.02, 0.02]
ALBEDO = [0.99, 0.95, 0.8]
# Base colour: about the dipole's total diffuse reflectance for that albedo at eta 1.3 (what the
# slab reflects in the PBGI solve); the opaque twin has the same colour and no medium.
BASE = [0.64, 0.41, 0.20]


def lerp(a, b, t): return tuple(x + (y - x) * t for x, y in zip(a, b))


def strip(a, b, c, d, pieces):
    """Quad a b c d (a->b the long side) split along a->b into `pieces` quads."""
    return [[lerp(a, b, i / pieces), lerp(a, b, (i + 1) / pieces), lerp(d, c, (i + 1) / pieces), lerp(d, c, i / pieces)]
            for i in range(pieces)]


def slab(cx):
    """The box [cx +- SIZE/2] x [+-SIZE/2] x [+-THICKNESS/2], faces wound outwards."""
    x0, x1, y0, y1, z0, z1 = cx - SIZE / 2, cx + SIZE / 2, -SIZE / 2, SIZE / 2, -THICKNESS / 2, THICKNESS / 2
    pieces = round(SIZE / THICKNESS)
    quads = [[(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],   # camera side, +z
             [(x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0)]]   # lit side, -z
    quads += strip((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1), pieces)  # -y
    quads += strip((x1, y1, z0), (x0, y1, z0), (x0, y1, z1), (x1, y1, z1), pieces)  # +y
    quads += strip((x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1), pieces)  # -x
    quads += strip((x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1), pieces)  # +x
    return quads


def square(centre, u, v):
    """centre +- u +- v, normal u x v."""
    c, corners = centre, []
    for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        corners.append(tuple(c[i] + su * u[i] + sv * v[i] for i in range(3)))
    return [corners]


writer = GltfWriter()
add_mesh, nodes = writer.add_mesh, writer.nodes
materials = [
    material("wax", BASE, extras={"pbgi_subsurface": {"mean_free_path": MEAN_FREE_PATH, "albedo": ALBEDO, "ior": 1.3}}),
    material("plaster", BASE),
    material("back_light", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], 4.0),
    material("fill_light", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], 3.0),
]
add_mesh("translucent_slab", slab(CENTRES["translucent"]), 0)
add_mesh("opaque_slab", slab(CENTRES["opaque"]), 1)
for name, cx in CENTRES.items():  # facing +z, towards the slab's lit side
    add_mesh(name + "_back_light", square((cx, 0.0, LIGHT_Z), (LIGHT_SIZE / 2, 0, 0), (0, LIGHT_SIZE / 2, 0)), 2)
# A dim fill light above the camera, out of its view, so that the opaque slab's camera side shows
# (faintly) at all. It faces the slabs: normal (0, -0.625, -0.781).
add_mesh("fill_light", square((0.0, 1.2, 1.5), (0.5, 0, 0), (0, -0.156, 0.125)), 3)
# The camera: at (0, 0, 3) looking along -z (the glTF camera's own direction) at the unlit sides.
nodes.append({"name": "camera", "camera": 0, "translation": [0.0, 0.0, 3.0]})

write_gltf("translucent_slabs.gltf", "scenes/translucent/make_translucent_gltf.py", writer, materials,
           [{"name": "front", "type": "perspective", "perspective": {"yfov": 0.65, "znear": 0.05}}])
