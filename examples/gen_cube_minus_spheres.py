#!/usr/bin/env python3
"""Writes cube_minus_spheres.json: a 2-unit cube minus 300 seeded-random spheres.

The sphere centres lie near the cube's surface (a random face point pushed in or out by up to
0.1), so most spheres bite visible pits; radii are uniform in [0.05, 0.2]. Same seed, same file:
    python3 examples/gen_cube_minus_spheres.py > examples/cube_minus_spheres.json
"""
import random
import sys

SEED = 20240601
COUNT = 300


def main() -> None:
    rng = random.Random(SEED)
    spheres = []
    for _ in range(COUNT):
        axis = rng.randrange(3)
        side = rng.choice((-1.0, 1.0))
        c = [rng.uniform(-1.0, 1.0) for _ in range(3)]
        c[axis] = side * (1.0 + rng.uniform(-0.1, 0.1))
        r = rng.uniform(0.05, 0.2)
        spheres.append('      { "sphere": { "center": [%.4f, %.4f, %.4f], "radius": %.4f } }'
                       % (c[0], c[1], c[2], r))
    out = sys.stdout
    out.write("// A 2-unit cube minus %d seeded-random spheres (radius 0.05-0.2), written by\n"
              "// gen_cube_minus_spheres.py (seed %d). The pits show the cutters' material.\n"
              % (COUNT, SEED))
    out.write("""{
  "camera": { "type": "perspective", "eye": [3.4, 2.6, 4.0], "look_at": [0, 0, 0], "fov": 35 },
  "image": { "width": 800, "height": 600, "samples": 4 },
  "background": [0.1, 0.1, 0.12],
  "ambient": [0.1, 0.1, 0.1],
  "lights": [
    { "point": { "position": [5, 8, 6], "intensity": [120, 120, 120] } },
    { "directional": { "direction": [1, -1, -0.5], "color": [0.3, 0.3, 0.3] } }
  ],
  "materials": {
    "stone": { "diffuse": [0.8, 0.75, 0.65] },
    "pit":   { "diffuse": [0.9, 0.45, 0.1] }
  },
  "scene": {
    "difference": [
      { "box": { "min": [-1, -1, -1], "max": [1, 1, 1] }, "material": "stone" },
      { "union": [
""")
    out.write(",\n".join(spheres))
    out.write("""
      ], "material": "pit" }
    ]
  }
}
""")


if __name__ == "__main__":
    main()
