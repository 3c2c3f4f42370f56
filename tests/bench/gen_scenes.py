#!/usr/bin/env python3
"""Writes the whole-render benchmark scenes, each as csgrt JSON and as an equivalent POV-Ray file,
and the open-mesh scenes (MIT 6.837 format with an OBJ height field, for run_mesh_bench.py).

    python3 tests/bench/gen_scenes.py            # into tests/bench/scenes/ (checked in)

Every scene: 1920x1080, one sample per pixel, one point light with shadows, the same camera in
both renderers (csgrt's vertical fov is turned into POV-Ray's horizontal angle; POV-Ray's
left-handed frame is mirrored with a negative `right` so both images match). Light falloff: csgrt
divides intensity by r^2, POV-Ray uses fade_power 2 with fade_distance 1, i.e. 2 / (1 + r^2), so
the POV-Ray light gets half the intensity. Random scenes use fixed seeds: same seed, same files.
"""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "scenes")
WIDTH, HEIGHT = 1920, 1080

CUBE_CAMERA = dict(eye=(3.4, 2.6, 4.0), look_at=(0, 0, 0), fov=35)
LIGHT = dict(position=(5, 8, 6), intensity=120)


def fmt(v):
    return "%.6g" % v


def vec(v):
    return "[" + ", ".join(fmt(x) for x in v) + "]"


def pvec(v):
    return "<" + ", ".join(fmt(x) for x in v) + ">"


# --- Scene trees: ("box", lo, hi), ("sphere", c, r), ("cylinder", p0, p1, r),
#     (op, [children], material or None) with op in union / intersection / difference ---------

def leaves(node):
    if node[0] in ("union", "intersection", "difference"):
        return sum(leaves(c) for c in node[1])
    return 1


def to_json(node, indent):
    pad = " " * indent
    mat = ""
    if node[0] in ("union", "intersection", "difference"):
        if len(node) > 2 and node[2]:
            mat = ', "material": "%s"' % node[2]
        kids = [to_json(c, indent + 2) for c in node[1]]
        return '%s{ "%s": [\n%s\n%s]%s }' % (pad, node[0], ",\n".join(kids), pad, mat)
    if len(node) > 3 and node[-1] and isinstance(node[-1], str):
        mat = ', "material": "%s"' % node[-1]
    if node[0] == "box":
        body = '"box": { "min": %s, "max": %s }' % (vec(node[1]), vec(node[2]))
    elif node[0] == "sphere":
        body = '"sphere": { "center": %s, "radius": %s }' % (vec(node[1]), fmt(node[2]))
    elif node[0] == "cylinder":
        body = '"cylinder": { "p0": %s, "p1": %s, "radius": %s }' % (
            vec(node[1]), vec(node[2]), fmt(node[3]))
    else:
        raise ValueError(node[0])
    return "%s{ %s%s }" % (pad, body, mat)


def to_pov(node, indent, materials):
    pad = " " * indent
    if node[0] in ("union", "intersection", "difference"):
        kids = "\n".join(to_pov(c, indent + 2, materials) for c in node[1])
        tex = ""
        if len(node) > 2 and node[2]:
            tex = "\n%s  texture { T_%s }" % (pad, node[2])
        return "%s%s {\n%s%s\n%s}" % (pad, node[0], kids, tex, pad)
    tex = ""
    if len(node) > 3 and node[-1] and isinstance(node[-1], str):
        tex = " texture { T_%s }" % node[-1]
    if node[0] == "box":
        return "%sbox { %s, %s%s }" % (pad, pvec(node[1]), pvec(node[2]), tex)
    if node[0] == "sphere":
        return "%ssphere { %s, %s%s }" % (pad, pvec(node[1]), fmt(node[2]), tex)
    if node[0] == "cylinder":
        return "%scylinder { %s, %s, %s%s }" % (pad, pvec(node[1]), pvec(node[2]),
                                                fmt(node[3]), tex)
    raise ValueError(node[0])


def write_scene(name, title, tree, materials, camera=CUBE_CAMERA, light=LIGHT):
    os.makedirs(OUT, exist_ok=True)
    n = leaves(tree)
    bg = (0.1, 0.1, 0.12)
    ambient = 0.1
    mats = ",\n".join('    "%s": { "diffuse": %s }' % (k, vec(v)) for k, v in materials.items())
    with open(os.path.join(OUT, name + ".json"), "w") as f:
        f.write("// %s (%d primitives).\n// Written by tests/bench/gen_scenes.py; the same "
                "scene as %s.pov.\n" % (title, n, name))
        f.write('{\n  "camera": { "type": "perspective", "eye": %s, "look_at": %s, '
                '"up": [0, 1, 0], "fov": %s },\n' %
                (vec(camera["eye"]), vec(camera["look_at"]), fmt(camera["fov"])))
        f.write('  "image": { "width": %d, "height": %d, "samples": 1 },\n' % (WIDTH, HEIGHT))
        f.write('  "background": %s,\n  "ambient": %s,\n' % (vec(bg), vec([ambient] * 3)))
        f.write('  "lights": [ { "point": { "position": %s, "intensity": %s } } ],\n' %
                (vec(light["position"]), vec([light["intensity"]] * 3)))
        f.write('  "materials": {\n%s\n  },\n' % mats)
        f.write('  "scene":\n%s\n}\n' % to_json(tree, 2))

    aspect = WIDTH / HEIGHT
    hfov = 2 * math.degrees(math.atan(aspect * math.tan(math.radians(camera["fov"]) / 2)))
    with open(os.path.join(OUT, name + ".pov"), "w") as f:
        f.write("// %s (%d primitives).\n// Written by tests/bench/gen_scenes.py; the same "
                "scene as %s.json.\n// povray +I%s.pov +W%d +H%d +WT2 -A +Q9\n" %
                (title, n, name, name, WIDTH, HEIGHT))
        f.write("#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb 1 }\n")
        f.write("background { color rgb %s }\n" % pvec(bg))
        # A negative right vector gives POV-Ray the right-handed frame csgrt uses.
        f.write("camera {\n  perspective\n  location %s\n  up <0, 1, 0>\n  right <%s, 0, 0>\n"
                "  angle %s\n  look_at %s\n}\n" %
                (pvec(camera["eye"]), fmt(-aspect), fmt(hfov), pvec(camera["look_at"])))
        f.write("light_source { %s color rgb %s fade_distance 1 fade_power 2 }\n" %
                (pvec(light["position"]), pvec([light["intensity"] / 2] * 3)))
        for k, v in materials.items():
            f.write("#declare T_%s = texture { pigment { color rgb %s } "
                    "finish { ambient %s diffuse 1 specular 0 } }\n" % (k, pvec(v), fmt(ambient)))
        f.write(to_pov(tree, 0, materials) + "\n")
    return n


def classic():
    # (cube n sphere) - three cylinders along x, y and z: the README's example figure.
    cyl = [("cylinder", (-2, 0, 0), (2, 0, 0), 0.55), ("cylinder", (0, -2, 0), (0, 2, 0), 0.55),
           ("cylinder", (0, 0, -2), (0, 0, 2), 0.55)]
    tree = ("difference", [
        ("intersection", [("box", (-1, -1, -1), (1, 1, 1), "red"),
                          ("sphere", (0, 0, 0), 1.35, "blue")], None),
        ("union", cyl, "green")], None)
    return write_scene("classic", "The classic CSG figure: (cube n sphere) - three cylinders",
                       tree, {"red": (0.85, 0.12, 0.10), "blue": (0.15, 0.30, 0.85),
                              "green": (0.15, 0.70, 0.20)},
                       camera=dict(eye=(3.6, 2.8, 4.4), look_at=(0, 0, 0), fov=32))


def cube_minus_spheres(count, seed):
    # Centres uniform in the cube; for 300 spheres radii uniform in [0.05, 0.2] (the issue's
    # scene). Larger counts scale the radii by (300 / count)^(1/3), so the spheres remove the
    # same fraction of the cube (about a third) in finer grain: the scene stays a holed cube and
    # the comparison measures the cost of N, not of a cube eaten to dust (3000 spheres of the
    # 300's size would cover its volume four times over).
    rng = random.Random(seed)
    k = (300.0 / count) ** (1.0 / 3.0)
    spheres = [("sphere", tuple(round(rng.uniform(-1, 1), 4) for _ in range(3)),
                round(k * rng.uniform(0.05, 0.2), 4)) for _ in range(count)]
    tree = ("difference", [("box", (-1, -1, -1), (1, 1, 1), "stone"),
                           ("union", spheres, "pit")], None)
    return write_scene("cube_minus_%d_spheres" % count,
                       "A 2-unit cube minus %d random spheres (seed %d)" % (count, seed), tree,
                       {"stone": (0.8, 0.75, 0.65), "pit": (0.9, 0.45, 0.1)})


def menger(level):
    # The cube [-1, 1]^3 minus, at every level l, a square rod along each axis through the
    # middle of each of the 9^(l-1) cells of the face grid. Rods stick out of the cube by 0.1
    # so that no rod end lies on a cube face (POV-Ray would show coincident-surface speckles).
    rods = []
    for lvl in range(1, level + 1):
        cells = 3 ** (lvl - 1)
        cell = 2.0 / cells
        hole = cell / 3
        for i in range(cells):
            for j in range(cells):
                u = -1 + (i + 0.5) * cell
                v = -1 + (j + 0.5) * cell
                for axis in range(3):
                    lo, hi = [0.0] * 3, [0.0] * 3
                    a, b = [k for k in range(3) if k != axis]
                    lo[axis], hi[axis] = -1.1, 1.1
                    lo[a], hi[a] = u - hole / 2, u + hole / 2
                    lo[b], hi[b] = v - hole / 2, v + hole / 2
                    rods.append(("box", tuple(round(x, 9) for x in lo),
                                 tuple(round(x, 9) for x in hi)))
    tree = ("difference", [("box", (-1, -1, -1), (1, 1, 1), "stone"),
                           ("union", rods, "pit")], None)
    return write_scene("menger_%d" % level, "A Menger sponge, level %d" % level, tree,
                       {"stone": (0.8, 0.75, 0.65), "pit": (0.9, 0.45, 0.1)})


def union_of_spheres(count, seed):
    # Centres uniform in a 4-unit cube, radii uniform in [0.03, 0.12]: a dense cloud.
    rng = random.Random(seed)
    spheres = [("sphere", tuple(round(rng.uniform(-1.6, 1.6), 4) for _ in range(3)),
                round(rng.uniform(0.03, 0.12), 4)) for _ in range(count)]
    tree = ("union", spheres, "stone")
    return write_scene("union_%d_spheres" % count,
                       "A union of %d random spheres (seed %d)" % (count, seed), tree,
                       {"stone": (0.8, 0.75, 0.65)},
                       camera=dict(eye=(5.1, 3.9, 6.0), look_at=(0, 0, 0), fov=35),
                       light=dict(position=(7.5, 12, 9), intensity=270))


def open_height_field(nx, nz):
    # An open height field (no sides, no bottom: the OBJ reader makes it one triangle per face,
    # lone surfaces) over the same rectangle at every resolution, so a finer one covers the same
    # screen area, under a sphere that shadows it, seen by the same camera. Cells are 2 triangles.
    name = "open_mesh_%d" % (2 * nx * nz)
    os.makedirs(OUT, exist_ok=True)
    x0, x1, z0, z1 = -2.0, 2.0, -2.5, 2.5

    def height(x, z):
        return 0.25 * math.sin(2.1 * x) * math.cos(1.7 * z) + 0.1 * math.sin(3.3 * x + 2.3 * z)

    with open(os.path.join(OUT, name + ".obj"), "w") as f:
        f.write("# An open height field, %d x %d cells, %d triangles (tests/bench/gen_scenes.py)\n"
                % (nx, nz, 2 * nx * nz))
        for j in range(nz + 1):
            for i in range(nx + 1):
                x = x0 + (x1 - x0) * i / nx
                z = z0 + (z1 - z0) * j / nz
                f.write("v %s %s %s\n" % (fmt(x), fmt(height(x, z)), fmt(z)))
        for j in range(nz):
            for i in range(nx):
                a = j * (nx + 1) + i + 1  # OBJ indices start at 1
                b, c, d = a + 1, a + nx + 2, a + nx + 1
                f.write("f %d %d %d\nf %d %d %d\n" % (a, d, c, a, c, b))
    with open(os.path.join(OUT, name + ".txt"), "w") as f:
        f.write("""PerspectiveCamera {
    center 0 2.9 3.5
    direction 0 -0.6 -0.8
    up 0 1 0
    angle 50
}

Lights {
    numLights 1
    PointLight { position 2 6 3 color 1 1 1 attenuation 0 0 0.02 }
}

Background {
    color 0.1 0.1 0.12
    ambientLight 0.1 0.1 0.1
}

Materials {
    numMaterials 2
    Material { diffuseColor 0.8 0.75 0.65 }
    Material { diffuseColor 0.9 0.45 0.1 }
}

Group {
    numObjects 2
    MaterialIndex 0
    TriangleMesh { obj_file %s.obj }
    MaterialIndex 1
    Sphere { center 0.3 0.9 0.2 radius 0.5 }
}
""" % name)
    return 2 * nx * nz


def main():
    print("classic", classic())
    print("cube_minus_300_spheres", cube_minus_spheres(300, 300))
    print("cube_minus_3000_spheres", cube_minus_spheres(3000, 3000))
    print("menger_3", menger(3))
    print("union_10000_spheres", union_of_spheres(10000, 10000))
    # The same field at 16x the triangles: 80 x 100 and 20 x 25 cells.
    print("open_mesh_16000", open_height_field(80, 100))
    print("open_mesh_1000", open_height_field(20, 25))


if __name__ == "__main__":
    main()
