// OpenSCAD's computed 2-D geometry, through Clipper 1 (the library OpenSCAD itself uses): the
// polygon sets the faceted mode builds, polygon() with its fill rule, 2-D booleans, offset, and
// the meshes OpenSCAD 2021 extrudes from a polygon set. The exact mode does not clip: it keeps
// primitives/profile/profile2d.h's CSG tree and uses these only where a polygon must be computed
// (offset, text and import outlines).
#pragma once

#include <array>
#include <cstdint>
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
// outline (Clipper union at OpenSCAD 2021's fixed 2^16 per unit, coordinates truncated toward
// zero; vertices within 0.001 of their neighbours' chord dropped). Self-intersections resolve by
// the rule. Throws std::invalid_argument for a non-finite point or one beyond Clipper's range
// (|coordinate| >= 2^46, about 7e13), where OpenSCAD skips the polygon with a warning.
Polygons2 SanitizePaths(const Paths2& paths, FillRule rule);

enum class PolygonOp { kUnion, kDifference, kIntersection };
// OpenSCAD's 2-D union, difference (first minus the rest) and intersection of sanitized sets
// (Clipper, non-zero fill, at the same grid and cleaning). A single operand comes back as it is
// (OpenSCAD copies a lone child); empty operands act as empty sets (an intersection with one
// is empty, as openscad's own output shows).
Polygons2 CombinePolygons(PolygonOp op, const std::vector<Polygons2>& operands);

// offset(r = ...) (kRound, arcs divided as OpenSCAD divides them from $fn/$fa/$fs) or
// offset(delta = ..., chamfer = false/true) (kMiter / kChamfer), as OpenSCAD 2021 computes it.
// `arcTolerance` > 0 overrides OpenSCAD's arc division with a maximum deviation of the round
// joins from the true arcs (the exact mode's choice); the result is then cleaned at a tenth of
// it instead of OpenSCAD's 0.001, so the deviation stays within about 1.1 arcTolerance plus the
// 2^-16 grid. amount < 0 shrinks.
enum class OffsetJoin { kRound, kMiter, kChamfer };
Polygons2 OffsetPolygons(const Polygons2& in, OffsetJoin join, double amount,
                         const OpenScadResolution& res, double arcTolerance = 0);

// The mapped set (2-D affine: p -> a p + b). Under a mirror (det a < 0) the set is sanitized
// again through Clipper, as OpenSCAD does, so outlines stay counter-clockwise; a singular map
// gives the empty set (OpenSCAD removes the object with a warning, which is the caller's).
Polygons2 TransformPolygons(const Polygons2& in, const Mat2& a, const Vec2& b);

// linear_extrude and rotate_extrude exactly as OpenSCAD 2021 builds them (slices, twist, scale,
// fragments, the start angle), closed and outward-oriented (counter-clockwise seen from
// outside). `slices` <= 0 means "not given" (OpenSCAD 2021's own choice: from twist, scale and
// $fn/$fa/$fs through the profile's largest radius and the height; openscad treats a given
// slices < 1 the same way).
// Inputs are validated by the caller (height > 0 and finite; angle in (0, 360]); a negative
// scale component counts as 0 (OpenSCAD clamps it), and an empty profile gives an empty mesh.
// Wall quads are split as openscad splits them (its STL's triangles are reproduced); the
// planar caps are triangulated here (openscad uses libtess2), on the profile's own vertices.
PolyMesh OpenScadLinearExtrudeMesh(const Polygons2& profile, double height, bool center, int slices,
                                   double twistDegrees, const Vec2& scale,
                                   const OpenScadResolution& res);
PolyMesh OpenScadRotateExtrudeMesh(const Polygons2& profile, double angleDegrees,
                                   const OpenScadResolution& res);

// Triangles (counter-clockwise in the plane, as vertex ids) covering a sanitized set on its own
// vertices, path k's vertex i having the id ids[k][i]: the extrusions' caps. Each outline gets
// its holes bridged in (rightmost hole first, each to the nearest ring vertex it sees) and the
// ring so made is ear-clipped; both steps ask a grid for the edges and reflex vertices near
// them, so a cap of n vertices takes about n log n (n = 5000: milliseconds). A triangle that
// repeats an id (a bridge's or a touching vertex's) is dropped.
std::vector<std::array<uint32_t, 3>> TriangulatePolygons(
    const Polygons2& polygons, const std::vector<std::vector<uint32_t>>& ids);

// The exact profile of a non-empty polygon set (even-odd over its paths, which for a sanitized
// set is the set itself).
Profile2D ProfileOf(const Polygons2& polygons);

}  // namespace csgrt
