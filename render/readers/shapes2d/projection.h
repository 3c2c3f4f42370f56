// projection() of a 3-D tree to the reader's 2-D tree (render/readers/shapes2d/shape2d.h).
//
//   - cut = true, the z = 0 section: it distributes over every boolean, so each leaf is cut and
//     the section is the same boolean of the leaves' sections. A sphere (under any affine map)
//     cuts to its exact ellipse, a cylinder to the ellipse of its side clipped by the strip
//     between its caps' lines (a parallelogram when its axis lies parallel to the plane); a mesh
//     (every solid of --facets=openscad, extrusions, imports) and a box to the polygon of their
//     triangles' crossings, exact up to rounding.
//   - cut = false, the outline (the solid's shadow on z = 0): the union of the leaves' shadows,
//     so only for unions of solids (a difference's shadow is not a function of its operands'
//     shadows). A sphere's is the ellipse of its map's xy rows, a cone's or cylinder's the hull
//     of its two end disks' shadows (render/readers/shapes2d/hull2d.h), a box's the hull of its
//     projected corners, both exact; a mesh's the union of its projected triangles through
//     Clipper at OpenSCAD's 2^-16 grid, as openscad computes it (PolysetUtils::project), from
//     only the triangles facing up when the mesh is closed (the same region, see MeshShadow).
//     With --facets=openscad a difference or intersection (of meshes: every solid of that mode)
//     is evaluated to a mesh with CGAL's corefinement (csg/reference/mesh_boolean.h) and its
//     triangles' shadows are united the same way: openscad's outline.
//   - What has no closed form here (in the exact mode the outline of a difference or
//     intersection; the section of a cone with two radii, a leaf of another kind) is traced: its
//     membership (a vertical line
//     meets the solid; the point on z = 0 is inside) is sampled on a grid of 1024 cells along the
//     region's longer side, the contours are extracted by marching squares and each vertex is
//     bisected onto the boundary along its grid edge to a millionth of the extent. Between
//     vertices the polygon follows the boundary to within a cell (a curve of radius R within
//     cell^2 / 8R); a feature thinner than a cell may be lost. *report says so, with the figures.
#pragma once

#include "csg/node.h"
#include "render/readers/shapes2d/shape2d.h"

namespace csgrt {

// What was traced (see above), for the reader's warning.
struct ProjectionReport {
  bool traced = false;
  double cell = 0;             // the coarsest grid spacing used
  double vertexDeviation = 0;  // the largest bisection tolerance used
};

Shape2Ptr ProjectionCut(const Node& tree, ProjectionReport* report = nullptr);
// `faceted` (--facets=openscad): a difference or intersection of meshes is evaluated with CGAL's
// corefinement and its triangles' shadows united, as openscad computes it, not traced.
Shape2Ptr ProjectionOutline(const Node& tree, bool faceted, ProjectionReport* report = nullptr);

}  // namespace csgrt
