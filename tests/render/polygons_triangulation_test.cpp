// The extrusion caps' triangulation (TriangulatePolygons): on polygons of many vertices (a
// 5000-gon, combs and a spiral full of reflex vertices, plates with hundreds of holes) the
// triangles must cover exactly the region: each counter-clockwise, their areas summing to the
// region's, their union (Clipper, exact on the region's grid) equal to the region, so none lies
// outside and none overlaps another. On small random regions the triangles must be the very
// ones of the quadratic ear clipping the grid-accelerated one replaced (kept below as the
// reference), which tried every vertex in every ear and every edge against every bridge.
// Each test takes well under a second in a release build.
#include <gtest/gtest.h>
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "render/random_regions.h"
#include "render/readers/shapes2d/polygons.h"

namespace csgrt {
namespace {

using testing::DiscRegion;
using testing::RandomTouchingRegion;
using testing::SquareRegion;
using Triangles = std::vector<std::array<uint32_t, 3>>;

// ---- The quadratic reference (the triangulation as it was) ------------------------------------
namespace quadratic {

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double SignedArea(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) a += Cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

bool InsidePath(const Vec2& q, const std::vector<Vec2>& p) {
  bool in = false;
  for (size_t i = 0, n = p.size(), j = n - 1; i < n; j = i++) {
    const Vec2 &a = p[i], &b = p[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

struct CapVertex {
  Vec2 p;
  uint32_t id;
};

// Direction d leaves vertex v into the region, which lies to the left of a -> v -> b.
bool InCone(const Vec2& a, const Vec2& v, const Vec2& b, const Vec2& d) {
  const Vec2 e0 = a - v, e1 = b - v;
  if (Cross(v - a, b - v) >= 0) return Cross(e1, d) > 0 && Cross(d, e0) > 0;
  return !(Cross(e0, d) >= 0 && Cross(d, e1) >= 0);
}

// Segments pq and ab cross at a point interior to both.
bool ProperlyCross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  const double d1 = Cross(q - p, a - p), d2 = Cross(q - p, b - p);
  const double d3 = Cross(b - a, p - a), d4 = Cross(b - a, q - a);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

bool SegmentBlocked(const Vec2& m, const Vec2& p, const std::vector<CapVertex>& ring) {
  for (size_t i = 0, n = ring.size(); i < n; ++i) {
    const Vec2 &a = ring[i].p, &b = ring[(i + 1) % n].p;
    if (a == m || a == p || b == m || b == p) continue;
    if (ProperlyCross(m, p, a, b)) return true;
  }
  return false;
}

// Splices hole (clockwise) into ring (counter-clockwise) through a bridge from the hole's
// rightmost vertex to the nearest ring vertex it can see.
void BridgeHole(std::vector<CapVertex>& ring, const std::vector<CapVertex>& hole,
                const std::vector<std::vector<CapVertex>>& pending) {
  size_t mi = 0;
  for (size_t i = 1; i < hole.size(); ++i)
    if (hole[i].p.x() > hole[mi].p.x() ||
        (hole[i].p.x() == hole[mi].p.x() && hole[i].p.y() < hole[mi].p.y()))
      mi = i;
  const size_t hn = hole.size();
  const Vec2 m = hole[mi].p, mPrev = hole[(mi + hn - 1) % hn].p, mNext = hole[(mi + 1) % hn].p;
  size_t best = SIZE_MAX, nearest = 0;
  double bestD = kInf, nearestD = kInf;
  for (size_t i = 0, n = ring.size(); i < n; ++i) {
    const Vec2& p = ring[i].p;
    const double d = (p - m).squaredNorm();
    if (d < nearestD) nearestD = d, nearest = i;
    if (d >= bestD) continue;
    if (p != m) {
      if (!InCone(ring[(i + n - 1) % n].p, p, ring[(i + 1) % n].p, m - p)) continue;
      if (!InCone(mPrev, m, mNext, p - m)) continue;
    }
    if (SegmentBlocked(m, p, ring) || SegmentBlocked(m, p, hole)) continue;
    bool blocked = false;
    for (const auto& h : pending)
      if ((blocked = SegmentBlocked(m, p, h))) break;
    if (blocked) continue;
    bestD = d, best = i;
  }
  if (best == SIZE_MAX) best = nearest;  // degenerate input: keep the mesh closed regardless
  std::vector<CapVertex> merged;
  merged.reserve(ring.size() + hn + 2);
  merged.insert(merged.end(), ring.begin(), ring.begin() + static_cast<ptrdiff_t>(best) + 1);
  for (size_t k = 0; k <= hn; ++k) merged.push_back(hole[(mi + k) % hn]);
  merged.push_back(ring[best]);
  merged.insert(merged.end(), ring.begin() + static_cast<ptrdiff_t>(best) + 1, ring.end());
  ring = std::move(merged);
}

bool PointInTriangle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& p) {
  return Cross(b - a, p - a) >= 0 && Cross(c - b, p - b) >= 0 && Cross(a - c, p - c) >= 0;
}

// Ear clipping of a counter-clockwise, weakly simple ring; triangles counter-clockwise. It
// walks on from each ear it cuts, so a ring of n vertices takes about n^2 steps.
void EarClip(std::vector<CapVertex> ring, std::vector<std::array<uint32_t, 3>>& out) {
  auto emit = [&](const CapVertex& a, const CapVertex& b, const CapVertex& c) {
    if (a.id != b.id && b.id != c.id && a.id != c.id) out.push_back({a.id, b.id, c.id});
  };
  auto cut = [&](size_t i) {
    const size_t n = ring.size();
    emit(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
    ring.erase(ring.begin() + static_cast<ptrdiff_t>(i));
  };
  // Pass 0 takes strictly convex ears with no other vertex in them; pass 1, after a whole
  // round without one, flat vertices (collinear or spikes); after that the most convex vertex
  // goes, so clipping always ends.
  size_t i = 0, misses = 0;
  int pass = 0;
  while (ring.size() > 3) {
    const size_t n = ring.size();
    i %= n;
    const Vec2 &a = ring[(i + n - 1) % n].p, &b = ring[i].p, &c = ring[(i + 1) % n].p;
    const double cr = Cross(b - a, c - b);
    bool ear = pass == 0 ? cr > 0 : cr == 0;
    for (size_t k = 0; ear && pass == 0 && k < n; ++k) {
      const Vec2& p = ring[k].p;
      if (p != a && p != b && p != c && PointInTriangle(a, b, c, p)) ear = false;
    }
    if (ear) {
      cut(i);
      i = i == 0 ? 0 : i - 1;  // the previous vertex may have become an ear
      misses = 0, pass = 0;
      continue;
    }
    ++i;
    if (++misses < n) continue;
    misses = 0;
    if (++pass < 2) continue;
    size_t best = 0;
    double bestCr = -kInf;
    for (size_t k = 0; k < n; ++k) {
      const double ck = Cross(ring[k].p - ring[(k + n - 1) % n].p, ring[(k + 1) % n].p - ring[k].p);
      if (ck > bestCr) bestCr = ck, best = k;
    }
    cut(best);
    pass = 0;
  }
  if (ring.size() == 3) emit(ring[0], ring[1], ring[2]);
}

std::vector<std::array<uint32_t, 3>> TriangulateCap(const Polygons2& poly,
                                                    const std::vector<std::vector<uint32_t>>& ids) {
  const size_t np = poly.paths.size();
  std::vector<double> area(np);
  std::vector<size_t> outlines, holes;
  for (size_t k = 0; k < np; ++k) {
    area[k] = SignedArea(poly.paths[k]);
    (area[k] >= 0 ? outlines : holes).push_back(k);
  }
  std::vector<std::vector<size_t>> holesOf(np);
  std::vector<size_t> lone;  // clockwise paths with no outline (an unsanitized input)
  for (size_t h : holes) {
    size_t owner = SIZE_MAX;
    double ownerArea = kInf;
    for (const Vec2& q : poly.paths[h]) {
      for (size_t o : outlines)
        if (area[o] < ownerArea && area[o] >= -area[h] && InsidePath(q, poly.paths[o]))
          owner = o, ownerArea = area[o];
      if (owner != SIZE_MAX) break;
    }
    if (owner == SIZE_MAX) {  // numerically lost: the largest outline keeps the mesh closed
      for (size_t o : outlines)
        if (owner == SIZE_MAX || area[o] > area[owner]) owner = o;
    }
    if (owner != SIZE_MAX)
      holesOf[owner].push_back(h);
    else
      lone.push_back(h);
  }
  auto ringOf = [&](size_t k) {
    std::vector<CapVertex> r;
    for (size_t i = 0; i < poly.paths[k].size(); ++i) r.push_back({poly.paths[k][i], ids[k][i]});
    return r;
  };
  std::vector<std::array<uint32_t, 3>> tris;
  for (size_t o : outlines) {
    std::vector<CapVertex> ring = ringOf(o);
    std::vector<std::vector<CapVertex>> pending;
    for (size_t h : holesOf[o]) pending.push_back(ringOf(h));
    std::sort(pending.begin(), pending.end(), [](const auto& a, const auto& b) {
      auto maxX = [](const auto& r) {
        double x = -kInf;
        for (const auto& v : r) x = std::max(x, v.p.x());
        return x;
      };
      return maxX(a) > maxX(b);
    });
    while (!pending.empty()) {
      std::vector<CapVertex> hole = std::move(pending.front());
      pending.erase(pending.begin());
      BridgeHole(ring, hole, pending);
    }
    EarClip(std::move(ring), tris);
  }
  // A clockwise path alone is clipped as the region it winds round, its triangles reversed
  // back to clockwise, so that the cap still closes the walls it bounds.
  for (size_t h : lone) {
    std::vector<CapVertex> ring = ringOf(h);
    std::reverse(ring.begin(), ring.end());
    const size_t first = tris.size();
    EarClip(std::move(ring), tris);
    for (size_t t = first; t < tris.size(); ++t) std::swap(tris[t][1], tris[t][2]);
  }
  return tris;
}

}  // namespace quadratic

// ---- Checks -----------------------------------------------------------------------------------

// Ids 0, 1, ... in path order, and the point of each id.
std::vector<std::vector<uint32_t>> SequentialIds(const Polygons2& p, std::vector<Vec2>& points) {
  std::vector<std::vector<uint32_t>> ids;
  for (const auto& path : p.paths) {
    ids.emplace_back();
    for (const Vec2& v : path) {
      ids.back().push_back(static_cast<uint32_t>(points.size()));
      points.push_back(v);
    }
  }
  return ids;
}

double RegionArea(const Polygons2& p) {
  double a = 0;
  for (const auto& path : p.paths) a += quadratic::SignedArea(path);
  return a;
}

// Clipper's integers for points on the 2^-16 grid every sanitized set lies on (exact).
ClipperLib::Path OnGrid(const std::vector<Vec2>& pts) {
  ClipperLib::Path p;
  for (const Vec2& v : pts) {
    const double x = v.x() * 65536, y = v.y() * 65536;
    EXPECT_EQ(x, std::round(x));
    EXPECT_EQ(y, std::round(y));
    p.emplace_back(static_cast<ClipperLib::cInt>(x), static_cast<ClipperLib::cInt>(y));
  }
  return p;
}

double ClipperArea(const ClipperLib::Paths& paths) {
  double a = 0;
  for (const auto& p : paths) a += ClipperLib::Area(p);
  return a / (65536.0 * 65536.0);
}

double TwiceArea(const std::array<uint32_t, 3>& t, const std::vector<Vec2>& points) {
  return quadratic::Cross(points[t[1]] - points[t[0]], points[t[2]] - points[t[0]]);
}

// Whether two counter-clockwise triangles share interior points: no edge of either separates
// them (exact on the 2^-16 grid: the products are exact doubles at these sizes).
bool Overlap(const std::array<uint32_t, 3>& t, const std::array<uint32_t, 3>& u,
             const std::vector<Vec2>& points) {
  auto separates = [&](const std::array<uint32_t, 3>& a, const std::array<uint32_t, 3>& b) {
    for (int e = 0; e < 3; ++e) {
      const Vec2 &p = points[a[e]], &q = points[a[(e + 1) % 3]];
      bool outside = true;
      for (int k = 0; k < 3; ++k)
        outside = outside && quadratic::Cross(q - p, points[b[k]] - p) <= 0;
      if (outside) return true;
    }
    return false;
  };
  return !separates(t, u) && !separates(u, t);
}

// Whether the triangles are counter-clockwise and no two overlap (all pairs: small sets).
bool ClockwiseOrOverlapping(const Triangles& tris, const std::vector<Vec2>& points) {
  for (size_t i = 0; i < tris.size(); ++i) {
    if (TwiceArea(tris[i], points) < 0) return true;
    for (size_t j = i + 1; j < tris.size(); ++j)
      if (TwiceArea(tris[i], points) > 0 && TwiceArea(tris[j], points) > 0 &&
          Overlap(tris[i], tris[j], points))
        return true;
  }
  return false;
}

// The triangles cover exactly `region`: counter-clockwise, areas summing to the region's, no two
// overlapping (every pair checked exactly for a few hundred triangles; for more, their union
// through Clipper on the exact grid integers has the sum's area), and their union equal to the
// region (Clipper), so that none leaves it.
void ExpectExactCover(const Polygons2& region, const Triangles& tris,
                      const std::vector<Vec2>& points) {
  const double area = RegionArea(region);
  double sum = 0;
  ClipperLib::Paths pieces, regionPaths;
  for (const auto& t : tris) {
    const Vec2 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    const double ta = 0.5 * quadratic::Cross(b - a, c - a);
    ASSERT_GE(ta, 0) << "a clockwise triangle " << a.transpose() << ", " << b.transpose() << ", "
                     << c.transpose();
    sum += ta;
    if (ta > 0) pieces.push_back(OnGrid({a, b, c}));
  }
  for (const auto& path : region.paths) regionPaths.push_back(OnGrid(path));
  EXPECT_NEAR(sum, area, 1e-12 * area);
  ClipperLib::Paths united, outside, uncovered;
  ClipperLib::Clipper c;
  c.AddPaths(pieces, ClipperLib::ptSubject, true);
  c.Execute(ClipperLib::ctUnion, united, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  if (tris.size() <= 400)
    EXPECT_FALSE(ClockwiseOrOverlapping(tris, points)) << "triangles overlap";
  else
    EXPECT_NEAR(ClipperArea(united), area, 1e-12 * area) << "triangles overlap";
  c.Clear();
  c.AddPaths(united, ClipperLib::ptSubject, true);
  c.AddPaths(regionPaths, ClipperLib::ptClip, true);
  c.Execute(ClipperLib::ctDifference, outside, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  c.Clear();
  c.AddPaths(regionPaths, ClipperLib::ptSubject, true);
  c.AddPaths(united, ClipperLib::ptClip, true);
  c.Execute(ClipperLib::ctDifference, uncovered, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  EXPECT_EQ(ClipperArea(outside), 0) << "triangles outside the region";
  EXPECT_EQ(ClipperArea(uncovered), 0) << "region left uncovered";
}

Triangles Triangulate(const Polygons2& region, std::vector<Vec2>& points) {
  points.clear();
  return TriangulatePolygons(region, SequentialIds(region, points));
}

// ---- Tests ------------------------------------------------------------------------------------

TEST(CapTriangulation, FiveThousandGonCircle) {
  // Radius 10^4: the chord's sagitta (0.002) survives OpenSCAD's 0.001 cleaning.
  const Polygons2 circle = DiscRegion(0, 0, 10000, 5000);
  ASSERT_EQ(circle.paths.size(), 1u);
  ASSERT_GT(circle.paths[0].size(), 4900u);
  std::vector<Vec2> points;
  const Triangles tris = Triangulate(circle, points);
  EXPECT_EQ(tris.size(), circle.paths[0].size() - 2);
  ExpectExactCover(circle, tris, points);
}

TEST(CapTriangulation, CombsAndASpiralOfReflexVertices) {
  // A comb of 1500 teeth: every tooth's two inner corners are reflex.
  std::vector<Vec2> comb = {{0, 0}};
  for (int i = 0; i < 1500; ++i) {
    comb.emplace_back(2 * i + 1, 0);
    comb.emplace_back(2 * i + 1, -10);
    comb.emplace_back(2 * i + 2, -10);
    comb.emplace_back(2 * i + 2, 0);
  }
  comb.emplace_back(3001, 0);
  comb.emplace_back(3001, 5);
  comb.emplace_back(0, 5);
  const Polygons2 combRegion = SanitizePaths({comb}, FillRule::kEvenOdd);
  std::vector<Vec2> points;
  Triangles tris = Triangulate(combRegion, points);
  ExpectExactCover(combRegion, tris, points);
  // A double comb, teeth interleaved from both sides (a zig-zag corridor).
  std::vector<Vec2> zig;
  for (int i = 0; i <= 800; ++i) zig.emplace_back(i, i % 2 ? 10 : 0);
  for (int i = 800; i >= 0; --i) zig.emplace_back(i, (i % 2 ? 10 : 0) + 1);
  const Polygons2 zigRegion = SanitizePaths({zig}, FillRule::kEvenOdd);
  tris = Triangulate(zigRegion, points);
  ExpectExactCover(zigRegion, tris, points);
  // A spiral band of 6 turns, 2000 vertices a side: its inner side is all reflex.
  std::vector<Vec2> spiral;
  const int steps = 2000;
  for (int i = 0; i <= steps; ++i) {
    const double t = 12 * M_PI * i / steps, r = 10 + 3 * t;
    spiral.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  for (int i = steps; i >= 0; --i) {
    const double t = 12 * M_PI * i / steps, r = 10 + 3 * t - 6;
    spiral.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  const Polygons2 spiralRegion = SanitizePaths({spiral}, FillRule::kEvenOdd);
  ASSERT_EQ(spiralRegion.paths.size(), 1u);
  tris = Triangulate(spiralRegion, points);
  ExpectExactCover(spiralRegion, tris, points);
}

TEST(CapTriangulation, PlatesWithHundredsOfHoles) {
  // A 1000-gon disc with 400 square holes, and a plate whose 300 round holes (each a 24-gon)
  // hold islands: every hole is bridged in and the whole clipped as one ring per outline.
  std::vector<Polygons2> parts = {DiscRegion(0, 0, 120, 1000)};
  for (int i = -10; i < 10; ++i)
    for (int j = -10; j < 10; ++j) parts.push_back(SquareRegion(i * 8 + 2, j * 8 + 2, 4));
  const Polygons2 sieve = CombinePolygons(PolygonOp::kDifference, parts);
  ASSERT_GT(sieve.paths.size(), 300u);
  std::vector<Vec2> points;
  Triangles tris = Triangulate(sieve, points);
  ExpectExactCover(sieve, tris, points);

  std::vector<Polygons2> plate = {SquareRegion(0, 0, 200)}, islands;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 15; ++j) {
      plate.push_back(DiscRegion(10 * i + 5, 13 * j + 6, 4, 24));
      if ((i + j) % 3 == 0) islands.push_back(DiscRegion(10 * i + 5, 13 * j + 6, 2, 12));
    }
  Polygons2 region = CombinePolygons(PolygonOp::kDifference, plate);
  islands.insert(islands.begin(), region);
  region = CombinePolygons(PolygonOp::kUnion, islands);
  tris = Triangulate(region, points);
  ExpectExactCover(region, tris, points);
}

TEST(CapTriangulation, SameTrianglesAsTheQuadraticClipping) {
  // Random unions and differences of squares and polygonal discs on a coarse grid (outlines and
  // holes touching at vertices and along edges): an exact cover, and the same triangles, in the
  // same order, as the reference.
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> cell(0, 12), size(1, 5), sides(3, 12);
  int compared = 0, withHoles = 0, referenceWrong = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Polygons2 region = RandomTouchingRegion(rng, cell, size, sides);
    if (region.paths.empty()) continue;
    for (const auto& path : region.paths)
      if (quadratic::SignedArea(path) < 0) {
        ++withHoles;
        break;
      }
    std::vector<Vec2> points;
    const auto ids = SequentialIds(region, points);
    const Triangles fast = TriangulatePolygons(region, ids);
    // Where the quadratic clipping covered the region right, the very same triangles.
    const Triangles reference = quadratic::TriangulateCap(region, ids);
    if (ClockwiseOrOverlapping(reference, points))
      ++referenceWrong;
    else
      EXPECT_EQ(fast, reference) << "trial " << trial;
    SCOPED_TRACE("trial " + std::to_string(trial));
    ExpectExactCover(region, fast, points);
    ++compared;
  }
  EXPECT_GT(compared, 150);
  // One region with this seed (an outline pinched at a vertex into two loops) got overlapping
  // and clockwise triangles from the quadratic clipping: the spike left of a clipped-off loop
  // was an ear's corner there. Everywhere else the triangles are the same.
  EXPECT_EQ(referenceWrong, 1);
  EXPECT_GT(withHoles, 20);
}

}  // namespace
}  // namespace csgrt
