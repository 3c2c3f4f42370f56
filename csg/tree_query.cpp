#include <algorithm>
#include <cmath>
#include <iterator>

#include "csg/tree.h"
#include "csg/tree_rules.h"

// Queries on the compiled tree: the first visible boundary, the shadow test, the surfaces, and
// point membership.

namespace csgrt {

bool CsgTree::FirstIn(int32_t node, const Ray& r, TRange range, Boundary* b, EvalScratch& s,
                      size_t depth) const {
  const OpNode& n = nodes_[node];
  switch (n.kind) {
    case NodeKind::kPrimitive: {
      ++s.counters.nodesVisited;
      if (!n.bounds.IntersectP(r, s.invDir, range, nullptr, nullptr)) {
        ++s.counters.boundsCulled;
        return false;
      }
      SpanList& l = s.Push();
      EvalLeaf(n.leaf, r, range, l, s);
      const bool found = !l.empty();
      if (found) *b = l.front().in;
      s.Pop();
      return found;
    }

    case NodeKind::kUnion:
    case NodeKind::kGroup: {  // a group read as a solid (its membership) is the union
      ++s.counters.nodesVisited;
      if (!n.bounds.IntersectP(r, s.invDir, range, nullptr, nullptr)) {
        ++s.counters.boundsCulled;
        return false;
      }
      // The union's first in is its children's earliest first in; on a tie the child that comes
      // first in Eval's order, the children's order, wins (Union and UnionAll prefer the
      // earlier list). Each child is evaluated only up to the best hit so far: in index order,
      // strictly before it; in a BVH's near-first order, up to it included (the next double up),
      // for an earlier child that ties.
      bool found = false;
      uint32_t best = 0;
      TRange window = range;
      if (n.bvh) {
        n.bvh->Traverse(r, &window, [&](uint32_t i, double) {
          Boundary cb;
          if (FirstIn(n.children[i], r, window, &cb, s, depth + 1) &&
              (!found || cb.t < b->t || (cb.t == b->t && i < best))) {
            *b = cb;
            best = i;
            found = true;
            window.max = std::nextafter(cb.t, kInf);
          }
          return true;
        });
      } else {
        for (uint32_t i = 0; i < n.children.size(); ++i) {
          Boundary cb;
          if (FirstIn(n.children[i], r, window, &cb, s, depth + 1) && (!found || cb.t < b->t)) {
            *b = cb;
            found = true;
            window.max = cb.t;
            if (window.max <= range.min) break;  // nothing can come before the start
          }
        }
      }
      return found;
    }

    case NodeKind::kIntersection: {
      SpanList& l = s.Push();
      Eval(node, r, range, l, s, depth);
      const bool found = !l.empty();
      if (found) *b = l.front().in;
      s.Pop();
      return found;
    }

    case NodeKind::kDifference: {
      ++s.counters.nodesVisited;
      if (!n.bounds.IntersectP(r, s.invDir, range, nullptr, nullptr)) {
        ++s.counters.boundsCulled;
        return false;
      }
      SpanList& minuend = s.Push();
      SpanList& out = s.Push();
      Eval(n.children[0], r, range, minuend, s, depth + 1);
      bool found = false;
      if (!minuend.empty()) {
        const double lo = minuend.front().in.t, hi = minuend.back().out.t;
        // (A n W) - B = (A - B) n W: a hit found inside window W is the first one. Windows
        // follow each other (each starts where the last, empty, one ended), so a ray that
        // finds nothing costs about one full evaluation.
        double step = n.bvh ? (hi - lo) * kFirstWindowFraction : kInf;
        if (!(step > 0)) step = kInf;  // an extent of a few subnormals: one window
        double start = range.min, end = lo;
        while (true) {
          end += step;
          const bool last = !(end < hi);
          out = minuend;
          out.Clip(TRange{start, last ? range.max : end});
          Subtract(n, r, out, s, depth);
          if (!out.empty()) {
            if (out.front().in.t == start && start > range.min) {
              // The result starts exactly where the window does: its real boundary there was
              // clipped away. Evaluate from the range's start instead (rare: a measure-zero t).
              out = minuend;
              if (!last) out.Clip(TRange{range.min, end});
              Subtract(n, r, out, s, depth);
            }
            *b = out.front().in;
            found = true;
            break;
          }
          if (last) break;
          ++s.counters.windowRetries;
          start = end;
          step *= 4;
        }
      }
      s.Pop(2);
      return found;
    }
  }
  return false;
}

bool CsgTree::FirstHit(const Ray& r, TRange range, Boundary* hit, EvalScratch& s) const {
  ++s.counters.rays;
  ++s.counters.firstHitRays;
  if (root_ < 0 || !r.IsValid() || std::isnan(range.min) || std::isnan(range.max) || range.Empty())
    return false;
  s.invDir = r.d.cwiseInverse();
  if (nodes_[root_].kind == NodeKind::kGroup) return GroupFirstHit(r, range, hit, s);
  return VisibleIn(root_, r, range, hit, s, 0);
}

bool CsgTree::VisibleIn(int32_t node, const Ray& r, TRange range, Boundary* hit, EvalScratch& s,
                        size_t depth) const {
  if (nodes_[node].height > kMaxRecursiveHeight) {
    // A tall tree: read full spans (what FirstIn always equals), without recursion.
    SpanList& l = s.Push();
    EvalTall(node, r, range, l, s);
    bool found = false;
    if (!l.empty() && (l.front().in.IsSurface() || l.front().out.IsSurface())) {
      *hit = l.front().in.IsSurface() ? l.front().in : l.front().out;
      found = true;
    }
    s.Pop();
    return found;
  }
  Boundary b;
  if (!FirstIn(node, r, range, &b, s, depth)) return false;
  if (b.IsSurface()) {
    *hit = b;
    return true;
  }
  // The ray starts inside the solid: the visible wall is the first span's out.
  SpanList& l = s.Push();
  Eval(node, r, range, l, s, depth);
  bool found = false;
  if (!l.empty() && l.front().out.IsSurface()) {
    *hit = l.front().out;
    found = true;
  }
  s.Pop();
  return found;
}

bool CsgTree::GroupFirstHit(const Ray& r, TRange range, Boundary* hit, EvalScratch& s) const {
  // Nested groups (kept when the tree is not flattened) are opened in place: the nearest hit
  // over a group of groups is the nearest over all their members. A stack, not recursion.
  std::vector<int32_t>& groups = s.Groups();
  groups.clear();
  groups.push_back(root_);
  bool found = false;
  TRange window = range;
  auto consider = [&](int32_t c) {
    if (nodes_[c].kind == NodeKind::kGroup) {
      groups.push_back(c);
      return;
    }
    Boundary cb;
    if (VisibleIn(c, r, window, &cb, s, 1) &&
        (!found || cb.t < hit->t || (cb.t == hit->t && cb.leaf < hit->leaf))) {
      *hit = cb;
      found = true;
      // Up to the hit included (the next double up): a tie may still win by leaf order.
      window.max = std::nextafter(cb.t, kInf);
    }
  };
  while (!groups.empty()) {
    const OpNode& n = nodes_[groups.back()];
    groups.pop_back();
    ++s.counters.nodesVisited;
    if (!n.bounds.IntersectP(r, s.invDir, window, nullptr, nullptr)) {
      ++s.counters.boundsCulled;
      continue;
    }
    if (n.bvh) {
      n.bvh->Traverse(r, &window, [&](uint32_t i, double) {
        consider(n.children[i]);
        return true;
      });
    } else {
      for (int32_t c : n.children) consider(c);
    }
  }
  return found;
}

double CsgTree::ShadowHalfWidth(const Ray& r) const {
  // A small fraction of the scene's size (or of the ray's origin distance, for a point far
  // outside the scene), in units of the ray's direction.
  const double scale = std::max(boundsScale_, r.o.cwiseAbs().maxCoeff());
  const double h = kShadowWindowFraction * scale / r.d.norm();
  return h > 0 && std::isfinite(h) ? h : kInf;
}

bool CsgTree::Occluded(const Ray& r, double tLight, uint32_t ownLeaf, EvalScratch& s,
                       Boundary* blocker) const {
  ++s.counters.rays;
  ++s.counters.occludedRays;
  if (root_ < 0 || !r.IsValid() || !(tLight > 0)) return false;
  s.invDir = r.d.cwiseInverse();
  const double h = ShadowHalfWidth(r);
  if (nodes_[root_].kind == NodeKind::kGroup)
    return GroupOccluded(r, tLight, ownLeaf, h, s, blocker);
  return OccludedNode(root_, r, tLight, ownLeaf, h, s, blocker);
}

bool CsgTree::OwnLeafCrossing(uint32_t ownLeaf, const Ray& r, double h, EvalScratch& s,
                              double* tc) const {
  if (ownLeaf >= leaves_.size()) return false;
  SpanList& l = s.Push();
  double dist = kInf;
  // Within [-h, h] first: a crossing nearer than h is the nearest on the whole line.
  for (const double reach : {h, kInf}) {
    EvalLeaf(ownLeaf, r, TRange{-reach, reach}, l, s);
    for (size_t k = 0; k < 2 * l.size(); ++k) {
      const Boundary& b = l.BoundaryAt(k);
      if (b.IsSurface() && std::abs(b.t) < dist) {
        dist = std::abs(b.t);
        *tc = b.t;
      }
    }
    if (dist < reach || reach == kInf) break;
  }
  s.Pop();
  return dist < kInf;
}

bool CsgTree::OccludedNode(int32_t node, const Ray& r, double tLight, uint32_t ownLeaf, double h,
                           EvalScratch& s, Boundary* blocker) const {
  if (nodes_[node].kind == NodeKind::kUnion && h < tLight) {
    const ShadowVerdict v = UnionOccluded(node, r, tLight, ownLeaf, h, s, blocker);
    if (v != ShadowVerdict::kUndecided) return v == ShadowVerdict::kBlocked;
  }
  SpanList& l = s.Push();
  bool decided = false, blocked = false;
  size_t own = 0;
  if (h < kInf) {
    EvalSubtree(node, r, TRange{-h, tLight}, l, s, 0);
    own = OwnByTag(l, ownLeaf, h, &decided);
  }
  double tc = 0;
  bool leafCrosses = false;
  if (!decided) {
    // The result has no boundary on ownLeaf near the origin: find the leaf's own crossing, and
    // the result's boundary nearest it, first within the window, then on the whole line.
    leafCrosses = OwnLeafCrossing(ownLeaf, r, h, s, &tc);
    if (leafCrosses && h < kInf && std::abs(tc) < h) own = OwnByPosition(l, tc, -h, &decided);
  }
  if (!decided) {
    if (h < kInf) ++s.counters.windowRetries;
    EvalSubtree(node, r, TRange{-kInf, tLight}, l, s, 0);
    // Without any crossing of ownLeaf, every surface boundary in (0, tLight) blocks.
    own = leafCrosses ? OwnByPosition(l, tc, -kInf, &decided) : 2 * l.size();
  }
  blocked = BlockedExcept(l, own, tLight, blocker);
  s.Pop();
  return blocked;
}

CsgTree::ShadowVerdict CsgTree::UnionOccluded(int32_t node, const Ray& r, double tLight,
                                              uint32_t ownLeaf, double h, EvalScratch& s,
                                              Boundary* blocker) const {
  const OpNode& n = nodes_[node];
  // A taller union's operands may be tall too: the explicit-stack evaluation reuses this
  // level's candidate list.
  if (n.height > kMaxRecursiveHeight) return ShadowVerdict::kUndecided;
  const TRange shadow{-h, tLight};
  ++s.counters.nodesVisited;
  if (!n.bounds.IntersectP(r, s.invDir, shadow, nullptr, nullptr)) {
    ++s.counters.boundsCulled;
    return ShadowVerdict::kLit;  // no boundary at all
  }
  std::vector<uint32_t>& cand = s.Candidates(0);
  cand.clear();
  if (n.bvh)
    n.bvh->Query(r, shadow, cand);
  else
    for (uint32_t i = 0; i < n.children.size(); ++i) cand.push_back(i);
  // The operands whose boxes meet the window [-h, h] are the union there: evaluated and merged
  // over the whole segment; the others (kept at the front of cand) only if it comes to them.
  const TRange window{-h, h};
  std::vector<const SpanList*>& lists = s.ListPtrs(0);
  lists.clear();
  size_t farCount = 0, pushed = 0;
  for (uint32_t i : cand) {
    const int32_t c = n.children[i];
    if (!nodes_[c].bounds.IntersectP(r, s.invDir, window, nullptr, nullptr)) {
      cand[farCount++] = i;
      continue;
    }
    SpanList& l = s.Push();
    ++pushed;
    Eval(c, r, shadow, l, s, 1);
    if (!l.empty()) lists.push_back(&l);
  }
  SpanList& near = s.Push();
  ++pushed;
  UniteOperands(lists.data(), lists.size(), near, s);
  bool decided = false;
  const size_t own = OwnByTag(near, ownLeaf, h, &decided);
  ShadowVerdict v = ShadowVerdict::kUndecided;
  if (decided && BlockedExcept(near, own, h, blocker)) {
    v = ShadowVerdict::kBlocked;  // within (0, h) the near operands are the whole union
  } else if (decided && OutsideAt(near, h)) {
    // Outside every operand at t = h, the union's next boundary is any operand's first one
    // beyond: the first operand found crossing (h, tLight) decides.
    v = BlockedExcept(near, own, tLight, blocker) ? ShadowVerdict::kBlocked : ShadowVerdict::kLit;
    for (size_t k = 0; k < farCount && v == ShadowVerdict::kLit; ++k)
      if (CrossesSurface(n.children[cand[k]], r, TRange{h, tLight}, s, blocker))
        v = ShadowVerdict::kBlocked;
  }
  s.Pop(pushed);
  return v;
}

bool CsgTree::CrossesSurface(int32_t node, const Ray& r, TRange segment, EvalScratch& s,
                             Boundary* blocker) const {
  SpanList& l = s.Push();
  EvalSubtree(node, r, segment, l, s, 1);
  bool blocked = false;
  for (size_t k = 0; k < 2 * l.size() && !blocked; ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (b.IsSurface() && b.t > segment.min && b.t < segment.max) {
      if (blocker) *blocker = b;
      blocked = true;
    }
  }
  s.Pop();
  return blocked;
}

bool CsgTree::GroupOccluded(const Ray& r, double tLight, uint32_t ownLeaf, double h, EvalScratch& s,
                            Boundary* blocker) const {
  std::vector<int32_t>& groups = s.Groups();
  groups.clear();
  groups.push_back(root_);
  bool blocked = false;
  while (!groups.empty() && !blocked) {
    const OpNode& n = nodes_[groups.back()];
    groups.pop_back();
    ++s.counters.nodesVisited;
    // The child that holds ownLeaf, if any (ranges ascend, so a binary search finds it).
    const auto& ranges = n.childLeaves;
    auto it = std::upper_bound(ranges.begin(), ranges.end(), ownLeaf,
                               [](uint32_t leaf, const auto& rg) { return leaf < rg.first; });
    int64_t own = -1;
    if (it != ranges.begin() && ownLeaf < std::prev(it)->second)
      own = std::prev(it) - ranges.begin();
    if (own >= 0) {
      const int32_t c = n.children[own];
      if (nodes_[c].kind == NodeKind::kGroup)
        groups.push_back(c);  // the same rule one level down
      else if (OccludedNode(c, r, tLight, ownLeaf, h, s, blocker))
        return true;
    }
    // Every other child blocks by any surface it crosses in (0, tLight).
    auto visit = [&](uint32_t i) {
      if (static_cast<int64_t>(i) == own) return true;
      const int32_t c = n.children[i];
      if (nodes_[c].kind == NodeKind::kGroup) {
        groups.push_back(c);
        return true;
      }
      blocked = CrossesSurface(c, r, TRange{0, tLight}, s, blocker);
      return !blocked;  // any blocker will do
    };
    if (n.bvh) {
      TRange segment{0, tLight};
      n.bvh->Traverse(r, &segment, [&](uint32_t i, double) { return visit(i); });
    } else {
      for (uint32_t i = 0; i < n.children.size() && visit(i); ++i) {
      }
    }
  }
  return blocked;
}

// Equal to a loop over the surfaces in leaf order that keeps a hit only when it is strictly
// nearer than the best so far: the nearest hit, the first surface in leaf order on a tie. The
// BVH meets them in another order, so a surface may still tie the best (the window reaches the
// next double up) and wins when it comes first in leaf order (surfaces_ is ascending, so item
// order is leaf order).
bool CsgTree::SurfaceHit(const Ray& r, TRange range, double* t, uint32_t* leaf,
                         uint32_t* face) const {
  if (surfaces_.empty() || !r.IsValid()) return false;
  const Vec3 invDir = r.d.cwiseInverse();
  bool hit = false;
  uint32_t best = 0;
  TRange window = range;
  surfaceBvh_.Traverse(r, &window, [&](uint32_t i, double) {
    const CompiledLeaf& l = leaves_[surfaces_[i]];
    if (!l.worldBounds.IntersectP(r, invDir, window, nullptr, nullptr)) return true;
    double th;
    uint32_t f;
    if (l.primitive->Hit(l.identity ? r : l.objectFromWorld.Apply(r), window, &th, &f) &&
        (!hit || th < *t || i < best)) {
      *t = th;
      *leaf = surfaces_[i];
      *face = f;
      best = i;
      hit = true;
      window.max = std::nextafter(th, kInf);  // Hit's range is open: th itself stays in
    }
    return true;
  });
  return hit;
}

bool CsgTree::SurfaceOccluded(const Ray& r, double tLight, uint32_t ownLeaf,
                              Boundary* blocker) const {
  if (surfaces_.empty() || !r.IsValid() || !(tLight > 0)) return false;
  const Vec3 invDir = r.d.cwiseInverse();
  const TRange segment{0, tLight};
  TRange window = segment;
  bool blocked = false;
  surfaceBvh_.Traverse(r, &window, [&](uint32_t i, double) {
    const uint32_t id = surfaces_[i];
    if (id == ownLeaf) return true;
    const CompiledLeaf& l = leaves_[id];
    if (!l.worldBounds.IntersectP(r, invDir, segment, nullptr, nullptr)) return true;
    double th;
    uint32_t f;
    if (l.primitive->Hit(l.identity ? r : l.objectFromWorld.Apply(r), segment, &th, &f) && th > 0 &&
        th < tLight) {
      if (blocker) *blocker = Boundary{th, id, f, false};
      blocked = true;
      return false;  // any blocker will do
    }
    return true;
  });
  return blocked;
}

bool CsgTree::ContainsNode(int32_t node, const Vec3& p) const {
  const OpNode& n = nodes_[node];
  if (!n.bounds.Contains(p) && n.bounds.IsFinite()) return false;
  switch (n.kind) {
    case NodeKind::kPrimitive: {
      const CompiledLeaf& l = leaves_[n.leaf];
      return l.primitive->Contains(l.identity ? p : l.objectFromWorld.Point(p));
    }
    case NodeKind::kUnion:
    case NodeKind::kGroup:  // a group's membership is the union's
      for (int32_t c : n.children)
        if (ContainsNode(c, p)) return true;
      return false;
    case NodeKind::kIntersection:
      for (int32_t c : n.children)
        if (!ContainsNode(c, p)) return false;
      return true;
    case NodeKind::kDifference:
      if (!ContainsNode(n.children[0], p)) return false;
      for (size_t i = 1; i < n.children.size(); ++i)
        if (ContainsNode(n.children[i], p)) return false;
      return true;
  }
  return false;
}

bool CsgTree::Contains(const Vec3& p) const {
  if (root_ < 0) return false;
  return nodes_[root_].height > kMaxRecursiveHeight ? ContainsTall(p) : ContainsNode(root_, p);
}

// ContainsNode with an explicit stack through the nodes taller than kMaxRecursiveHeight,
// stopping at the first child that decides, as ContainsNode does.
bool CsgTree::ContainsTall(const Vec3& p) const {
  struct Task {
    int32_t node;
    uint32_t next = 0;
  };
  std::vector<Task> tasks{Task{root_}};
  bool value = false;     // the result of the task finished last
  bool returned = false;  // value is for child tasks.back().next - 1
  while (!tasks.empty()) {
    Task& t = tasks.back();
    const OpNode& n = nodes_[t.node];
    if (t.next == 0 && !n.bounds.Contains(p) && n.bounds.IsFinite()) {
      value = false;
      tasks.pop_back();
      returned = true;
      continue;
    }
    if (returned) {
      returned = false;
      const uint32_t i = t.next - 1;
      // A child that decides: a union's inside child, an intersection's outside one, a
      // difference's outside minuend or inside subtrahend.
      bool decided = false;
      if (UnionLike(n.kind) && value) decided = true;
      if (n.kind == NodeKind::kIntersection && !value) decided = true;
      if (n.kind == NodeKind::kDifference && (i == 0 ? !value : value)) {
        decided = true;
        value = false;
      }
      if (decided) {
        tasks.pop_back();
        returned = true;
        continue;
      }
    }
    if (t.next == n.children.size()) {
      value = !UnionLike(n.kind);  // no child decided
      tasks.pop_back();
      returned = true;
      continue;
    }
    const int32_t c = n.children[t.next++];
    if (nodes_[c].height <= kMaxRecursiveHeight) {
      value = ContainsNode(c, p);
      returned = true;
    } else {
      tasks.push_back(Task{c});  // t is not used after this
    }
  }
  return value;
}

}  // namespace csgrt
