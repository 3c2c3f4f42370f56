#include "primitives/profile/profile_rings.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace csgrt {
namespace {

double Orient(const Vec2& a, const Vec2& b, const Vec2& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

double SignedArea(const std::vector<Vec2>& ring) {
  double area = 0;
  for (size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * area;
}

bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

// Whether the closed segments ab and cd have a point in common.
bool SegmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = Orient(a, b, c), o2 = Orient(a, b, d);
  const double o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  return (o1 == 0 && OnSegment(a, b, c)) || (o2 == 0 && OnSegment(a, b, d)) ||
         (o3 == 0 && OnSegment(c, d, a)) || (o4 == 0 && OnSegment(c, d, b));
}

// Crossing parity of a horizontal ray from p (p on no ring, as the rings do not touch).
bool InsideRing(const std::vector<Vec2>& ring, const Vec2& p) {
  bool inside = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside;
}

// Drops vertices where the ring goes straight on (they change neither region nor walls).
std::vector<Vec2> WithoutStraightVertices(std::vector<Vec2> ring) {
  bool changed = true;
  while (changed && ring.size() >= 3) {
    changed = false;
    for (size_t i = 0; i < ring.size() && ring.size() >= 3; ++i) {
      const Vec2& p = ring[(i + ring.size() - 1) % ring.size()];
      const Vec2& q = ring[(i + 1) % ring.size()];
      if (Orient(p, ring[i], q) == 0 && (ring[i] - p).dot(q - ring[i]) > 0) {
        ring.erase(ring.begin() + ptrdiff_t(i));
        changed = true;
      }
    }
  }
  return ring;
}

struct Edge {
  Vec2 a, b;
  uint32_t ring, index;
};

// The rings' edges sorted by their smallest x, for a sweep.
std::vector<Edge> EdgesByLeftEnd(const std::vector<std::vector<Vec2>>& rings) {
  std::vector<Edge> edges;
  for (uint32_t r = 0; r < rings.size(); ++r)
    for (uint32_t i = 0; i < rings[r].size(); ++i)
      edges.push_back({rings[r][i], rings[r][(i + 1) % rings[r].size()], r, i});
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return std::min(x.a.x(), x.b.x()) < std::min(y.a.x(), y.b.x());
  });
  return edges;
}

// No two edges meet except consecutive edges of a ring at their shared vertex (and those do not
// fold back onto each other). A sweep over the edges sorted by their smallest x.
bool RingsAreSimpleAndApart(const std::vector<std::vector<Vec2>>& rings) {
  const std::vector<Edge> edges = EdgesByLeftEnd(rings);
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    const double xmax = std::max(e.a.x(), e.b.x());
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const Edge& f = edges[j];
      if (std::min(f.a.x(), f.b.x()) > xmax) break;
      const size_t n = rings[e.ring].size();
      if (e.ring == f.ring && n > 3) {
        // Consecutive edges share one vertex; they must meet nowhere else.
        const bool fNext = f.index == (e.index + 1) % n, eNext = e.index == (f.index + 1) % n;
        if (fNext || eNext) {
          const Edge& first = fNext ? e : f;
          const Edge& second = fNext ? f : e;
          if (Orient(first.a, first.b, second.b) == 0 &&
              (first.b - first.a).dot(second.b - second.a) < 0)
            return false;
          continue;
        }
      } else if (e.ring == f.ring) {
        continue;  // a triangle: every pair is consecutive, and a non-degenerate one is simple
      }
      if (SegmentsMeet(e.a, e.b, f.a, f.b)) return false;
    }
  }
  return true;
}

// Rings that touch (a vertex on another edge, a ring through one point twice, rings sharing a
// vertex) made into simple rings that meet only at shared vertices: a vertex lying inside an edge
// is inserted into it, and a ring through one point twice is split there into two rings (the
// even-odd region is unchanged: crossing parities add). False when two edges still cross or
// overlap.
bool SplitAtTouchingPoints(std::vector<std::vector<Vec2>>& rings) {
  std::vector<Vec2> all;
  for (const auto& r : rings) all.insert(all.end(), r.begin(), r.end());
  std::vector<std::vector<Vec2>> withJunctions;
  for (const auto& r : rings) {
    std::vector<Vec2> ring;
    for (size_t k = 0; k < r.size(); ++k) {
      const Vec2 a = r[k], b = r[(k + 1) % r.size()];
      ring.push_back(a);
      std::vector<Vec2> inside;
      for (const Vec2& p : all)
        if (p != a && p != b && Orient(a, b, p) == 0 && OnSegment(a, b, p)) inside.push_back(p);
      std::sort(inside.begin(), inside.end(), [&](const Vec2& x, const Vec2& y) {
        return (x - a).squaredNorm() < (y - a).squaredNorm();
      });
      inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
      ring.insert(ring.end(), inside.begin(), inside.end());
    }
    withJunctions.push_back(std::move(ring));
  }
  rings.clear();
  for (std::vector<Vec2>& r : withJunctions) {
    // Peel off a loop wherever the ring returns to a point it has passed.
    std::vector<Vec2> stack;
    for (const Vec2& v : r) {
      const auto seen = std::find(stack.begin(), stack.end(), v);
      if (seen != stack.end()) {
        std::vector<Vec2> loop(seen, stack.end());
        if (loop.size() >= 3) rings.push_back(std::move(loop));
        stack.erase(seen + 1, stack.end());
      } else {
        stack.push_back(v);
      }
    }
    if (stack.size() >= 3) rings.push_back(std::move(stack));
  }
  // (The junction vertices stay even where a ring goes straight on: another ring's walls meet
  // them.)
  rings.erase(
      std::remove_if(rings.begin(), rings.end(),
                     [](const std::vector<Vec2>& r) { return r.size() < 3 || SignedArea(r) == 0; }),
      rings.end());
  if (rings.empty()) return false;
  // Now any two edges may share an endpoint and nothing else.
  const std::vector<Edge> edges = EdgesByLeftEnd(rings);
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    const double xmax = std::max(e.a.x(), e.b.x());
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const Edge& f = edges[j];
      if (std::min(f.a.x(), f.b.x()) > xmax) break;
      if (!SegmentsMeet(e.a, e.b, f.a, f.b)) continue;
      const bool aShared = e.a == f.a || e.a == f.b, bShared = e.b == f.a || e.b == f.b;
      if (aShared == bShared) return false;  // a crossing, or the same edge twice
      const Vec2 s = aShared ? e.a : e.b, x = aShared ? e.b : e.a, y = f.a == s ? f.b : f.a;
      if (Orient(s, x, y) == 0 && (x - s).dot(y - s) > 0) return false;  // overlapping edges
    }
  }
  return true;
}

// Whether ring `inner` lies inside ring `outer`, the two meeting at most at shared vertices:
// decided by its vertices off `outer` (all must agree, else the rings cross at a shared vertex),
// or by an edge's midpoint when every vertex is on `outer`. False in *consistent on a crossing.
bool RingInside(const std::vector<Vec2>& inner, const std::vector<Vec2>& outer, bool* consistent) {
  int votes = 0, total = 0;
  for (const Vec2& v : inner) {
    if (std::find(outer.begin(), outer.end(), v) != outer.end()) continue;
    ++total;
    votes += InsideRing(outer, v) ? 1 : 0;
  }
  if (total == 0) return InsideRing(outer, 0.5 * (inner[0] + inner[1]));
  if (votes != 0 && votes != total) *consistent = false;
  return 2 * votes > total;
}

// Whether q lies in the open wedge on the left of prev -> p -> next.
bool InWedge(const Vec2& prev, const Vec2& p, const Vec2& next, const Vec2& q) {
  const bool left1 = Orient(prev, p, q) > 0, left2 = Orient(p, next, q) > 0;
  return Orient(prev, p, next) > 0 ? left1 && left2 : left1 || left2;
}

struct CapVertex {
  Vec2 p;
  uint32_t id;
};

// Whether the closed segment uv reaches the open diagonal ac (a shared endpoint alone does not).
bool MeetsDiagonal(const Vec2& a, const Vec2& c, const Vec2& u, const Vec2& v) {
  if (!SegmentsMeet(a, c, u, v)) return false;
  const bool uEnd = u == a || u == c, vEnd = v == a || v == c;
  if (uEnd && vEnd) return false;  // the diagonal itself
  if (!uEnd && !vEnd) return true;
  const Vec2 s = uEnd ? u : v, other = uEnd ? v : u, far = s == a ? c : a;
  return Orient(s, far, other) == 0 && (other - s).dot(far - s) > 0;
}

// Ear clipping of a counter-clockwise, weakly simple ring (holes bridged in). A vertex that
// goes straight on up to rounding (an extrusion's cut points along an edge) is not taken as an
// ear's tip while a true corner is left: its triangle would be a sliver along the boundary.
// With `pinched` (the ring passes through a point more than once: holes touching their outline
// or each other) an ear must also have no edge reach into it across its diagonal, since the
// edges at another pass through a corner are not seen by the vertex test.
bool EarClip(std::vector<CapVertex> ring, std::vector<std::array<uint32_t, 3>>& out, bool pinched) {
  auto areaOf = [](const std::vector<CapVertex>& r) {
    double a = 0;
    for (size_t i = 0; i < r.size(); ++i)
      a += r[i].p.x() * r[(i + 1) % r.size()].p.y() - r[i].p.y() * r[(i + 1) % r.size()].p.x();
    return 0.5 * a;
  };
  // A pinched ring can end as slits of no area (a hole's edges run both ways): nothing left.
  const double whole = pinched ? areaOf(ring) : 0;
  auto slitsOnly = [&] { return pinched && areaOf(ring) <= 1e-12 * whole; };
  bool strict = true;
  while (ring.size() > 3 && !slitsOnly()) {
    bool clipped = false;
    const size_t n = ring.size();
    for (size_t i = 0; i < n && !clipped; ++i) {
      const CapVertex& a = ring[(i + n - 1) % n];
      const CapVertex& b = ring[i];
      const CapVertex& c = ring[(i + 1) % n];
      const double turn = Orient(a.p, b.p, c.p);
      if (!(turn > (strict ? 1e-9 * (b.p - a.p).norm() * (c.p - b.p).norm() : 0))) continue;
      bool ear = true;
      for (size_t k = 0; k < n && ear; ++k) {
        const Vec2& p = ring[k].p;
        if (p == a.p || p == b.p || p == c.p) continue;
        ear = !(Orient(a.p, b.p, p) >= 0 && Orient(b.p, c.p, p) >= 0 && Orient(c.p, a.p, p) >= 0);
      }
      for (size_t k = 0; k < n && ear && pinched; ++k)
        if (k != i && (k + 1) % n != i)
          ear = !MeetsDiagonal(a.p, c.p, ring[k].p, ring[(k + 1) % n].p);
      if (!ear) continue;
      out.push_back({a.id, b.id, c.id});
      ring.erase(ring.begin() + ptrdiff_t(i));
      clipped = true;
      strict = true;
    }
    if (!clipped && !strict) return false;
    if (!clipped) strict = false;
  }
  if (ring.size() == 3 && !slitsOnly()) out.push_back({ring[0].id, ring[1].id, ring[2].id});
  return true;
}

}  // namespace

size_t ProfileRings::VertexCount() const {
  size_t n = 0;
  for (const auto& r : rings) n += r.size();
  return n;
}

double ProfileRings::Area() const {
  double a = 0;
  for (const auto& r : rings) a += SignedArea(r);
  return a;
}

bool TriangulateRings(std::vector<std::vector<Vec2>> rings, ProfileRings* out, std::string* why,
                      bool touching) {
  const size_t count = rings.size();
  if (count == 0) return *why = "an empty polygon", false;
  // Nesting: which other rings hold the ring (any vertex will do when rings do not touch).
  std::vector<std::vector<char>> inside(count, std::vector<char>(count, 0));
  bool consistent = true;
  for (size_t i = 0; i < count; ++i)
    for (size_t j = 0; j < count; ++j)
      if (i != j)
        inside[i][j] = touching ? RingInside(rings[i], rings[j], &consistent)
                                : InsideRing(rings[j], rings[i][0]);
  if (!consistent) return *why = "a polygon whose paths cross", false;
  std::vector<int> depth(count, 0);
  std::vector<int> parent(count, -1);
  for (size_t i = 0; i < count; ++i)
    for (size_t j = 0; j < count; ++j) depth[i] += inside[i][j];
  for (size_t i = 0; i < count; ++i) {
    const bool outline = depth[i] % 2 == 0;
    if ((SignedArea(rings[i]) > 0) != outline) std::reverse(rings[i].begin(), rings[i].end());
    if (outline) continue;
    for (size_t j = 0; j < count; ++j)
      if (depth[j] == depth[i] - 1 && inside[i][j]) parent[i] = int(j);
  }
  std::vector<uint32_t> firstId(count, 0);
  for (size_t i = 1; i < count; ++i) firstId[i] = firstId[i - 1] + uint32_t(rings[i - 1].size());

  std::vector<std::array<uint32_t, 3>> cap;
  for (size_t o = 0; o < count; ++o) {
    if (parent[o] != -1 || depth[o] % 2 != 0) continue;
    std::vector<CapVertex> merged;
    for (uint32_t k = 0; k < rings[o].size(); ++k) merged.push_back({rings[o][k], firstId[o] + k});
    std::vector<size_t> holes;
    for (size_t h = 0; h < count; ++h)
      if (parent[h] == int(o)) holes.push_back(h);
    auto maxX = [&](size_t h) {
      return std::max_element(rings[h].begin(), rings[h].end(),
                              [](const Vec2& a, const Vec2& b) { return a.x() < b.x(); });
    };
    std::sort(holes.begin(), holes.end(),
              [&](size_t a, size_t b) { return maxX(a)->x() > maxX(b)->x(); });
    // Bridge each hole, rightmost first, from its rightmost vertex to the nearest vertex of the
    // merged ring that it sees: the bridge meets no edge of the outline or of any hole.
    for (size_t hi = 0; hi < holes.size(); ++hi) {
      const size_t h = holes[hi];
      const uint32_t mi = uint32_t(maxX(h) - rings[h].begin());
      const Vec2 m = rings[h][mi];
      std::vector<size_t> order(merged.size());
      std::iota(order.begin(), order.end(), size_t(0));
      std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return (merged[a].p - m).squaredNorm() < (merged[b].p - m).squaredNorm();
      });
      size_t bridge = merged.size();
      for (size_t cand : order) {
        const Vec2 p = merged[cand].p;
        if (p == m) {
          // A hole touching at its rightmost vertex: spliced in there (a bridge of no length) at
          // the pass through that point whose wedge holds the hole.
          const size_t nm = merged.size();
          const Vec2 holeNext = rings[h][(mi + 1) % rings[h].size()];
          if (InWedge(merged[(cand + nm - 1) % nm].p, p, merged[(cand + 1) % nm].p, holeNext)) {
            bridge = cand;
            break;
          }
          continue;
        }
        bool clear = true;
        // Edges at the bridge's ends may meet it there, but not run along it.
        auto check = [&](const Vec2& u, const Vec2& v) {
          if ((u == m && v == p) || (u == p && v == m) || MeetsDiagonal(m, p, u, v)) clear = false;
        };
        for (size_t k = 0; k < merged.size() && clear; ++k)
          check(merged[k].p, merged[(k + 1) % merged.size()].p);
        for (size_t hj = hi; hj < holes.size() && clear; ++hj) {
          const auto& r = rings[holes[hj]];
          for (size_t k = 0; k < r.size() && clear; ++k) check(r[k], r[(k + 1) % r.size()]);
        }
        if (!clear) continue;
        // A bridge that crosses no edge lies in the region iff its midpoint does.
        const Vec2 mid = 0.5 * (m + p);
        bool inRegion = InsideRing(rings[o], mid);
        for (size_t hj : holes) inRegion = inRegion && !InsideRing(rings[hj], mid);
        if (inRegion) {
          bridge = cand;
          break;
        }
      }
      if (bridge == merged.size())
        return *why = "a polygon whose holes could not be bridged", false;
      const bool zeroLength = merged[bridge].p == m;
      std::vector<CapVertex> next(merged.begin(), merged.begin() + ptrdiff_t(bridge) + 1);
      const auto& r = rings[h];
      for (size_t k = zeroLength ? 1 : 0; k <= r.size(); ++k) {
        const uint32_t idx = uint32_t((mi + k) % r.size());
        next.push_back({r[idx], firstId[h] + idx});
      }
      next.insert(next.end(), merged.begin() + ptrdiff_t(bridge) + (zeroLength ? 1 : 0),
                  merged.end());
      merged = std::move(next);
    }
    if (!EarClip(std::move(merged), cap, touching))
      return *why = "a polygon whose cap could not be triangulated", false;
  }
  out->rings = std::move(rings);
  out->cap = std::move(cap);
  return true;
}

bool PolygonProfileRings(const Profile2D& profile, ProfileRings* out, std::string* why) {
  if (profile.LeafCount() != 1) return *why = "a composite profile", false;
  uint32_t first, count;
  profile.LeafElements(0, &first, &count);
  if (count == 0) return *why = "an empty profile", false;
  if (profile.Element(first).kind != ProfileElement::kSegment) return *why = "an ellipse", false;
  // Paths are stored as chains of edges (b of one is a of the next); a chain closes where an
  // edge returns to the chain's first point.
  std::vector<std::vector<Vec2>> rings;
  std::vector<Vec2> ring;
  Vec2 start = profile.Element(first).a;
  for (uint32_t i = first; i < first + count; ++i) {
    const ProfileElement& e = profile.Element(i);
    if (ring.empty()) start = e.a;
    ring.push_back(e.a);
    if (e.b == start) {
      ring = WithoutStraightVertices(std::move(ring));
      if (ring.size() >= 3 && SignedArea(ring) != 0) rings.push_back(ring);
      ring.clear();
    } else if (i + 1 == first + count || profile.Element(i + 1).a != e.b) {
      return *why = "a polygon with an open path", false;
    }
  }
  if (rings.empty()) return *why = "a polygon of no area", false;
  if (RingsAreSimpleAndApart(rings)) return TriangulateRings(std::move(rings), out, why);
  if (!SplitAtTouchingPoints(rings)) return *why = "a polygon whose paths cross", false;
  if (!TriangulateRings(std::move(rings), out, why, true)) return false;
  out->touching = true;
  return true;
}

ProfileRings CutEdges(const ProfileRings& in, double maxPiece) {
  ProfileRings out;
  out.touching = in.touching;
  // New ids: each old vertex, then its edge's cut points, ring by ring.
  std::vector<uint32_t> newId;
  // The cut points of each old directed edge, by its ends' positions: at a vertex rings share, a
  // cap triangle may name either ring's copy.
  using EdgeKey = std::array<double, 4>;
  auto keyOf = [](const Vec2& a, const Vec2& b) { return EdgeKey{a.x(), a.y(), b.x(), b.y()}; };
  std::map<EdgeKey, std::vector<uint32_t>> cutsOf;
  std::vector<Vec2> oldPoints;
  for (const auto& r : in.rings) oldPoints.insert(oldPoints.end(), r.begin(), r.end());
  oldPoints.insert(oldPoints.end(), in.capPoints.begin(), in.capPoints.end());
  for (const auto& r : in.rings) {
    out.rings.emplace_back();
    for (size_t k = 0; k < r.size(); ++k) {
      const Vec2 a = r[k], b = r[(k + 1) % r.size()];
      const int pieces = std::max(1, int(std::ceil((b - a).norm() / maxPiece)));
      newId.push_back(uint32_t(out.VertexCount()));
      std::vector<uint32_t>& cuts = cutsOf[keyOf(a, b)];
      out.rings.back().push_back(a);
      for (int i = 1; i < pieces; ++i) {
        cuts.push_back(uint32_t(out.VertexCount()));
        out.rings.back().push_back(a + (b - a) * (double(i) / pieces));
      }
    }
  }
  auto pointOf = [&](uint32_t id) {
    for (const auto& r : out.rings) {
      if (id < r.size()) return r[id];
      id -= uint32_t(r.size());
    }
    return out.capPoints[id];
  };
  const uint32_t ringVertices = uint32_t(out.VertexCount());
  for (const auto& t : in.cap) {
    // The triangle's boundary with the cut points of its ring edges (in the ring's direction,
    // which is the triangle's).
    std::vector<uint32_t> boundary;
    int cutSides = 0, cutSide = -1;
    for (int i = 0; i < 3; ++i) {
      boundary.push_back(newId[t[i]]);
      const auto it = cutsOf.find(keyOf(oldPoints[t[i]], oldPoints[t[(i + 1) % 3]]));
      if (it == cutsOf.end() || it->second.empty()) continue;
      boundary.insert(boundary.end(), it->second.begin(), it->second.end());
      ++cutSides;
      cutSide = i;
    }
    if (cutSides == 0) {
      out.cap.push_back({newId[t[0]], newId[t[1]], newId[t[2]]});
    } else if (cutSides == 1) {
      // A fan from the corner opposite the cut side.
      const uint32_t apex = newId[t[(cutSide + 2) % 3]];
      const size_t start =
          size_t(std::find(boundary.begin(), boundary.end(), newId[t[cutSide]]) - boundary.begin());
      for (size_t k = 0; k + 2 < boundary.size(); ++k) {
        const uint32_t u = boundary[(start + k) % boundary.size()];
        const uint32_t v = boundary[(start + k + 1) % boundary.size()];
        out.cap.push_back({u, v, apex});
      }
    } else {
      // A fan from the centroid, strictly inside.
      const uint32_t c = ringVertices + uint32_t(out.capPoints.size());
      out.capPoints.push_back((pointOf(newId[t[0]]) + pointOf(newId[t[1]]) + pointOf(newId[t[2]])) /
                              3);
      for (size_t k = 0; k < boundary.size(); ++k)
        out.cap.push_back({boundary[k], boundary[(k + 1) % boundary.size()], c});
    }
  }
  return out;
}

std::vector<std::vector<Vec2>> ConvexPieces(const ProfileRings& rings) {
  std::vector<Vec2> points;
  for (const auto& r : rings.rings) points.insert(points.end(), r.begin(), r.end());
  points.insert(points.end(), rings.capPoints.begin(), rings.capPoints.end());
  // Pieces as counter-clockwise id cycles, starting from the cap's triangles with area.
  std::vector<std::vector<uint32_t>> pieces;
  for (const auto& t : rings.cap)
    if (Orient(points[t[0]], points[t[1]], points[t[2]]) > 0) pieces.push_back({t[0], t[1], t[2]});
  auto convex = [&](const std::vector<uint32_t>& c) {
    for (size_t k = 0; k < c.size(); ++k)
      if (Orient(points[c[k]], points[c[(k + 1) % c.size()]], points[c[(k + 2) % c.size()]]) < 0)
        return false;
    return true;
  };
  // Greedy merging across shared sides while the union stays convex.
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < pieces.size() && !merged; ++i)
      for (size_t j = i + 1; j < pieces.size() && !merged; ++j) {
        const auto& p = pieces[i];
        const auto& q = pieces[j];
        for (size_t a = 0; a < p.size() && !merged; ++a) {
          const uint32_t u = p[a], v = p[(a + 1) % p.size()];
          const auto at = std::find(q.begin(), q.end(), v);
          if (at == q.end() || q[size_t(at - q.begin() + 1) % q.size()] != u) continue;
          // p runs u -> v, q runs v -> u: p up to u, then q from u round to v.
          std::vector<uint32_t> joined(p.begin() + ptrdiff_t(a) + 1, p.end());
          joined.insert(joined.end(), p.begin(), p.begin() + ptrdiff_t(a) + 1);
          const size_t start = size_t(at - q.begin() + 1) % q.size();
          for (size_t k = 1; k + 1 < q.size(); ++k) joined.push_back(q[(start + k) % q.size()]);
          if (!convex(joined)) continue;
          pieces[i] = std::move(joined);
          pieces.erase(pieces.begin() + ptrdiff_t(j));
          merged = true;
        }
      }
  }
  std::vector<std::vector<Vec2>> out;
  for (const auto& c : pieces) {
    std::vector<Vec2> ring;
    for (uint32_t id : c) ring.push_back(points[id]);
    out.push_back(WithoutStraightVertices(std::move(ring)));
  }
  return out;
}

void WeldCoincidentVertices(PolyMesh& m) {
  std::map<std::array<double, 3>, uint32_t> first;
  std::vector<uint32_t> to(m.vertices.size());
  for (uint32_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3& v = m.vertices[i];
    to[i] = first.emplace(std::array<double, 3>{v.x(), v.y(), v.z()}, i).first->second;
  }
  std::vector<std::array<uint32_t, 3>> kept;
  for (auto t : m.triangles) {
    for (uint32_t& v : t) v = to[v];
    if (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) kept.push_back(t);
  }
  m.triangles = std::move(kept);
}

}  // namespace csgrt
