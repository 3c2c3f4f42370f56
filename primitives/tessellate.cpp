#include "primitives/tessellate.h"

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/local_frame.h"
#include "primitives/mesh.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"

namespace csgrt {

namespace {

using Tri = std::array<uint32_t, 3>;

// Fan-triangulates a convex polygon given counter-clockwise from outside.
void AddFan(const std::vector<uint32_t>& poly, std::vector<Tri>& out) {
  for (size_t i = 1; i + 1 < poly.size(); ++i) out.push_back({poly[0], poly[i], poly[i + 1]});
}

// Distance of the plane of triangle t from c (positive when c is behind the outward normal).
double PlaneDistance(const PolyMesh& m, const Tri& t, const Vec3& c) {
  const Vec3& a = m.vertices[t[0]];
  const Vec3 n = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).normalized();
  return n.dot(a - c);
}

// --- Sphere: icosphere ---------------------------------------------------------------------
//
// Deviation: the mesh is convex and star-shaped about the centre c, so along every direction
// from c the mesh lies between the nearest face plane and the farthest vertex. Hence
//   h = max(R - min_f dist(c, plane_f), max_v |v - c| - R, R - min_v |v - c|)
// bounds the distance both ways (mesh -> sphere and sphere -> mesh). The inner mesh has its
// vertices on the sphere (so h = R - r_in up to rounding); the outer one is the inner one scaled
// about c by R / r_in, which puts every face plane at distance >= R.
Tessellation Icosphere(const Sphere& s, int level, TessellationSide side) {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  PolyMesh unit;
  unit.vertices = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                   {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                   {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (Vec3& v : unit.vertices) v.normalize();
  unit.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      unit.vertices.push_back((unit.vertices[a] + unit.vertices[b]).normalized());
      const uint32_t i = uint32_t(unit.vertices.size() - 1);
      mid.emplace(key, i);
      return i;
    };
    std::vector<Tri> next;
    next.reserve(unit.triangles.size() * 4);
    for (const Tri& t : unit.triangles) {
      const uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                     ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    unit.triangles = std::move(next);
  }
  const Vec3& c = s.center();
  const double R = s.radius();
  Tessellation out;
  out.mesh.triangles = unit.triangles;
  out.mesh.vertices.reserve(unit.vertices.size());
  for (const Vec3& u : unit.vertices) out.mesh.vertices.push_back(c + R * u);
  if (side == TessellationSide::kOuter) {
    double rIn = kInf;
    for (const Tri& t : out.mesh.triangles) rIn = std::min(rIn, PlaneDistance(out.mesh, t, c));
    const double scale = R / rIn;
    for (size_t i = 0; i < unit.vertices.size(); ++i)
      out.mesh.vertices[i] = c + (R * scale) * unit.vertices[i];
  }
  double minPlane = kInf, minVertex = kInf, maxVertex = 0;
  for (const Tri& t : out.mesh.triangles)
    minPlane = std::min(minPlane, PlaneDistance(out.mesh, t, c));
  for (const Vec3& v : out.mesh.vertices) {
    minVertex = std::min(minVertex, (v - c).norm());
    maxVertex = std::max(maxVertex, (v - c).norm());
  }
  out.deviation = std::max({R - minPlane, maxVertex - R, R - minVertex, 0.0});
  return out;
}

// --- Cone / cylinder: a regular n-gon frustum -------------------------------------------------
//
// Ring vertices sit at the angles 2 pi k / n on both caps (so the side quads are planar) at the
// cap radius r (inner: the polygon is inscribed in the disc) or r / cos(pi / n) (outer: its
// edges touch the circle). Caps are fans around the cap centre.
//
// Deviation: every cross-section z = const of the frustum's side is the chord polygon of the
// two rings interpolated linearly, so the radial distance of the mesh from the true surface at
// any height is at most its value at one of the caps; at a cap it lies between the vertex
// distance rho_k and the chord-midpoint distance mu_k from the axis. Hence
//   h = max over both rings and k of max(|rho_k - r|, |mu_k - r|),
// computed from the produced coordinates. The true surface distance is at most the radial one.
Tessellation Frustum(const Cone& cone, int level, TessellationSide side) {
  const int n = 8 << level;
  const Vec3 axisVec = cone.p1() - cone.p0();
  const Vec3 w = axisVec.normalized();
  const Mat3 frame = LocalFrameFromAxis(w);
  const Vec3 u = frame.row(0), v = frame.row(1);
  const double grow = side == TessellationSide::kOuter ? 1 / std::cos(kPi / n) : 1.0;
  Tessellation out;
  PolyMesh& m = out.mesh;
  const std::array<Vec3, 2> centre = {cone.p0(), cone.p1()};
  const std::array<double, 2> radius = {cone.r0(), cone.r1()};
  std::array<std::vector<uint32_t>, 2> ring;
  std::array<uint32_t, 2> centreIndex{};
  for (int e = 0; e < 2; ++e) {
    centreIndex[e] = uint32_t(m.vertices.size());
    m.vertices.push_back(centre[e]);
    if (radius[e] == 0) {
      ring[e].assign(n, centreIndex[e]);  // the apex
      continue;
    }
    for (int k = 0; k < n; ++k) {
      const double a = 2 * kPi * k / n;
      ring[e].push_back(uint32_t(m.vertices.size()));
      m.vertices.push_back(centre[e] + (radius[e] * grow) * (std::cos(a) * u + std::sin(a) * v));
    }
  }
  // Counter-clockwise around +w seen from p1's side: u, v, w is right-handed.
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    const uint32_t a0 = ring[0][k], a1 = ring[0][k1], b0 = ring[1][k], b1 = ring[1][k1];
    if (radius[0] != 0) m.triangles.push_back({centreIndex[0], a1, a0});  // cap 0 faces -w
    if (radius[1] != 0) m.triangles.push_back({centreIndex[1], b0, b1});  // cap 1 faces +w
    if (radius[0] != 0) m.triangles.push_back({a0, a1, b1});
    if (radius[1] != 0) m.triangles.push_back({a0, b1, b0});
  }
  // Radial distance of a point from the axis line.
  auto radial = [&](const Vec3& p) {
    const Vec3 q = p - cone.p0();
    return (q - q.dot(w) * w).norm();
  };
  double h = 0;
  for (int e = 0; e < 2; ++e) {
    if (radius[e] == 0) continue;
    for (int k = 0; k < n; ++k) {
      const Vec3& a = m.vertices[ring[e][k]];
      const Vec3& b = m.vertices[ring[e][(k + 1) % n]];
      h = std::max(
          {h, std::abs(radial(a) - radius[e]), std::abs(radial(0.5 * (a + b)) - radius[e])});
    }
  }
  out.deviation = h;
  return out;
}

// --- Torus: an n x m grid ----------------------------------------------------------------
//
// Vertex (i, j) sits at angle 2 pi i / n around the axis and 2 pi j / m around the tube, on a
// cross-section polygon of radius r' about the tube's centre circle, at distance rho from the
// axis. Chords around the axis cut inwards by at most delta = (R + r)(1 - cos(pi / n)) (the
// largest rho times the sagitta factor), chords around the tube by r'(1 - cos(pi / m)).
//   kOnSurface: r' = r (vertices on the torus; the mesh is neither inside nor outside).
//   kInner: r' = r - delta, so the around-axis chords cannot leave the tube (robustness.md B.5).
//   kOuter: the polygon circumscribes the disc of radius r + delta (vertex radius
//           (r + delta) / cos(pi / m)) and rho is stretched by 1 / cos(pi / n).
// Deviation: every facet point is within the two chord sagittas of the facet's vertices' swept
// cross-sections, and the torus distance |hypot(rho - R, z) - r| is 1-Lipschitz, so
//   h = max_v |dist(v)| + rho_max (1 - cos(pi / n)) + r' (1 - cos(pi / m)),
// with dist(v) and rho_max computed from the produced vertices.
Tessellation TorusGrid(const Torus& torus, int level, TessellationSide side) {
  const int n = 8 << level, m = 4 << level;
  const double R = torus.major(), r = torus.minor();
  const double delta = (R + r) * (1 - std::cos(kPi / n));
  double tube = r, rhoScale = 1;
  if (side == TessellationSide::kInner) {
    tube = r - delta;
    if (!(tube > 0))
      throw std::invalid_argument("tessellate: " + torus.ToString() + " is too thin for an inner" +
                                  " tessellation at level " + std::to_string(level));
  } else if (side == TessellationSide::kOuter) {
    tube = (r + delta) / std::cos(kPi / m);
    rhoScale = 1 / std::cos(kPi / n);
  }
  const Vec3 w = torus.axis();
  const Mat3 frame = LocalFrameFromAxis(w);
  const Vec3 u = frame.row(0), v = frame.row(1);
  Tessellation out;
  PolyMesh& mesh = out.mesh;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    const Vec3 radial = std::cos(a) * u + std::sin(a) * v;
    for (int j = 0; j < m; ++j) {
      const double b = 2 * kPi * j / m;
      const double rho = (R + tube * std::cos(b)) * rhoScale;
      mesh.vertices.push_back(torus.center() + rho * radial + (tube * std::sin(b)) * w);
    }
  }
  auto at = [&](int i, int j) { return uint32_t((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      // Outward: around the axis (u -> v) then around the tube (radial -> w).
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  double vertexDistance = 0, rhoMax = 0;
  for (const Vec3& p : mesh.vertices) {
    const Vec3 q = p - torus.center();
    const double z = q.dot(w);
    const double rho = (q - z * w).norm();
    rhoMax = std::max(rhoMax, rho);
    vertexDistance = std::max(vertexDistance, std::abs(std::hypot(rho - R, z) - r));
  }
  out.deviation =
      vertexDistance + rhoMax * (1 - std::cos(kPi / n)) + tube * (1 - std::cos(kPi / m));
  return out;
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
  if (const auto* s = dynamic_cast<const Sphere*>(&p)) return Icosphere(*s, level, side);
  if (const auto* c = dynamic_cast<const Cone*>(&p)) return Frustum(*c, level, side);
  if (const auto* t = dynamic_cast<const Torus*>(&p)) return TorusGrid(*t, level, side);
  Tessellation out;
  out.exact = true;
  if (const auto* b = dynamic_cast<const Box*>(&p)) {
    out.mesh = ClippedBox(b->lo(), b->hi(), Vec3::Zero(), 0);
    return out;
  }
  if (const auto* m = dynamic_cast<const Mesh*>(&p)) {
    out.mesh = m->polymesh();
    return out;
  }
  if (const auto* h = dynamic_cast<const HalfSpace*>(&p)) {
    if (clip.Empty() || !clip.IsFinite())
      throw std::invalid_argument("tessellate: a half-space needs a finite clip box");
    out.mesh = ClippedBox(clip.lo, clip.hi, h->normal(), h->offset());
    if (out.mesh.triangles.size() < 4)
      throw std::invalid_argument("tessellate: " + h->ToString() + " does not meet the clip box " +
                                  clip.ToString());
    // The cut points are rounded: measure how far any vertex is from the plane (the mesh is
    // convex, so its faces are no farther from the true polytope than its vertices).
    // Box corners are exact; every other vertex is a cut point meant to lie on the plane.
    const double nn = h->normal().norm();
    for (const Vec3& v : out.mesh.vertices) {
      bool isCorner = true;
      for (int i = 0; i < 3; ++i) isCorner &= v[i] == clip.lo[i] || v[i] == clip.hi[i];
      if (!isCorner)
        out.deviation = std::max(out.deviation, std::abs(h->normal().dot(v) - h->offset()) / nn);
    }
    return out;
  }
  throw std::invalid_argument(std::string("tessellate: no tessellation for ") + p.Name());
}

}  // namespace csgrt
