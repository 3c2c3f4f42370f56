#include "render/readers/triangulate.h"

#include <cstddef>

namespace csgrt {

void PolygonTriangulator::Triangulate(const std::vector<Vec3>& pts, std::span<const uint32_t> face,
                                      std::vector<std::array<uint32_t, 3>>& out) {
  const size_t n = face.size();
  if (n < 3) return;
  if (n == 3) {
    out.push_back({face[0], face[1], face[2]});
    return;
  }
  auto fan = [&] {
    for (size_t i = 1; i + 1 < n; ++i) out.push_back({face[0], face[i], face[i + 1]});
  };
  Vec3 normal = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) normal += pts[face[i]].cross(pts[face[(i + 1) % n]]);
  if (!(normal.squaredNorm() > 0)) return fan();
  // Project onto the two axes left when the normal's largest component is dropped; `orient`
  // makes the polygon counter-clockwise in that projection.
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int ax = (drop + 1) % 3, ay = (drop + 2) % 3;
  const double orient = normal[drop] > 0 ? 1 : -1;
  auto cross2 = [&](uint32_t a, uint32_t b, uint32_t c) {
    const Vec3 &pa = pts[a], &pb = pts[b], &pc = pts[c];
    return orient * ((pb[ax] - pa[ax]) * (pc[ay] - pa[ay]) - (pb[ay] - pa[ay]) * (pc[ax] - pa[ax]));
  };
  poly_.assign(face.begin(), face.end());
  const size_t first = out.size();
  size_t guard = 0;
  while (poly_.size() > 3 && guard < 4 * n * n) {
    bool clipped = false;
    // Corners are tried from the second on, so a convex polygon becomes the fan from its first
    // vertex (the triangles every other reader would make of it).
    for (size_t k = 0; k < poly_.size() && !clipped; ++k, ++guard) {
      const size_t m = poly_.size();
      const size_t i = (k + 1) % m;
      const uint32_t a = poly_[(i + m - 1) % m], b = poly_[i], c = poly_[(i + 1) % m];
      if (!(cross2(a, b, c) > 0)) continue;  // a reflex or degenerate corner is no ear
      bool empty = true;
      for (uint32_t p : poly_) {
        if (p == a || p == b || p == c) continue;
        if (cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      poly_.erase(poly_.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) break;
  }
  if (poly_.size() == 3) {
    out.push_back({poly_[0], poly_[1], poly_[2]});
    return;
  }
  out.resize(first);
  fan();
}

}  // namespace csgrt
