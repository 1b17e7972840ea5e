#!/usr/bin/env python3
"""Writes a generated city as one glTF 2.0 binary (.glb): the scale benchmark's scene.

    python3 scenes/city/make_city.py --triangles 1M --seed 1 -o city_1m.glb

--triangles N   the target triangle count (as drawn: an instanced mesh counts once per
                instance): an integer, or with a k / M suffix (50k, 1M, 2.5M, 10M); 1000 to 100M.
--seed S        the seed of the layout (an integer 0 .. 2^64-1) [1]
-o, --output    the .glb to write

What it makes (see README.md here): a street grid of square blocks around the origin. Each block
is a raised pad (sidewalk) with four buildings or, one block in seven, a park of trees. Buildings
are boxes (some with a tower on a podium) whose facades are cut into floors and bays, each bay a
window recessed into the wall (a few of them lit: emissive), under a parapet and a roof with
boxes and water tanks on it; every building is its own mesh. Trees (round and conifer), street
lamps (with an emissive lamp) and cars in six colours are shared meshes placed by node
instancing. Streets, sidewalks and the ground outside the city are tessellated grids. An
emissive sky dome and an emissive sun disk light the scene; a perspective camera looks down a
street.

How the count is reached: blocks are taken in order of distance from the origin; each block's
items (its pad and streets, then its buildings and props, in turn) are added until the running
triangle count reaches the target, so the last item overshoots it by at most one building. The
ground outside the city, the sky and the sun come on top (about 1 % at 1 M). The city grows
outward: a larger target keeps the smaller city's blocks, buildings and the camera's view, and adds
blocks around them.

Bit-identical output for the same arguments on any machine: the only randomness is a splitmix64
generator written out here; geometry uses integers and IEEE +, -, *, / and sqrt (all correctly
rounded), never libm's trigonometry or pow; circles come from repeatedly bisecting a square's
corners; float32 rounding happens once, when a value is packed; JSON numbers are Python's
shortest repr. (Python's float sum() is not used: its summation changed between versions.)
"""
import json
import math
import os
import struct
import sys
from array import array

M64 = (1 << 64) - 1


def fail(message):
    print(f"make_city.py: {message}", file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------------------------------------
# Randomness: splitmix64 (Steele, Lea and Flood 2014), one stream per item keyed by its place.

def mix64(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M64
    return z ^ (z >> 31)


class Rng:
    def __init__(self, *keys):
        s = 0x2545F4914F6CDD1D
        for k in keys:
            s = mix64((s + (k & M64) + 0x9E3779B97F4A7C15) & M64)
        self.state = s

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & M64
        return mix64(self.state)

    def uniform(self, lo=0.0, hi=1.0):
        return lo + (hi - lo) * ((self.next() >> 11) * (1.0 / 9007199254740992.0))

    def below(self, n):
        return self.next() % n

    def chance(self, p):
        return self.uniform() < p


# ---------------------------------------------------------------------------------------------
# Exact-enough geometry without libm trigonometry.

def circle(n):
    """(cos, sin) of 2 pi i / n for i in 0..n-1, n = 4 * 2^k: a square's corners bisected."""
    pts = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]
    while len(pts) < n:
        out = []
        for a, b in zip(pts, pts[1:] + pts[:1]):
            mx, my = a[0] + b[0], a[1] + b[1]
            length = math.sqrt(mx * mx + my * my)
            out += [a, (mx / length, my / length)]
        pts = out
    if len(pts) != n:
        raise ValueError(f"circle({n}): n must be 4 * 2^k")
    return pts


CIRCLE = {n: circle(n) for n in (8, 16, 32, 64)}


def normalize(x, y, z):
    length = math.sqrt(x * x + y * y + z * z)
    return (x / length, y / length, z / length)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def yaw_quaternion(k):
    """Rotation about +y by 2 pi k / 32, as glTF's (x, y, z, w)."""
    c, s = CIRCLE[64][k % 64] if k >= 0 else CIRCLE[64][(64 + k) % 64]
    return [0.0, s, 0.0, c]


# ---------------------------------------------------------------------------------------------
# Meshes: one primitive per material, float32 positions and normals, flat or smooth.

class Prim:
    __slots__ = ("pos", "nrm", "idx")

    def __init__(self):
        self.pos, self.nrm, self.idx = array("f"), array("f"), array("I")

    def vcount(self):
        return len(self.pos) // 3

    def quad(self, a, b, c, d, n):
        """Counter-clockwise seen from the side n points to; one flat normal."""
        base = len(self.pos) // 3
        self.pos.extend(a + b + c + d)
        self.nrm.extend(n + n + n + n)
        self.idx.extend((base, base + 1, base + 2, base, base + 2, base + 3))

    def quad_facing(self, pts, n):
        """A planar quad wound to face n, whatever the order of pts."""
        a, b, c = pts[0], pts[1], pts[2]
        e = cross((b[0] - a[0], b[1] - a[1], b[2] - a[2]), (c[0] - a[0], c[1] - a[1], c[2] - a[2]))
        if e[0] * n[0] + e[1] * n[1] + e[2] * n[2] < 0:
            pts = pts[::-1]
        self.quad(pts[0], pts[1], pts[2], pts[3], n)


class Mesh:
    def __init__(self, name):
        self.name = name
        self.prims = {}  # material index -> Prim, in first-use order

    def prim(self, material):
        p = self.prims.get(material)
        if p is None:
            p = self.prims[material] = Prim()
        return p

    def triangles(self):
        t = 0
        for p in self.prims.values():
            t += len(p.idx) // 3
        return t


def add_box(mesh, mat, x0, y0, z0, x1, y1, z1, bottom=False, top_mat=None):
    """An axis-aligned box, flat faces; no bottom face unless asked."""
    p = mesh.prim(mat)
    p.quad((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1), (0.0, 0.0, 1.0))
    p.quad((x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0), (0.0, 0.0, -1.0))
    p.quad((x1, y0, z1), (x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (1.0, 0.0, 0.0))
    p.quad((x0, y0, z0), (x0, y0, z1), (x0, y1, z1), (x0, y1, z0), (-1.0, 0.0, 0.0))
    mesh.prim(mat if top_mat is None else top_mat).quad(
        (x0, y1, z1), (x1, y1, z1), (x1, y1, z0), (x0, y1, z0), (0.0, 1.0, 0.0))
    if bottom:
        p.quad((x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1), (0.0, -1.0, 0.0))


def add_cylinder(mesh, mat, cx, cz, y0, y1, r, segments, rings=1, cap_mat=None, axis="y"):
    """A smooth-sided cylinder with a flat top cap (fan), along y, or along z for a wheel
    (then cx, cz are its x and y and y0, y1 its z range, and both ends are capped)."""
    ring = CIRCLE[segments]
    p = mesh.prim(mat)

    def place(c, s, h):
        if axis == "y":
            return (cx + r * c, h, cz + r * s)
        return (cx + r * c, cz + r * s, h)

    def normal(c, s):
        return (c, 0.0, s) if axis == "y" else (c, s, 0.0)

    base = p.vcount()
    for k in range(rings + 1):
        h = y0 + (y1 - y0) * k / rings if k < rings else y1
        for c, s in ring:
            p.pos.extend(place(c, s, h))
            p.nrm.extend(normal(c, s))
    for k in range(rings):
        r0, r1 = base + k * segments, base + (k + 1) * segments
        for i in range(segments):
            j = (i + 1) % segments
            if axis == "y":  # outward and counter-clockwise: angle grows from +x towards +z
                p.idx.extend((r0 + i, r1 + i, r1 + j, r0 + i, r1 + j, r0 + j))
            else:
                p.idx.extend((r0 + i, r0 + j, r1 + j, r0 + i, r1 + j, r1 + i))
    caps = [(y1, 1.0)] if axis == "y" else [(y1, 1.0), (y0, -1.0)]
    cp = mesh.prim(mat if cap_mat is None else cap_mat)
    for h, sign in caps:
        n = (0.0, sign, 0.0) if axis == "y" else (0.0, 0.0, sign)
        centre = cp.vcount()
        cp.pos.extend((cx, h, cz) if axis == "y" else (cx, cz, h))
        cp.nrm.extend(n)
        for c, s in ring:
            cp.pos.extend(place(c, s, h))
            cp.nrm.extend(n)
        for i in range(segments):
            j = (i + 1) % segments
            a, b = centre + 1 + i, centre + 1 + j
            # +y cap seen from above: x to z is clockwise, so (centre, b, a); +z cap: (centre, a, b).
            if (axis == "y") == (sign > 0):
                cp.idx.extend((centre, b, a))
            else:
                cp.idx.extend((centre, a, b))


def add_cone(mesh, mat, cx, cz, y0, y1, r, segments, rings):
    """A smooth cone, base radius r at y0, apex at y1 (no base)."""
    ring = CIRCLE[segments]
    h = y1 - y0
    p = mesh.prim(mat)
    base = p.vcount()
    for k in range(rings + 1):
        f = k / rings
        rk = r * (1.0 - f)
        y = y0 + h * f if k < rings else y1
        for c, s in ring:
            p.pos.extend((cx + rk * c, y, cz + rk * s))
            p.nrm.extend(normalize(h * c, r, h * s))
    for k in range(rings):
        r0, r1 = base + k * segments, base + (k + 1) * segments
        for i in range(segments):
            j = (i + 1) % segments
            if k == rings - 1:
                p.idx.extend((r0 + i, r1 + i, r0 + j))
            else:
                p.idx.extend((r0 + i, r1 + i, r1 + j, r0 + i, r1 + j, r0 + j))
    # the underside: a flat fan facing down
    d = mesh.prim(mat)
    centre = d.vcount()
    d.pos.extend((cx, y0, cz))
    d.nrm.extend((0.0, -1.0, 0.0))
    for c, s in ring:
        d.pos.extend((cx + r * c, y0, cz + r * s))
        d.nrm.extend((0.0, -1.0, 0.0))
    for i in range(segments):
        d.idx.extend((centre, centre + 1 + i, centre + 1 + (i + 1) % segments))


OCTAHEDRON = [((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))]
for _sx in (1.0, -1.0):
    for _sy in (1.0, -1.0):
        for _sz in (1.0, -1.0):
            if (_sx, _sy, _sz) != (1.0, 1.0, 1.0):
                a, b, c = (_sx, 0.0, 0.0), (0.0, _sy, 0.0), (0.0, 0.0, _sz)
                OCTAHEDRON.append((a, b, c) if _sx * _sy * _sz > 0 else (a, c, b))


def add_ellipsoid(mesh, mat, centre, radii, n):
    """A smooth ellipsoid: an octahedron's faces cut n x n, pushed onto the unit sphere, scaled."""
    p = mesh.prim(mat)
    cx, cy, cz = centre
    ax, ay, az = radii
    for A, B, C in OCTAHEDRON:
        base = p.vcount()
        rows = []
        for i in range(n + 1):
            for j in range(n + 1 - i):
                k = n - i - j
                x = (k * A[0] + i * B[0] + j * C[0]) / n
                y = (k * A[1] + i * B[1] + j * C[1]) / n
                z = (k * A[2] + i * B[2] + j * C[2]) / n
                ux, uy, uz = normalize(x, y, z)
                p.pos.extend((cx + ax * ux, cy + ay * uy, cz + az * uz))
                p.nrm.extend(normalize(ux / ax, uy / ay, uz / az))
            rows.append(n + 1 - i)
        # vertex (i, j) of this face is at base + offset[i] + j
        offset, o = [], 0
        for count in rows:
            offset.append(o)
            o += count
        for i in range(n):
            for j in range(n - i):
                v0 = base + offset[i] + j
                v1 = v0 + 1
                v2 = base + offset[i + 1] + j
                p.idx.extend((v0, v2, v1))  # (A, B, C) runs counter-clockwise seen from outside
                if j < n - i - 1:
                    p.idx.extend((v1, v2, v2 + 1))


# ---------------------------------------------------------------------------------------------
# Materials.

MATERIALS = []
MAT = {}


def material(name, rgb, roughness=0.9, metallic=0.0, emission=None, strength=1.0):
    m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0],
                                                "metallicFactor": metallic, "roughnessFactor": roughness}}
    if emission is not None:
        m["emissiveFactor"] = list(emission)
        if strength != 1.0:
            m["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": strength}}
    MAT[name] = len(MATERIALS)
    MATERIALS.append(m)


material("asphalt", (0.07, 0.07, 0.08))
material("sidewalk", (0.42, 0.41, 0.39))
material("grass", (0.12, 0.26, 0.07))
material("ground", (0.24, 0.21, 0.15))
FACADES = ["brick", "sandstone", "concrete", "plaster", "slate", "verdigris"]
material("brick", (0.42, 0.17, 0.11))
material("sandstone", (0.62, 0.52, 0.36))
material("concrete", (0.46, 0.46, 0.47))
material("plaster", (0.72, 0.70, 0.66))
material("slate", (0.20, 0.21, 0.24))
material("verdigris", (0.24, 0.40, 0.38))
material("glass", (0.04, 0.06, 0.09), roughness=0.25)
material("lit_window", (0.3, 0.25, 0.2), emission=(1.0, 0.78, 0.5), strength=1.6)
material("roof", (0.28, 0.28, 0.29))
material("rooftop_metal", (0.52, 0.53, 0.55), roughness=0.5)
material("bark", (0.22, 0.14, 0.08))
material("leaves", (0.10, 0.25, 0.05))
material("needles", (0.05, 0.17, 0.07))
material("lamp_post", (0.09, 0.09, 0.10), roughness=0.6)
material("lamp_light", (0.8, 0.8, 0.8), emission=(1.0, 0.86, 0.62), strength=12.0)
material("car_glass", (0.02, 0.03, 0.04), roughness=0.2)
material("tyre", (0.03, 0.03, 0.03))
CAR_PAINTS = ["red", "blue", "white", "black", "silver", "yellow"]
material("paint_red", (0.55, 0.04, 0.03), roughness=0.4)
material("paint_blue", (0.04, 0.12, 0.45), roughness=0.4)
material("paint_white", (0.80, 0.80, 0.78), roughness=0.4)
material("paint_black", (0.03, 0.03, 0.035), roughness=0.4)
material("paint_silver", (0.55, 0.56, 0.58), roughness=0.4)
material("paint_yellow", (0.75, 0.55, 0.05), roughness=0.4)
# The sky: three bands of an emissive dome (radiance in the scene's units), and the sun.
material("sky_horizon", (0.0, 0.0, 0.0), emission=(0.86, 0.90, 1.0), strength=0.6)
material("sky_middle", (0.0, 0.0, 0.0), emission=(0.50, 0.64, 1.0), strength=0.5)
material("sky_zenith", (0.0, 0.0, 0.0), emission=(0.32, 0.47, 1.0), strength=0.45)
SUN_RATIO = 0.15  # the sun disk's radius over its distance from the city's centre
SUN_ILLUMINANCE = 4.0  # at the centre, facing the sun: radiance 4 / pi from a white surface
# A Lambertian disk of radiance L and radius R seen on axis from distance D gives irradiance
# pi L R^2 / (D^2 + R^2).
material("sun", (0.0, 0.0, 0.0), emission=(1.0, 0.88, 0.72),
         strength=SUN_ILLUMINANCE * (1.0 + SUN_RATIO * SUN_RATIO) / (SUN_RATIO * SUN_RATIO) / math.pi)


# ---------------------------------------------------------------------------------------------
# City layout (metres; y up).

BLOCK = 64.0           # a block's pad, sidewalk included
STREET = 14.0          # asphalt between two pads
PITCH = BLOCK + STREET
SIDEWALK = 4.0
PAD_H = 0.15
PAD_CELLS = 8          # pad and ground grid: 8 m
STREET_CELLS = 3
FLOOR_H = 3.5
GROUND_FLOOR_H = 4.5
BAY = 4.0
PARAPET_H = 0.9
PARAPET_T = 0.3
RECESS = 0.25


def pad_breaks(centre):
    h = BLOCK / 2
    return [centre - h + BLOCK * k / PAD_CELLS for k in range(PAD_CELLS)] + [centre + h]


def facade(mesh, wall_mat, normal, coords, levels, windows, lit, fixed):
    """One wall of a box: a vertex grid over `coords` (positions along the wall, in the order of
    the wall's right-hand direction seen from outside) x `levels` (heights), with each cell in
    `windows` ((coord index, level index) of a window's opening) recessed into a window pane.
    `fixed` is the wall's x (normal along x) or z (normal along z)."""
    nx, _, nz = normal
    along_x = nz != 0.0

    def at(a, y, depth=0.0):
        if along_x:
            return (a, y, fixed - nz * depth)
        return (fixed - nx * depth, y, a)

    p = mesh.prim(wall_mat)
    base = p.vcount()
    ncols = len(coords)
    for y in levels:
        for a in coords:
            p.pos.extend(at(a, y))
            p.nrm.extend(normal)
    idx = p.idx
    for li in range(len(levels) - 1):
        r0 = base + li * ncols
        r1 = r0 + ncols
        for ci in range(ncols - 1):
            if (ci, li) in windows:
                continue
            idx.extend((r0 + ci, r0 + ci + 1, r1 + ci + 1, r0 + ci, r1 + ci + 1, r1 + ci))
    # the windows: four reveal faces and the pane
    if along_x:
        u = (1.0, 0.0, 0.0) if coords[-1] > coords[0] else (-1.0, 0.0, 0.0)
    else:
        u = (0.0, 0.0, 1.0) if coords[-1] > coords[0] else (0.0, 0.0, -1.0)
    neg_u = (-u[0], 0.0, -u[2])
    for (ci, li) in windows:
        a0, a1, y0, y1 = coords[ci], coords[ci + 1], levels[li], levels[li + 1]
        o00, o10, o11, o01 = at(a0, y0), at(a1, y0), at(a1, y1), at(a0, y1)
        i00, i10, i11, i01 = (at(a0, y0, RECESS), at(a1, y0, RECESS), at(a1, y1, RECESS), at(a0, y1, RECESS))
        p.quad_facing([o00, o10, i10, i00], (0.0, 1.0, 0.0))
        p.quad_facing([o01, o11, i11, i01], (0.0, -1.0, 0.0))
        p.quad_facing([o00, o01, i01, i00], u)
        p.quad_facing([o10, o11, i11, i10], neg_u)
        mesh.prim(MAT["lit_window"] if (ci, li) in lit else MAT["glass"]).quad(i00, i10, i11, i01, normal)


def grid_quads(prim, xs, zs, y, skip=None):
    """A horizontal vertex grid over xs x zs (increasing), facing up, without the cells skip(i, j)
    names (and without the vertices only they would use)."""
    index = {}
    up = (0.0, 1.0, 0.0)

    def vertex(i, j):
        v = index.get((i, j))
        if v is None:
            v = index[(i, j)] = prim.vcount()
            prim.pos.extend((xs[i], y, zs[j]))
            prim.nrm.extend(up)
        return v

    for j in range(len(zs) - 1):
        for i in range(len(xs) - 1):
            if skip is not None and skip(i, j):
                continue
            a, b, c, d = vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1)
            # seen from above (+y), x then z runs clockwise: (a, d, c, b) is counter-clockwise
            prim.idx.extend((a, d, c, a, c, b))


def splits(lo, hi, step):
    n = max(1, int((hi - lo) / step + 0.5))
    return [lo + (hi - lo) * k / n for k in range(n)] + [hi]


def add_block_box(mesh, rng, wall_mat, x0, z0, x1, z1, y0, floors, ground_floor, lit_p, style):
    """A box of `floors` floors from y0 with windowed facades, a parapet and a roof; returns the
    roof's height and its inner rectangle."""
    levels = [y0]
    window_rows = []
    y = y0
    for f in range(floors):
        fh = GROUND_FLOOR_H if (ground_floor and f == 0) else FLOOR_H
        sill = 0.3 if (ground_floor and f == 0) else style["sill"]
        head = fh - (0.5 if (ground_floor and f == 0) else style["head_gap"])
        levels += [y + sill, y + head]
        window_rows.append(len(levels) - 2)
        y = y + fh
        levels.append(y)
    roof_y = y
    levels.append(roof_y + PARAPET_H)
    shop_row = window_rows[0] if ground_floor else -1
    margin = style["margin"]
    # walls, each seen from outside, coordinates along its right-hand direction
    sides = [
        ((0.0, 0.0, 1.0), z1, x0, x1),    # +z face: right is +x
        ((0.0, 0.0, -1.0), z0, x1, x0),   # -z face: right is -x
        ((1.0, 0.0, 0.0), x1, z1, z0),    # +x face: right is -z
        ((-1.0, 0.0, 0.0), x0, z0, z1),   # -x face: right is +z
    ]
    for normal, fixed, a0, a1 in sides:
        length = a1 - a0 if a1 > a0 else a0 - a1
        bays = max(1, int(length / style["bay"] + 0.5))
        coords = []
        for b in range(bays):
            s0 = a0 + (a1 - a0) * b / bays
            s1 = a0 + (a1 - a0) * (b + 1) / bays
            coords += [s0, s0 + (s1 - s0) * margin, s1 - (s1 - s0) * margin]
        coords.append(a1)
        windows, lit = set(), set()
        for row in window_rows:
            p_lit = 0.35 if row == shop_row else lit_p
            for b in range(bays):
                cell = (3 * b + 1, row)
                windows.add(cell)
                if rng.chance(p_lit):
                    lit.add(cell)
        facade(mesh, wall_mat, normal, coords, levels, windows, lit, fixed)
    # parapet: top rim and inner faces, then the roof
    t = PARAPET_T
    ix0, iz0, ix1, iz1 = x0 + t, z0 + t, x1 - t, z1 - t
    py = roof_y + PARAPET_H
    w = mesh.prim(wall_mat)
    up = (0.0, 1.0, 0.0)
    w.quad_facing([(x0, py, z0), (x1, py, z0), (ix1, py, iz0), (ix0, py, iz0)], up)
    w.quad_facing([(x1, py, z0), (x1, py, z1), (ix1, py, iz1), (ix1, py, iz0)], up)
    w.quad_facing([(x1, py, z1), (x0, py, z1), (ix0, py, iz1), (ix1, py, iz1)], up)
    w.quad_facing([(x0, py, z1), (x0, py, z0), (ix0, py, iz0), (ix0, py, iz1)], up)
    w.quad_facing([(ix0, roof_y, iz0), (ix1, roof_y, iz0), (ix1, py, iz0), (ix0, py, iz0)], (0.0, 0.0, 1.0))
    w.quad_facing([(ix0, roof_y, iz1), (ix1, roof_y, iz1), (ix1, py, iz1), (ix0, py, iz1)], (0.0, 0.0, -1.0))
    w.quad_facing([(ix0, roof_y, iz0), (ix0, roof_y, iz1), (ix0, py, iz1), (ix0, py, iz0)], (1.0, 0.0, 0.0))
    w.quad_facing([(ix1, roof_y, iz0), (ix1, roof_y, iz1), (ix1, py, iz1), (ix1, py, iz0)], (-1.0, 0.0, 0.0))
    grid_quads(mesh.prim(MAT["roof"]), splits(ix0, ix1, 5.0), splits(iz0, iz1, 5.0), roof_y)
    return roof_y, (ix0, iz0, ix1, iz1)


def add_rooftop(mesh, rng, roof_y, rect, tall):
    ix0, iz0, ix1, iz1 = rect
    metal = MAT["rooftop_metal"]
    w, d = ix1 - ix0, iz1 - iz0
    for _ in range(1 + rng.below(3)):
        bw, bd, bh = rng.uniform(1.5, 4.0), rng.uniform(1.5, 3.0), rng.uniform(1.0, 2.2)
        if bw > w - 2.0 or bd > d - 2.0:
            continue
        x = ix0 + 1.0 + rng.uniform() * (w - 2.0 - bw)
        z = iz0 + 1.0 + rng.uniform() * (d - 2.0 - bd)
        add_box(mesh, metal, x, roof_y, z, x + bw, roof_y + bh, z + bd)
    if rng.chance(0.6) and w > 7.0 and d > 7.0:
        r = rng.uniform(1.2, 2.0)
        cx = ix0 + 1.0 + r + rng.uniform() * (w - 2.0 - 2.0 * r)
        cz = iz0 + 1.0 + r + rng.uniform() * (d - 2.0 - 2.0 * r)
        legs = roof_y + 1.2
        for lx, lz in ((-0.6, -0.6), (0.6, -0.6), (0.6, 0.6), (-0.6, 0.6)):
            add_box(mesh, metal, cx + lx * r - 0.1, roof_y, cz + lz * r - 0.1, cx + lx * r + 0.1, legs, cz + lz * r + 0.1)
        top = legs + rng.uniform(2.5, 4.0)
        add_cylinder(mesh, MAT["bark"], cx, cz, legs, top, r, 16, rings=3, cap_mat=MAT["bark"])
        add_cone(mesh, MAT["roof"], cx, cz, top, top + 0.8 * r, r * 1.08, 16, 2)
    if tall:
        h = rng.uniform(5.0, 12.0)
        cx, cz = (ix0 + ix1) / 2, (iz0 + iz1) / 2
        add_cylinder(mesh, metal, cx, cz, roof_y, roof_y + h, 0.12, 8, rings=4)


def add_building(mesh, rng, x0, z0, x1, z1, centre_distance):
    """A building on the lot [x0, x1] x [z0, z1] (pad top): returns nothing, fills `mesh`."""
    wall_mat = MAT[FACADES[rng.below(len(FACADES))]]
    style = {"bay": rng.uniform(3.2, 5.0), "margin": rng.uniform(0.14, 0.3),
             "sill": rng.uniform(0.8, 1.1), "head_gap": rng.uniform(0.5, 0.9)}
    # Downtown is taller: floors fall off with distance from the centre (rationally).
    f = centre_distance / 700.0
    top_floors = 3 + int(rng.uniform() * (4.0 + 26.0 / (1.0 + f * f)))
    lit_p = rng.uniform(0.01, 0.06)
    if top_floors >= 10 and rng.chance(0.55):
        podium = 2 + rng.below(3)
        roof_y, rect = add_block_box(mesh, rng, wall_mat, x0, z0, x1, z1, PAD_H, podium, True, lit_p, style)
        add_rooftop(mesh, rng, roof_y, rect, False)
        ix0, iz0, ix1, iz1 = rect
        w, d = ix1 - ix0, iz1 - iz0
        tw, td = w * rng.uniform(0.45, 0.7), d * rng.uniform(0.45, 0.7)
        tx = ix0 + (w - tw) * rng.uniform(0.2, 0.8)
        tz = iz0 + (d - td) * rng.uniform(0.2, 0.8)
        tower_mat = MAT[FACADES[rng.below(len(FACADES))]]
        roof_y, rect = add_block_box(mesh, rng, tower_mat, tx, tz, tx + tw, tz + td, roof_y, top_floors - podium,
                                     False, lit_p, style)
        add_rooftop(mesh, rng, roof_y, rect, True)
    else:
        roof_y, rect = add_block_box(mesh, rng, wall_mat, x0, z0, x1, z1, PAD_H, top_floors, True, lit_p, style)
        add_rooftop(mesh, rng, roof_y, rect, top_floors >= 12)


def add_pad(mesh, cx, cz, park):
    """A block's raised pad: the top as an 8 m grid, four curbs."""
    xs, zs = pad_breaks(cx), pad_breaks(cz)
    grid_quads(mesh.prim(MAT["grass" if park else "sidewalk"]), xs, zs, PAD_H)
    curb = mesh.prim(MAT["sidewalk"])
    x0, x1, z0, z1 = xs[0], xs[-1], zs[0], zs[-1]
    for i in range(len(xs) - 1):
        curb.quad((xs[i], 0.0, z1), (xs[i + 1], 0.0, z1), (xs[i + 1], PAD_H, z1), (xs[i], PAD_H, z1), (0.0, 0.0, 1.0))
        curb.quad((xs[i + 1], 0.0, z0), (xs[i], 0.0, z0), (xs[i], PAD_H, z0), (xs[i + 1], PAD_H, z0), (0.0, 0.0, -1.0))
    for i in range(len(zs) - 1):
        curb.quad((x1, 0.0, zs[i + 1]), (x1, 0.0, zs[i]), (x1, PAD_H, zs[i]), (x1, PAD_H, zs[i + 1]), (1.0, 0.0, 0.0))
        curb.quad((x0, 0.0, zs[i]), (x0, 0.0, zs[i + 1]), (x0, PAD_H, zs[i + 1]), (x0, PAD_H, zs[i]), (-1.0, 0.0, 0.0))


# ---------------------------------------------------------------------------------------------
# Props: shared meshes, in local coordinates (y up, standing on y = 0).

def make_round_tree():
    m = Mesh("tree_round")
    add_cylinder(m, MAT["bark"], 0.0, 0.0, 0.0, 3.2, 0.22, 16, rings=3)
    add_ellipsoid(m, MAT["leaves"], (0.0, 4.6, 0.0), (2.4, 2.1, 2.4), 10)
    add_ellipsoid(m, MAT["leaves"], (0.9, 5.9, 0.5), (1.6, 1.5, 1.6), 8)
    return m


def make_conifer():
    m = Mesh("tree_conifer")
    add_cylinder(m, MAT["bark"], 0.0, 0.0, 0.0, 1.6, 0.18, 16, rings=2)
    for y0, r, h in ((1.2, 2.2, 3.2), (2.9, 1.7, 2.8), (4.4, 1.2, 2.4)):
        add_cone(m, MAT["needles"], 0.0, 0.0, y0, y0 + h, r, 32, 4)
    return m


def make_lamp():
    m = Mesh("street_lamp")
    post = MAT["lamp_post"]
    add_cylinder(m, post, 0.0, 0.0, 0.0, 0.6, 0.16, 16, rings=1)
    add_cylinder(m, post, 0.0, 0.0, 0.6, 6.2, 0.07, 16, rings=4)
    add_box(m, post, -0.05, 6.05, -0.05, 1.6, 6.2, 0.05)
    # the head: a box whose underside is the lamp
    add_box(m, post, 1.2, 5.85, -0.2, 1.9, 6.1, 0.2)
    m.prim(MAT["lamp_light"]).quad((1.25, 5.84, -0.17), (1.85, 5.84, -0.17), (1.85, 5.84, 0.17), (1.25, 5.84, 0.17),
                                   (0.0, -1.0, 0.0))
    return m


CAR_BODY = [(-2.2, 0.72), (-2.15, 0.92), (-1.6, 0.98), (1.2, 0.96), (2.05, 0.88), (2.2, 0.66)]
CAR_CABIN = [(-1.45, 0.9), (-0.95, 1.42), (0.35, 1.46), (1.15, 0.9)]


def extrude_profile(mesh, mat_side, mat_top_for, profile, bottom, half_width):
    """A shape extruded across z from a profile of (x, top y) points over a flat bottom."""
    z0, z1 = -half_width, half_width
    side = mesh.prim(mat_side)
    for (xa, ya), (xb, yb) in zip(profile, profile[1:]):
        side.quad((xa, bottom, z1), (xb, bottom, z1), (xb, yb, z1), (xa, ya, z1), (0.0, 0.0, 1.0))
        side.quad((xb, bottom, z0), (xa, bottom, z0), (xa, ya, z0), (xb, yb, z0), (0.0, 0.0, -1.0))
    for k, ((xa, ya), (xb, yb)) in enumerate(zip(profile, profile[1:])):
        n = normalize(-(yb - ya), xb - xa, 0.0)
        mesh.prim(mat_top_for(k)).quad((xa, ya, z1), (xb, yb, z1), (xb, yb, z0), (xa, ya, z0), n)
    xa, ya = profile[0]
    xb, yb = profile[-1]
    side.quad((xa, bottom, z0), (xa, bottom, z1), (xa, ya, z1), (xa, ya, z0), (-1.0, 0.0, 0.0))
    side.quad((xb, bottom, z1), (xb, bottom, z0), (xb, yb, z0), (xb, yb, z1), (1.0, 0.0, 0.0))
    side.quad((xa, bottom, z0), (xb, bottom, z0), (xb, bottom, z1), (xa, bottom, z1), (0.0, -1.0, 0.0))


def make_car():
    """A car along +x: a body and a cabin extruded from profiles, four wheels. Material
    PAINT (a placeholder index) is the body's, swapped per colour variant."""
    m = Mesh("car")
    glass = MAT["car_glass"]
    extrude_profile(m, PAINT, lambda k: PAINT, CAR_BODY, 0.32, 0.9)
    extrude_profile(m, glass, lambda k: PAINT if k == 1 else glass, CAR_CABIN, 0.85, 0.78)
    for x in (-1.38, 1.38):
        for z0, z1 in ((0.7, 0.94), (-0.94, -0.7)):
            add_cylinder(m, MAT["tyre"], x, 0.34, z0, z1, 0.34, 32, rings=2, cap_mat=MAT["lamp_post"], axis="z")
    return m


PAINT = -1


# ---------------------------------------------------------------------------------------------
# The glb.

class Glb:
    def __init__(self):
        self.bin = bytearray()
        self.views, self.accessors, self.meshes, self.nodes = [], [], [], []

    def view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.views.append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data), "target": target})
        self.bin += data
        return len(self.views) - 1

    @staticmethod
    def raw(a):
        if sys.byteorder != "little":
            a = array(a.typecode, a)
            a.byteswap()
        return a.tobytes()

    def geometry(self, mesh):
        """Writes the mesh's primitives' data; returns [(attributes, indices accessor, material)]."""
        out = []
        for mat, p in mesh.prims.items():
            if not p.idx:
                continue
            n = p.vcount()
            pos_v = self.view(self.raw(p.pos), 34962)
            nrm_v = self.view(self.raw(p.nrm), 34962)
            if n <= 65536:
                idx = array("H", p.idx)
                ctype = 5123
            else:
                idx, ctype = p.idx, 5125
            idx_v = self.view(self.raw(idx), 34963)
            lo = [min(p.pos[k::3]) for k in range(3)]
            hi = [max(p.pos[k::3]) for k in range(3)]
            a = len(self.accessors)
            self.accessors += [
                {"bufferView": pos_v, "componentType": 5126, "count": n, "type": "VEC3", "min": lo, "max": hi},
                {"bufferView": nrm_v, "componentType": 5126, "count": n, "type": "VEC3"},
                {"bufferView": idx_v, "componentType": ctype, "count": len(p.idx), "type": "SCALAR"},
            ]
            out.append(({"POSITION": a, "NORMAL": a + 1}, a + 2, mat))
        return out

    def mesh(self, name, geometry, paint=None):
        prims = [{"attributes": attrs, "indices": ind, "material": paint if mat == PAINT else mat}
                 for attrs, ind, mat in geometry]
        self.meshes.append({"name": name, "primitives": prims})
        return len(self.meshes) - 1

    def write(self, path, extra):
        doc = {"asset": {"version": "2.0", "generator": "pbgi scenes/city/make_city.py"}}
        doc.update(extra)
        doc.update({"meshes": self.meshes, "nodes": self.nodes, "accessors": self.accessors,
                    "bufferViews": self.views, "buffers": [{"byteLength": len(self.bin)}]})
        text = json.dumps(doc, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        while len(self.bin) % 4:
            self.bin.append(0)
        total = 12 + 8 + len(text) + 8 + len(self.bin)
        with open(path, "wb") as f:
            f.write(struct.pack("<III", 0x46546C67, 2, total))
            f.write(struct.pack("<II", len(text), 0x4E4F534A))
            f.write(text)
            f.write(struct.pack("<II", len(self.bin), 0x004E4942))
            f.write(self.bin)


# ---------------------------------------------------------------------------------------------

def parse_count(text):
    t = text.strip()
    scale = 1
    if t[-1:] in ("k", "K"):
        scale, t = 1000, t[:-1]
    elif t[-1:] in ("m", "M"):
        scale, t = 1000000, t[:-1]
    try:
        if "." in t:
            whole, frac = t.split(".", 1)
            if not (whole.isdigit() or whole == "") or not frac.isdigit():
                raise ValueError
            value = (int(whole or "0") * 10 ** len(frac) + int(frac)) * scale // 10 ** len(frac)
        else:
            if not t.isdigit():
                raise ValueError
            value = int(t) * scale
    except ValueError:
        fail(f"--triangles {text}: must be a count like 50000, 50k, 1M or 2.5M")
    if not 1000 <= value <= 100000000:
        fail(f"--triangles {text}: must be from 1000 to 100M")
    return value


def parse_args(argv):
    opts = {"triangles": None, "seed": 1, "output": None}
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("-h", "--help"):
            print("\n\n".join(__doc__.split("\n\n")[:3]))
            sys.exit(0)
        if a not in ("--triangles", "--seed", "-o", "--output"):
            fail(f"unknown argument '{a}' (usage: make_city.py --triangles N [--seed S] -o OUT.glb)")
        if i + 1 >= len(argv):
            fail(f"{a}: needs a value")
        v = argv[i + 1]
        if a == "--triangles":
            opts["triangles"] = parse_count(v)
        elif a == "--seed":
            if not v.isdigit() or int(v) > M64:
                fail(f"--seed {v}: must be an integer from 0 to 2^64-1")
            opts["seed"] = int(v)
        else:
            opts["output"] = v
        i += 2
    if opts["triangles"] is None:
        fail("--triangles N is required (usage: make_city.py --triangles N [--seed S] -o OUT.glb)")
    if opts["output"] is None:
        fail("-o OUT.glb is required")
    if not opts["output"].lower().endswith(".glb"):
        fail(f"-o {opts['output']}: writes glTF binary, so the name must end in .glb")
    return opts


def block_order(limit):
    """Blocks (i, j) within |i|, |j| <= limit, nearest the centre first (integer keys)."""
    blocks = [(i, j) for i in range(-limit, limit + 1) for j in range(-limit, limit + 1)]
    blocks.sort(key=lambda b: (b[0] * b[0] + b[1] * b[1], b[0], b[1]))
    return blocks


def main(argv):
    opts = parse_args(argv)
    target, seed = opts["triangles"], opts["seed"]
    glb = Glb()
    nodes = glb.nodes

    # Shared prop meshes.
    props = {}
    for name, maker in (("tree_round", make_round_tree), ("tree_conifer", make_conifer), ("lamp", make_lamp)):
        m = maker()
        props[name] = (glb.mesh(m.name, glb.geometry(m)), m.triangles())
    car = make_car()
    car_geometry = glb.geometry(car)
    car_meshes = [glb.mesh(f"car_{c}", car_geometry, paint=MAT[f"paint_{c}"]) for c in CAR_PAINTS]
    car_tris = car.triangles()

    total = 0
    counts = {"buildings": 0, "building_triangles": 0, "instances": 0, "instanced_triangles": 0,
              "ground_triangles": 0}
    city = {}  # (i, j) -> park?

    def place(mesh_index, tris, x, z, yaw, y=PAD_H):
        nonlocal total
        node = {"mesh": mesh_index, "translation": [x, y, z]}
        if yaw % 32:
            node["rotation"] = yaw_quaternion(yaw)
        nodes.append(node)
        total += tris
        counts["instances"] += 1
        counts["instanced_triangles"] += tris

    def emit(mesh):
        nonlocal total
        t = mesh.triangles()
        nodes.append({"name": mesh.name, "mesh": glb.mesh(mesh.name, glb.geometry(mesh))})
        total += t
        return t

    limit = 1
    while (2 * limit + 1) * (2 * limit + 1) * 60000 < target * 2:
        limit += 1
    for (bi, bj) in block_order(limit + 2):
        if total >= target:
            break
        cx, cz = bi * PITCH, bj * PITCH
        rng = Rng(seed, bi, bj)
        park = (bi, bj) != (0, 0) and rng.below(7) == 0
        city[(bi, bj)] = park
        pad = Mesh(f"block_{bi}_{bj}")
        add_pad(pad, cx, cz, park)
        counts["ground_triangles"] += emit(pad)
        h = BLOCK / 2
        inner = h - SIDEWALK
        items = []
        if park:
            for gi in range(5):
                for gj in range(5):
                    prng = Rng(seed, bi, bj, 100 + gi * 5 + gj)
                    x = cx - inner + 2.0 + (2 * inner - 4.0) * gi / 4 + prng.uniform(-2.0, 2.0)
                    z = cz - inner + 2.0 + (2 * inner - 4.0) * gj / 4 + prng.uniform(-2.0, 2.0)
                    kind = "tree_round" if prng.chance(0.6) else "tree_conifer"
                    items.append(("prop", kind, x, z, prng.below(32)))
        else:
            half = inner
            lots = [(cx - half, cz - half, cx, cz), (cx, cz - half, cx + half, cz),
                    (cx - half, cz, cx, cz + half), (cx, cz, cx + half, cz + half)]
            for k, (x0, z0, x1, z1) in enumerate(lots):
                items.append(("building", k, x0, z0, x1, z1))
        # sidewalk and street props along the four sides
        side_items = []
        for side in range(4):
            srng = Rng(seed, bi, bj, 10 + side)
            # side 0: z = cz - h (street towards -z), 1: x = cx + h, 2: z = cz + h, 3: x = cx - h
            for k in range(6):
                t = -h + 6.0 + (2 * h - 12.0) * k / 5
                if side == 0:
                    tx, tz, ox, oz, yaw = cx + t, cz - h, 0.0, 1.0, 8
                elif side == 1:
                    tx, tz, ox, oz, yaw = cx + h, cz + t, -1.0, 0.0, 0
                elif side == 2:
                    tx, tz, ox, oz, yaw = cx - t, cz + h, 0.0, -1.0, 24
                else:
                    tx, tz, ox, oz, yaw = cx - h, cz - t, 1.0, 0.0, 16
                if k % 2 == 0:   # lamps at the curb, the arm over the street
                    side_items.append(("prop", "lamp", tx + ox * 0.6, tz + oz * 0.6, yaw))
                elif not park:   # trees along the sidewalk
                    kind = "tree_round" if srng.chance(0.7) else "tree_conifer"
                    side_items.append(("prop", kind, tx + ox * 2.2, tz + oz * 2.2, srng.below(32)))
                # parked cars in the street's nearer lane, along it
                if srng.chance(0.55):
                    car_yaw = (yaw + 8) % 32 if srng.chance(0.5) else (yaw + 24) % 32
                    side_items.append(("car", srng.below(len(CAR_PAINTS)), tx - ox * 2.4, tz - oz * 2.4, car_yaw))
        # interleave so that a partly filled last block is still mixed
        order = []
        n_b, n_s = len(items), len(side_items)
        for k in range(max(n_b, 1)):
            if k < n_b:
                order.append(items[k])
            lo, hi = k * n_s // max(n_b, 1), (k + 1) * n_s // max(n_b, 1)
            order += side_items[lo:hi]
        for item in order:
            if total >= target:
                break
            if item[0] == "building":
                _, k, x0, z0, x1, z1 = item
                lrng = Rng(seed, bi, bj, k)
                sx, sz = lrng.uniform(0.5, 2.5), lrng.uniform(0.5, 2.5)
                ex, ez = lrng.uniform(0.5, 2.5), lrng.uniform(0.5, 2.5)
                bx, bz = (x0 + x1) / 2, (z0 + z1) / 2
                m = Mesh(f"building_{bi}_{bj}_{k}")
                add_building(m, lrng, x0 + sx, z0 + sz, x1 - ex, z1 - ez, math.sqrt(bx * bx + bz * bz))
                counts["buildings"] += 1
                counts["building_triangles"] += emit(m)
            elif item[0] == "prop":
                _, kind, x, z, yaw = item
                place(props[kind][0], props[kind][1], x, z, yaw)
            else:
                _, colour, x, z, yaw = item
                place(car_meshes[colour], car_tris, x, z, yaw, y=0.0)

    # The ground: one grid whose lines run along every pad edge (no T-junctions at the curbs),
    # asphalt within the city's blocks' cells, earth beyond; coarser farther out.
    radius_blocks = 0
    for (bi, bj) in city:
        radius_blocks = max(radius_blocks, bi * bi + bj * bj)
    city_radius = (math.sqrt(radius_blocks) + 1.0) * PITCH
    dome = max(4.0 * city_radius, 1500.0)
    n = 0
    for (bi, bj) in city:
        n = max(n, abs(bi), abs(bj))
    edge = n * PITCH + PITCH / 2
    xs = [-edge]
    for i in range(-n, n + 1):
        c = i * PITCH
        xs += splits(c - PITCH / 2, c - BLOCK / 2, STREET / STREET_CELLS)[1:]
        xs += pad_breaks(c)[1:]
        xs += splits(c + BLOCK / 2, c + PITCH / 2, STREET / STREET_CELLS)[1:]
    far = []
    step, x = PITCH, edge
    while x < dome * 1.05:
        step = step * 1.5
        x = x + step
        far.append(x)
    xs = [-v for v in reversed(far)] + xs + far
    asphalt, earth = Mesh("streets"), Mesh("ground")

    def cell_kind(i, j):
        mx, mz = (xs[i] + xs[i + 1]) / 2, (xs[j] + xs[j + 1]) / 2
        bi, bj = math.floor(mx / PITCH + 0.5), math.floor(mz / PITCH + 0.5)
        if (bi, bj) not in city:
            return "earth"
        h = BLOCK / 2
        if abs(mx - bi * PITCH) < h and abs(mz - bj * PITCH) < h:
            return "pad"
        return "asphalt"

    kinds = [[cell_kind(i, j) for i in range(len(xs) - 1)] for j in range(len(xs) - 1)]
    grid_quads(asphalt.prim(MAT["asphalt"]), xs, xs, 0.0, skip=lambda i, j: kinds[j][i] != "asphalt")
    grid_quads(earth.prim(MAT["ground"]), xs, xs, 0.0, skip=lambda i, j: kinds[j][i] != "earth")
    for m in (asphalt, earth):
        counts["ground_triangles"] += emit(m)

    # The sky: a dome of three emissive bands, facing in, and the sun disk inside it.
    sky = Mesh("sky")
    ring = CIRCLE[32]
    elevations = CIRCLE[32][:9]  # 0 .. 90 degrees in 11.25 degree steps
    bands = ["sky_horizon", "sky_middle", "sky_middle", "sky_middle", "sky_middle", "sky_zenith", "sky_zenith",
             "sky_zenith"]
    for e in range(8):
        p = sky.prim(MAT[bands[e]])
        (c0, s0), (c1, s1) = elevations[e], elevations[e + 1]
        base = p.vcount()
        for ce, se in ((c0, s0), (c1, s1)):
            for c, s in ring:
                ux, uy, uz = ce * c, se, ce * s
                p.pos.extend((dome * ux, dome * uy, dome * uz))
                p.nrm.extend((-ux, -uy, -uz))
        for i in range(32):
            j = (i + 1) % 32
            a, b, cc, d = base + i, base + j, base + 32 + j, base + 32 + i
            # counter-clockwise seen from inside
            if e < 7:
                p.idx.extend((a, b, cc, a, cc, d))
            else:
                p.idx.extend((a, b, d))  # the top ring meets at the zenith
    emit(sky)
    # The sun: behind the camera's left shoulder, about 28 degrees up.
    sd = normalize(-0.55, 0.5, -0.75)
    distance = dome * 0.8
    radius = distance * SUN_RATIO
    sun = Mesh("sun")
    sp = sun.prim(MAT["sun"])
    inward = (-sd[0], -sd[1], -sd[2])
    e1 = normalize(*cross(sd, (0.0, 1.0, 0.0)))
    e2 = cross(e1, sd)
    centre = (sd[0] * distance, sd[1] * distance, sd[2] * distance)
    sp.pos.extend(centre)
    sp.nrm.extend(inward)
    for c, s in CIRCLE[32]:
        sp.pos.extend(tuple(centre[k] + radius * (c * e1[k] + s * e2[k]) for k in range(3)))
        sp.nrm.extend(inward)
    for i in range(32):
        a, b = 1 + i, 1 + (i + 1) % 32
        sp.idx.extend((0, a, b))
    if cross((sp.pos[3] - sp.pos[0], sp.pos[4] - sp.pos[1], sp.pos[5] - sp.pos[2]),
             (sp.pos[6] - sp.pos[0], sp.pos[7] - sp.pos[1], sp.pos[8] - sp.pos[2]))[1] > 0:
        for t in range(0, len(sp.idx), 3):
            sp.idx[t + 1], sp.idx[t + 2] = sp.idx[t + 2], sp.idx[t + 1]
    emit(sun)

    # The camera: 22 m over the crossing south of the centre (between block columns 0 and 1,
    # rows -2 and -1), looking north (+z) up the street, turned a little east (+x, the image's
    # left) and down: a three-quarter view down the street.
    eye = (PITCH / 2, 22.0, -1.5 * PITCH)
    fwd = normalize(0.33, -0.19, 1.0)
    zc = (-fwd[0], -fwd[1], -fwd[2])
    xc = normalize(*cross((0.0, 1.0, 0.0), zc))
    yc = cross(zc, xc)
    nodes.append({"name": "camera", "camera": 0,
                  "matrix": [xc[0], xc[1], xc[2], 0.0, yc[0], yc[1], yc[2], 0.0, zc[0], zc[1], zc[2], 0.0,
                             eye[0], eye[1], eye[2], 1.0]})
    extra = {
        "extensionsUsed": ["KHR_materials_emissive_strength"],
        "scene": 0,
        "scenes": [{"name": "city", "nodes": list(range(len(nodes)))}],
        "cameras": [{"name": "street", "type": "perspective", "perspective": {"yfov": 0.87, "znear": 0.5}}],
        "materials": MATERIALS,
    }
    try:
        glb.write(opts["output"], extra)
    except OSError as e:
        fail(f"-o {opts['output']}: cannot write: {e.strerror}")
    print(f"{opts['output']}: {total} triangles (target {target}): {counts['buildings']} buildings "
          f"{counts['building_triangles']}, {counts['instances']} instances {counts['instanced_triangles']}, "
          f"ground {counts['ground_triangles']}; {len(city)} blocks, {len(glb.bin)} bytes of geometry")


if __name__ == "__main__":
    main(sys.argv[1:])
