#!/usr/bin/env python3
"""scenes/city/make_city.py: the same arguments give the same bytes, a valid .glb with about the
asked-for triangle count, and pbgi renders it lit.

Usage: city_test.py PBGI MAKE_CITY WORK_DIR
Generates the 50k city twice (compares the files), checks the glb's header and chunks and the
count, renders it at 64 x 64 and decodes the PNG (zlib, the five PNG filters) to check that the
image is neither black nor white.
"""
import json
import os
import struct
import subprocess
import sys
import zlib

TARGET = 50000


def fail(message):
    print(f"city_test: FAIL: {message}")
    sys.exit(1)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")
    return r


def glb_triangles(path):
    data = open(path, "rb").read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != 0x46546C67 or version != 2 or length != len(data):
        fail(f"{path}: not a glTF 2 binary of its own length")
    json_len, json_type = struct.unpack_from("<II", data, 12)
    if json_type != 0x4E4F534A or json_len % 4:
        fail(f"{path}: first chunk is not padded JSON")
    doc = json.loads(data[20:20 + json_len])
    bin_off = 20 + json_len
    bin_len, bin_type = struct.unpack_from("<II", data, bin_off)
    if bin_type != 0x004E4942 or bin_off + 8 + bin_len != len(data) or doc["buffers"][0]["byteLength"] > bin_len:
        fail(f"{path}: second chunk is not the buffer")
    per_mesh = []
    for mesh in doc["meshes"]:
        t = 0
        for p in mesh["primitives"]:
            acc = doc["accessors"][p["indices"]]
            view = doc["bufferViews"][acc["bufferView"]]
            if view["byteOffset"] + view["byteLength"] > bin_len:
                fail(f"{path}: bufferView past the buffer")
            t += acc["count"] // 3
        per_mesh.append(t)
    drawn = 0
    for node in doc["nodes"]:
        if "mesh" in node:
            drawn += per_mesh[node["mesh"]]
    if not any("camera" in n for n in doc["nodes"]):
        fail(f"{path}: no camera node")
    if not any("emissiveFactor" in m for m in doc["materials"]):
        fail(f"{path}: no emissive material")
    return drawn


def png_rgb(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path}: not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack_from(">I4s", data, pos)
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack_from(">IIBB", body)
            if depth != 8 or colour not in (2, 6):
                fail(f"{path}: expected 8-bit RGB or RGBA")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return [v for row in rows for i, v in enumerate(row) if i % channels < 3]


def main():
    pbgi, make_city, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    a, b = os.path.join(work, "city_a.glb"), os.path.join(work, "city_b.glb")
    out = run([sys.executable, make_city, "--triangles", str(TARGET), "--seed", "7", "-o", a]).stdout
    run([sys.executable, make_city, "--triangles", str(TARGET), "--seed", "7", "-o", b])
    if open(a, "rb").read() != open(b, "rb").read():
        fail("two runs with the same arguments wrote different files")
    drawn = glb_triangles(a)
    if not TARGET <= drawn <= TARGET * 1.5:
        fail(f"{drawn} triangles drawn for a target of {TARGET}")
    if f" {drawn} triangles" not in out:
        fail(f"the generator's summary does not give the {drawn} triangles the file draws: {out.strip()}")
    png, stats = os.path.join(work, "city.png"), os.path.join(work, "city.json")
    if os.path.exists(stats):
        os.remove(stats)
    run([pbgi, a, "-o", png, "--width", "64", "--height", "64", "--stats-json", stats, "--quiet"])
    rendered = json.loads(open(stats).read().splitlines()[0])["triangles"]
    if rendered != drawn:
        fail(f"pbgi drew {rendered} triangles, the file has {drawn}")
    px = png_rgb(png)
    mean = 0
    for v in px:
        mean += v
    mean /= len(px)
    lit = len([v for v in px if v > 0])
    if not (lit > len(px) // 2 and 20 < mean < 235):
        fail(f"the image is not lit: mean {mean:.1f}/255, {lit} of {len(px)} channel values above 0")
    print(f"city_test: ok: {drawn} triangles, identical files, image mean {mean:.1f}/255")


main()
