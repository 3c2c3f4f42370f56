// OpenSCAD's hull() and minkowski() of 3-D children, as the .csg reader builds them.
//
// The children are flattened first: a union (group, for loop, color, transforms) contributes its
// parts, since the hull of a union is the hull of its parts and a Minkowski sum distributes over
// a union. A difference or an intersection is evaluated to a closed mesh with CGAL's
// corefinement of its leaves' meshes (csg/reference/mesh_boolean.h; a leaf tessellated, with a
// warning giving the deviation, unless it is a box or a mesh). In the exact mode, convex
// primitives (sphere, cube, cylinder, cone) under their transforms are traced exactly through
// their support functions (primitives/convex_support.h); meshes and evaluated booleans enter by
// their vertices, which span the same hull; other exact solids (extrusions, tori) by their
// tessellation, with a warning giving its deviation; an extrusion whose profile is a 2-D boolean
// or a self-intersecting polygon as the extrusions of its union's operands and of the connected
// parts of their regions computed as polygons (shapes2d/profile_region.h). A hull whose parts are
// all meshes, and every part in --facets=openscad, goes through CGAL's convex_hull_3 of the points
// (minkowski: of the pairwise vertex sums), which is what openscad does, so the result is
// openscad's polyhedron.
//
// A polygon whose paths touch enters as the convex pieces of its region (they meet only along
// sides, so no part's mesh pinches).
//
// minkowski(): a uniformly scaled polygon linear_extrude is split into convex parts from its
// profile (the convex pieces' frustums, exact; with a twist, slab hulls with a proven deviation:
// openscad_hull.cpp ExtrusionConvexParts); another non-convex operand into convex parts as
// openscad splits it (CGAL's Nef convex_decomposition_3, csg/reference/convex_decomposition.h; a
// located error in a build without the CGAL reference, or for a mesh that pinches), and the sum
// is the union of the sums of every combination of convex parts, each exact where its parts are
// convex primitives.
#pragma once

#include <vector>

#include "csg/base/source_loc.h"
#include "csg/node.h"

namespace csgrt {

class SceneBuilder;

// Returns null when the result has no volume (e.g. a hull of coplanar points).
NodePtr OpenScadHull(bool minkowski, std::vector<NodePtr> children, bool faceted,
                     SceneBuilder& builder, const SourceLoc& where);

}  // namespace csgrt
