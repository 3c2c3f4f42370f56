#include "primitives/tessellate.h"

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "primitives/local_frame.h"

namespace csgrt {

namespace {

using Tri = std::array<uint32_t, 3>;

// Fan-triangulates a convex polygon given counter-clockwise from outside.
void AddFan(const std::vector<uint32_t>& poly, std::vector<Tri>& out) {
  for (size_t i = 1; i + 1 < poly.size(); ++i) out.push_back({poly[0], poly[i], poly[i + 1]});
}

}  // namespace

PolyMesh ClippedBox(const Vec3& lo, const Vec3& hi, const Vec3& normal, double offset) {
  // Corner i has coordinates (bit 0: x, bit 1: y, bit 2: z) of lo / hi.
  std::array<Vec3, 8> corner;
  std::array<double, 8> sd;  // signed plane value: inside when <= 0
  for (int i = 0; i < 8; ++i) {
    corner[i] = Vec3(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
    sd[i] = normal.dot(corner[i]) - offset;
  }
  // Faces counter-clockwise from outside: -x, +x, -y, +y, -z, +z.
  static constexpr int kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  PolyMesh m;
  std::array<int, 8> cornerIndex;
  cornerIndex.fill(-1);
  auto cornerVertex = [&](int i) {
    if (cornerIndex[i] < 0) {
      cornerIndex[i] = int(m.vertices.size());
      m.vertices.push_back(corner[i]);
    }
    return uint32_t(cornerIndex[i]);
  };
  // A cut point is computed once per box edge, from its lower corner, so the two faces that
  // share the edge share the vertex bit for bit. A cut at a corner is that corner.
  std::map<std::pair<int, int>, uint32_t> cut;
  std::vector<uint32_t> capVertices;
  auto cutVertex = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    auto it = cut.find({a, b});
    if (it != cut.end()) return it->second;
    const double s = sd[a] / (sd[a] - sd[b]);
    uint32_t i;
    if (s <= 0) {
      i = cornerVertex(a);
    } else if (s >= 1) {
      i = cornerVertex(b);
    } else {
      i = uint32_t(m.vertices.size());
      m.vertices.push_back(corner[a] + s * (corner[b] - corner[a]));
    }
    cut.emplace(std::make_pair(a, b), i);
    if (std::find(capVertices.begin(), capVertices.end(), i) == capVertices.end())
      capVertices.push_back(i);
    return i;
  };
  for (const auto& f : kFaces) {
    std::vector<uint32_t> poly;
    for (int k = 0; k < 4; ++k) {
      const int a = f[k], b = f[(k + 1) % 4];
      const bool ina = sd[a] <= 0, inb = sd[b] <= 0;
      if (ina) poly.push_back(cornerVertex(a));
      if (ina != inb) poly.push_back(cutVertex(a, b));
    }
    // A cut at a corner repeats that corner: drop repeats (cyclically).
    std::vector<uint32_t> clean;
    for (uint32_t i : poly)
      if (clean.empty() || clean.back() != i) clean.push_back(i);
    while (clean.size() > 1 && clean.front() == clean.back()) clean.pop_back();
    if (clean.size() >= 3) AddFan(clean, m.triangles);
  }
  // Corners lying exactly on the plane are also on the cap.
  for (int i = 0; i < 8; ++i)
    if (sd[i] == 0) {
      const uint32_t v = cornerVertex(i);
      if (std::find(capVertices.begin(), capVertices.end(), v) == capVertices.end())
        capVertices.push_back(v);
    }
  if (capVertices.size() >= 3 && normal.squaredNorm() > 0) {
    // The cap is convex: order its vertices by angle about their centroid, counter-clockwise
    // seen from the side the normal points to.
    Vec3 centroid = Vec3::Zero();
    for (uint32_t i : capVertices) centroid += m.vertices[i];
    centroid /= double(capVertices.size());
    const Mat3 frame = LocalFrameFromAxis(normal.normalized());
    std::vector<std::pair<double, uint32_t>> byAngle;
    for (uint32_t i : capVertices) {
      const Vec3 q = m.vertices[i] - centroid;
      byAngle.push_back({std::atan2(frame.row(1).dot(q), frame.row(0).dot(q)), i});
    }
    std::sort(byAngle.begin(), byAngle.end());
    std::vector<uint32_t> poly;
    for (const auto& [angle, i] : byAngle) poly.push_back(i);
    AddFan(poly, m.triangles);
  }
  return m;
}

Tessellation Tessellate(const Primitive& p, int level, TessellationSide side, const Bounds3& clip) {
  if (level < 0 || level > kMaxTessellationLevel)
    throw std::invalid_argument("tessellate: level " + std::to_string(level) + " is outside [0, " +
                                std::to_string(kMaxTessellationLevel) + "]");
  if (!p.IsSolid())
    throw std::invalid_argument(std::string("tessellate: ") + p.Name() + " is not a solid");
  return p.Tessellate(level, side, clip);
}

}  // namespace csgrt
