#include "csg/bvh.h"

#include <algorithm>
#include <numeric>

namespace csgrt {

Bvh::Bvh(const std::vector<Bounds3>& items, int maxLeafSize) {
  std::vector<uint32_t> idx;
  std::vector<Vec3> centroids(items.size());
  for (uint32_t i = 0; i < items.size(); ++i) {
    if (items[i].Empty()) continue;  // an empty item can never be hit
    if (!items[i].IsFinite()) {
      unbounded_.push_back(i);
      continue;
    }
    idx.push_back(i);
    centroids[i] = items[i].Center();
    root_.Extend(items[i]);
  }
  if (!unbounded_.empty()) root_ = Bounds3::Infinite();
  if (idx.empty()) return;
  nodes_.reserve(2 * idx.size());
  Build(idx, centroids, items, 0, static_cast<uint32_t>(idx.size()), std::max(1, maxLeafSize));
  order_ = std::move(idx);
}

// Median split on the longest axis of the centroids: O(n log n), depth O(log n) (so the fixed
// traversal stack of 128 entries cannot overflow), and good enough for CSG children, which are
// few or evenly spread.
uint32_t Bvh::Build(std::vector<uint32_t>& idx, std::vector<Vec3>& centroids,
                    const std::vector<Bounds3>& items, uint32_t begin, uint32_t end, int maxLeaf) {
  const uint32_t me = static_cast<uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Bounds3 b, cb;
  for (uint32_t i = begin; i < end; ++i) {
    b.Extend(items[idx[i]]);
    cb.Extend(centroids[idx[i]]);
  }
  nodes_[me].bounds = b;
  if (end - begin <= static_cast<uint32_t>(maxLeaf)) {
    nodes_[me].first = begin;
    nodes_[me].count = end - begin;
    return me;
  }
  int axis = 0;
  const Vec3 ext = cb.Diagonal();
  if (ext.y() > ext[axis]) axis = 1;
  if (ext.z() > ext[axis]) axis = 2;
  const uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(idx.begin() + begin, idx.begin() + mid, idx.begin() + end,
                   [&](uint32_t x, uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  nodes_[me].axis = static_cast<uint8_t>(axis);
  Build(idx, centroids, items, begin, mid, maxLeaf);
  const uint32_t right = Build(idx, centroids, items, mid, end, maxLeaf);
  nodes_[me].first = right;
  nodes_[me].count = 0;
  return me;
}

size_t Bvh::Query(const Ray& r, TRange range, std::vector<uint32_t>& out) const {
  size_t tested = 0;
  TRange rr = range;
  Traverse(r, &rr, [&](uint32_t i, double) {
    out.push_back(i);
    ++tested;
    return true;
  });
  return tested;
}

}  // namespace csgrt
