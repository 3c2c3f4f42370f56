#include <cmath>
#include <utility>

#include "csg/tree.h"
#include "csg/tree_rules.h"

// Span evaluation: the solid's full span list along a ray.

namespace csgrt {

namespace {

// Scratch lists of the tall nodes' tasks up to this many spans are kept between rays.
constexpr size_t kKeptTallListCapacity = 64;

}  // namespace

void CsgTree::Spans(const Ray& r, TRange range, SpanList& out, EvalScratch& s) const {
  ++s.counters.rays;
  out.clear();
  if (root_ < 0 || !r.IsValid() || std::isnan(range.min) || std::isnan(range.max) || range.Empty())
    return;
  s.invDir = r.d.cwiseInverse();
  EvalRoot(r, range, out, s);
}

void CsgTree::EvalRoot(const Ray& r, TRange range, SpanList& out, EvalScratch& s) const {
  EvalSubtree(root_, r, range, out, s, 0);
}

void CsgTree::EvalSubtree(int32_t node, const Ray& r, TRange range, SpanList& out, EvalScratch& s,
                          size_t depth) const {
  if (nodes_[node].height > kMaxRecursiveHeight)
    EvalTall(node, r, range, out, s);
  else
    Eval(node, r, range, out, s, depth);
}

// Eval with an explicit stack of tasks for the nodes taller than kMaxRecursiveHeight; their
// shorter subtrees go to Eval. The same spans as Eval: children in the same order over the same
// windows (a union's over its range, an intersection's or a difference's later children over
// what is left), without the BVHs of the tall nodes themselves.
void CsgTree::EvalTall(int32_t root, const Ray& r, TRange range, SpanList& out,
                       EvalScratch& s) const {
  struct Task {
    int32_t node;
    TRange range;
    SpanList* out;
    SpanList* child = nullptr;  // children after the first, before they are merged into out
    SpanList* tmp = nullptr;
    uint32_t next = 0;  // the next child to evaluate
  };
  // Reused per thread: no allocation per ray after the first on a tall tree.
  thread_local std::vector<Task> tasks;
  tasks.clear();
  // Starts a task: true when it is done at once (culled, or short enough for Eval).
  auto begin = [&](Task& t) {
    const OpNode& n = nodes_[t.node];
    if (n.height <= kMaxRecursiveHeight) {
      Eval(t.node, r, t.range, *t.out, s, 0);
      return true;
    }
    ++s.counters.nodesVisited;
    t.out->clear();
    if (!n.bounds.IntersectP(r, s.invDir, t.range, nullptr, nullptr)) {
      ++s.counters.boundsCulled;
      return true;
    }
    t.child = &s.Push();
    t.tmp = &s.Push();
    return false;
  };
  // Merges the child just evaluated (the first one was evaluated into out itself).
  auto merge = [&](Task& t) {
    if (t.next <= 1) return;
    const NodeKind kind = nodes_[t.node].kind;
    if (UnionLike(kind))
      Union(*t.out, *t.child, *t.tmp);
    else if (kind == NodeKind::kIntersection)
      Intersection(*t.out, *t.child, *t.tmp);
    else
      Difference(*t.out, *t.child, *t.tmp);
    ++s.counters.merges;
    std::swap(*t.out, *t.tmp);
  };
  tasks.push_back(Task{root, range, &out});
  if (begin(tasks.back())) return;
  while (!tasks.empty()) {
    Task& t = tasks.back();
    const OpNode& n = nodes_[t.node];
    // An intersection or a difference with nothing left does not evaluate its other children.
    const bool done =
        t.next == n.children.size() || (t.next > 0 && !UnionLike(n.kind) && t.out->empty());
    if (done) {
      // The scratch lists keep their capacity for the next ray, except large ones: a tall
      // chain can need a long list at every level (nested shells: O(n^2) spans in all).
      for (SpanList* l : {t.child, t.tmp})
        if (l->capacity() > kKeptTallListCapacity) *l = SpanList();
      s.Pop(2);
      tasks.pop_back();
      if (!tasks.empty()) merge(tasks.back());
      continue;
    }
    const uint32_t i = t.next++;
    Task c{n.children[i], t.range, i == 0 ? t.out : t.child};
    if (i > 0 && !UnionLike(n.kind)) c.range = TRange{t.out->front().in.t, t.out->back().out.t};
    if (begin(c))
      merge(t);
    else
      tasks.push_back(c);  // t is not used after this
  }
}

void CsgTree::EvalLeaf(uint32_t leaf, const Ray& r, TRange range, SpanList& out,
                       EvalScratch& s) const {
  const CompiledLeaf& l = leaves_[leaf];
  ++s.counters.primitiveTests;
  if (l.identity) {
    l.primitive->Spans(r, range, leaf, out);
    return;
  }
  const Ray ro = l.objectFromWorld.Apply(r);
  l.primitive->Spans(ro, range, leaf, out);
  GrowByRayRounding(l, r, out);
}

void CsgTree::GrowByRayRounding(const CompiledLeaf& l, const Ray& r, SpanList& out) {
  if (out.empty()) return;
  // The object-space ray is off the exact one by up to eo (origin) and ed (direction) per
  // component; an end with sensitivity S moves by at most S (eo + |t| ed).
  const Mat4& m = l.objectFromWorld.Matrix();
  const Mat3 am = m.topLeftCorner<3, 3>().cwiseAbs();
  const double eo =
      l.rayGamma * (am * r.o.cwiseAbs() + m.topRightCorner<3, 1>().cwiseAbs()).maxCoeff() +
      l.rayAbs;
  const double ed = l.rayGamma * (am * r.d.cwiseAbs()).maxCoeff();
  auto grow = [&](Boundary& b) {
    if (b.err == 0) return;  // no claim: stays exact as before
    b.err = ErrBound(b.err + SensitivityValue(b.sensitivity) * (eo + std::abs(b.t) * ed));
  };
  for (Span& sp : out) {
    grow(sp.in);
    grow(sp.out);
  }
}

void CsgTree::Eval(int32_t node, const Ray& r, TRange range, SpanList& out, EvalScratch& s,
                   size_t depth) const {
  const OpNode& n = nodes_[node];
  ++s.counters.nodesVisited;
  out.clear();
  // A node whose bounds the ray misses is not evaluated.
  if (!n.bounds.IntersectP(r, s.invDir, range, nullptr, nullptr)) {
    ++s.counters.boundsCulled;
    return;
  }
  switch (n.kind) {
    case NodeKind::kPrimitive:
      EvalLeaf(n.leaf, r, range, out, s);
      return;

    case NodeKind::kUnion:
    case NodeKind::kGroup: {  // a group's spans are its membership: the union
      std::vector<uint32_t>& cand = s.Candidates(depth);
      cand.clear();
      if (n.bvh)
        n.bvh->Query(r, range, cand);
      else
        for (uint32_t i = 0; i < n.children.size(); ++i) cand.push_back(i);
      std::vector<const SpanList*>& lists = s.ListPtrs(depth);
      lists.clear();
      size_t pushed = 0;
      for (uint32_t i : cand) {
        SpanList& l = s.Push();
        ++pushed;
        Eval(n.children[i], r, range, l, s, depth + 1);
        if (!l.empty()) lists.push_back(&l);
      }
      UniteOperands(lists.data(), lists.size(), out, s);
      s.Pop(pushed);
      return;
    }

    case NodeKind::kIntersection: {
      // Each child is evaluated only within the extent of what is left, and the first empty
      // result ends the node.
      Eval(n.children[0], r, range, out, s, depth + 1);
      SpanList& child = s.Push();
      SpanList& tmp = s.Push();
      for (size_t i = 1; i < n.children.size() && !out.empty(); ++i) {
        const TRange narrowed{out.front().in.t, out.back().out.t};
        Eval(n.children[i], r, narrowed, child, s, depth + 1);
        Intersection(out, child, tmp);
        ++s.counters.merges;
        out = tmp;  // a copy, not a swap: each list keeps the capacity it grew to
      }
      s.Pop(2);
      return;
    }

    case NodeKind::kDifference:
      Eval(n.children[0], r, range, out, s, depth + 1);
      Subtract(n, r, out, s, depth);
      return;
  }
}

void CsgTree::Subtract(const OpNode& n, const Ray& r, SpanList& out, EvalScratch& s,
                       size_t depth) const {
  if (out.empty()) return;  // A - B does not evaluate B where A is empty
  std::vector<uint32_t>& cand = s.Candidates(depth);
  cand.clear();
  const TRange extent{out.front().in.t, out.back().out.t};
  if (n.bvh) {
    n.bvh->Query(r, extent, cand);
    for (uint32_t& c : cand) ++c;  // the BVH indexes the subtrahends from 0
  } else {
    for (uint32_t i = 1; i < n.children.size(); ++i) cand.push_back(i);
  }
  SpanList& child = s.Push();
  SpanList& tmp = s.Push();
  if (cand.size() > kSequentialSubtrahends) {
    // Many subtrahends cross this ray: subtracting them one by one would cost
    // O(k * |result|), quadratic when each leaves a hole. Union them in one sort-based sweep
    // (O(N log N)) and subtract once.
    std::vector<const SpanList*>& lists = s.ListPtrs(depth);
    lists.clear();
    for (uint32_t i : cand) {
      SpanList& l = s.Push();
      Eval(n.children[i], r, extent, l, s, depth + 1);
      if (!l.empty()) lists.push_back(&l);
    }
    UnionAll(lists.data(), lists.size(), child, s.Events());
    Difference(out, child, tmp);
    s.counters.merges += lists.size();
    out = tmp;
    s.Pop(cand.size() + 2);
    return;
  }
  for (uint32_t i : cand) {
    // Subtrahends only inside what is left of the minuend.
    const TRange narrowed{out.front().in.t, out.back().out.t};
    Eval(n.children[i], r, narrowed, child, s, depth + 1);
    if (child.empty()) continue;
    Difference(out, child, tmp);
    ++s.counters.merges;
    out = tmp;  // a copy, not a swap: each list keeps the capacity it grew to
    if (out.empty()) break;
  }
  s.Pop(2);
}

}  // namespace csgrt
