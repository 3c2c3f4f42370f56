// An indexed triangle mesh: what mesh files load into and what tessellations produce.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "csg/base/math.h"

namespace csgrt {

struct PolyMesh {
  std::vector<Vec3> vertices;
  // Counter-clockwise seen from outside (outward normals by the right-hand rule).
  std::vector<std::array<uint32_t, 3>> triangles;

  Bounds3 Bounds() const {
    Bounds3 b;
    for (const Vec3& v : vertices) b.Extend(v);
    return b;
  }
};

}  // namespace csgrt
