// OpenSCAD's computed 2-D geometry, through Clipper 1 (the library OpenSCAD itself uses): the
// polygon sets the faceted mode builds, polygon() with its fill rule, 2-D booleans, offset, and
// the meshes OpenSCAD 2021 extrudes from a polygon set. The exact mode does not clip: it keeps
// primitives/profile/profile2d.h's CSG tree and uses these only where a polygon must be computed
// (offset, text and import outlines).
#pragma once

#include <vector>

#include "primitives/polymesh.h"
#include "primitives/profile/profile2d.h"
#include "render/readers/openscad_facets.h"

namespace csgrt {

// Closed outlines; the last point is not repeated.
using Paths2 = std::vector<std::vector<Vec2>>;

enum class FillRule { kEvenOdd, kNonZero, kPositive };

// A region as OpenSCAD's Polygon2d holds it once sanitized by Clipper: outlines
// counter-clockwise, holes clockwise, no two paths crossing; empty paths = the empty set.
struct Polygons2 {
  Paths2 paths;
  Bounds2 Bounds() const;
};

// The region `paths` fill under `rule`, cleaned as OpenSCAD cleans a polygon() or an imported
// outline (Clipper union at OpenSCAD's fixed-point scale). Self-intersections resolve by the rule.
Polygons2 SanitizePaths(const Paths2& paths, FillRule rule);

enum class PolygonOp { kUnion, kDifference, kIntersection };
// OpenSCAD's 2-D union, difference (first minus the rest) and intersection of sanitized sets.
Polygons2 CombinePolygons(PolygonOp op, const std::vector<Polygons2>& operands);

// offset(r = ...) (kRound, arcs divided as OpenSCAD divides them from $fn/$fa/$fs) or
// offset(delta = ..., chamfer = false/true) (kMiter / kChamfer), as OpenSCAD 2021 computes it.
// `arcTolerance` > 0 overrides OpenSCAD's arc division with a maximum deviation of the round
// joins from the true arcs (the exact mode's choice). amount < 0 shrinks.
enum class OffsetJoin { kRound, kMiter, kChamfer };
Polygons2 OffsetPolygons(const Polygons2& in, OffsetJoin join, double amount,
                         const OpenScadResolution& res, double arcTolerance = 0);

// The mapped set (2-D affine: p -> a p + b); a mirror reverses the paths so outlines stay
// counter-clockwise.
Polygons2 TransformPolygons(const Polygons2& in, const Mat2& a, const Vec2& b);

// linear_extrude and rotate_extrude exactly as OpenSCAD 2021 builds them (slices, twist, scale,
// fragments, the start angle), closed and outward-oriented (counter-clockwise seen from
// outside). `slices` <= 0 means "not given" (OpenSCAD's own choice from twist and $fn/$fa/$fs).
// Inputs are validated by the caller (height > 0 and finite; angle in (0, 360]).
PolyMesh OpenScadLinearExtrudeMesh(const Polygons2& profile, double height, bool center, int slices,
                                   double twistDegrees, const Vec2& scale,
                                   const OpenScadResolution& res);
PolyMesh OpenScadRotateExtrudeMesh(const Polygons2& profile, double angleDegrees,
                                   const OpenScadResolution& res);

// The exact profile of a non-empty polygon set (even-odd over its paths, which for a sanitized
// set is the set itself).
Profile2D ProfileOf(const Polygons2& polygons);

}  // namespace csgrt
