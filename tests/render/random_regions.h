// Regions for the 2-D tests on OpenSCAD's grid: squares, polygonal discs, and random unions and
// differences of them whose outlines and holes touch at vertices and along edges.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "render/readers/shapes2d/polygons.h"

namespace csgrt::testing {

// The square [x, x + s] x [y, y + s].
inline Polygons2 SquareRegion(double x, double y, double s) {
  return SanitizePaths({{{x, y}, {x + s, y}, {x + s, y + s}, {x, y + s}}}, FillRule::kEvenOdd);
}

// The regular n-gon inscribed in the circle of radius r about (cx, cy), a vertex on +x.
inline Polygons2 DiscRegion(double cx, double cy, double r, int n) {
  std::vector<Vec2> ring;
  for (int i = 0; i < n; ++i)
    ring.emplace_back(cx + r * std::cos(2 * M_PI * i / n), cy + r * std::sin(2 * M_PI * i / n));
  return SanitizePaths({ring}, FillRule::kEvenOdd);
}

// Eight parts at grid positions (cell), of grid sizes (size): squares and discs of `sides`
// sides, alternately; four united, two cut out, one added, one cut out. The draws per part are
// x, y, size, then a disc's sides, so a seed gives the same regions wherever it is used.
template <class Rng>
Polygons2 RandomTouchingRegion(Rng& rng, std::uniform_int_distribution<int>& cell,
                               std::uniform_int_distribution<int>& size,
                               std::uniform_int_distribution<int>& sides) {
  std::vector<Polygons2> parts;
  for (int k = 0; k < 8; ++k) {
    const double x = cell(rng), y = cell(rng), r = size(rng);
    parts.push_back(k % 2 ? SquareRegion(x, y, r) : DiscRegion(x, y, r, sides(rng)));
  }
  Polygons2 region = CombinePolygons(PolygonOp::kUnion, {parts[0], parts[1], parts[2], parts[3]});
  region = CombinePolygons(PolygonOp::kDifference, {region, parts[4], parts[5]});
  region = CombinePolygons(PolygonOp::kUnion, {region, parts[6]});
  return CombinePolygons(PolygonOp::kDifference, {region, parts[7]});
}

}  // namespace csgrt::testing
