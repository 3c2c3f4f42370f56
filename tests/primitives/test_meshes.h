// Triangle meshes for the tests: the library's box to build on, and the checks of the meshes the
// tessellations make (closed, oriented, their volume).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <utility>

#include "primitives/box_mesh.h"
#include "primitives/polymesh.h"

namespace csgrt::testing {

// The box to build on is the library's (primitives/box_mesh.h).
using csgrt::BoxMesh;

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
