"""Shared by the scene generators (cornell/, translucent/, per_pixel_floor/): quads to a glTF mesh in one buffer.

Each quad becomes two triangles (0,1,2), (0,2,3) with the flat normal of its first triangle and a
tangent along its first edge, so it must be wound counter-clockwise seen from its front.
"""
import base64, json, struct

from vec3 import cross, dot, normalize, sub  # noqa: F401  (scenes/vec3.py; re-exported for the generators)


class GltfWriter:
    """Collects buffer views, accessors, meshes and one node per mesh."""

    def __init__(self):
        self.buffer = bytearray()
        self.buffer_views, self.accessors, self.meshes, self.nodes = [], [], [], []

    def add_view(self, data, target):
        while len(self.buffer) % 4: self.buffer.append(0)
        self.buffer_views.append({"buffer": 0, "byteOffset": len(self.buffer), "byteLength": len(data), "target": target})
        self.buffer.extend(data)
        return len(self.buffer_views) - 1

    def add_mesh(self, name, quads, material, scale=1.0):
        """Positions are multiplied by `scale` (e.g. millimetres to metres)."""
        positions, normals, tangents, indices = [], [], [], []
        for q in quads:
            n = normalize(cross(sub(q[1], q[0]), sub(q[2], q[0])))
            t = normalize(sub(q[1], q[0]))
            t = normalize(sub(t, tuple(dot(t, n) * x for x in n)))
            base = len(positions)
            for p in q:
                positions.append(tuple(x * scale for x in p)); normals.append(n); tangents.append(t + (1.0,))
            indices += [base, base + 1, base + 2, base, base + 2, base + 3]
        pos_view = self.add_view(b"".join(struct.pack("<3f", *p) for p in positions), 34962)
        nrm_view = self.add_view(b"".join(struct.pack("<3f", *p) for p in normals), 34962)
        tan_view = self.add_view(b"".join(struct.pack("<4f", *p) for p in tangents), 34962)
        idx_view = self.add_view(b"".join(struct.pack("<H", i) for i in indices), 34963)
        lo = [min(p[i] for p in positions) for i in range(3)]
        hi = [max(p[i] for p in positions) for i in range(3)]
        a = len(self.accessors)
        self.accessors.extend([
            {"bufferView": pos_view, "componentType": 5126, "count": len(positions), "type": "VEC3", "min": lo, "max": hi},
            {"bufferView": nrm_view, "componentType": 5126, "count": len(normals), "type": "VEC3"},
            {"bufferView": tan_view, "componentType": 5126, "count": len(tangents), "type": "VEC4"},
            {"bufferView": idx_view, "componentType": 5123, "count": len(indices), "type": "SCALAR"},
        ])
        self.meshes.append({"name": name, "primitives": [{
            "attributes": {"POSITION": a, "NORMAL": a + 1, "TANGENT": a + 2}, "indices": a + 3, "material": material}]})
        self.nodes.append({"name": name, "mesh": len(self.meshes) - 1})

    def buffers(self):
        return [{"byteLength": len(self.buffer),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.buffer)).decode()}]


def material(name, rgb, emission=None, strength=1.0, extras=None):
    """A rough dielectric glTF material; emissive with KHR_materials_emissive_strength if `emission`."""
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": rgb + [1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}}
    if emission:
        m["emissiveFactor"] = emission
        m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": strength}}
    if extras: m["extras"] = extras
    return m


def write_gltf(path, generator, writer, materials, cameras, animations=None):
    """One scene of every node of `writer`, emissive strength declared as used."""
    gltf = {
        "asset": {"version": "2.0", "generator": generator},
        "extensionsUsed": ["KHR_materials_emissive_strength"],
        "scene": 0,
        "scenes": [{"nodes": list(range(len(writer.nodes)))}],
        "nodes": writer.nodes,
        "cameras": cameras,
        "meshes": writer.meshes,
        "materials": materials,
        "accessors": writer.accessors,
        "bufferViews": writer.buffer_views,
        "buffers": writer.buffers(),
    }
    if animations: gltf["animations"] = animations
    with open(path, "w") as f:
        json.dump(gltf, f, indent=1)
