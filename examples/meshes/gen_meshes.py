#!/usr/bin/env python3
"""Writes the example meshes in this folder (closed, outward-oriented, CCW from outside):
icosphere.off (level-2 icosphere, radius 1), cube.stl (ASCII, [-1,1]^3) and lowpoly_blob.obj
(a level-2 icosphere pushed out radially into a rabbit-like head with two ears; star-shaped, so
still embedded). Run from anywhere: python3 gen_meshes.py"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def icosphere(level):
    p = (1 + math.sqrt(5)) / 2
    v = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p), (0, -1, -p),
         (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    norm = lambda a: tuple(x / math.sqrt(sum(y * y for y in a)) for x in a)
    v = [norm(a) for a in v]
    for _ in range(level):
        mid = {}

        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                v.append(norm(tuple((x + y) / 2 for x, y in zip(v[a], v[b]))))
                mid[k] = len(v) - 1
            return mid[k]
        nf = []
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return v, f


def fmt(x):
    return repr(round(x, 12))


def write_off(path, v, f):
    with open(path, "w") as o:
        o.write("OFF\n# level-2 icosphere, radius 1, vertices on the sphere\n")
        o.write(f"{len(v)} {len(f)} 0\n")
        for a in v:
            o.write(" ".join(fmt(x) for x in a) + "\n")
        for t in f:
            o.write("3 " + " ".join(map(str, t)) + "\n")


def write_stl_cube(path):
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    corner = lambda i: (1.0 if i & 1 else -1.0, 1.0 if i & 2 else -1.0, 1.0 if i & 4 else -1.0)
    with open(path, "w") as o:
        o.write("solid cube\n")
        for q in quads:
            for tri in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
                a, b, c = (corner(i) for i in tri)
                u = [b[k] - a[k] for k in range(3)]
                w = [c[k] - a[k] for k in range(3)]
                n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
                o.write("  facet normal %g %g %g\n    outer loop\n" % tuple(x / 4 for x in n))
                for p in (a, b, c):
                    o.write("      vertex %g %g %g\n" % p)
                o.write("    endloop\n  endfacet\n")
        o.write("endsolid cube\n")


def write_blob(path):
    v, f = icosphere(2)
    ears = [(-0.35, 0.9, 0.25), (0.35, 0.9, 0.25)]
    out = []
    for d in v:
        r = 1.0
        for e in ears:
            en = math.sqrt(sum(x * x for x in e))
            c = max(0.0, sum(a * b / en for a, b in zip(d, e)))
            r += 0.7 * c ** 10
        r += 0.12 * max(0.0, d[2]) ** 4  # a snout
        out.append(tuple(r * x for x in (d[0], d[1] * 0.9, d[2] * 1.1)))
    with open(path, "w") as o:
        o.write("# low-poly rabbit-like head: a radially displaced level-2 icosphere\no blob\n")
        for a in out:
            o.write("v " + " ".join(fmt(x) for x in a) + "\n")
        for t in f:
            o.write("f " + " ".join(str(i + 1) for i in t) + "\n")


if __name__ == "__main__":
    v, f = icosphere(2)
    write_off(os.path.join(HERE, "icosphere.off"), v, f)
    write_stl_cube(os.path.join(HERE, "cube.stl"))
    write_blob(os.path.join(HERE, "lowpoly_blob.obj"))
