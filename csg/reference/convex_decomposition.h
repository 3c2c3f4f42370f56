// A closed mesh as convex parts, as openscad's minkowski() decomposes a non-convex operand: CGAL's
// convex_decomposition_3 of the mesh's Nef polyhedron. This header includes no CGAL. The
// decomposition is a Nef translation unit (convex_decomposition.cpp), built with the CGAL
// reference (CSGRT_BUILD_REFERENCE); without it convex_decomposition_unavailable.cpp says so.
#pragma once

#include <stdexcept>
#include <vector>

#include "csg/base/math.h"
#include "primitives/polymesh.h"

namespace csgrt {

// Whether this build has the decomposition (false: ConvexParts throws).
bool ConvexDecompositionAvailable();

// Each convex part of the closed mesh's solid by its vertices (the part is their hull). Throws
// std::runtime_error when the mesh does not bound a volume, pinches at a vertex or an edge, or
// the build has no decomposition.
std::vector<std::vector<Vec3>> ConvexParts(const PolyMesh& closedMesh);

}  // namespace csgrt
