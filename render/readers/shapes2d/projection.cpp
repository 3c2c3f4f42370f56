#include "render/readers/shapes2d/projection.h"

#include <Eigen/Cholesky>
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "csg/reference/mesh_boolean.h"
#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/box_mesh.h"
#include "primitives/cone.h"
#include "primitives/mesh.h"
#include "primitives/sphere.h"
#include "render/readers/shapes2d/hull2d.h"
#include "render/tile_scheduler.h"

namespace csgrt {

namespace {

Vec3 Apply(const Mat4& m, const Vec3& p) { return (m * p.homogeneous()).head<3>(); }

// The z = 0 section of a closed mesh under m: the loops of its triangles' crossing segments,
// filled even-odd. A vertex on the plane counts as above it (a symbolic shift), so no segment
// degenerates and each crossed edge is met at one point shared by its two triangles.
Shape2Ptr MeshSection(const PolyMesh& mesh, const Mat4& m) {
  std::vector<Vec3> w;
  w.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) w.push_back(Apply(m, v));
  using Edge = std::pair<uint32_t, uint32_t>;
  std::map<Edge, uint32_t> pointOf;  // crossed edge -> crossing point
  std::vector<Vec2> points;
  auto crossing = [&](uint32_t a, uint32_t b) {
    const Edge e = a < b ? Edge{a, b} : Edge{b, a};
    auto [it, inserted] = pointOf.emplace(e, uint32_t(points.size()));
    if (inserted) {
      const Vec3 &p = w[e.first], &q = w[e.second];
      const double t = p.z() / (p.z() - q.z());
      points.emplace_back(p.x() + t * (q.x() - p.x()), p.y() + t * (q.y() - p.y()));
    }
    return it->second;
  };
  std::vector<std::array<uint32_t, 2>> segments;
  for (const auto& tri : mesh.triangles) {
    uint32_t cross[2];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = tri[k], b = tri[(k + 1) % 3];
      if ((w[a].z() >= 0) != (w[b].z() >= 0) && n < 2) cross[n++] = crossing(a, b);
    }
    if (n == 2 && cross[0] != cross[1]) segments.push_back({cross[0], cross[1]});
  }
  // Chain the segments through their shared points into closed loops.
  std::vector<std::vector<uint32_t>> at(points.size());
  for (uint32_t s = 0; s < segments.size(); ++s)
    for (uint32_t p : segments[s]) at[p].push_back(s);
  std::vector<bool> used(segments.size(), false);
  Paths2 paths;
  for (uint32_t s0 = 0; s0 < segments.size(); ++s0) {
    if (used[s0]) continue;
    std::vector<Vec2> loop;
    uint32_t s = s0, p = segments[s0][0];
    while (!used[s]) {
      used[s] = true;
      loop.push_back(points[p]);
      p = segments[s][0] == p ? segments[s][1] : segments[s][0];
      uint32_t next = s;
      for (uint32_t c : at[p])
        if (!used[c]) next = c;
      s = next;
    }
    if (loop.size() >= 3) paths.push_back(std::move(loop));
  }
  if (paths.empty()) return nullptr;
  return Shape2::Polygon(std::move(paths));
}

// The ellipsoid {p0 + a u : |u| <= 1} of a sphere under m.
void SphereMap(const Sphere& s, const Mat4& m, Vec3* p0, Mat3* a) {
  *p0 = Apply(m, s.center());
  *a = m.topLeftCorner<3, 3>() * s.radius();
}

Shape2Ptr Ellipse(const Vec2& c, const Mat2& m) {
  auto e = std::make_shared<Shape2>();
  e->kind = Shape2::kEllipse;
  e->c = c;
  e->m = m;
  return e;
}

Shape2Ptr SphereSection(const Sphere& s, const Mat4& m) {
  Vec3 p0;
  Mat3 a;
  SphereMap(s, m, &p0, &a);
  // In the unit ball's frame the plane is g.u = -p0.z: a disk of centre u0 and radius rho.
  const Vec3 g = a.row(2).transpose();
  const Vec3 u0 = -p0.z() * g / g.squaredNorm();
  const double d = u0.norm();
  const double rho2 = (1 - d) * (1 + d);
  if (!(rho2 > 0)) return nullptr;
  const double rho = std::sqrt(rho2);
  const Vec3 gn = g.normalized();
  const Vec3 e1 = (std::abs(gn.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(gn).normalized();
  const Vec3 e2 = gn.cross(e1);
  const Vec3 c = p0 + a * u0;
  Mat2 mm;
  mm.col(0) = rho * (a * e1).head<2>();
  mm.col(1) = rho * (a * e2).head<2>();
  return Ellipse(c.head<2>(), mm);
}

Shape2Ptr SphereShadow(const Sphere& s, const Mat4& m) {
  Vec3 p0;
  Mat3 a;
  SphereMap(s, m, &p0, &a);
  // The shadow {p0.xy + A_xy u}: the ellipse whose map M has M M^T = A_xy A_xy^T.
  const Eigen::Matrix<double, 2, 3> axy = a.topRows<2>();
  const Mat2 g = axy * axy.transpose();
  const Mat2 l = Eigen::LLT<Mat2>(g).matrixL();
  return Ellipse(p0.head<2>(), l);
}

// ---- A mesh's shadow, as openscad computes it ----
//
// openscad projects every triangle of the child's mesh, turns each counter-clockwise, unites them
// with Clipper at its 2^16 grid (non-zero fill; the result as plain paths) and unites that again
// into a tree, which it cleans (ClipperUtils::process, then the children's union). Two changes
// here keep thousands of triangles fast without changing the region:
//   - Clipper's tree output compares each new outline with all the others (quadratic in the
//     triangles): the first union writes plain paths, as openscad's does, and only the second,
//     over a few hundred outlines, builds the tree (SanitizePaths).
//   - For a closed, consistently oriented mesh only the triangles that keep their orientation
//     on the grid are united. The projection of a closed surface covers every point as often
//     with one orientation as with the other (its degree is zero), so a point a triangle covers
//     is also covered by one of positive orientation: the union is the same region, from half the
//     triangles, without the front and back layers overlapping everywhere.

constexpr double kClipperGrid = 65536.0;                 // OpenSCAD 2021's fixed Clipper scale
constexpr double kClipperRange = 4611686018427387904.0;  // 2^62: beyond it Clipper refuses

using GridPoint = std::array<int64_t, 2>;

// x * 2^16 truncated toward zero, as SanitizePaths converts (polygons.h).
GridPoint OnClipperGrid(const Vec3& p) {
  const double x = p.x() * kClipperGrid, y = p.y() * kClipperGrid;
  if (!(std::abs(x) < kClipperRange) || !(std::abs(y) < kClipperRange))
    throw std::invalid_argument(
        "projected point (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
        ") is not finite or beyond Clipper's range (|coordinate| < 7.0e13)");
  return {static_cast<int64_t>(x), static_cast<int64_t>(y)};
}

// The sign of the triangle's area on the grid, exactly (the products need 127 bits).
int GridOrientation(const GridPoint& a, const GridPoint& b, const GridPoint& c) {
  __extension__ using Wide = __int128;
  const Wide cross = Wide(b[0] - a[0]) * Wide(c[1] - a[1]) - Wide(b[1] - a[1]) * Wide(c[0] - a[0]);
  return cross > 0 ? 1 : cross < 0 ? -1 : 0;
}

// Every edge used as often from a to b as from b to a (the triangles form a cycle: the surface
// of a boolean's result, an extrusion), not a sheet or a soup of unshared vertices.
bool ClosedAndConsistent(const PolyMesh& mesh) {
  std::unordered_map<uint64_t, int> balance;
  balance.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;  // a triangle with a repeated vertex has no area
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      balance[key] += a < b ? 1 : -1;
    }
  for (const auto& [edge, count] : balance)
    if (count != 0) return false;
  return true;
}

Shape2Ptr MeshShadow(const PolyMesh& mesh, const Mat4& m) {
  std::vector<GridPoint> grid;
  grid.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) grid.push_back(OnClipperGrid(Apply(m, v)));
  const bool closed = ClosedAndConsistent(mesh);
  ClipperLib::Paths triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const int orientation = GridOrientation(grid[t[0]], grid[t[1]], grid[t[2]]);
    if (orientation == 0 || (closed && orientation < 0)) continue;
    ClipperLib::Path path;
    for (int k = 0; k < 3; ++k) {
      const GridPoint& g = grid[t[orientation > 0 ? k : 2 - k]];
      path.emplace_back(g[0], g[1]);
    }
    triangles.push_back(std::move(path));
  }
  if (triangles.empty()) return nullptr;
  ClipperLib::Clipper clipper;
  clipper.AddPaths(triangles, ClipperLib::ptSubject, true);
  ClipperLib::Paths united;
  clipper.Execute(ClipperLib::ctUnion, united, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  // Back to model units, exactly (a power of two), for the second union.
  Paths2 outlines;
  outlines.reserve(united.size());
  for (const ClipperLib::Path& path : united) {
    std::vector<Vec2> outline;
    outline.reserve(path.size());
    for (const ClipperLib::IntPoint& q : path)
      outline.emplace_back(double(q.X) / kClipperGrid, double(q.Y) / kClipperGrid);
    outlines.push_back(std::move(outline));
  }
  Polygons2 u = SanitizePaths(outlines, FillRule::kNonZero);
  if (u.paths.empty()) return nullptr;
  return Shape2::Polygon(std::move(u.paths));
}

Shape2Ptr BoxShadow(const Box& b, const Mat4& m) {
  Polygons2 corners;
  corners.paths.emplace_back();
  for (const Vec3& v : BoxMesh(b.lo(), b.hi()).vertices)
    corners.paths[0].push_back(Apply(m, v).head<2>());
  Polygons2 hull = OpenScadHull({corners});
  if (hull.paths.empty()) return nullptr;
  return Shape2::Polygon(std::move(hull.paths));
}

// The disk of radius r about p perpendicular to the cone's axis, under m, seen from above: an
// ellipse, or a segment's ends when it is seen edge-on, or a point.
void DiskShadow(const Cone& k, const Vec3& p, double r, const Mat4& m,
                std::vector<std::pair<Vec2, Mat2>>* ellipses, std::vector<Vec2>* points) {
  const Vec2 c = Apply(m, p).head<2>();
  if (r == 0) {
    points->push_back(c);
    return;
  }
  const Vec3 axis = (k.p1() - k.p0()).normalized();
  const Vec3 e1 =
      (std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(axis).normalized();
  const Vec3 e2 = axis.cross(e1);
  const Mat3 l = m.topLeftCorner<3, 3>();
  Mat2 mm;
  mm.col(0) = r * (l * e1).head<2>();
  mm.col(1) = r * (l * e2).head<2>();
  const double size = mm.squaredNorm();
  if (std::abs(mm.determinant()) > 1e-12 * size) {
    ellipses->push_back({c, mm});
    return;
  }
  // Rank one: both columns along one direction; the unit disk maps onto c +- sigma d.
  const Vec2 col = mm.col(0).squaredNorm() >= mm.col(1).squaredNorm() ? mm.col(0) : mm.col(1);
  if (!(col.squaredNorm() > 0)) {
    points->push_back(c);
    return;
  }
  const Vec2 reach = std::sqrt(size) * col.normalized();
  points->push_back(c + reach);
  points->push_back(c - reach);
}

// A frustum is the hull of its two end disks, and so is its shadow of theirs.
Shape2Ptr ConeShadow(const Cone& k, const Mat4& m) {
  std::vector<std::pair<Vec2, Mat2>> ellipses;
  std::vector<Vec2> points;
  DiskShadow(k, k.p0(), k.r0(), m, &ellipses, &points);
  DiskShadow(k, k.p1(), k.r1(), m, &ellipses, &points);
  return HullOfEllipsesAndPoints(ellipses, points);
}

// The convex polygon `poly` clipped to {x : a.x + b >= 0}.
std::vector<Vec2> ClipHalfPlane(const std::vector<Vec2>& poly, const Vec2& a, double b) {
  std::vector<Vec2> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec2 &p = poly[i], &q = poly[(i + 1) % poly.size()];
    const double fp = a.dot(p) + b, fq = a.dot(q) + b;
    if (fp >= 0) out.push_back(p);
    if ((fp >= 0) != (fq >= 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out;
}

// A cylinder under m is {c0 + A (u, v, w) : u^2 + v^2 <= 1, 0 <= w <= 1}. On z = 0, w is an
// affine function of (u, v) (unless the axis lies parallel to the plane): the section is the
// ellipse image of the unit disk intersected with the strip 0 <= w <= 1, both exact.
Shape2Ptr CylinderSection(const Cylinder& k, const Mat4& m) {
  const Vec3 axis = k.p1() - k.p0();
  const Vec3 an = axis.normalized();
  const Vec3 e1 = (std::abs(an.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(an).normalized();
  const Vec3 e2 = an.cross(e1);
  const Mat3 l = m.topLeftCorner<3, 3>();
  Mat3 a;
  a.col(0) = k.radius() * (l * e1);
  a.col(1) = k.radius() * (l * e2);
  a.col(2) = l * axis;
  const Vec3 c0 = Apply(m, k.p0());
  const Vec3 g = a.row(2).transpose();
  const Vec2 guv = g.head<2>();
  if (std::abs(g.z()) <= 1e-12 * g.norm()) {
    // The axis is parallel to the plane: a chord of the disk, swept along the axis.
    const double n = guv.norm();
    if (!(n > 0)) return nullptr;
    const double d = -c0.z() / n;
    const double half2 = (1 - std::abs(d)) * (1 + std::abs(d));
    if (!(half2 > 0)) return nullptr;
    const Vec2 mid = d * guv / n, along = std::sqrt(half2) * Vec2(-guv.y(), guv.x()) / n;
    std::vector<Vec2> quad;
    for (const auto& [s, w] : {std::pair{-1.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
      const Vec2 uv = mid + s * along;
      quad.push_back((c0 + a * Vec3(uv.x(), uv.y(), w)).head<2>());
    }
    return Shape2::Polygon(Paths2{quad});
  }
  // w = w0 + wuv.(u, v); the point's xy = c + n (u, v).
  const double w0 = -c0.z() / g.z();
  const Vec2 wuv = -guv / g.z();
  const Eigen::Matrix<double, 2, 3> axy = a.topRows<2>();
  const Mat2 nmap = axy.leftCols<2>() + axy.col(2) * wuv.transpose();
  const Vec2 c = c0.head<2>() + axy.col(2) * w0;
  const Shape2Ptr ellipse = Ellipse(c, nmap);
  // The strip in the plane, w(x) = w0 + wuv.N^-1 (x - c), clipped from the ellipse's box.
  const Vec2 gx = nmap.inverse().transpose() * wuv;  // w = w0 + gx.(x - c)
  const Bounds2 box = LeafBounds(ellipse);
  const Vec2 pad = 1e-9 * (box.hi - box.lo);
  std::vector<Vec2> poly = {Vec2(box.lo - pad), Vec2(box.hi.x() + pad.x(), box.lo.y() - pad.y()),
                            Vec2(box.hi + pad), Vec2(box.lo.x() - pad.x(), box.hi.y() + pad.y())};
  const bool whole = [&] {
    for (const Vec2& p : poly) {
      const double w = w0 + gx.dot(p - c);
      if (w < 0 || w > 1) return false;
    }
    return true;
  }();
  if (whole) return ellipse;
  poly = ClipHalfPlane(poly, gx, w0 - gx.dot(c));       // w >= 0
  poly = ClipHalfPlane(poly, -gx, 1 - w0 + gx.dot(c));  // w <= 1
  if (poly.size() < 3) return nullptr;
  return Shape2::Combine(Shape2::kIntersection, {ellipse, Shape2::Polygon(Paths2{poly})});
}

// ---- Traced regions: what has no closed form here ----
//
// The region {p : inside(p)} within box, traced on a grid of kTraceCells cells along the box's
// longer side: corners sampled, contours by marching squares (a saddle cell decided by its
// centre), each contour vertex moved onto the boundary by bisection along its grid edge to
// within a millionth of the extent. A finer grid would cost its square in samples (a 10^6-cell
// side is 10^12 rays): 1024 keeps a model's projection near a second.
constexpr int kTraceCells = 1024;

// inside(p, worker): membership at p, called from `threads` workers at once (worker < threads).
Shape2Ptr TraceRegion(const std::function<bool(const Vec2&, int)>& inside, int threads, Bounds2 box,
                      ProjectionReport* report) {
  if (box.Empty()) return nullptr;
  const double extent = (box.hi - box.lo).maxCoeff();
  if (!(extent > 0) || !std::isfinite(extent)) return nullptr;
  const double h = extent / kTraceCells;
  const double tol = std::fmax(1e-6 * extent, 64 * kMachineEpsilon * extent);
  // One padding cell each side, so the grid's border is outside and every contour closes.
  const Vec2 lo = box.lo - Vec2::Constant(h);
  const int nx = int(std::ceil((box.hi.x() - box.lo.x()) / h)) + 2;
  const int ny = int(std::ceil((box.hi.y() - box.lo.y()) / h)) + 2;
  auto corner = [&](int i, int j) { return Vec2(lo.x() + i * h, lo.y() + j * h); };
  const size_t stride = size_t(nx) + 1;
  std::vector<char> in(stride * (size_t(ny) + 1));
  // The renderer's scheduler (std::threads under ThreadSanitizer, which cannot see TBB's).
  ForEachTile(size_t(ny) + 1, threads, [&](size_t row, int worker) {
    const int j = int(row);
    for (int i = 0; i <= nx; ++i) in[j * stride + i] = inside(corner(i, j), worker) ? 1 : 0;
  });
  if (report) {
    report->traced = true;
    report->cell = std::fmax(report->cell, h);
    report->vertexDeviation = std::fmax(report->vertexDeviation, tol);
  }
  auto at = [&](int i, int j) { return in[j * stride + i] != 0; };
  // Crossing points, one per crossed grid edge: H(i, j) joins corners (i, j), (i + 1, j); V(i, j)
  // joins (i, j), (i, j + 1).
  std::unordered_map<uint64_t, uint32_t> pointOf;
  std::vector<Vec2> points;
  auto crossing = [&](int i0, int j0, int i1, int j1) {
    const uint64_t id = 2 * (uint64_t(std::min(j0, j1)) * stride + std::min(i0, i1)) + (i0 == i1);
    auto [it, inserted] = pointOf.emplace(id, uint32_t(points.size()));
    if (inserted) {
      Vec2 a = corner(i0, j0), b = corner(i1, j1);  // a inside, b outside
      if (!at(i0, j0)) std::swap(a, b);
      while ((b - a).norm() > tol) {
        const Vec2 mid = 0.5 * (a + b);
        (inside(mid, 0) ? a : b) = mid;
      }
      points.push_back(0.5 * (a + b));
    }
    return it->second;
  };
  std::vector<int64_t> next;  // segment from point p to next[p], the region on its left
  auto link = [&](uint32_t from, uint32_t to) {
    if (next.size() <= std::max(from, to)) next.resize(std::max(from, to) + 1, -1);
    next[from] = to;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};  // counter-clockwise
      bool v[4];
      int count = 0;
      for (int k = 0; k < 4; ++k) count += v[k] = at(ci[k], cj[k]);
      if (count == 0 || count == 4) continue;
      // Walking the cell's border counter-clockwise, edge k runs from corner k to corner k + 1:
      // an exit leaves the region, an entry comes back into it.
      int exits[2], entries[2], ne = 0, nn = 0;
      for (int k = 0; k < 4; ++k) {
        const int l = (k + 1) % 4;
        if (v[k] && !v[l]) exits[ne++] = k;
        if (!v[k] && v[l]) entries[nn++] = k;
      }
      auto pointOn = [&](int k) {
        const int l = (k + 1) % 4;
        return crossing(ci[k], cj[k], ci[l], cj[l]);
      };
      auto nextAfter = [&](int k, const int* edges, int n) {  // first of edges after k, CCW
        int best = -1, bestGap = 5;
        for (int e = 0; e < n; ++e) {
          const int gap = (edges[e] - k + 4) % 4;
          if (gap > 0 && gap < bestGap) bestGap = gap, best = edges[e];
        }
        return best;
      };
      bool joined = true;  // a saddle: are the inside corners joined through the centre?
      if (ne == 2) joined = inside(corner(i, j) + Vec2::Constant(0.5 * h), 0);
      if (joined) {
        // Each exit runs to the next entry, cutting off the outside corners between them.
        for (int e = 0; e < ne; ++e)
          link(pointOn(exits[e]), pointOn(nextAfter(exits[e], entries, nn)));
      } else {
        // Each inside corner is cut off alone: from the exit after an entry back to that entry.
        for (int e = 0; e < nn; ++e)
          link(pointOn(nextAfter(entries[e], exits, ne)), pointOn(entries[e]));
      }
    }
  Paths2 loops;
  std::vector<bool> used(points.size(), false);
  for (uint32_t p0 = 0; p0 < points.size(); ++p0) {
    if (used[p0]) continue;
    std::vector<Vec2> loop;
    for (int64_t p = p0; p >= 0 && !used[p]; p = p < int64_t(next.size()) ? next[p] : -1) {
      used[p] = true;
      loop.push_back(points[p]);
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  if (loops.empty()) return nullptr;
  // The loops are simple and disjoint by construction (each vertex stays on its own grid edge),
  // outlines counter-clockwise and holes clockwise: no Clipper pass, whose OpenSCAD cleaning
  // (dropping vertices within 0.001 of their neighbours' chord) would undo the bisection.
  return Shape2::Polygon(std::move(loops));
}

// A subtree under m compiled on its own, for the tracer's membership tests.
std::unique_ptr<CsgTree> CompileUnder(const Node& n, const Mat4& parent) {
  NodePtr copy = Transformed(n.Clone(), Transform(parent));
  return std::make_unique<CsgTree>(*copy);
}

Bounds2 BoundsXY(const CsgTree& tree) {
  Bounds2 b;
  const Bounds3 w = tree.Bounds();
  if (w.Empty()) return b;
  b.Extend(w.lo.head<2>());
  b.Extend(w.hi.head<2>());
  return b;
}

// The shadow of a subtree: the points whose vertical line meets the solid.
Shape2Ptr TracedShadow(const Node& n, const Mat4& parent, ProjectionReport* report) {
  const std::unique_ptr<CsgTree> tree = CompileUnder(n, parent);
  if (tree->Empty()) return nullptr;
  const Bounds3 w = tree->Bounds();
  const double zlo = w.lo.z() - 1, zhi = w.hi.z() + 1;
  const int threads = DefaultThreadCount();
  std::vector<std::pair<EvalScratch, SpanList>> scratch(static_cast<size_t>(threads));
  auto inside = [&](const Vec2& p, int worker) {
    auto& [s, spans] = scratch[static_cast<size_t>(worker)];
    spans.clear();
    tree->Spans(Ray{Vec3(p.x(), p.y(), 0), Vec3(0, 0, 1)}, TRange{zlo, zhi}, spans, s);
    return !spans.empty();
  };
  return TraceRegion(inside, threads, BoundsXY(*tree), report);
}

// The z = 0 section of a subtree by point membership.
Shape2Ptr TracedSection(const Node& n, const Mat4& parent, ProjectionReport* report) {
  const std::unique_ptr<CsgTree> tree = CompileUnder(n, parent);
  if (tree->Empty()) return nullptr;
  const Bounds3 w = tree->Bounds();
  if (!(w.lo.z() <= 0 && w.hi.z() >= 0)) return nullptr;
  auto inside = [&](const Vec2& p, int) { return tree->Contains(Vec3(p.x(), p.y(), 0)); };
  return TraceRegion(inside, DefaultThreadCount(), BoundsXY(*tree), report);
}

Shape2Ptr Cut(const Node& n, const Mat4& parent, ProjectionReport* report) {
  const Mat4 m = parent * n.transform.Matrix();
  if (n.kind == NodeKind::kPrimitive) {
    const Primitive& p = *n.primitive;
    if (const auto* mesh = dynamic_cast<const Mesh*>(&p)) return MeshSection(mesh->polymesh(), m);
    if (const auto* box = dynamic_cast<const Box*>(&p))
      return MeshSection(BoxMesh(box->lo(), box->hi()), m);
    if (const auto* sphere = dynamic_cast<const Sphere*>(&p)) return SphereSection(*sphere, m);
    if (const auto* cyl = dynamic_cast<const Cylinder*>(&p)) return CylinderSection(*cyl, m);
    // A cone with two radii cuts to a conic piece clipped by its caps: traced.
    return TracedSection(n, parent, report);
  }
  std::vector<Shape2Ptr> parts;
  for (const NodePtr& c : n.children) parts.push_back(Cut(*c, m, report));
  const Shape2::Kind op = n.kind == NodeKind::kUnion        ? Shape2::kUnion
                          : n.kind == NodeKind::kDifference ? Shape2::kDifference
                                                            : Shape2::kIntersection;
  return Shape2::Combine(op, std::move(parts));
}

// The subtree under `parent` as a boolean of its leaves' closed meshes; false when a leaf is not
// a mesh or a box (an exact solid, which --facets=openscad does not make).
bool PolyhedralCsg(const Node& n, const Mat4& parent, MeshCsg* out) {
  const Mat4 m = parent * n.transform.Matrix();
  if (n.kind == NodeKind::kPrimitive) {
    const Primitive& p = *n.primitive;
    if (const auto* mesh = dynamic_cast<const Mesh*>(&p)) {
      out->leaf = mesh->polymesh();
    } else if (const auto* box = dynamic_cast<const Box*>(&p)) {
      out->leaf = BoxMesh(box->lo(), box->hi());
    } else {
      return false;
    }
    for (Vec3& v : out->leaf.vertices) v = Apply(m, v);
    return true;
  }
  out->op = n.kind == NodeKind::kDifference     ? MeshCsg::Op::kDifference
            : n.kind == NodeKind::kIntersection ? MeshCsg::Op::kIntersection
                                                : MeshCsg::Op::kUnion;
  for (const NodePtr& c : n.children) {
    out->children.emplace_back();
    if (!PolyhedralCsg(*c, m, &out->children.back())) return false;
  }
  return true;
}

Shape2Ptr Shadow(const Node& n, const Mat4& parent, bool faceted, ProjectionReport* report) {
  const Mat4 m = parent * n.transform.Matrix();
  // --facets=openscad: openscad evaluates the boolean to a mesh and unites the shadows of its
  // triangles with Clipper; CGAL's corefinement gives the same solid.
  MeshCsg csg;
  if (faceted && n.kind != NodeKind::kPrimitive && n.kind != NodeKind::kUnion &&
      PolyhedralCsg(n, parent, &csg)) {
    PolyMesh solid;
    try {
      solid = EvaluateMeshCsg(csg);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("the outline of this ") + ToString(n.kind) +
                                  " cannot be evaluated (" + e.what() + ")");
    }
    if (solid.triangles.empty()) return nullptr;
    return MeshShadow(solid, Mat4::Identity());
  }
  if (n.kind == NodeKind::kPrimitive) {
    const Primitive& p = *n.primitive;
    if (const auto* mesh = dynamic_cast<const Mesh*>(&p)) return MeshShadow(mesh->polymesh(), m);
    if (const auto* box = dynamic_cast<const Box*>(&p)) return BoxShadow(*box, m);
    if (const auto* sphere = dynamic_cast<const Sphere*>(&p)) return SphereShadow(*sphere, m);
    if (const auto* cone = dynamic_cast<const Cone*>(&p)) return ConeShadow(*cone, m);
    return TracedShadow(n, parent, report);
  }
  // A difference's or intersection's shadow is not a function of its operands' shadows.
  if (n.kind != NodeKind::kUnion) return TracedShadow(n, parent, report);
  std::vector<Shape2Ptr> parts;
  for (const NodePtr& c : n.children) parts.push_back(Shadow(*c, m, faceted, report));
  return Shape2::Combine(Shape2::kUnion, std::move(parts));
}

}  // namespace

Shape2Ptr ProjectionCut(const Node& tree, ProjectionReport* report) {
  return Cut(tree, Mat4::Identity(), report);
}
Shape2Ptr ProjectionOutline(const Node& tree, bool faceted, ProjectionReport* report) {
  return Shadow(tree, Mat4::Identity(), faceted, report);
}

}  // namespace csgrt
