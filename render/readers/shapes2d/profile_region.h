// An exact profile's region as polygons, for the tessellations hull() and minkowski() need of an
// extrusion whose profile is a 2-D boolean or a self-intersecting polygon: the Profile2D tree
// evaluated with Clipper on a fine grid (not OpenSCAD's 2^16), ellipses as inscribed polygons,
// and the result's Hausdorff distance from the true region bounded.
#pragma once

#include <vector>

#include "primitives/profile/profile2d.h"

namespace csgrt {

struct ProfileRegion {
  // The connected parts: each an outline (counter-clockwise) and its holes (clockwise), strictly
  // simple, no two paths crossing or touching within a part; parts may touch each other.
  std::vector<std::vector<std::vector<Vec2>>> parts;
  // A bound on the Hausdorff distance between the union of the parts and the profile's region.
  double deviation = 0;
};

// Ellipses become inscribed `ellipseSides`-gons (>= 8). The bound: the region is evaluated a
// second and third time with every ellipse replaced by its inscribed or its circumscribed
// polygon so as to shrink (R-) or grow (R+) the result (a difference's subtrahends the other
// way), so R- lies in both the true region and the computed one, and both lie in R+; the bound is
// the smallest delta (doubled from the ellipses' own deviation) such that R+ lies within R-
// grown by delta (Clipper's round offset, whose arcs are inscribed), plus the grid's rounding.
// Without ellipses it is the grid's rounding alone. Throws std::invalid_argument when a
// coordinate is not finite or no bound is found.
ProfileRegion ProfileRegionParts(const Profile2D& profile, int ellipseSides);

// A polygon region (rings that do not cross, filled by the even-odd rule) cut into convex pieces
// for slab hulls of a twisted extrusion: the core (the region eroded by `depth`: every core point
// is at least that far from the boundary) and the strip (the rest) cut by a square grid of side
// `cell` (so every strip piece fits in a cell). Clipper on a 2^40 grid; `rounding` bounds how far
// a piece's vertex may lie from where exact arithmetic puts it (outside the region at most that).
// Throws std::invalid_argument when a piece cannot be triangulated.
struct SlabPieces {
  std::vector<std::vector<Vec2>> core, strip;
  double rounding = 0;
};
SlabPieces SplitForSlabs(const std::vector<std::vector<Vec2>>& rings, double depth, double cell);

}  // namespace csgrt
