#!/usr/bin/env python3
"""Writes the visual meshes of models/burger_description (our own shapes, in millimetres, as ROS
description packages ship them): meshes/burger_base.stl (binary STL: a rounded body with a lidar
on top) and meshes/tire.obj (a chamfered tyre round the z axis). Deterministic: running it again
gives the same bytes. Usage: scripts/make-burger-meshes.py [OUT_DIR]"""
import math
import os
import struct
import sys


def revolve(profile, segments):
    """Triangles of a closed solid of revolution about z: `profile` is a list of (r, z) from the
    bottom axis point round the outside to the top axis point (r = 0 at both ends)."""
    tris = []
    for s in range(segments):
        a0, a1 = 2 * math.pi * s / segments, 2 * math.pi * (s + 1) / segments
        for (r0, z0), (r1, z1) in zip(profile, profile[1:]):
            p00 = (r0 * math.cos(a0), r0 * math.sin(a0), z0)
            p01 = (r0 * math.cos(a1), r0 * math.sin(a1), z0)
            p10 = (r1 * math.cos(a0), r1 * math.sin(a0), z1)
            p11 = (r1 * math.cos(a1), r1 * math.sin(a1), z1)
            # outward (counter-clockwise seen from outside): the profile runs bottom to top
            if r0 > 0:
                tris.append((p00, p01, p11))
            if r1 > 0:
                tris.append((p00, p11, p10))
    return tris


def rounded_prism(sx, sy, corner, z0, z1, per_corner):
    """A box of footprint sx by sy (centred) with vertical edges rounded to `corner`, z0..z1."""
    ring = []
    cx, cy = sx / 2 - corner, sy / 2 - corner
    for q, (ox, oy) in enumerate([(cx, cy), (-cx, cy), (-cx, -cy), (cx, -cy)]):
        for k in range(per_corner + 1):
            a = math.pi / 2 * (q + k / per_corner)
            ring.append((ox + corner * math.cos(a), oy + corner * math.sin(a)))
    tris = []
    n = len(ring)
    for k in range(n):
        (x0, y0), (x1, y1) = ring[k], ring[(k + 1) % n]
        if (x0, y0) == (x1, y1):
            continue
        tris.append(((x0, y0, z0), (x1, y1, z0), (x1, y1, z1)))
        tris.append(((x0, y0, z0), (x1, y1, z1), (x0, y0, z1)))
        tris.append(((0, 0, z1), (x0, y0, z1), (x1, y1, z1)))  # top, seen from above
        tris.append(((0, 0, z0), (x1, y1, z0), (x0, y0, z0)))  # bottom, seen from below
    return tris


def normal(t):
    a, b, c = t
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    return [x / length for x in n]


def write_stl(path, tris):
    with open(path, "wb") as f:
        f.write(b"tocsim burger_base (mm)".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(t)))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(struct.pack("<H", 0))


def write_obj(path, tris):
    index, verts, faces = {}, [], []
    for t in tris:
        face = []
        for p in t:
            key = tuple(round(x, 6) for x in p)
            if key not in index:
                index[key] = len(verts) + 1
                verts.append(key)
            face.append(index[key])
        faces.append(face)
    with open(path, "w") as f:
        f.write("# tocsim tire (mm), axis z\n")
        for v in verts:
            f.write("v %.6f %.6f %.6f\n" % v)
        for a, b, c in faces:
            f.write("f %d %d %d\n" % (a, b, c))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "models", "burger_description", "meshes")
    os.makedirs(out, exist_ok=True)
    # body: 138 x 140 x 160 mm round the visual origin, a 35 mm lidar 40 mm tall on top
    body = rounded_prism(138, 140, 18, -80, 80, 6)
    lidar = [tuple((x, y, z + 80) for (x, y, z) in t)
             for t in revolve([(0, 0), (35, 0), (35, 34), (30, 40), (0, 40)], 32)]
    write_stl(os.path.join(out, "burger_base.stl"), body + lidar)
    # tyre: 33 mm radius, 18 mm wide, chamfered, with a hub recess
    tyre = [(0, -9), (24, -9), (31, -9), (33, -7), (33, 7), (31, 9), (24, 9), (0, 9)]
    write_obj(os.path.join(out, "tire.obj"), revolve(tyre, 36))


if __name__ == "__main__":
    main()
