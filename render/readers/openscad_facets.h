// Spheres and cylinders tessellated exactly as OpenSCAD 2021.01 does (src/primitives.cc and
// Calc::get_fragments_from_r), so that csgrt's spans of a model can be compared with the mesh
// OpenSCAD exports from it.
//
//   fragments: r < GRID_FINE (2^-20) -> 3; $fn > 0 -> max(floor($fn), 3) (2021 truncates; later
//              versions round up); else ceil(max(min(360 / $fa, 2 pi r / $fs), 5)).
//   circle:    vertex i at angle 360 i / n degrees, radius r, with OpenSCAD's exact sin/cos at
//              multiples of 30 and 90 degrees.
//   sphere:    (n + 1) / 2 rings of n vertices at polar angle 180 (i + 1/2) / rings (no pole
//              vertices), z = r cos(angle), ring radius r sin(angle); flat caps on the first and
//              last ring.
//   cylinder:  circles of n vertices at the bottom (r1) and top (r2); a zero radius is one apex.
//
// Every band between two rings joins vertices at equal angles, so each quad is a planar
// trapezoid and the solid does not depend on how OpenSCAD splits it into triangles.
#pragma once

#include "primitives/polymesh.h"

namespace csgrt {

// OpenSCAD's special variables; its defaults are $fn = 0, $fa = 12, $fs = 2.
struct OpenScadResolution {
  double fn = 0, fa = 12, fs = 2;
};

int OpenScadFragments(double r, const OpenScadResolution& res);

// OpenSCAD's sin/cos of an angle in degrees: exact at 0, 30 (sin), 60 (cos), 90 and their
// mirror images, std::sin/std::cos of the radian angle elsewhere.
double OpenScadSinDegrees(double degrees);
double OpenScadCosDegrees(double degrees);

// Closed, outward-oriented meshes (counter-clockwise seen from outside). r > 0, h > 0,
// r1, r2 >= 0 and not both 0 (the caller drops the cases OpenSCAD makes empty).
PolyMesh OpenScadSphereMesh(double r, const OpenScadResolution& res);
PolyMesh OpenScadCylinderMesh(double h, double r1, double r2, bool center,
                              const OpenScadResolution& res);

}  // namespace csgrt
