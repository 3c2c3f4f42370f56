#include "render/readers/shapes2d/polygons.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <utility>

namespace csgrt {

namespace {

// OpenSCAD 2021.01 converts to Clipper's integers at a fixed 2^16 per unit, truncating toward
// zero (a double converted to an integer); measured against openscad itself: 1 + 0.7 / 2^16
// comes back as 1, 1 + 1.4 / 2^16 as 1 + 1 / 2^16, at 1 and at 1000 alike.
constexpr double kClipperScale = 65536.0;
// toPolygon2d's CleanPolygon distance: 0.001 units.
constexpr double kCleaningDistance = 0.001 * kClipperScale;
// Clipper refuses coordinates beyond its hiRange (2^62 - 1); converting a larger double to a
// 64-bit integer is undefined, so refuse it first.
constexpr double kClipperRange = 4611686018427387904.0;  // 2^62
// offset(delta)'s miter limit in OpenSCAD: large enough that no corner is squared off.
constexpr double kMiterLimit = 1000000.0;

ClipperLib::Path ToPath(const std::vector<Vec2>& pts) {
  ClipperLib::Path p;
  p.reserve(pts.size());
  for (const Vec2& v : pts) {
    const double x = v.x() * kClipperScale, y = v.y() * kClipperScale;
    if (!(std::abs(x) < kClipperRange) || !(std::abs(y) < kClipperRange))
      throw std::invalid_argument("polygon point (" + std::to_string(v.x()) + ", " +
                                  std::to_string(v.y()) +
                                  ") is not finite or beyond Clipper's range (|coordinate| < "
                                  "7.0e13)");
    p.emplace_back(static_cast<ClipperLib::cInt>(x), static_cast<ClipperLib::cInt>(y));
  }
  return p;
}

ClipperLib::Paths ToPaths(const Paths2& paths) {
  ClipperLib::Paths out;
  out.reserve(paths.size());
  for (const auto& p : paths) out.push_back(ToPath(p));
  return out;
}

// OpenSCAD's toPolygon2d: the tree's contours in its depth-first order, each cleaned; contours
// that cleaning reduces below three points are dropped. Clipper's tree gives outlines
// counter-clockwise and holes clockwise.
Polygons2 FromTree(const ClipperLib::PolyTree& tree, double cleaning = kCleaningDistance) {
  Polygons2 out;
  for (const ClipperLib::PolyNode* n = tree.GetFirst(); n; n = n->GetNext()) {
    ClipperLib::Path cleaned;
    ClipperLib::CleanPolygon(n->Contour, cleaned, cleaning);
    if (cleaned.size() < 3) continue;
    std::vector<Vec2> path;
    path.reserve(cleaned.size());
    for (const auto& ip : cleaned)
      path.emplace_back(1.0 * ip.X / kClipperScale, 1.0 * ip.Y / kClipperScale);
    out.paths.push_back(std::move(path));
  }
  return out;
}

ClipperLib::PolyFillType FillOf(FillRule r) {
  switch (r) {
    case FillRule::kEvenOdd:
      return ClipperLib::pftEvenOdd;
    case FillRule::kNonZero:
      return ClipperLib::pftNonZero;
    case FillRule::kPositive:
      return ClipperLib::pftPositive;
  }
  return ClipperLib::pftEvenOdd;
}

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double SignedArea(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) a += Cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

// Crossing-number membership (boundary points either way).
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

// ---- Cap triangulation ------------------------------------------------------------------------
// The caps only need some triangulation of the region on the profile's own vertices (they are
// planar, so OpenSCAD's choice, libtess2's, does not change the solid): each outline with its
// holes bridged in, then ear clipping of the weakly simple ring that makes.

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

// A uniform grid of about one cell per item over a box: the cap triangulation's local queries
// (edges near a bridge, reflex vertices near an ear) look at the few cells a box meets
// instead of every item, which keeps a cap of many vertices near O(n log n).
class CapGrid {
 public:
  CapGrid(const Bounds2& box, size_t items) : lo_(box.lo) {
    side_ = static_cast<int>(std::clamp(std::ceil(std::sqrt(static_cast<double>(items))), 1.0,
                                        static_cast<double>(kMaxSide)));
    const Vec2 extent = box.hi - box.lo;
    scaleX_ = extent.x() > 0 ? side_ / extent.x() : 0;
    scaleY_ = extent.y() > 0 ? side_ / extent.y() : 0;
    cells_.resize(static_cast<size_t>(side_) * side_);
  }
  // Files `item` under every cell its box [lo, hi] meets.
  void Insert(const Vec2& lo, const Vec2& hi, uint32_t item) {
    const int x0 = Cell(lo.x(), lo_.x(), scaleX_), x1 = Cell(hi.x(), lo_.x(), scaleX_);
    const int y0 = Cell(lo.y(), lo_.y(), scaleY_), y1 = Cell(hi.y(), lo_.y(), scaleY_);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y) * side_ + x].push_back(item);
  }
  // Whether `test` holds for an item filed under a cell that the box [lo, hi] meets (an item
  // may be tested more than once).
  template <class Test>
  bool Any(const Vec2& lo, const Vec2& hi, Test&& test) const {
    const int x0 = Cell(lo.x(), lo_.x(), scaleX_), x1 = Cell(hi.x(), lo_.x(), scaleX_);
    const int y0 = Cell(lo.y(), lo_.y(), scaleY_), y1 = Cell(hi.y(), lo_.y(), scaleY_);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (uint32_t item : cells_[static_cast<size_t>(y) * side_ + x])
          if (test(item)) return true;
    return false;
  }

 private:
  static constexpr int kMaxSide = 512;
  int Cell(double v, double lo, double scale) const {
    return std::clamp(static_cast<int>(std::floor((v - lo) * scale)), 0, side_ - 1);
  }
  Vec2 lo_;
  int side_ = 1;
  double scaleX_ = 0, scaleY_ = 0;
  std::vector<std::vector<uint32_t>> cells_;
};

// Splices hole (clockwise) into ring (counter-clockwise) through a bridge from the hole's
// rightmost vertex to the nearest ring vertex it can see: a bridge that leaves both vertices
// into the region and properly crosses no edge of the ring, the hole or the holes still
// pending (the first in ring order among equally near ones).
void BridgeHole(std::vector<CapVertex>& ring, const std::vector<CapVertex>& hole,
                const std::vector<std::vector<CapVertex>>& pending) {
  size_t mi = 0;
  for (size_t i = 1; i < hole.size(); ++i)
    if (hole[i].p.x() > hole[mi].p.x() ||
        (hole[i].p.x() == hole[mi].p.x() && hole[i].p.y() < hole[mi].p.y()))
      mi = i;
  const size_t hn = hole.size();
  const Vec2 m = hole[mi].p, mPrev = hole[(mi + hn - 1) % hn].p, mNext = hole[(mi + 1) % hn].p;

  // The edges that may block a bridge: the ring's, the hole's and the pending holes'.
  std::vector<std::pair<Vec2, Vec2>> edges;
  Bounds2 box;
  box.Extend(m);
  auto addEdges = [&](const std::vector<CapVertex>& r) {
    for (size_t i = 0, n = r.size(); i < n; ++i) {
      edges.emplace_back(r[i].p, r[(i + 1) % n].p);
      box.Extend(r[i].p);
    }
  };
  addEdges(ring);
  addEdges(hole);
  for (const auto& h : pending) addEdges(h);
  auto crosses = [&](const Vec2& p, uint32_t k) {
    const auto& [a, b] = edges[k];
    if (a == m || a == p || b == m || b == p) return false;
    return ProperlyCross(m, p, a, b);
  };
  // The nearest candidate is usually the bridge: the first few are checked against every
  // edge, and a grid of the edges is built only when more are needed.
  constexpr int kPlainChecks = 4;
  int checks = 0;
  std::optional<CapGrid> grid;
  auto blocked = [&](const Vec2& p) {
    if (++checks <= kPlainChecks) {
      for (uint32_t k = 0; k < edges.size(); ++k)
        if (crosses(p, k)) return true;
      return false;
    }
    if (!grid) {
      grid.emplace(box, edges.size());
      for (uint32_t k = 0; k < edges.size(); ++k) {
        const auto& [a, b] = edges[k];
        grid->Insert(a.cwiseMin(b), a.cwiseMax(b), k);
      }
    }
    return grid->Any(m.cwiseMin(p), m.cwiseMax(p), [&](uint32_t k) { return crosses(p, k); });
  };

  // Candidates by distance, then ring order, taken in growing batches (a partial sort each):
  // the first whose bridge leaves both ends into the region unblocked is the bridge.
  const size_t n = ring.size();
  std::vector<std::pair<double, size_t>> byDistance(n);
  for (size_t i = 0; i < n; ++i) byDistance[i] = {(ring[i].p - m).squaredNorm(), i};
  size_t best = SIZE_MAX;
  for (size_t done = 0, batch = 16; done < n && best == SIZE_MAX; done += batch, batch *= 2) {
    const auto first = byDistance.begin() + static_cast<ptrdiff_t>(done);
    const auto last = byDistance.begin() + static_cast<ptrdiff_t>(std::min(n, done + batch));
    std::partial_sort(first, last, byDistance.end());
    for (auto it = first; it != last; ++it) {
      const size_t i = it->second;
      const Vec2& p = ring[i].p;
      if (p != m) {
        if (!InCone(ring[(i + n - 1) % n].p, p, ring[(i + 1) % n].p, m - p)) continue;
        if (!InCone(mPrev, m, mNext, p - m)) continue;
      }
      if (!blocked(p)) {
        best = i;
        break;
      }
    }
  }
  // Degenerate input with no visible vertex: the nearest keeps the mesh closed regardless.
  if (best == SIZE_MAX) best = byDistance.front().second;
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

// Ear clipping of a counter-clockwise, weakly simple ring; triangles counter-clockwise. The
// ring is a linked list, and an ear's emptiness is asked of the reflex and flat vertices only
// (a convex vertex inside a triangle of the ring implies a reflex one inside it), through a
// grid: about n log n steps where the plain scan of every vertex took n^2.
void EarClip(const std::vector<CapVertex>& ring, std::vector<std::array<uint32_t, 3>>& out) {
  const size_t n0 = ring.size();
  if (n0 < 3) return;
  std::vector<uint32_t> prev(n0), next(n0);
  for (size_t i = 0; i < n0; ++i)
    prev[i] = static_cast<uint32_t>((i + n0 - 1) % n0),
    next[i] = static_cast<uint32_t>((i + 1) % n0);
  auto at = [&](uint32_t i) -> const Vec2& { return ring[i].p; };
  auto corner = [&](uint32_t i) { return Cross(at(i) - at(prev[i]), at(next[i]) - at(i)); };
  Bounds2 box;
  for (const auto& v : ring) box.Extend(v.p);
  std::vector<char> alive(n0, 1), reflex(n0, 0), filed(n0, 0);
  size_t reflexCount = 0;
  for (uint32_t i = 0; i < n0; ++i) reflexCount += !(corner(i) > 0);
  CapGrid grid(box, reflexCount);
  // Cutting an ear only narrows its neighbours' corners, but a forced cut (below) may not: a
  // vertex that turns reflex is filed then.
  auto classify = [&](uint32_t i) {
    reflex[i] = !(corner(i) > 0);
    if (reflex[i] && !filed[i]) grid.Insert(at(i), at(i), i), filed[i] = 1;
  };
  for (uint32_t i = 0; i < n0; ++i) classify(i);
  // Vertices that share a point (a pinch of two loops, a bridge's ends): each one's next in a
  // cycle of the vertices at its point (itself alone).
  std::vector<uint32_t> twin(n0);
  {
    std::vector<uint32_t> byPoint(n0);
    for (uint32_t k = 0; k < n0; ++k) byPoint[k] = twin[k] = k;
    std::sort(byPoint.begin(), byPoint.end(), [&](uint32_t u, uint32_t v) {
      return std::pair(at(u).x(), at(u).y()) < std::pair(at(v).x(), at(v).y());
    });
    for (size_t s = 0; s < n0;) {
      size_t e = s + 1;
      while (e < n0 && at(byPoint[e]) == at(byPoint[s])) ++e;
      for (size_t k = s; k + 1 < e; ++k) twin[byPoint[k]] = byPoint[k + 1];
      if (e - s > 1) twin[byPoint[e - 1]] = byPoint[s];
      s = e;
    }
  }
  // Whether an edge at another vertex on the point of the ear's corner `apex` (its other
  // corners e0 then e1 counter-clockwise) turns into the ear: the ring then passes through the
  // triangle, though no vertex lies strictly inside it.
  auto entersAt = [&](uint32_t apex, uint32_t other0, uint32_t other1) {
    const Vec2 &v = at(apex), e0 = at(other0) - v, e1 = at(other1) - v;
    for (uint32_t k = twin[apex]; k != apex; k = twin[k]) {
      if (!alive[k]) continue;
      for (uint32_t w : {prev[k], next[k]}) {
        const Vec2 d = at(w) - v;
        if (Cross(e0, d) > 0 && Cross(d, e1) > 0) return true;
      }
    }
    return false;
  };
  auto isEmptyEar = [&](uint32_t i) {
    const uint32_t ia = prev[i], ic = next[i];
    const Vec2 &a = at(ia), &b = at(i), &c = at(ic);
    if (entersAt(i, ic, ia) || entersAt(ia, i, ic) || entersAt(ic, ia, i)) return false;
    return !grid.Any(a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c), [&](uint32_t k) {
      if (!alive[k] || !reflex[k]) return false;
      const Vec2& p = at(k);
      return p != a && p != b && p != c && PointInTriangle(a, b, c, p);
    });
  };
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (ring[a].id != ring[b].id && ring[b].id != ring[c].id && ring[a].id != ring[c].id)
      out.push_back({ring[a].id, ring[b].id, ring[c].id});
  };
  size_t count = n0;
  uint32_t head = 0;  // the first vertex in ring order, where a walk round starts again
  auto cut = [&](uint32_t i) {
    const uint32_t a = prev[i], c = next[i];
    emit(a, i, c);
    alive[i] = 0, next[a] = c, prev[c] = a, --count;
    if (head == i) head = c;
    classify(a), classify(c);
  };
  // Pass 0 takes strictly convex ears with no other vertex in them; pass 1, after a whole
  // round without one, flat vertices (collinear or spikes); after that the most convex vertex
  // goes, so clipping always ends.
  uint32_t i = 0;
  size_t misses = 0;
  int pass = 0;
  while (count > 3) {
    const double cr = corner(i);
    // A spike (both neighbours on one point: what is left of a loop clipped off at a pinch)
    // goes at once, its zero-area triangle keeping the cap's edges paired; an ear across it
    // would cover the pocket beside it.
    const bool spike = at(prev[i]) == at(next[i]);
    const bool ear = spike || (pass == 0 ? cr > 0 && isEmptyEar(i) : cr == 0);
    if (ear) {
      // Walk back one vertex, which may have become an ear (from the head: on from it).
      const uint32_t back = i == head ? next[i] : prev[i];
      cut(i);
      i = back;
      misses = 0, pass = 0;
      continue;
    }
    i = next[i];
    if (++misses < count) continue;
    misses = 0;
    if (++pass < 2) continue;
    uint32_t best = head;
    double bestCr = -kInf;
    uint32_t k = head;
    do {
      const double ck = corner(k);
      if (ck > bestCr) bestCr = ck, best = k;
      k = next[k];
    } while (k != head);
    if (i == best) i = next[i];
    cut(best);
    pass = 0;
  }
  emit(head, next[head], next[next[head]]);
}

// Triangles (counter-clockwise in the plane) of a sanitized set whose path k, vertex i has the
// id ids[k][i].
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

// Which way a directed edge a -> b is used among triangles [first, last): +1 forward, -1
// backward, 0 not at all.
int EdgeUse(const PolyMesh& m, size_t first, size_t last, uint32_t a, uint32_t b) {
  for (size_t t = first; t < last; ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t u = m.triangles[t][e], v = m.triangles[t][(e + 1) % 3];
      if (u == a && v == b) return 1;
      if (u == b && v == a) return -1;
    }
  return 0;
}

// Appends a cap (triangles of the profile, counter-clockwise in its plane) on the ring whose
// path 0 starts with vertices a, b, oriented against the walls [0, walls): a boundary edge
// runs the other way round in the cap than in the walls.
void AddCap(PolyMesh& m, const std::vector<std::array<uint32_t, 3>>& cap, size_t walls, uint32_t a,
            uint32_t b) {
  const size_t first = m.triangles.size();
  m.triangles.insert(m.triangles.end(), cap.begin(), cap.end());
  const int inCap = EdgeUse(m, first, m.triangles.size(), a, b);
  if (inCap != 0 && inCap == EdgeUse(m, 0, walls, a, b))
    for (size_t t = first; t < m.triangles.size(); ++t)
      std::swap(m.triangles[t][1], m.triangles[t][2]);
}

// The cap triangles of ring `from` moved to ring `to` (same paths, same vertex order).
std::vector<std::array<uint32_t, 3>> MoveCap(std::vector<std::array<uint32_t, 3>> cap,
                                             const std::vector<std::vector<uint32_t>>& from,
                                             const std::vector<std::vector<uint32_t>>& to) {
  uint32_t lo = UINT32_MAX, hi = 0;
  for (const auto& p : from)
    for (uint32_t v : p) lo = std::min(lo, v), hi = std::max(hi, v);
  std::vector<uint32_t> map(hi >= lo ? hi - lo + 1 : 0, 0);
  for (size_t p = 0; p < from.size(); ++p)
    for (size_t i = 0; i < from[p].size(); ++i) map[from[p][i] - lo] = to[p][i];
  std::vector<std::array<uint32_t, 3>> out;
  out.reserve(cap.size());
  for (auto& t : cap) {
    const std::array<uint32_t, 3> u{map[t[0] - lo], map[t[1] - lo], map[t[2] - lo]};
    if (u[0] != u[1] && u[1] != u[2] && u[0] != u[2]) out.push_back(u);
  }
  return out;
}

// Reverses every triangle when the mesh encloses negative volume, so it faces outward.
void OrientOutward(PolyMesh& m) {
  double v6 = 0;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    v6 += a.dot(b.cross(c));
  }
  if (v6 < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

// OpenSCAD's slice counts (src/calc.cc of 2021.01) for linear_extrude without `slices`.
constexpr double kGridFine = 0.00000095367431640625;

int HelixSlices(double rSqr, double height, double twist, const OpenScadResolution& res) {
  twist = std::fabs(twist);
  const int minSlices = std::max(static_cast<int>(std::ceil(twist / 120.0)), 1);
  if (std::sqrt(rSqr) < kGridFine || !std::isfinite(res.fn)) return minSlices;
  if (res.fn > 0.0) return std::max(static_cast<int>(std::ceil(twist / 360.0 * res.fn)), minSlices);
  const int faSlices = static_cast<int>(std::ceil(twist / res.fa));
  const double t = twist * M_PI / 180.0, c = height / t;
  const int fsSlices = static_cast<int>(std::ceil(t * std::sqrt(rSqr + c * c) / res.fs));
  return std::max(std::min(faSlices, fsSlices), minSlices);
}

double ArchimedesLength(double a, double theta) {
  return 0.5 * a * (theta * std::sqrt(1 + theta * theta) + std::asinh(theta));
}

int ConicalHelixSlices(double rSqr, double height, double twist, double scale,
                       const OpenScadResolution& res) {
  twist = std::fabs(twist);
  const double r = std::sqrt(rSqr);
  const int minSlices = std::max(static_cast<int>(std::ceil(twist / 120.0)), 1);
  if (r < kGridFine || !std::isfinite(res.fn)) return minSlices;
  if (res.fn > 0.0) return std::max(static_cast<int>(std::ceil(twist * res.fn / 360)), minSlices);
  const double rads = twist * M_PI / 180.0;
  const double angleEnd = scale > 1 ? rads * scale / (scale - 1) : rads / (1 - scale);
  const double angleStart = angleEnd - rads;
  const double a = r / angleEnd;
  const double spiral = ArchimedesLength(a, angleEnd) - ArchimedesLength(a, angleStart);
  const double total = std::sqrt(spiral * spiral + height * height);
  const int fsSlices = static_cast<int>(std::ceil(total / res.fs));
  const int faSlices = static_cast<int>(std::ceil(twist / res.fa));
  return std::max(std::min(faSlices, fsSlices), minSlices);
}

int DiagonalSlices(double deltaSqr, double height, const OpenScadResolution& res) {
  if (std::sqrt(deltaSqr) < kGridFine || !std::isfinite(res.fn)) return 1;
  if (res.fn > 0.0) return std::max(static_cast<int>(res.fn), 1);
  return std::max(static_cast<int>(std::ceil(std::sqrt(deltaSqr + height * height) / res.fs)), 1);
}

int LinearSlices(const Polygons2& p, double height, double twist, const Vec2& scale,
                 const OpenScadResolution& res) {
  double maxRSqr = 0, maxDeltaSqr = 0;
  for (const auto& path : p.paths)
    for (const Vec2& v : path) {
      maxRSqr = std::fmax(maxRSqr, v.squaredNorm());
      maxDeltaSqr = std::fmax(maxDeltaSqr, (v - v.cwiseProduct(scale)).squaredNorm());
    }
  const bool uniform = scale.x() == scale.y();
  if (twist != 0) {
    if (scale.x() == 1.0 && scale.y() == 1.0) return HelixSlices(maxRSqr, height, twist, res);
    if (!uniform)
      return std::max(DiagonalSlices(maxDeltaSqr, height, res),
                      HelixSlices(maxRSqr, height, twist, res));
    return ConicalHelixSlices(maxRSqr, height, twist, scale.x(), res);
  }
  return uniform ? 1 : DiagonalSlices(maxDeltaSqr, height, res);
}

}  // namespace

Bounds2 Polygons2::Bounds() const {
  Bounds2 b;
  for (const auto& p : paths)
    for (const Vec2& v : p) b.Extend(v);
  return b;
}

std::vector<std::array<uint32_t, 3>> TriangulatePolygons(
    const Polygons2& polygons, const std::vector<std::vector<uint32_t>>& ids) {
  return TriangulateCap(polygons, ids);
}

namespace {

// OpenSCAD's ClipperUtils::sanitize: a union of the paths under `rule`. `reorient` turns every
// path counter-clockwise first, as OpenSCAD does for a polygon not yet sanitized.
Polygons2 Union(const Paths2& paths, FillRule rule, bool reorient) {
  ClipperLib::Paths in = ToPaths(paths);
  if (reorient)
    for (auto& p : in)
      if (!ClipperLib::Orientation(p)) std::reverse(p.begin(), p.end());
  ClipperLib::Clipper c;
  c.AddPaths(in, ClipperLib::ptSubject, true);
  ClipperLib::PolyTree tree;
  c.Execute(ClipperLib::ctUnion, tree, FillOf(rule), FillOf(rule));
  return FromTree(tree);
}

}  // namespace

Polygons2 SanitizePaths(const Paths2& paths, FillRule rule) {
  // Orientation does not change an even-odd fill; the winding rules need the paths as given.
  return Union(paths, rule, rule == FillRule::kEvenOdd);
}

Polygons2 CombinePolygons(PolygonOp op, const std::vector<Polygons2>& operands) {
  if (operands.empty()) return {};
  // One child is copied as it is (OpenSCAD's applyToChildren2D), not run through Clipper.
  if (operands.size() == 1) return operands.front();
  ClipperLib::PolyTree tree;
  ClipperLib::Clipper c;
  if (op == PolygonOp::kIntersection) {
    for (const auto& o : operands)
      if (o.paths.empty()) return {};
    // Clipper intersects a subject with the union of the clips: a chain of binary steps.
    ClipperLib::Paths source = ToPaths(operands[0].paths);
    for (size_t i = 1; i < operands.size(); ++i) {
      c.Clear();
      c.AddPaths(source, ClipperLib::ptSubject, true);
      c.AddPaths(ToPaths(operands[i].paths), ClipperLib::ptClip, true);
      c.Execute(ClipperLib::ctIntersection, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      if (i + 1 < operands.size()) ClipperLib::PolyTreeToPaths(tree, source);
    }
    return FromTree(tree);
  }
  for (size_t i = 0; i < operands.size(); ++i)
    c.AddPaths(ToPaths(operands[i].paths), i == 0 ? ClipperLib::ptSubject : ClipperLib::ptClip,
               true);
  c.Execute(op == PolygonOp::kUnion ? ClipperLib::ctUnion : ClipperLib::ctDifference, tree,
            ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return FromTree(tree);
}

Polygons2 OffsetPolygons(const Polygons2& in, OffsetJoin join, double amount,
                         const OpenScadResolution& res, double arcTolerance) {
  if (in.paths.empty()) return {};
  if (!std::isfinite(amount)) throw std::invalid_argument("offset amount is not finite");
  const ClipperLib::JoinType jt = join == OffsetJoin::kRound   ? ClipperLib::jtRound
                                  : join == OffsetJoin::kMiter ? ClipperLib::jtMiter
                                                               : ClipperLib::jtSquare;
  double tolerance = arcTolerance;
  if (!(tolerance > 0)) {
    // OpenSCAD: the deviation of a regular n-gon inscribed in a circle of radius |amount|,
    // n = the fragments of |amount|. Clipper turns it back into (about) n steps per turn.
    const double n = OpenScadFragments(std::abs(amount), res);
    tolerance = std::abs(amount) * (1 - OpenScadCosDegrees(180 / n));
  }
  ClipperLib::ClipperOffset co(kMiterLimit, tolerance * kClipperScale);
  co.AddPaths(ToPaths(in.paths), jt, ClipperLib::etClosedPolygon);
  ClipperLib::PolyTree tree;
  co.Execute(tree, amount * kClipperScale);
  // OpenSCAD's cleaning drops every vertex within 0.001 of its neighbours' chord, which would
  // undo a finer requested deviation: an override cleans at a tenth of it instead.
  return FromTree(tree, join == OffsetJoin::kRound && arcTolerance > 0
                            ? std::min(kCleaningDistance, 0.1 * arcTolerance * kClipperScale)
                            : kCleaningDistance);
}

Polygons2 TransformPolygons(const Polygons2& in, const Mat2& a, const Vec2& b) {
  Polygons2 out;
  const double det = a.determinant();
  // OpenSCAD empties a 2-D object under a singular map (with a warning, the caller's).
  if (det == 0 || !std::isfinite(det)) return out;
  for (const auto& p : in.paths) {
    std::vector<Vec2> q;
    q.reserve(p.size());
    for (const Vec2& v : p)
      q.emplace_back(a(0, 0) * v.x() + a(0, 1) * v.y() + b.x(),
                     a(1, 0) * v.x() + a(1, 1) * v.y() + b.y());
    out.paths.push_back(std::move(q));
  }
  // A mirror turns the windings round: OpenSCAD sanitizes such a set again (keeping the
  // orientations, even-odd), which gives outlines counter-clockwise again, on its grid.
  if (det < 0) return Union(out.paths, FillRule::kEvenOdd, false);
  return out;
}

Profile2D ProfileOf(const Polygons2& polygons) {
  if (polygons.paths.empty()) throw std::invalid_argument("ProfileOf: the polygon set is empty");
  return Profile2D::Polygon(polygons.paths);
}

PolyMesh OpenScadLinearExtrudeMesh(const Polygons2& profile, double height, bool center, int slices,
                                   double twistDegrees, const Vec2& scaleIn,
                                   const OpenScadResolution& res) {
  PolyMesh m;
  if (profile.paths.empty() || !(height > 0)) return m;
  const Vec2 scale = scaleIn.cwiseMax(Vec2::Zero());  // OpenSCAD clamps a negative scale to 0
  const double h1 = center ? -height / 2.0 : 0, h2 = center ? height / 2.0 : height;
  const size_t s =
      slices > 0 ? static_cast<size_t>(slices)
                 : static_cast<size_t>(LinearSlices(profile, height, twistDegrees, scale, res));
  const bool apex = scale.x() == 0 && scale.y() == 0;

  // Ring k of path p: OpenSCAD's add_slice transform, Scaling(scale_k) * Rotation2D(-rot_k),
  // with rot_k, scale_k and h_k computed as it computes them, so that consecutive slices
  // share their rings exactly.
  const size_t np = profile.paths.size();
  std::vector<std::vector<std::vector<uint32_t>>> ids(s + 1);
  for (auto& r : ids) r.resize(np);
  for (size_t k = 0; k <= s; ++k) {
    const double rot = twistDegrees * k / s;
    const double hk = h1 + (h2 - h1) * k / s;
    const double sx = 1 - (1 - scale.x()) * k / s, sy = 1 - (1 - scale.y()) * k / s;
    // OpenSCAD's exact sin/cos of degrees: a quarter turn lands on exact coordinates.
    const double c = OpenScadCosDegrees(-rot), sn = OpenScadSinDegrees(-rot);
    const double m00 = sx * c, m01 = sx * -sn, m10 = sy * sn, m11 = sy * c;
    const bool top = k == s;
    uint32_t apexId = 0;
    if (top && apex) {
      apexId = static_cast<uint32_t>(m.vertices.size());
      m.vertices.emplace_back(0.0, 0.0, hk);
    }
    for (size_t p = 0; p < np; ++p) {
      for (const Vec2& v : profile.paths[p]) {
        if (top && apex) {
          ids[k][p].push_back(apexId);
          continue;
        }
        const Vec3 q(m00 * v.x() + m01 * v.y(), m10 * v.x() + m11 * v.y(), hk);
        ids[k][p].push_back(static_cast<uint32_t>(m.vertices.size()));
        m.vertices.push_back(q);
      }
    }
  }
  // Walls. Each quad is split along its shorter diagonal in the plane (OpenSCAD 2021's
  // add_slice; lengths within 10 ppm count as equal), from the lower ring's edge start to the
  // upper ring's edge end ("first") or the other one. Equal ones go "first" for a positive
  // twist on an outline, the other way for a twist <= 0 or a hole. An apex drops each quad's
  // second triangle. (Measured against
  // openscad's STL for twists of -270 to 270 degrees per slice, holes and scales.)
  const bool anyZero = scale.x() == 0 || scale.y() == 0;
  const bool backTwist = twistDegrees <= 0;  // rot_{k+1} <= rot_k
  for (size_t k = 0; k < s; ++k) {
    const bool topSlice = k + 1 == s;
    for (size_t p = 0; p < np; ++p) {
      const bool flip = (SignedArea(profile.paths[p]) < 0) != backTwist;
      const auto &lo = ids[k][p], &hi = ids[k + 1][p];
      const size_t n = lo.size();
      for (size_t i = 0; i < n; ++i) {
        const size_t j = (i + 1) % n;
        const uint32_t prev1 = lo[i], curr1 = lo[j], prev2 = hi[i], curr2 = hi[j];
        auto xy = [&](uint32_t v) { return Vec2(m.vertices[v].x(), m.vertices[v].y()); };
        const double l1 = (xy(prev1) - xy(curr2)).norm(), l2 = (xy(curr1) - xy(prev2)).norm();
        const int diff = 2 * std::fabs(l1 - l2) * 1e5 > l1 + l2 ? (l1 < l2 ? -1 : 1) : 0;
        // Under a top flattened by a zero scale openscad takes the other diagonal (measured
        // for scales [0, 1], [1, 0] and [0, 0.5], twists -30, 0 and 30, one and two slices).
        const bool first = (diff == -1 || (diff == 0 && !flip)) != (topSlice && anyZero);
        // OpenSCAD also drops the second triangle where one zero scale collapses the upper
        // edge to a point; it has no area, and the mesh keeps it to stay closed (a flattened
        // top keeps its own zero-area cap for the same reason).
        const bool second = !(topSlice && apex);
        if (first) {
          m.triangles.push_back({curr1, curr2, prev1});
          if (second) m.triangles.push_back({prev2, prev1, curr2});
        } else {
          m.triangles.push_back({curr1, prev2, prev1});
          if (second) m.triangles.push_back({curr1, curr2, prev2});
        }
      }
    }
  }
  // One triangulation serves both caps: the top ring repeats the bottom's paths.
  const size_t walls = m.triangles.size();
  const auto cap = TriangulateCap(profile, ids[0]);
  AddCap(m, cap, walls, ids[0][0][0], ids[0][0][1]);
  if (!apex) AddCap(m, MoveCap(cap, ids[0], ids[s]), walls, ids[s][0][0], ids[s][0][1]);
  OrientOutward(m);
  return m;
}

PolyMesh OpenScadRotateExtrudeMesh(const Polygons2& profile, double angleDegrees,
                                   const OpenScadResolution& res) {
  PolyMesh m;
  if (profile.paths.empty()) return m;
  double minX = 0, maxX = 0;
  for (const auto& p : profile.paths)
    for (const Vec2& v : p) minX = std::fmin(minX, v.x()), maxX = std::fmax(maxX, v.x());
  const bool full = angleDegrees == 360;
  const unsigned fragments = static_cast<unsigned>(
      std::fmax(OpenScadFragments(maxX - minX, res) * std::abs(angleDegrees) / 360, 1));
  // OpenSCAD reverses each ring (fill_ring's flip) for these cases; it only changes which
  // diagonal each (planar) quad gets, kept here so the triangles match its output.
  const bool flip = (minX >= 0 && angleDegrees > 0 && !full) || (minX < 0 && full);
  // A full turn starts on the -X axis (OpenSCAD keeps it for older models); a partial one
  // starts on +X and turns counter-clockwise about +z.
  const unsigned rings = full ? fragments : fragments + 1;
  const size_t np = profile.paths.size();
  std::vector<std::vector<std::vector<uint32_t>>> ids(rings);
  for (auto& r : ids) r.resize(np);
  for (unsigned k = 0; k < rings; ++k) {
    const double a = full ? -90 + k * 360.0 / fragments : 90 - k * angleDegrees / fragments;
    const double sa = OpenScadSinDegrees(a), ca = OpenScadCosDegrees(a);
    for (size_t p = 0; p < np; ++p)
      for (const Vec2& v : profile.paths[p]) {
        ids[k][p].push_back(static_cast<uint32_t>(m.vertices.size()));
        m.vertices.emplace_back(v.x() * sa, v.x() * ca, v.y());
      }
  }
  for (size_t p = 0; p < np; ++p) {
    const size_t n = profile.paths[p].size();
    auto at = [&](unsigned k, size_t i) { return ids[k % rings][p][flip ? n - 1 - i : i]; };
    for (unsigned j = 0; j < fragments; ++j) {
      for (size_t i = 0; i < n; ++i) {
        const size_t i1 = (i + 1) % n;
        m.triangles.push_back({at(j, i), at(j + 1, i1), at(j, i1)});
        m.triangles.push_back({at(j, i), at(j + 1, i), at(j + 1, i1)});
      }
    }
  }
  if (!full) {
    const size_t walls = m.triangles.size();
    const auto cap = TriangulateCap(profile, ids[0]);
    AddCap(m, cap, walls, ids[0][0][0], ids[0][0][1]);
    AddCap(m, MoveCap(cap, ids[0], ids[fragments]), walls, ids[fragments][0][0],
           ids[fragments][0][1]);
  }
  OrientOutward(m);
  return m;
}

}  // namespace csgrt
