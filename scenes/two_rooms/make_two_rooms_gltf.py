#!/usr/bin/env python3
"""Writes two_rooms.gltf and two_rooms_colour.gltf: two rooms joined by a door (see README.md here).

Run from this folder: python3 make_two_rooms_gltf.py. The outputs are committed; this script
records how they were made. Units are metres, +y up. Room A (x < 0) has an area light in its
ceiling; room B (x > 0) has none. The shared wall (x in [-0.05, 0.05]) has a door opening
(z in [1, 2], y in [0, 2]); a door panel hinged on room B's side swings from open (90 degrees,
lying in room B) at t = 0 to closed at t = 2 s, and room B's dependency on room A fades from 1 to
0 over the same time (pbgi_dependencies extras, scenes/group_extras.h). Every surface is a
quad, two triangles wound counter-clockwise seen from the side its normal points to.
two_rooms_colour.gltf is the same with room A's far wall and floor saturated red, to show colour
shift (slides 30-32).
"""
import base64, json, math, os, struct, sys

WALL = 0.05          # half thickness of the shared wall
W, H, D = 2.55, 2.5, 3.0  # each room spans |x| in [WALL, W], y in [0, H], z in [0, D]
DOOR_Z0, DOOR_Z1, DOOR_H = 1.0, 2.0, 2.0
DURATION = 2.0       # seconds for the door to close


sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from vec3 import sub, cross, dot, normalize  # noqa: E402  (scenes/vec3.py)


def rect(axis, at, lo, hi, normal_sign):
    """An axis-aligned rectangle on the plane coordinate[axis] = at, spanning lo..hi in the other
    two coordinates (in x, y, z order), wound so its normal is normal_sign along the axis."""
    u, v = [i for i in range(3) if i != axis]
    def point(a, b):
        p = [0.0, 0.0, 0.0]
        p[axis], p[u], p[v] = at, a, b
        return tuple(p)
    quad = [point(lo[0], lo[1]), point(hi[0], lo[1]), point(hi[0], hi[1]), point(lo[0], hi[1])]
    n = cross(sub(quad[1], quad[0]), sub(quad[2], quad[0]))
    return quad if n[axis] * normal_sign > 0 else quad[::-1]


def build(colour_shift):
    buffer = bytearray()
    buffer_views, accessors, meshes, nodes = [], [], [], []

    def add_view(data, target=None):
        while len(buffer) % 4: buffer.append(0)
        view = {"buffer": 0, "byteOffset": len(buffer), "byteLength": len(data)}
        if target: view["target"] = target
        buffer_views.append(view)
        buffer.extend(data)
        return len(buffer_views) - 1

    def add_accessor(values, component_format, gltf_type, target=None, bounds=False):
        """Packs `values` (tuples, or ints for SCALAR) into a new view and returns its accessor."""
        rows = [v if isinstance(v, tuple) else (v,) for v in values]
        view = add_view(b"".join(struct.pack("<" + component_format * len(r), *r) for r in rows), target)
        accessor = {"bufferView": view, "componentType": {"f": 5126, "H": 5123}[component_format],
                    "count": len(rows), "type": gltf_type}
        if bounds:
            accessor["min"] = [min(r[i] for r in rows) for i in range(len(rows[0]))]
            accessor["max"] = [max(r[i] for r in rows) for i in range(len(rows[0]))]
        accessors.append(accessor)
        return len(accessors) - 1

    def add_mesh(name, quads, material):
        positions, normals, indices = [], [], []
        for q in quads:
            n = normalize(cross(sub(q[1], q[0]), sub(q[2], q[0])))
            base = len(positions)
            positions += q
            normals += [n] * 4
            indices += [base, base + 1, base + 2, base, base + 2, base + 3]
        attributes = {"POSITION": add_accessor(positions, "f", "VEC3", 34962, bounds=True),
                      "NORMAL": add_accessor(normals, "f", "VEC3", 34962)}
        meshes.append({"name": name, "primitives": [{
            "attributes": attributes, "indices": add_accessor(indices, "H", "SCALAR", 34963), "material": material}]})
        return len(meshes) - 1

    def add_node(name, mesh=None, group=None, **extra):
        node = {"name": name}
        if mesh is not None: node["mesh"] = mesh
        if group: node["extras"] = {"pbgi_group": group}
        node.update(extra)
        nodes.append(node)
        return len(nodes) - 1

    WHITE, RED, DOOR, LIGHT = 0, 1, 2, 3
    roots = []
    for room, side in (("room_a", -1), ("room_b", 1)):
        x_in, x_out = side * WALL, side * W          # the shared wall's face and the far wall
        xs = sorted((x_in, x_out))
        centre_x = 0.5 * (x_in + x_out)
        red = colour_shift and room == "room_a"
        surfaces = [
            ("floor", [rect(1, 0.0, (xs[0], 0.0), (xs[1], D), 1)], RED if red else WHITE),
            ("ceiling", [rect(1, H, (xs[0], 0.0), (xs[1], D), -1)], WHITE),
            ("far_wall", [rect(0, x_out, (0.0, 0.0), (H, D), -side)], RED if red else WHITE),
            ("front_wall", [rect(2, 0.0, (xs[0], 0.0), (xs[1], H), 1)], WHITE),
            ("back_wall", [rect(2, D, (xs[0], 0.0), (xs[1], H), -1)], WHITE),
            # The shared wall's face in this room, around the door opening (rect spans y then z)
            ("shared_wall", [rect(0, x_in, (0.0, 0.0), (H, DOOR_Z0), side),
                             rect(0, x_in, (0.0, DOOR_Z1), (H, D), side),
                             rect(0, x_in, (DOOR_H, DOOR_Z0), (H, DOOR_Z1), side)], WHITE),
        ]
        children = [add_node(f"{room}_{name}", add_mesh(f"{room}_{name}", quads, material))
                    for name, quads, material in surfaces]
        if room == "room_a":
            light = rect(1, H - 0.01, (centre_x - 0.5, 1.0), (centre_x + 0.5, 2.0), -1)
            children.append(add_node("ceiling_light", add_mesh("ceiling_light", [light], LIGHT)))
        else:
            # The door opening's jambs and lintel, inside the wall's thickness, seen from room B
            jambs = [rect(2, DOOR_Z0, (-WALL, 0.0), (WALL, DOOR_H), 1),
                     rect(2, DOOR_Z1, (-WALL, 0.0), (WALL, DOOR_H), -1),
                     rect(1, DOOR_H, (-WALL, DOOR_Z0), (WALL, DOOR_Z1), -1)]
            children.append(add_node("door_frame", add_mesh("door_frame", jambs, WHITE)))
        roots.append(add_node(room, group=room, children=children))

    # The door: a 6 cm panel, slightly larger than the opening, hinged at (0.08, 0, 1) on room B's
    # side. In the hinge's frame the panel spans x in [-0.03, 0.03], z in [-0.02, 1.02]. Its face
    # towards room A (closed) gathers as room A, its face towards room B as room B.
    t = 0.03
    face_a = rect(0, -t, (0.0, -0.02), (DOOR_H + 0.02, 1.02), -1)
    face_b = rect(0, t, (0.0, -0.02), (DOOR_H + 0.02, 1.02), 1)
    edges = [rect(2, -0.02, (-t, 0.0), (t, DOOR_H + 0.02), -1), rect(2, 1.02, (-t, 0.0), (t, DOOR_H + 0.02), 1),
             rect(1, DOOR_H + 0.02, (-t, -0.02), (t, 1.02), 1)]
    door_children = [add_node("door_side_a", add_mesh("door_side_a", [face_a], DOOR), group="room_a"),
                     add_node("door_side_b", add_mesh("door_side_b", [face_b] + edges, DOOR), group="room_b")]
    open_rotation = [0.0, math.sin(math.pi / 4), 0.0, math.cos(math.pi / 4)]  # 90 degrees about +y
    hinge = add_node("door_hinge", children=door_children, translation=[WALL + t, 0.0, DOOR_Z0], rotation=open_rotation)
    roots.append(hinge)

    times = add_accessor([0.0, DURATION], "f", "SCALAR", bounds=True)
    rotations = add_accessor([tuple(open_rotation), (0.0, 0.0, 0.0, 1.0)], "f", "VEC4")
    animation = {"name": "door_closes", "samplers": [{"input": times, "output": rotations,
                                                      "interpolation": "LINEAR"}],
                 "channels": [{"sampler": 0, "target": {"node": hinge, "path": "rotation"}}]}

    def look_at(eye, target):
        """A glTF camera node's rotation quaternion: local -z towards target, +y up."""
        f = normalize(sub(target, eye))
        z = tuple(-c for c in f)
        x = normalize(cross((0.0, 1.0, 0.0), z))
        y = cross(z, x)
        m = [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]
        w = math.sqrt(max(0.0, 1.0 + m[0][0] + m[1][1] + m[2][2])) / 2
        return [(m[2][1] - m[1][2]) / (4 * w), (m[0][2] - m[2][0]) / (4 * w), (m[1][0] - m[0][1]) / (4 * w), w]

    camera_b_eye, camera_a_eye = (2.35, 1.6, 0.25), (-2.35, 1.6, 2.75)
    roots.append(add_node("camera_room_b", camera=0, translation=list(camera_b_eye),
                          rotation=look_at(camera_b_eye, (0.0, 1.0, 1.7))))
    roots.append(add_node("camera_room_a", camera=1, translation=list(camera_a_eye),
                          rotation=look_at(camera_a_eye, (0.0, 1.0, 1.3))))

    def material(name, rgb, emission=0.0):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0], "metallicFactor": 0.0,
                                                    "roughnessFactor": 1.0}}
        if emission:
            m["emissiveFactor"] = [1.0, 1.0, 1.0]
            m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": emission}}
        return m

    fov = 2.0 * math.atan(12.5 / 20.0)  # a 20 mm lens on 25 mm film: wide, as in a room
    return {
        "asset": {"version": "2.0", "generator": "pbgi scenes/two_rooms/make_two_rooms_gltf.py"},
        "extensionsUsed": ["KHR_materials_emissive_strength"],
        "scene": 0,
        "scenes": [{"name": "two_rooms", "nodes": roots,
                    "extras": {"pbgi_dependencies": {"room_b": {"room_a": {"times": [0.0, DURATION], "values": [1.0, 0.0]}}}}}],
        "nodes": nodes,
        "meshes": meshes,
        "animations": [animation],
        "cameras": [{"name": "room_b_view", "type": "perspective", "perspective": {"yfov": fov, "aspectRatio": 1.0, "znear": 0.01}},
                    {"name": "room_a_view", "type": "perspective", "perspective": {"yfov": fov, "aspectRatio": 1.0, "znear": 0.01}}],
        "materials": [material("white", (0.75, 0.75, 0.75)), material("red", (0.85, 0.05, 0.05)),
                      material("door", (0.55, 0.40, 0.25)), material("light", (0.8, 0.8, 0.8), emission=15.0)],
        "accessors": accessors,
        "bufferViews": buffer_views,
        "buffers": [{"byteLength": len(buffer),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(buffer)).decode()}],
    }


for file, colour_shift in (("two_rooms.gltf", False), ("two_rooms_colour.gltf", True)):
    with open(file, "w") as f:
        json.dump(build(colour_shift), f, indent=1)
        f.write("\n")
