// Triangle meshes for the tests: a box to build on, and the checks of the meshes the
// tessellations make (closed, oriented, their volume).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <utility>

#include "primitives/polymesh.h"

namespace csgrt::testing {

// The axis-aligned box [lo, hi] as 12 triangles, outward and counter-clockwise; corner i has
// bit 0 for x, bit 1 for y, bit 2 for z of lo or hi.
inline PolyMesh BoxMesh(const Vec3& lo, const Vec3& hi) {
  PolyMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(
        Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()));
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// Closed and consistently oriented: every directed edge once and its reverse once; and no
// triangle of zero area.
inline ::testing::AssertionResult ClosedAndOriented(const PolyMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : m.triangles) {
    const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    if (!(n.norm() > 0)) return ::testing::AssertionFailure() << "a degenerate triangle";
    for (int i = 0; i < 3; ++i) ++edges[{t[i], t[(i + 1) % 3]}];
  }
  for (const auto& [e, n] : edges)
    if (n != 1 || edges.count({e.second, e.first}) != 1 || edges.at({e.second, e.first}) != 1)
      return ::testing::AssertionFailure() << "edge " << e.first << "-" << e.second;
  return ::testing::AssertionSuccess();
}

// The enclosed volume of a closed, outward-oriented mesh (the divergence theorem, per triangle).
inline double Volume(const PolyMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

}  // namespace csgrt::testing
