#!/usr/bin/env python3
"""Writes the hollow box with a door (issue 24's door case) as OBJ: a cube of side S with walls
T thick, whose only opening is a square door of side D through the +x wall (outer faces facing
out, the cavity's faces facing into it, the door's tunnel facing into the tunnel).

    gen_door_box.py OUT.obj [S T D]      # default 10 0.2 0.6 (metres)
"""
import sys


def main():
    out = sys.argv[1]
    s, t, d = (float(x) for x in sys.argv[2:5]) if len(sys.argv) >= 5 else (10.0, 0.2, 0.6)
    verts, faces = [], []

    def quad(p, normal):
        # p: four corners of a planar quad; orient it counter-clockwise about `normal`.
        a, b, c = p[0], p[1], p[2]
        u = [b[i] - a[i] for i in range(3)]
        v = [c[i] - a[i] for i in range(3)]
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        if sum(n[i] * normal[i] for i in range(3)) < 0:
            p = p[::-1]
        base = len(verts) + 1
        verts.extend(p)
        faces.append((base, base + 1, base + 2))
        faces.append((base, base + 2, base + 3))

    def box(lo, hi, sign):
        # Five faces of the box (all but +x), facing out (sign 1) or in (sign -1); the +x face
        # with a square hole of side d about its centre.
        x0, y0, z0 = lo
        x1, y1, z1 = hi
        quad([(x0, y0, z0), (x0, y1, z0), (x0, y1, z1), (x0, y0, z1)], (-sign, 0, 0))
        quad([(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)], (0, -sign, 0))
        quad([(x0, y1, z0), (x1, y1, z0), (x1, y1, z1), (x0, y1, z1)], (0, sign, 0))
        quad([(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0)], (0, 0, -sign))
        quad([(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], (0, 0, sign))
        cy, cz = 0.5 * (y0 + y1), 0.5 * (z0 + z1)
        h0, h1 = cy - d / 2, cy + d / 2
        g0, g1 = cz - d / 2, cz + d / 2
        n = (sign, 0, 0)
        quad([(x1, y0, z0), (x1, y1, z0), (x1, y1, g0), (x1, y0, g0)], n)
        quad([(x1, y0, g1), (x1, y1, g1), (x1, y1, z1), (x1, y0, z1)], n)
        quad([(x1, y0, g0), (x1, h0, g0), (x1, h0, g1), (x1, y0, g1)], n)
        quad([(x1, h1, g0), (x1, y1, g0), (x1, y1, g1), (x1, h1, g1)], n)

    box((0, 0, 0), (s, s, s), 1)
    box((t, t, t), (s - t, s - t, s - t), -1)
    c = 0.5 * s
    y0, y1 = c - d / 2, c + d / 2
    xa, xb = s - t, s
    quad([(xa, y0, y0), (xb, y0, y0), (xb, y1, y0), (xa, y1, y0)], (0, 0, 1))
    quad([(xa, y0, y1), (xb, y0, y1), (xb, y1, y1), (xa, y1, y1)], (0, 0, -1))
    quad([(xa, y0, y0), (xb, y0, y0), (xb, y0, y1), (xa, y0, y1)], (0, 1, 0))
    quad([(xa, y1, y0), (xb, y1, y0), (xb, y1, y1), (xa, y1, y1)], (0, -1, 0))
    with open(out, "w") as f:
        for v in verts:
            f.write("v %.9g %.9g %.9g\n" % v)
        for a, b, cc in faces:
            f.write("f %d %d %d\n" % (a, b, cc))


if __name__ == "__main__":
    main()
