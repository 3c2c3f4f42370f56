// The OpenSCAD .csg reader: the flattened CSG tree that `openscad model.scad -o model.csg` writes
// (syntax and every argument's effect in render/readers/openscad-csg.md), read into a
// csgrt::Scene.
//
//   3-D: cube, sphere, cylinder (r/r1/r2/d/d1/d2, center), polyhedron (faces clockwise seen from
//   outside, any polygon size), import of STL/OFF/OBJ; 2-D: square, circle, polygon (paths,
//   even-odd), offset, text, import of DXF/SVG (render/readers/shapes2d/); linear_extrude and
//   rotate_extrude of 2-D children; multmatrix, union, difference, intersection, group, render,
//   color (becomes a material named by its rgba), and for hand-written files translate, rotate,
//   scale and mirror. Modifiers: `%` (background) and `*` (disable) drop their subtree from the
//   solid, `#` (highlight) keeps it unchanged, `!` (root) makes the first such subtree, without
//   its ancestors, the whole model: what OpenSCAD's own dump does with them. Mixed 2-D and 3-D
//   children are dropped with OpenSCAD's warnings.
//
// hull, minkowski, resize, projection, surface are an InputError naming the node and its line.
// Curves are exact by default (quadrics, ellipses, tori, helicoidal walls) but a small explicit
// $fn (OpenScadOptions::polygonMaxFn); with facets == kOpenScad everything is tessellated
// exactly as OpenSCAD 2021 does (render/readers/openscad_facets.h, shapes2d/polygons.h), so the
// spans match the mesh OpenSCAD exports.
#pragma once

#include <string>

#include "render/readers/scene_load.h"
#include "render/scene.h"

namespace csgrt {

enum class OpenScadFacets { kExact, kOpenScad };

// "exact" or "openscad"; throws std::invalid_argument for anything else.
OpenScadFacets ParseOpenScadFacets(const std::string& name);

struct OpenScadOptions {
  OpenScadFacets facets = OpenScadFacets::kExact;
  // In the exact mode, a circle, sphere, cylinder or rotate_extrude with an explicit $fn from 1
  // to this keeps OpenSCAD's polygon (a $fn = 6 cylinder is a hexagonal prism); 0: every curve
  // is exact.
  int polygonMaxFn = kDefaultPolygonFn;
};

// Parses .csg text; `path` names it in error messages (FILE:LINE:COL) and in scene.path.
// The scene gets OpenSCAD's default look: the Cornfield colours, two lights that follow the
// camera, and the default camera of `openscad -o x.png` (render/readers/openscad_camera.h), 512 x
// 512.
Scene ReadOpenScadCsg(const std::string& text, const std::string& path,
                      const OpenScadOptions& options, const SceneLimits& limits = {});
Scene ReadOpenScadCsg(const std::string& text, const std::string& path,
                      OpenScadFacets facets = OpenScadFacets::kExact,
                      const SceneLimits& limits = {});

// Reads a .csg file (its text limited to limits.maxFileBytes).
Scene LoadOpenScadCsgFile(const std::string& path, OpenScadFacets facets = OpenScadFacets::kExact,
                          const SceneLimits& limits = {});

}  // namespace csgrt
