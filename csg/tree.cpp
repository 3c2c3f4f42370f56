#include "csg/tree.h"

#include <sstream>
#include <stdexcept>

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

// Up to this many subtrahends crossing a ray are subtracted one at a time (each narrowing the
// window for the next, and stopping once nothing is left); beyond it they are united first.
constexpr size_t kSequentialSubtrahends = 16;

std::string Where(const Node& n) { return n.origin.empty() ? std::string() : n.origin + ": "; }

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
  ++stats_.operators;
  nodes_.push_back(std::move(op));
  return static_cast<int32_t>(nodes_.size() - 1);
}

int32_t CsgTree::Compile(const Operand& o, bool underSolidOp, size_t depth) {
  const Node& n = *o.node;
  ++stats_.inputNodes;
  depth_ = std::max(depth_, depth);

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
      if (underSolidOp)
        throw std::invalid_argument(Where(n) + "a " + std::string(p.Name()) +
                                    " is a surface, not a solid: it cannot be an operand of an "
                                    "intersection or a difference");
      surfaces_.push_back(id);
      return -1;
    }
    OpNode op;
    op.kind = NodeKind::kPrimitive;
    op.leaf = id;
    op.bounds = leaves_[id].worldBounds;
    nodes_.push_back(std::move(op));
    return static_cast<int32_t>(nodes_.size() - 1);
  }

  if (n.children.empty()) return -1;  // an empty operator is the empty set

  // Gather the operands, splicing same-operator children into this node (iteratively: a
  // 10^4-deep chain of unions must not recurse here). For a difference, the minuend chain
  // (((A - B) - C) - D) flattens to A - B - C - D, and unions among the subtrahends flatten too.
  auto childOperand = [&](const Operand& parent, const Node& c) {
    return Operand{&c, parent.worldFromNode * c.transform,
                   c.material != kNoMaterial ? c.material : parent.material, parent.forcedMaterial};
  };
  auto spliceable = [&](const Node& c, NodeKind kind) {
    return options_.flatten && c.kind == kind && !c.children.empty() && !c.cutsTakeMinuendMaterial;
  };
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

  const bool solidOp = n.kind != NodeKind::kUnion;
  std::vector<Operand> operands;
  if (n.kind == NodeKind::kDifference) {
    // Walk down the minuend chain, collecting each level's subtrahends (innermost level first,
    // which keeps the children in the order they were written).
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
    operands.push_back(childOperand(innermost, *innermost.node->children[0]));
    for (size_t k = chain.size(); k-- > 0;) {
      Operand level = chain[k];
      if (level.node->cutsTakeMinuendMaterial) {
        const Node& m = *level.node->children[0];
        level.forcedMaterial = m.material != kNoMaterial ? m.material : level.material;
      }
      gather(level, NodeKind::kUnion, 1, operands);
    }
  } else {
    gather(o, n.kind, 0, operands);
  }

  std::vector<int32_t> kids;
  kids.reserve(operands.size());
  for (size_t i = 0; i < operands.size(); ++i) {
    const int32_t c = Compile(operands[i], solidOp, depth + 1);
    if (c < 0) {
      // An empty operand: it vanishes from a union and from a difference's subtrahends, empties
      // an intersection, and empties a difference when it is the minuend.
      if (n.kind == NodeKind::kIntersection || (n.kind == NodeKind::kDifference && i == 0)) {
        ++stats_.foldedEmpty;
        return -1;
      }
      continue;
    }
    if (options_.prune && n.kind == NodeKind::kDifference && i > 0 &&
        !nodes_[kids[0]].bounds.Overlaps(nodes_[c].bounds)) {
      ++stats_.droppedSubtrahends;
      continue;
    }
    kids.push_back(c);
  }
  if (kids.empty()) return -1;
  if (kids.size() == 1) return kids[0];  // a one-child operator is its child
  const int32_t id = AddOperator(n.kind, std::move(kids));
  if (options_.prune && n.kind == NodeKind::kIntersection && nodes_[id].bounds.Empty()) {
    ++stats_.foldedEmpty;
    return -1;
  }
  return id;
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
  Eval(root_, r, range, out, s, 0);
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
      // first in Eval's order wins (Union and UnionAll prefer the earlier list), which is the
      // order visited here, so a later child only counts when strictly earlier. Each child is
      // evaluated only up to the best hit so far.
      bool found = false;
      TRange window = range;
      auto visit = [&](uint32_t i, double) {
        Boundary cb;
        if (FirstIn(n.children[i], r, window, &cb, s, depth + 1) && (!found || cb.t < b->t)) {
          *b = cb;
          found = true;
          window.max = cb.t;
        }
        return !(found && window.max <= range.min);  // nothing can come before the start
      };
      if (n.bvh) {
        n.bvh->Traverse(r, &window, visit);
      } else {
        for (uint32_t i = 0; i < n.children.size(); ++i)
          if (!visit(i, 0)) break;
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
    Eval(root_, r, TRange{-h, tLight}, l, s, 0);
    blocked = BlockedBy(l, tLight, ownLeaf, h, &decided, blocker);
  }
  if (!decided) {
    if (h < kInf) ++s.counters.windowRetries;
    Eval(root_, r, TRange{-kInf, tLight}, l, s, 0);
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

bool CsgTree::Contains(const Vec3& p) const { return root_ >= 0 && ContainsNode(root_, p); }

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
