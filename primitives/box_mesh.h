// An axis-aligned box as a closed triangle mesh, for the code that needs a box's triangles
// (projection's sections and mesh booleans, the tests' meshes).
#pragma once

#include "primitives/polymesh.h"

namespace csgrt {

// The box [lo, hi] as 12 triangles, outward and counter-clockwise seen from outside; corner i
// (vertex i) has bit 0 for x, bit 1 for y, bit 2 for z of lo or hi.
PolyMesh BoxMesh(const Vec3& lo, const Vec3& hi);

}  // namespace csgrt
