#!/usr/bin/env python3
"""Write the library's "pipe" model: a closed cylinder mesh as ASCII PLY.

Radius 0.05 m, length 0.40 m, axis along z, centred at the origin (z from
-0.20 to +0.20 m), 64 segments around, rings along the length so that the
side triangles are about as long as they are wide (not slivers), and flat
caps (a fan around a centre vertex, with one inner ring so that the cap
triangles are not long needles). Coordinates in metres. Python 3 standard
library only.

Usage: make_pipe.py [OUT.ply] [--radius R] [--length L] [--segments N]
"""
import argparse
import math


def cylinder_mesh(radius, length, segments):
    """Vertices and outward-oriented (counter-clockwise) triangles."""
    # Rings along the length: side edges about as long as the arc between
    # two segments.
    arc = 2.0 * math.pi * radius / segments
    rings = max(2, int(round(length / arc)) + 1)
    verts = []
    for k in range(rings):
        z = -0.5 * length + length * k / (rings - 1)
        for i in range(segments):
            a = 2.0 * math.pi * i / segments
            verts.append((radius * math.cos(a), radius * math.sin(a), z))
    faces = []
    for k in range(rings - 1):
        for i in range(segments):
            j = (i + 1) % segments
            a, b = k * segments + i, k * segments + j
            c, d = a + segments, b + segments
            faces.append((a, b, d))
            faces.append((a, d, c))
    # Caps: an inner ring at half the radius, then a fan to the centre.
    for end, z in ((0, -0.5 * length), (rings - 1, 0.5 * length)):
        outer0 = end * segments
        inner0 = len(verts)
        for i in range(segments):
            a = 2.0 * math.pi * (i + 0.5) / segments
            verts.append((0.5 * radius * math.cos(a), 0.5 * radius * math.sin(a), z))
        centre = len(verts)
        verts.append((0.0, 0.0, z))
        top = z > 0
        for i in range(segments):
            j = (i + 1) % segments
            o_i, o_j = outer0 + i, outer0 + j
            n_i, n_p = inner0 + i, inner0 + (i - 1) % segments
            # Ring between the outer rim and the inner ring.
            tris = [(o_i, n_i, o_j), (o_i, n_p, n_i), (n_i, centre, inner0 + j)]
            # These run clockwise seen from +z: reversed on the top cap so
            # that its normal is +z, kept on the bottom one (normal -z).
            for t in tris:
                faces.append((t[0], t[2], t[1]) if top else t)
    return verts, faces


def signed_volume(verts, faces):
    v = 0.0
    for a, b, c in faces:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = verts[a], verts[b], verts[c]
        v += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx)
              + az * (bx * cy - by * cx)) / 6.0
    return v


def write_ply(path, verts, faces):
    with open(path, "w", encoding="ascii") as f:
        f.write("ply\nformat ascii 1.0\n")
        f.write("comment artisan benchmark pipe: closed cylinder, metres\n")
        f.write(f"element vertex {len(verts)}\n")
        f.write("property float x\nproperty float y\nproperty float z\n")
        f.write(f"element face {len(faces)}\n")
        f.write("property list uchar int vertex_indices\nend_header\n")
        for x, y, z in verts:
            f.write(f"{x:.7f} {y:.7f} {z:.7f}\n")
        for a, b, c in faces:
            f.write(f"3 {a} {b} {c}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default="pipe.ply")
    ap.add_argument("--radius", type=float, default=0.05)
    ap.add_argument("--length", type=float, default=0.40)
    ap.add_argument("--segments", type=int, default=64)
    a = ap.parse_args()
    verts, faces = cylinder_mesh(a.radius, a.length, a.segments)
    vol = signed_volume(verts, faces)
    expect = math.pi * a.radius ** 2 * a.length
    # The polygon's area is a little under the circle's.
    if not (0.97 * expect < vol <= expect):
        raise SystemExit(f"make_pipe: bad orientation or volume {vol} (expected ~{expect})")
    write_ply(a.out, verts, faces)
    print(f"wrote {a.out}: {len(verts)} vertices, {len(faces)} triangles, "
          f"radius {a.radius} m, length {a.length} m, volume {vol:.6f} m^3")


if __name__ == "__main__":
    main()
