#include "csg/tree.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "csg/base/input_error.h"

namespace csgrt {

std::vector<const SpanList*>& EvalScratch::ListPtrs(size_t depth) {
  while (ptrs_.size() <= depth) ptrs_.emplace_back();
  return ptrs_[depth];
}

std::vector<uint32_t>& EvalScratch::Candidates(size_t depth) {
  while (candidates_.size() <= depth) candidates_.emplace_back();
  return candidates_[depth];
}

// ------------------------------------------------------------------------------------------------
// Compilation
// ------------------------------------------------------------------------------------------------

// A node as it reaches its compiled parent: with the transform and materials accumulated along
// any same-operator chain that was flattened into the parent.
struct CsgTree::Operand {
  const Node* node;
  Transform worldFromNode;  // includes node->transform
  int material;             // effective material (node's own, else inherited)
  int forcedMaterial;       // overrides every leaf below (cutsTakeMinuendMaterial)
};

namespace {

// Subtrees up to this many levels are evaluated by recursion (a few hundred bytes of stack per
// level, well inside a worker thread's stack); taller ones, such as a right-nested difference
// chain A - (B - (C - ...)) which does not flatten, by an explicit stack.
constexpr uint32_t kMaxRecursiveHeight = 512;
// Scratch lists of the tall nodes' tasks up to this many spans are kept between rays.
constexpr size_t kKeptTallListCapacity = 64;

// Up to this many subtrahends crossing a ray are subtracted one at a time (each narrowing the
// window for the next, and stopping once nothing is left); beyond it they are united first.
constexpr size_t kSequentialSubtrahends = 16;

}  // namespace

CsgTree::CsgTree(const Node& root, const Options& options) : options_(options) {
  const int mat = root.material;
  root_ = Compile(Operand{&root, root.transform, mat, kNoMaterial}, false, 1);
  bounds_ = root_ >= 0 ? nodes_[root_].bounds : Bounds3();
  for (uint32_t s : surfaces_) bounds_.Extend(leaves_[s].worldBounds);
  stats_.leaves = leaves_.size() - surfaces_.size();
  stats_.surfaces = surfaces_.size();
}

int32_t CsgTree::AddOperator(NodeKind kind, std::vector<int32_t> children) {
  OpNode op;
  op.kind = kind;
  op.children = std::move(children);
  switch (kind) {
    case NodeKind::kUnion:
      for (int32_t c : op.children) op.bounds.Extend(nodes_[c].bounds);
      break;
    case NodeKind::kIntersection:
      op.bounds = Bounds3::Infinite();
      for (int32_t c : op.children) op.bounds = Intersect(op.bounds, nodes_[c].bounds);
      break;
    case NodeKind::kDifference:
      op.bounds = nodes_[op.children[0]].bounds;
      break;
    case NodeKind::kPrimitive:
      break;
  }
  // A BVH over the children a ray may skip: a union's, or a difference's subtrahends.
  const size_t first = kind == NodeKind::kDifference ? 1 : 0;
  if (kind != NodeKind::kIntersection && op.children.size() - first >= options_.bvhMinChildren) {
    std::vector<Bounds3> b;
    for (size_t i = first; i < op.children.size(); ++i) b.push_back(nodes_[op.children[i]].bounds);
    op.bvh = std::make_unique<Bvh>(b);
    ++stats_.bvhNodes;
  }
  for (int32_t c : op.children) op.height = std::max(op.height, nodes_[c].height + 1);
  ++stats_.operators;
  nodes_.push_back(std::move(op));
  return static_cast<int32_t>(nodes_.size() - 1);
}

// Iterative, with an explicit stack of operator frames: a right-nested chain such as
// A - (B - (C - ...)) does not flatten, and 10^5 levels must not overflow the call stack.
int32_t CsgTree::Compile(const Operand& root, bool underSolidOp, size_t depth) {
  auto childOperand = [&](const Operand& parent, const Node& c) {
    return Operand{&c, parent.worldFromNode * c.transform,
                   c.material != kNoMaterial ? c.material : parent.material, parent.forcedMaterial};
  };
  auto spliceable = [&](const Node& c, NodeKind kind) {
    return options_.flatten && c.kind == kind && !c.children.empty() && !c.cutsTakeMinuendMaterial;
  };
  // Gathers the operands, splicing same-operator children into this node. For a difference, the
  // minuend chain (((A - B) - C) - D) flattens to A - B - C - D, and unions among the
  // subtrahends flatten too.
  auto gather = [&](const Operand& parent, NodeKind kind, size_t from,
                    std::vector<Operand>& outOps) {
    std::vector<Operand> stack;
    for (size_t i = parent.node->children.size(); i-- > from;)
      stack.push_back(childOperand(parent, *parent.node->children[i]));
    while (!stack.empty()) {
      Operand c = stack.back();
      stack.pop_back();
      if (spliceable(*c.node, kind)) {
        ++stats_.flattened;
        ++stats_.inputNodes;
        for (size_t i = c.node->children.size(); i-- > 0;)
          stack.push_back(childOperand(c, *c.node->children[i]));
      } else {
        outOps.push_back(c);
      }
    }
  };

  struct Frame {
    NodeKind kind;
    size_t depth;
    std::vector<Operand> operands;
    size_t next = 0;  // operands[next - 1] is the one being compiled
    std::vector<int32_t> kids;
  };
  std::vector<Frame> frames;
  int32_t result = -1;  // the compiled index of the operand finished last (-1: empty)

  // Starts one operand: a leaf or an empty operator is done at once (true, in result); an
  // operator gets a frame.
  auto start = [&](const Operand& o, bool solidParent, size_t d) {
    const Node& n = *o.node;
    ++stats_.inputNodes;
    depth_ = std::max(depth_, d);
    if (n.kind == NodeKind::kPrimitive) {
      const Primitive& p = *n.primitive;
      CompiledLeaf leaf;
      leaf.primitive = n.primitive;
      leaf.worldFromObject = o.worldFromNode;
      leaf.objectFromWorld = o.worldFromNode.Inverse();
      leaf.identity = o.worldFromNode.IsIdentity();
      leaf.material = o.forcedMaterial != kNoMaterial ? o.forcedMaterial : o.material;
      leaf.worldBounds = o.worldFromNode.Apply(p.Bounds());
      leaf.origin = n.origin;
      leaves_.push_back(std::move(leaf));
      const uint32_t id = static_cast<uint32_t>(leaves_.size() - 1);
      if (!p.IsSolid()) {
        if (solidParent)
          throw CompileError(n.origin,
                             "a " + std::string(p.Name()) +
                                 " is a surface, not a solid: it cannot be an operand of an "
                                 "intersection or a difference");
        surfaces_.push_back(id);
        result = -1;
        return true;
      }
      OpNode op;
      op.kind = NodeKind::kPrimitive;
      op.leaf = id;
      op.bounds = leaves_[id].worldBounds;
      nodes_.push_back(std::move(op));
      result = static_cast<int32_t>(nodes_.size() - 1);
      return true;
    }
    if (n.children.empty()) {  // an empty operator is the empty set
      result = -1;
      return true;
    }
    Frame f{n.kind, d, {}, 0, {}};
    if (n.kind == NodeKind::kDifference) {
      // Walk down the minuend chain, collecting each level's subtrahends (innermost level
      // first, which keeps the children in the order they were written).
      std::vector<Operand> chain{o};
      while (true) {
        const Operand& top = chain.back();
        const Node& m = *top.node->children[0];
        if (!spliceable(m, NodeKind::kDifference) || top.node->cutsTakeMinuendMaterial) break;
        ++stats_.flattened;
        ++stats_.inputNodes;
        chain.push_back(childOperand(top, m));
      }
      const Operand& innermost = chain.back();
      f.operands.push_back(childOperand(innermost, *innermost.node->children[0]));
      for (size_t k = chain.size(); k-- > 0;) {
        Operand level = chain[k];
        if (level.node->cutsTakeMinuendMaterial) {
          const Node& m = *level.node->children[0];
          level.forcedMaterial = m.material != kNoMaterial ? m.material : level.material;
        }
        gather(level, NodeKind::kUnion, 1, f.operands);
      }
    } else {
      gather(o, n.kind, 0, f.operands);
    }
    f.kids.reserve(f.operands.size());
    frames.push_back(std::move(f));
    return false;
  };

  if (start(root, underSolidOp, depth)) return result;
  bool returned = false;  // result holds the operand frames.back() is waiting for
  while (!frames.empty()) {
    Frame& f = frames.back();
    if (returned) {
      returned = false;
      const int32_t c = result;
      const size_t i = f.next - 1;
      bool folded = false;
      if (c < 0) {
        // An empty operand: it vanishes from a union and from a difference's subtrahends,
        // empties an intersection, and empties a difference when it is the minuend.
        if (f.kind == NodeKind::kIntersection || (f.kind == NodeKind::kDifference && i == 0)) {
          ++stats_.foldedEmpty;
          folded = true;
        }
      } else if (options_.prune && f.kind == NodeKind::kDifference && i > 0 &&
                 !nodes_[f.kids[0]].bounds.Overlaps(nodes_[c].bounds)) {
        ++stats_.droppedSubtrahends;
      } else {
        f.kids.push_back(c);
      }
      if (folded) {
        frames.pop_back();
        result = -1;
        returned = true;
        continue;
      }
    }
    if (f.next < f.operands.size()) {
      const Operand o = f.operands[f.next++];
      const bool solidOp = f.kind != NodeKind::kUnion;
      const size_t d = f.depth + 1;
      returned = start(o, solidOp, d);  // may push a frame (f is not used after this)
      continue;
    }
    // Every operand compiled: the node itself.
    const NodeKind kind = f.kind;
    std::vector<int32_t> kids = std::move(f.kids);
    frames.pop_back();
    returned = true;
    if (kids.empty()) {
      result = -1;
    } else if (kids.size() == 1) {
      result = kids[0];  // a one-child operator is its child
    } else {
      result = AddOperator(kind, std::move(kids));
      if (options_.prune && kind == NodeKind::kIntersection && nodes_[result].bounds.Empty()) {
        ++stats_.foldedEmpty;
        result = -1;
      }
    }
  }
  return result;
}

// ------------------------------------------------------------------------------------------------
// Evaluation
// ------------------------------------------------------------------------------------------------

void CsgTree::Spans(const Ray& r, TRange range, SpanList& out, EvalScratch& s) const {
  ++s.counters.rays;
  out.clear();
  if (root_ < 0 || !r.IsValid() || std::isnan(range.min) || std::isnan(range.max) || range.Empty())
    return;
  s.invDir = r.d.cwiseInverse();
  EvalRoot(r, range, out, s);
}

void CsgTree::EvalRoot(const Ray& r, TRange range, SpanList& out, EvalScratch& s) const {
  if (nodes_[root_].height > kMaxRecursiveHeight)
    EvalTall(r, range, out, s);
  else
    Eval(root_, r, range, out, s, 0);
}

// Eval with an explicit stack of tasks for the nodes taller than kMaxRecursiveHeight; their
// shorter subtrees go to Eval. The same spans as Eval: children in the same order over the same
// windows (a union's over its range, an intersection's or a difference's later children over
// what is left), without the BVHs of the tall nodes themselves.
void CsgTree::EvalTall(const Ray& r, TRange range, SpanList& out, EvalScratch& s) const {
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
    if (kind == NodeKind::kUnion)
      Union(*t.out, *t.child, *t.tmp);
    else if (kind == NodeKind::kIntersection)
      Intersection(*t.out, *t.child, *t.tmp);
    else
      Difference(*t.out, *t.child, *t.tmp);
    ++s.counters.merges;
    std::swap(*t.out, *t.tmp);
  };
  tasks.push_back(Task{root_, range, &out});
  if (begin(tasks.back())) return;
  while (!tasks.empty()) {
    Task& t = tasks.back();
    const OpNode& n = nodes_[t.node];
    // An intersection or a difference with nothing left does not evaluate its other children.
    const bool done =
        t.next == n.children.size() || (t.next > 0 && n.kind != NodeKind::kUnion && t.out->empty());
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
    if (i > 0 && n.kind != NodeKind::kUnion)
      c.range = TRange{t.out->front().in.t, t.out->back().out.t};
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
  if (l.identity)
    l.primitive->Spans(r, range, leaf, out);
  else
    l.primitive->Spans(l.objectFromWorld.Apply(r), range, leaf, out);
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

    case NodeKind::kUnion: {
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
      if (lists.size() == 1) {
        out = *lists[0];
      } else if (lists.size() == 2) {
        Union(*lists[0], *lists[1], out);
        ++s.counters.merges;
      } else if (lists.size() > 2) {
        UnionAll(lists.data(), lists.size(), out, s.Events());
        s.counters.merges += lists.size() - 1;
      }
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

// ------------------------------------------------------------------------------------------------
// First-boundary and any-hit evaluation
// ------------------------------------------------------------------------------------------------

namespace {

// FirstHit on a difference with a BVH first subtracts within this fraction of the minuend's
// extent from its entry, and widens the window fourfold until it holds a hit. (A speed choice
// only: every window's answer is exact, since clipping commutes with the booleans.)
constexpr double kFirstWindowFraction = 1.0 / 8;
// Occluded first evaluates the shadow ray within t in [-h, tLight], h this fraction of the
// scene's scale along the ray. (A speed choice only: a window that does not hold the own
// crossing is widened to the whole line.)
constexpr double kShadowWindowFraction = 1e-6;

}  // namespace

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

    case NodeKind::kUnion: {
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
  if (nodes_[root_].height > kMaxRecursiveHeight) {
    // A tall tree: read full spans (what FirstIn always equals), without recursion.
    SpanList& l = s.Push();
    EvalTall(r, range, l, s);
    bool found = false;
    if (!l.empty() && (l.front().in.IsSurface() || l.front().out.IsSurface())) {
      *hit = l.front().in.IsSurface() ? l.front().in : l.front().out;
      found = true;
    }
    s.Pop();
    return found;
  }
  Boundary b;
  if (!FirstIn(root_, r, range, &b, s, 0)) return false;
  if (b.IsSurface()) {
    *hit = b;
    return true;
  }
  // The ray starts inside the solid: the visible wall is the first span's out.
  SpanList& l = s.Push();
  Eval(root_, r, range, l, s, 0);
  bool found = false;
  if (!l.empty() && l.front().out.IsSurface()) {
    *hit = l.front().out;
    found = true;
  }
  s.Pop();
  return found;
}

bool CsgTree::BlockedBy(const SpanList& l, double tLight, uint32_t ownLeaf, double halfWidth,
                        bool* decided, Boundary* blocker) {
  // The crossing of ownLeaf at the origin: its boundary nearest to t = 0.
  const size_t nb = 2 * l.size();
  size_t ownK = nb;
  double ownDist = kInf;
  for (size_t k = 0; k < nb; ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (b.leaf == ownLeaf && std::abs(b.t) < ownDist) {
      ownDist = std::abs(b.t);
      ownK = k;
    }
  }
  // Within a window of half-width h, a crossing nearer than h is the nearest on the whole line.
  *decided = ownDist < halfWidth;
  if (!*decided) return false;
  for (size_t k = 0; k < nb; ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (k != ownK && b.IsSurface() && b.t > 0 && b.t < tLight) {
      if (blocker) *blocker = b;
      return true;
    }
  }
  return false;
}

bool CsgTree::Occluded(const Ray& r, double tLight, uint32_t ownLeaf, EvalScratch& s,
                       Boundary* blocker) const {
  ++s.counters.rays;
  ++s.counters.occludedRays;
  if (root_ < 0 || !r.IsValid() || !(tLight > 0)) return false;
  s.invDir = r.d.cwiseInverse();
  SpanList& l = s.Push();
  // The window's half-width in t: a small fraction of the scene's size (or of the ray's origin
  // distance, for a point far outside the scene), in units of the ray's direction.
  const double scale =
      std::max(bounds_.IsFinite() ? bounds_.Scale() : 0.0, r.o.cwiseAbs().maxCoeff());
  double h = kShadowWindowFraction * scale / r.d.norm();
  if (!(h > 0) || !std::isfinite(h)) h = kInf;
  bool decided = false, blocked = false;
  if (h < kInf) {
    EvalRoot(r, TRange{-h, tLight}, l, s);
    blocked = BlockedBy(l, tLight, ownLeaf, h, &decided, blocker);
  }
  if (!decided) {
    if (h < kInf) ++s.counters.windowRetries;
    EvalRoot(r, TRange{-kInf, tLight}, l, s);
    blocked = BlockedBy(l, tLight, ownLeaf, kInf, &decided, blocker);
    if (!decided) {
      // No crossing of ownLeaf anywhere: every surface boundary in (0, tLight) blocks.
      blocked = false;
      for (size_t k = 0; k < 2 * l.size() && !blocked; ++k) {
        const Boundary& b = l.BoundaryAt(k);
        if (b.IsSurface() && b.t > 0 && b.t < tLight) {
          if (blocker) *blocker = b;
          blocked = true;
        }
      }
    }
  }
  s.Pop();
  return blocked;
}

bool CsgTree::SurfaceHit(const Ray& r, TRange range, double* t, uint32_t* leaf,
                         uint32_t* face) const {
  bool hit = false;
  for (uint32_t id : surfaces_) {
    const CompiledLeaf& l = leaves_[id];
    if (!l.worldBounds.IntersectP(r, range, nullptr, nullptr)) continue;
    const Ray objRay = l.identity ? r : l.objectFromWorld.Apply(r);
    double th;
    uint32_t f;
    if (l.primitive->Hit(objRay, range, &th, &f)) {
      range.max = th;  // keep the closest
      *t = th;
      *leaf = id;
      *face = f;
      hit = true;
    }
  }
  return hit;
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
      if (n.kind == NodeKind::kUnion && value) decided = true;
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
      value = n.kind != NodeKind::kUnion;  // no child decided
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

Vec3 CsgTree::WorldNormal(const Ray& r, const Boundary& b) const {
  const CompiledLeaf& l = leaves_[b.leaf];
  Vec3 n;
  if (l.identity) {
    n = l.primitive->Normal(r.At(b.t), b.face);
  } else {
    // The hit point in object space from the object-space ray (same t), then the normal back by
    // the inverse transpose.
    const Vec3 pObj = l.objectFromWorld.Apply(r).At(b.t);
    n = l.worldFromObject.Normal(l.primitive->Normal(pObj, b.face));
  }
  const double len = n.norm();
  if (len > 0 && std::isfinite(len)) n /= len;
  return b.flipped ? -n : n;
}

std::string CsgTree::ToString() const {
  std::ostringstream o;
  o << "CsgTree{" << nodes_.size() << " nodes, " << leaves_.size() << " leaves, depth " << depth_
    << ", bounds " << bounds_.ToString() << "}";
  return o.str();
}

}  // namespace csgrt
