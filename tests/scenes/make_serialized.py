#!/usr/bin/env python3
"""Writes Mitsuba serialized files (the format of Mitsuba's documentation):
tests/scenes/two-meshes.serialized (version 4) of two meshes, an octahedron in
single precision with vertex normals and a tetrahedron in double precision with
texture coordinates and no normals, and tests/scenes/quad-v3.serialized
(version 3, no names) of two triangles. Mitsuba 3 renders the first in
tests/scenes/mitsuba/glossy.xml; tests/test_mitsuba_scenes.cpp reads both.

    python3 tests/scenes/make_serialized.py
"""
import math
import os
import struct
import zlib

HAS_NORMALS, HAS_TEXCOORDS, SINGLE, DOUBLE = 0x0001, 0x0002, 0x1000, 0x2000


def mesh(name, flags, positions, triangles, normals=None, texcoords=None, version=4):
    real = "d" if flags & DOUBLE else "f"
    named = name.encode() + b"\0" if version == 4 else b""
    body = struct.pack("<I", flags) + named + struct.pack("<QQ", len(positions), len(triangles))
    for block in (positions, normals, texcoords):
        for v in block or []:
            body += struct.pack("<" + real * len(v), *v)
    for t in triangles:
        body += struct.pack("<3I", *t)
    return struct.pack("<HH", 0x041C, version) + zlib.compress(body)


octahedron = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
octa_faces = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
s = 1 / math.sqrt(3)
tetrahedron = [(s, s, s), (s, -s, -s), (-s, s, -s), (-s, -s, s)]
tetra_faces = [(0, 1, 2), (0, 3, 1), (0, 2, 3), (1, 3, 2)]

meshes = [mesh("octahedron", HAS_NORMALS | SINGLE, octahedron, octa_faces, normals=octahedron),
          mesh("tetrahedron", HAS_TEXCOORDS | DOUBLE, tetrahedron, tetra_faces,
               texcoords=[(0, 0), (1, 0), (0, 1), (1, 1)])]


def write(name, meshes, offset_format):
    offsets, data = [], b""
    for m in meshes:
        offsets.append(len(data))
        data += m
    data += struct.pack("<%d%s" % (len(offsets), offset_format), *offsets) + struct.pack("<I", len(offsets))
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), name)
    with open(path, "wb") as f:
        f.write(data)
    print(path, len(data), "bytes")


write("two-meshes.serialized", meshes, "Q")
write("quad-v3.serialized", [mesh("", SINGLE, [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [(0, 1, 2), (0, 2, 3)], version=3)], "I")
