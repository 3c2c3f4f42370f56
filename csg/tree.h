// The compiled CSG tree: flat arrays of operator nodes and leaves, every leaf carrying its full
// transform, every node its cached world bounds and, when it has many children, a BVH over them;
// the surfaces (non-solid leaves) have one BVH of their own. Built once from a Node tree
// (tree_compile.cpp); evaluated concurrently by any number of threads, each with its own
// EvalScratch: spans (tree_evaluate.cpp), and first hits, shadows, surfaces and membership
// (tree_query.cpp).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "csg/base/bvh.h"
#include "csg/base/span.h"
#include "csg/node.h"

namespace csgrt {

struct CompiledLeaf {
  std::shared_ptr<const Primitive> primitive;
  Transform worldFromObject;
  Transform objectFromWorld;
  bool identity = true;  // worldFromObject is the identity: no ray transform needed
  // Rounding of the object-space ray: per unit of |M| |o| + |c| (origin) and |M| |d|
  // (direction), M c = objectFromWorld, plus rayAbs (origin, absolute): the span ends' error
  // bounds grow by it.
  double rayGamma = 0, rayAbs = 0;
  int material = kNoMaterial;
  Bounds3 worldBounds;
  SourceLoc origin;
};

// What compilation left out or reshaped (reported by --stats).
struct CompileStats {
  size_t inputNodes = 0;
  size_t leaves = 0;
  size_t operators = 0;
  size_t flattened = 0;           // same-operator children spliced into their parent
  size_t droppedSubtrahends = 0;  // subtrahends whose bounds miss the minuend
  size_t foldedEmpty = 0;         // intersections with disjoint bounds (and empty results)
  size_t bvhNodes = 0;            // operator nodes given a BVH over their children
  size_t surfaces = 0;            // non-solid leaves (triangles, planes) rendered as surfaces
  size_t groups = 0;              // nearest-surface groups (NodeKind::kGroup) kept as groups
};

// Work counters, per thread (in EvalScratch), summed by the caller.
struct EvalCounters {
  uint64_t rays = 0;
  uint64_t nodesVisited = 0;
  uint64_t primitiveTests = 0;
  uint64_t boundsCulled = 0;   // nodes skipped because the ray missed their bounds
  uint64_t merges = 0;         // span-list merges performed
  uint64_t firstHitRays = 0;   // FirstHit queries (primary rays)
  uint64_t occludedRays = 0;   // Occluded queries (shadow rays)
  uint64_t windowRetries = 0;  // FirstHit / Occluded windows that had to be widened
  void Add(const EvalCounters& o) {
    rays += o.rays;
    nodesVisited += o.nodesVisited;
    primitiveTests += o.primitiveTests;
    boundsCulled += o.boundsCulled;
    merges += o.merges;
    firstHitRays += o.firstHitRays;
    occludedRays += o.occludedRays;
    windowRetries += o.windowRetries;
  }
};

// Per-thread scratch: span lists handed out as a stack during a ray's evaluation, reused across
// rays so the hot path stops allocating after warm-up.
class EvalScratch {
 public:
  SpanList& Push() {
    if (top_ == lists_.size()) lists_.emplace_back(std::make_unique<SpanList>());
    return *lists_[top_++];
  }
  void Pop(size_t n = 1) { top_ -= n; }
  std::vector<UnionEvent>& Events() { return events_; }
  std::vector<const SpanList*>& ListPtrs(size_t depth);
  std::vector<uint32_t>& Candidates(size_t depth);
  // The groups a FirstHit or Occluded query on a group still has to open.
  std::vector<int32_t>& Groups() { return groups_; }
  EvalCounters counters;
  // The world ray's reciprocal direction, set by each query for the nodes' bounds tests.
  Vec3 invDir = Vec3::Ones();

 private:
  std::vector<std::unique_ptr<SpanList>> lists_;
  size_t top_ = 0;
  std::vector<UnionEvent> events_;
  // Deques: growing them while an outer recursion level holds a reference must not move it.
  std::deque<std::vector<const SpanList*>> ptrs_;
  std::deque<std::vector<uint32_t>> candidates_;
  std::vector<int32_t> groups_;
};

class CsgTree {
 public:
  struct Options {
    bool flatten = true;
    bool prune = true;  // drop subtrahends that miss the minuend, fold disjoint intersections
    size_t bvhMinChildren = 4;  // n-ary nodes with at least this many children get a BVH
  };

  CsgTree() = default;
  // Throws CompileError (csg/base/input_error.h) when the tree is malformed (e.g. a surface used
  // as an operand of an intersection or difference), naming the node's origin.
  explicit CsgTree(const Node& root) : CsgTree(root, Options{}) {}
  CsgTree(const Node& root, const Options& options);

  // The solid's spans along a world-space ray, clipped to range. Thread-safe (const). A group's
  // spans are the union of its children's (which points are inside some child): what
  // `csgrt spans` and `csgrt check` read; what a ray sees in a group is FirstHit's.
  void Spans(const Ray& r, TRange range, SpanList& out, EvalScratch& scratch) const;
  // The visible boundary of the solid along r: the first span's in, or, when the ray starts
  // inside (that in is the window's clipped end), its out; false when Spans(r, range) has no such
  // surface boundary. Always equal to reading Spans, but cheaper: a union visits its children
  // near to far and stops at the first box that starts beyond the best hit so far; a difference
  // with a BVH subtracts within a window from the minuend's entry that grows until it holds a
  // hit; other operators read full spans within the window narrowed so far.
  // A group (at the root, nested groups opened in place) is a set of separate solids: its hit
  // is the nearest of its children's own visible boundaries, each child read as above as if it
  // were alone, so a ray starting inside a child sees that child's inner wall and any child in
  // between; the children are visited through the group's BVH, nearest box first, each only up
  // to the best hit so far. On a tie the leaf first in leaf order (file order) wins.
  bool FirstHit(const Ray& r, TRange range, Boundary* hit, EvalScratch& s) const;
  // The shadow test on the solids (surfaces are the caller's, see render/shading.h), with no
  // epsilon: the shadow ray starts exactly at a hit point on leaf ownLeaf; its spans over
  // [-inf, tLight] are read, the origin's crossing is the spans' boundary nearest t_c, the
  // crossing of ownLeaf's own spans nearest t = 0, and the ray is blocked iff another surface
  // boundary lies in (0, tLight). That boundary is ownLeaf's own at t_c, except where another
  // operand's face coincides with it and bounds the result there (a union's operands with one
  // top plane: the ray leaves both at t ~ 0, the union by the other's face): that face is not a
  // blocker, and a ray that leaves the solid and enters it again is blocked by the entry.
  // Evaluated first in a small window around t = 0, where ownLeaf's boundary nearest t = 0
  // identifies itself by its tag (the same boundary, unless ownLeaf crosses the ray twice within
  // the window), and over the whole line only when the window cannot decide.
  // In a group the rule holds per child: the child that holds ownLeaf by that rule, every other
  // child by any surface boundary of its own spans in (0, tLight) (a separate surface blocks
  // even where the union would hide it inside another child).
  bool Occluded(const Ray& r, double tLight, uint32_t ownLeaf, EvalScratch& s,
                Boundary* blocker = nullptr) const;
  // Closest non-solid surface (triangle, plane) hit in range; false if none. On a tie the surface
  // first in leaf order wins. A BVH over the surfaces' world bounds, nearest box first, the
  // range narrowing at each hit: the cost grows with the log of the surfaces the ray can meet.
  bool SurfaceHit(const Ray& r, TRange range, double* t, uint32_t* leaf, uint32_t* face) const;
  // The shadow test on the surfaces: whether a surface other than leaf ownLeaf crosses r at a t
  // in (0, tLight) (a triangle is planar: a ray from a point on it never meets it again). Through
  // the same BVH, stopping at the first such crossing, which goes to *blocker (some blocking
  // surface, not necessarily the nearest).
  bool SurfaceOccluded(const Ray& r, double tLight, uint32_t ownLeaf,
                       Boundary* blocker = nullptr) const;
  // The medium just past the origin of r, a point on leaf ownLeaf's surface (kNoLeaf: a point
  // on no solid's surface): the material of the solid that contains the points r.At(t) for
  // small t > 0, read from spans (tree_media.cpp), or kNoMaterial outside every solid. The
  // solids are the root union's children (the whole tree when the root is not a union), so a
  // liquid inside a glass or a bubble cut out of one are told apart; where several overlap,
  // the last in the union's order.
  int MediumAt(const Ray& r, uint32_t ownLeaf, EvalScratch& s) const;
  // The point-membership oracle: the boolean of the leaves' Contains (a group: the union).
  bool Contains(const Vec3& p) const;

  // Unit world-space normal at boundary b of ray r (outward from the solid the spans bound:
  // a subtrahend's surface comes back flipped).
  Vec3 WorldNormal(const Ray& r, const Boundary& b) const;
  int MaterialOf(const Boundary& b) const {
    return b.IsSurface() ? leaves_[b.leaf].material : kNoMaterial;
  }

  Bounds3 Bounds() const { return bounds_; }
  // Non-solid leaves (triangles, planes), which SurfaceHit and SurfaceOccluded test.
  size_t SurfaceCount() const { return surfaces_.size(); }
  bool Empty() const { return root_ < 0 && surfaces_.empty(); }
  const std::vector<CompiledLeaf>& Leaves() const { return leaves_; }
  const CompileStats& Stats() const { return stats_; }
  size_t Depth() const { return depth_; }
  std::string ToString() const;

 private:
  friend class TreeCompiler;
  friend class PacketTracer;  // the packet queries (csg/packet/) mirror Eval and FirstIn
  // Subtrees up to this many levels are evaluated by recursion (a few hundred bytes of stack per
  // level, well inside a worker thread's stack); taller ones, such as a right-nested difference
  // chain A - (B - (C - ...)) which does not flatten, by an explicit stack.
  static constexpr uint32_t kMaxRecursiveHeight = 512;
  // Up to this many subtrahends crossing a ray are subtracted one at a time (each narrowing the
  // window for the next, and stopping once nothing is left); beyond it they are united first.
  static constexpr size_t kSequentialSubtrahends = 16;
  // FirstHit on a difference with a BVH first subtracts within this fraction of the minuend's
  // extent from its entry, and widens the window fourfold until it holds a hit. (A speed choice
  // only: every window's answer is exact, since clipping commutes with the booleans.)
  static constexpr double kFirstWindowFraction = 1.0 / 8;

  struct OpNode {
    NodeKind kind;                  // kPrimitive: a leaf reference
    uint32_t leaf = 0;              // kPrimitive only
    std::vector<int32_t> children;  // node indices; for difference, [0] is the minuend
    Bounds3 bounds;
    std::unique_ptr<Bvh> bvh;  // over children (for difference: over the subtrahends)
    uint32_t height = 1;       // levels in the subtree, this node included
    // Groups only: each child's leaves, [first, end), ascending (compile order is leaf order).
    std::vector<std::pair<uint32_t, uint32_t>> childLeaves;
  };
  // Union and group merge their children's spans the same way (a group's spans are its
  // membership).
  static bool UnionLike(NodeKind k) { return k == NodeKind::kUnion || k == NodeKind::kGroup; }

  void Eval(int32_t node, const Ray& r, TRange range, SpanList& out, EvalScratch& s,
            size_t depth) const;
  // Subtracts node n's subtrahends from out (which holds the minuend's spans on entry).
  void Subtract(const OpNode& n, const Ray& r, SpanList& out, EvalScratch& s, size_t depth) const;
  // The in boundary of the first span of Eval(node, range) (possibly a clipped end).
  bool FirstIn(int32_t node, const Ray& r, TRange range, Boundary* b, EvalScratch& s,
               size_t depth) const;
  // The crossing of leaf ownLeaf's own spans (alone, not in the tree) nearest t = 0, looked for
  // within [-h, h] first; false when the leaf's spans along r have no surface boundary.
  bool OwnLeafCrossing(uint32_t ownLeaf, const Ray& r, double h, EvalScratch& s, double* tc) const;
  void EvalLeaf(uint32_t leaf, const Ray& r, TRange range, SpanList& out, EvalScratch& s) const;
  // Grows the error bounds of out, leaf l's spans along the object-space image of world ray r,
  // by the rounding of that image.
  static void GrowByRayRounding(const CompiledLeaf& l, const Ray& r, SpanList& out);
  // Occluded's window half-width h along r (inf when r gives no usable scale).
  double ShadowHalfWidth(const Ray& r) const;
  bool ContainsNode(int32_t node, const Vec3& p) const;
  // Eval and ContainsNode from the root without recursing through nodes taller than
  // kMaxRecursiveHeight: a right-nested chain 10^5 deep would overflow the stack.
  void EvalRoot(const Ray& r, TRange range, SpanList& out, EvalScratch& s) const;
  // Eval of any node, by EvalTall when it is taller than kMaxRecursiveHeight.
  void EvalSubtree(int32_t node, const Ray& r, TRange range, SpanList& out, EvalScratch& s,
                   size_t depth) const;
  void EvalTall(int32_t node, const Ray& r, TRange range, SpanList& out, EvalScratch& s) const;
  // FirstHit's rule on one node read as a solid: its first span's in, or that span's out when
  // the in is the range's clipped start.
  bool VisibleIn(int32_t node, const Ray& r, TRange range, Boundary* hit, EvalScratch& s,
                 size_t depth) const;
  // FirstHit and Occluded on a root group.
  bool GroupFirstHit(const Ray& r, TRange range, Boundary* hit, EvalScratch& s) const;
  bool GroupOccluded(const Ray& r, double tLight, uint32_t ownLeaf, double halfWidth,
                     EvalScratch& s, Boundary* blocker) const;
  // Occluded's rule on one node read as a solid, evaluated first within [-halfWidth, tLight].
  bool OccludedNode(int32_t node, const Ray& r, double tLight, uint32_t ownLeaf, double halfWidth,
                    EvalScratch& s, Boundary* blocker) const;
  enum class ShadowVerdict : uint8_t { kLit, kBlocked, kUndecided };
  // OccludedNode on a union, decided from the operands that meet the window [-halfWidth,
  // halfWidth]: where the ray is outside them at its end (a lit point's shadow ray leaves its
  // solid), any operand's crossing beyond blocks, and the search stops at the first.
  // kUndecided when the window cannot tell.
  ShadowVerdict UnionOccluded(int32_t node, const Ray& r, double tLight, uint32_t ownLeaf,
                              double halfWidth, EvalScratch& s, Boundary* blocker) const;
  // Whether node's spans have a surface boundary inside segment (one goes to *blocker).
  bool CrossesSurface(int32_t node, const Ray& r, TRange segment, EvalScratch& s,
                      Boundary* blocker) const;
  bool ContainsTall(const Vec3& p) const;

  std::vector<OpNode> nodes_;
  std::vector<CompiledLeaf> leaves_;
  std::vector<uint32_t> surfaces_;  // leaf indices of non-solid leaves, ascending
  Bvh surfaceBvh_;                  // over surfaces_ (item i is leaf surfaces_[i])
  int32_t root_ = -1;
  Bounds3 bounds_;
  double boundsScale_ = 0;  // bounds_.Scale() when finite, else 0: the shadow windows' scale
  size_t depth_ = 0;
  CompileStats stats_;
  Options options_;
};

}  // namespace csgrt
