#!/usr/bin/env python3
"""A scan-sized PLY of triangle strips and its face-list twin, for loading benchmarks.

A torus of W x H vertices stored as one `tristrips` row (binary little endian, int indices),
one strip per band of the tube, bands joined alternately by a -1 restart and by a degenerate
run (4 degenerate triangles), as strip generators write them; the twin lists the same
2 W H triangles as faces. The default 500 x 268 is about the size of the Igea scan
(134,000 vertices, 268,000 triangles).

Usage: benchmarks/gen_strips_ply.py STRIPS.ply TWIN.ply [W H]
"""
import math
import struct
import sys


def main():
    strips_path, twin_path = sys.argv[1], sys.argv[2]
    w = int(sys.argv[3]) if len(sys.argv) > 3 else 500
    h = int(sys.argv[4]) if len(sys.argv) > 4 else 268
    verts = []
    for j in range(h):
        for i in range(w):
            u, v = 2 * math.pi * i / w, 2 * math.pi * j / h
            verts.append(((2 + 0.7 * math.cos(v)) * math.cos(u),
                          (2 + 0.7 * math.cos(v)) * math.sin(u), 0.7 * math.sin(v)))

    def vid(i, j):
        return (j % h) * w + (i % w)

    strip, triangles = [], []
    for j in range(h):
        band = []
        for i in range(w + 1):
            band += [vid(i, j + 1), vid(i, j)]
        for k in range(len(band) - 2):
            a, b, c = band[k], band[k + 1], band[k + 2]
            triangles.append((a, b, c) if k % 2 == 0 else (b, a, c))
        if strip:
            strip += [-1] if j % 2 == 0 else [strip[-1], band[0]]
        strip += band
    vertex_bytes = b"".join(struct.pack("<fff", *p) for p in verts)
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
              "property float y\nproperty float z\n" % len(verts))
    with open(strips_path, "wb") as f:
        f.write((header + "element tristrips 1\nproperty list int int vertex_indices\n"
                 "end_header\n").encode())
        f.write(vertex_bytes)
        f.write(struct.pack("<i", len(strip)) + struct.pack("<%di" % len(strip), *strip))
    with open(twin_path, "wb") as f:
        f.write((header + "element face %d\nproperty list uchar int vertex_indices\n"
                 "end_header\n" % len(triangles)).encode())
        f.write(vertex_bytes)
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in triangles))
    print("%d vertices, %d triangles, %d strip indices" % (len(verts), len(triangles), len(strip)))


if __name__ == "__main__":
    main()
