// The readers' one polygon triangulator: OBJ and OFF faces and OpenSCAD polyhedron faces.
//
// Ear clipping in the plane of the polygon's Newell normal, so a concave face (an L, a star) is
// cut along diagonals that stay inside it; a fan from the first vertex would cover the notch.
// The triangles keep the polygon's orientation. A face the clipper cannot finish (one that is
// not simple, or not planar enough to project) falls back to a fan, the best guess left.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "csg/base/math.h"

namespace csgrt {

class PolygonTriangulator {
 public:
  // Appends the triangles of `polygon` (indices into `points`, in order around the face).
  void Triangulate(const std::vector<Vec3>& points, std::span<const uint32_t> polygon,
                   std::vector<std::array<uint32_t, 3>>& out);

 private:
  std::vector<uint32_t> poly_;  // scratch, reused from face to face
};

// The number of triangles a polygon of n vertices becomes.
inline size_t TriangleCount(size_t n) { return n < 3 ? 0 : n - 2; }

}  // namespace csgrt
