// The bounding volume hierarchy, the one every ray query uses: over the children of an n-ary
// CSG node, the triangles of a closed mesh, and the tree's surface leaves (lone triangles, open
// meshes). Built by the surface area heuristic; queries list the items whose boxes a ray
// segment touches, through the one slab test (Bounds3::IntersectP).
#pragma once

#include <cstdint>
#include <vector>

#include "csg/base/math.h"

namespace csgrt {

class Bvh {
 public:
  Bvh() = default;  // over no items: every query reports nothing
  // Items with non-finite boxes (unbounded solids) are never culled: every query reports them.
  explicit Bvh(const std::vector<Bounds3>& items, int maxLeafSize = 2);

  // Appends to out the indices of the items whose boxes the ray touches within range (and of
  // their leaf-mates: a leaf's items share its box test), each once and in ascending order,
  // and returns how many. No
  // allocation once out has capacity.
  size_t Query(const Ray& r, TRange range, std::vector<uint32_t>& out) const;
  // Visits the items whose boxes the ray touches within range, nearest box entry first where the
  // tree can tell. visit(index, tEnterBox) returns false to stop early. The range can be
  // narrowed by the visitor through the pointer it receives (e.g. after a closest hit). Every box
  // is grown by pad on each side first (see Bounds3::IntersectP). No allocation.
  template <class Visit>
  void Traverse(const Ray& r, TRange* range, Visit&& visit, double pad = 0) const;

  // Query and Traverse for several rays at once (a packet of up to 32): visits each item whose
  // box at least one ray of `active` touches, as visit(index, mask of those rays), each item
  // once. hits(box, mask, &t) gives the rays of mask that meet box (per ray, Bounds3::IntersectP
  // on its range, so that each ray's items are those Query reports for it) and t, the entry of
  // the lowest of them: the children of each node are visited nearer box first by it. Each box
  // is tested when it is reached, so a visitor that narrows the ranges hits reads (a nearest-hit
  // search) stops a ray's descent beyond its best hit.
  template <class Hits, class Visit>
  void TraverseLanes(uint32_t active, Hits&& hits, Visit&& visit) const;

  size_t NodeCount() const { return nodes_.size(); }
  // Levels from the root to the deepest leaf (at most 64 + log2 of the item count).
  size_t Depth() const { return depth_; }
  const Bounds3& RootBounds() const { return root_; }

 private:
  // A node's box in floats, rounded outwards: it holds the box of doubles it stands for, so
  // the slab test on it (in doubles) culls nothing that box would keep, and a node is half the
  // size (32 bytes: two to a cache line).
  struct Node {
    float lo[3] = {}, hi[3] = {};
    uint32_t first = 0;  // leaf: first index into order_; inner: index of the right child
    uint32_t count = 0;  // leaf: item count; inner: 0 (left child follows this node)
    void SetBounds(const Bounds3& b);
    Bounds3 Bounds() const {
      Bounds3 b;
      b.lo = Vec3(lo[0], lo[1], lo[2]);
      b.hi = Vec3(hi[0], hi[1], hi[2]);
      return b;
    }
  };
  static_assert(sizeof(Node) == 32);
  uint32_t Build(std::vector<uint32_t>& idx, std::vector<Vec3>& centroids,
                 const std::vector<Bounds3>& items, uint32_t begin, uint32_t end, int maxLeaf,
                 uint32_t depth);
  static uint32_t SahSplit(std::vector<uint32_t>& idx, const std::vector<Vec3>& centroids,
                           const std::vector<Bounds3>& items, uint32_t begin, uint32_t end,
                           const Bounds3& centroidBounds);

  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;
  std::vector<uint32_t> unbounded_;
  Bounds3 root_;
  size_t depth_ = 0;
};

template <class Visit>
void Bvh::Traverse(const Ray& r, TRange* range, Visit&& visit, double pad) const {
  for (uint32_t u : unbounded_)
    if (!visit(u, range->min)) return;
  if (nodes_.empty()) return;
  struct Entry {
    uint32_t node;
    double t;
  };
  Entry stack[128];
  int sp = 0;
  double t0, t1;
  const Vec3 invDir = r.d.cwiseInverse();  // once per query, not per box
  if (!nodes_[0].Bounds().IntersectP(r, invDir, *range, &t0, &t1, pad)) return;
  stack[sp++] = {0, t0};
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.t > range->max) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (uint32_t i = 0; i < n.count; ++i)
        if (!visit(order_[n.first + i], e.t)) return;
      continue;
    }
    // Push the far child first so the near one is visited first.
    const uint32_t left = e.node + 1, right = n.first;
    double la, lb, ra, rb;
    const bool hl = nodes_[left].Bounds().IntersectP(r, invDir, *range, &la, &lb, pad);
    const bool hr = nodes_[right].Bounds().IntersectP(r, invDir, *range, &ra, &rb, pad);
    if (hl && hr) {
      if (la <= ra) {
        stack[sp++] = {right, ra};
        stack[sp++] = {left, la};
      } else {
        stack[sp++] = {left, la};
        stack[sp++] = {right, ra};
      }
    } else if (hl) {
      stack[sp++] = {left, la};
    } else if (hr) {
      stack[sp++] = {right, ra};
    }
  }
}

template <class Hits, class Visit>
void Bvh::TraverseLanes(uint32_t active, Hits&& hits, Visit&& visit) const {
  if (!active) return;
  for (uint32_t u : unbounded_) visit(u, active);
  if (nodes_.empty()) return;
  struct Entry {
    uint32_t node, mask;
  };
  Entry stack[128];
  int sp = 0;
  double t = 0;
  const uint32_t root = hits(nodes_[0].Bounds(), active, &t);
  if (root) stack[sp++] = {0, root};
  while (sp > 0) {
    const Entry e = stack[--sp];
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (uint32_t i = 0; i < n.count; ++i) visit(order_[n.first + i], e.mask);
      continue;
    }
    const uint32_t left = e.node + 1, right = n.first;
    double tl = 0, tr = 0;
    const uint32_t ml = hits(nodes_[left].Bounds(), e.mask, &tl);
    const uint32_t mr = hits(nodes_[right].Bounds(), e.mask, &tr);
    // Push the far child first so the near one is visited first.
    const bool leftFirst = !mr || (ml && tl <= tr);
    const Entry near = leftFirst ? Entry{left, ml} : Entry{right, mr};
    const Entry far = leftFirst ? Entry{right, mr} : Entry{left, ml};
    if (far.mask) stack[sp++] = far;
    if (near.mask) stack[sp++] = near;
  }
}

}  // namespace csgrt
