#include "csg/base/bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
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
  Build(idx, centroids, items, 0, static_cast<uint32_t>(idx.size()), std::max(1, maxLeafSize), 0);
  order_ = std::move(idx);
}

namespace {

// The float nearest x on the side of dir (a box's low side rounds down, its high side up).
float RoundOutwards(double x, float dir) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (x > kMax) return dir > 0 ? std::numeric_limits<float>::infinity() : static_cast<float>(kMax);
  if (x < -kMax)
    return dir < 0 ? -std::numeric_limits<float>::infinity() : static_cast<float>(-kMax);
  const float f = static_cast<float>(x);
  if (dir < 0 ? static_cast<double>(f) > x : static_cast<double>(f) < x)
    return std::nextafter(f, dir);
  return f;
}

}  // namespace

void Bvh::Node::SetBounds(const Bounds3& b) {
  constexpr float kInfF = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 3; ++k) {
    lo[k] = RoundOutwards(b.lo[k], -kInfF);
    hi[k] = RoundOutwards(b.hi[k], kInfF);
  }
}

namespace {

// Centroids are sorted into this many bins per axis to price the splits (as in pbrt and Embree's
// builders: near the full sweep's quality at O(n) per level).
constexpr int kSahBins = 16;
// Below this depth the tree splits by the median instead, whose depth is log2 of the item
// count: together they stay within Traverse's fixed stack of 128 entries.
constexpr uint32_t kMaxSahDepth = 64;

// Half the surface area: the relative chance that a ray crossing the parent crosses b.
double HalfArea(const Bounds3& b) {
  if (b.Empty()) return 0;
  const Vec3 d = b.Diagonal();
  return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
}

int BinOf(double c, double lo, double extent) {
  const int k = static_cast<int>(kSahBins * ((c - lo) / extent));
  return std::clamp(k, 0, kSahBins - 1);
}

}  // namespace

// Splits by the surface area heuristic: the cut between bins that minimizes the expected number
// of children a ray crossing the node must test, A(left) n(left) + A(right) n(right). Returns
// the partition point of idx[begin, end), or begin when no cut separates the centroids.
uint32_t Bvh::SahSplit(std::vector<uint32_t>& idx, const std::vector<Vec3>& centroids,
                       const std::vector<Bounds3>& items, uint32_t begin, uint32_t end,
                       const Bounds3& centroidBounds) {
  struct Bin {
    Bounds3 box;
    uint32_t count = 0;
  };
  int bestAxis = -1, bestCut = 0;
  double bestCost = kInf;
  for (int axis = 0; axis < 3; ++axis) {
    const double lo = centroidBounds.lo[axis], extent = centroidBounds.Diagonal()[axis];
    if (!(extent > 0) || !std::isfinite(extent)) continue;
    Bin bins[kSahBins];
    for (uint32_t i = begin; i < end; ++i) {
      Bin& bin = bins[BinOf(centroids[idx[i]][axis], lo, extent)];
      bin.box.Extend(items[idx[i]]);
      ++bin.count;
    }
    // rightCost[k]: the cost of bins k .. last, for the cut before bin k.
    double rightCost[kSahBins];
    Bounds3 box;
    uint32_t count = 0;
    for (int k = kSahBins - 1; k > 0; --k) {
      box.Extend(bins[k].box);
      count += bins[k].count;
      rightCost[k] = HalfArea(box) * count;
    }
    box = Bounds3();
    count = 0;
    for (int k = 1; k < kSahBins; ++k) {
      box.Extend(bins[k - 1].box);
      count += bins[k - 1].count;
      if (count == 0 || count == end - begin) continue;
      const double cost = HalfArea(box) * count + rightCost[k];
      if (cost < bestCost) {  // false for NaN (boxes too large for their area to be finite)
        bestCost = cost;
        bestAxis = axis;
        bestCut = k;
      }
    }
  }
  if (bestAxis < 0) return begin;
  const double lo = centroidBounds.lo[bestAxis], extent = centroidBounds.Diagonal()[bestAxis];
  const auto mid = std::partition(idx.begin() + begin, idx.begin() + end, [&](uint32_t i) {
    return BinOf(centroids[i][bestAxis], lo, extent) < bestCut;
  });
  return static_cast<uint32_t>(mid - idx.begin());
}

uint32_t Bvh::Build(std::vector<uint32_t>& idx, std::vector<Vec3>& centroids,
                    const std::vector<Bounds3>& items, uint32_t begin, uint32_t end, int maxLeaf,
                    uint32_t depth) {
  const uint32_t me = static_cast<uint32_t>(nodes_.size());
  nodes_.emplace_back();
  depth_ = std::max<size_t>(depth_, depth + 1);
  Bounds3 b, cb;
  for (uint32_t i = begin; i < end; ++i) {
    b.Extend(items[idx[i]]);
    cb.Extend(centroids[idx[i]]);
  }
  nodes_[me].SetBounds(b);
  if (end - begin <= static_cast<uint32_t>(maxLeaf)) {
    nodes_[me].first = begin;
    nodes_[me].count = end - begin;
    return me;
  }
  uint32_t mid = depth < kMaxSahDepth ? SahSplit(idx, centroids, items, begin, end, cb) : begin;
  if (mid == begin || mid == end) {
    // Median split on the longest axis of the centroids (also when they all coincide).
    int axis = 0;
    const Vec3 ext = cb.Diagonal();
    if (ext.y() > ext[axis]) axis = 1;
    if (ext.z() > ext[axis]) axis = 2;
    mid = begin + (end - begin) / 2;
    std::nth_element(
        idx.begin() + begin, idx.begin() + mid, idx.begin() + end,
        [&](uint32_t x, uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  }
  Build(idx, centroids, items, begin, mid, maxLeaf, depth + 1);
  const uint32_t right = Build(idx, centroids, items, mid, end, maxLeaf, depth + 1);
  nodes_[me].first = right;
  nodes_[me].count = 0;
  return me;
}

size_t Bvh::Query(const Ray& r, TRange range, std::vector<uint32_t>& out) const {
  const size_t first = out.size();
  TRange rr = range;
  Traverse(r, &rr, [&](uint32_t i, double) {
    out.push_back(i);
    return true;
  });
  // Traversal order depends on where the range starts (boxes are ordered by their clipped
  // entry); index order does not, so the CSG tie rules see the same order in every window.
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  return out.size() - first;
}

}  // namespace csgrt
