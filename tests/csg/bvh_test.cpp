// The BVH reports every item whose box a ray touches (and, as leaves are tested by their own
// box, maybe a leaf-mate that it misses), once, whatever the split heuristic made of them: checked
// against testing every box, on spreads that stress the surface area heuristic (overlapping rods,
// coincident boxes, sizes spanning many orders of magnitude).
#include "csg/base/bvh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

namespace csgrt {
namespace {

std::vector<Bounds3> RandomBoxes(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> pos(-1, 1), size(0.01, 0.3);
  std::vector<Bounds3> b;
  for (int i = 0; i < n; ++i) {
    const Vec3 c(pos(rng), pos(rng), pos(rng));
    const Vec3 h(size(rng), size(rng), size(rng));
    b.emplace_back(c - h, c + h);
  }
  return b;
}

// Long rods along each axis through a grid, as a Menger sponge's cuts: every rod overlaps many.
std::vector<Bounds3> Rods(int cells) {
  std::vector<Bounds3> b;
  const double cell = 2.0 / cells, half = cell / 6;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int axis = 0; axis < 3; ++axis) {
        Vec3 lo, hi;
        const int a = (axis + 1) % 3, c = (axis + 2) % 3;
        const double u = -1 + (i + 0.5) * cell, v = -1 + (j + 0.5) * cell;
        lo[axis] = -1.1;
        hi[axis] = 1.1;
        lo[a] = u - half;
        hi[a] = u + half;
        lo[c] = v - half;
        hi[c] = v + half;
        b.emplace_back(lo, hi);
      }
  return b;
}

// Boxes doubling in size and distance: centroids no bin split can balance.
std::vector<Bounds3> Geometric(int n) {
  std::vector<Bounds3> b;
  for (int i = 0; i < n; ++i) {
    const double s = std::ldexp(1.0, i - n / 2);
    b.emplace_back(Vec3(s, -s, -s), Vec3(2 * s, s, s));
  }
  return b;
}

std::set<uint32_t> BruteForce(const std::vector<Bounds3>& items, const Ray& r, TRange range) {
  std::set<uint32_t> hit;
  for (uint32_t i = 0; i < items.size(); ++i)
    if (!items[i].Empty() && items[i].IntersectP(r, range, nullptr, nullptr)) hit.insert(i);
  return hit;
}

Ray RandomRay(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g;
  const Vec3 o(spread * u(rng), spread * u(rng), spread * u(rng));
  Vec3 d(g(rng), g(rng), g(rng));
  // Now and then along an axis: zero components take the slab test's special path.
  if (rng() % 4 == 0) d = Vec3::Unit(static_cast<int>(rng() % 3)) * (rng() % 2 ? 1 : -1);
  return Ray{o, d.normalized()};
}

void ExpectQueriesComplete(const std::vector<Bounds3>& items, double spread, uint64_t seed) {
  const Bvh bvh(items);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<uint32_t> out;
  for (int k = 0; k < 2000; ++k) {
    const Ray r = RandomRay(rng, spread);
    const TRange range = k % 3 == 0 ? TRange{0, kInf} : TRange{spread * u(rng), 4 * spread};
    out.clear();
    bvh.Query(r, range, out);
    const std::set<uint32_t> got(out.begin(), out.end());
    ASSERT_EQ(got.size(), out.size()) << "an item reported twice";
    for (uint32_t i : BruteForce(items, r, range))
      ASSERT_TRUE(got.count(i)) << "ray " << k << " touches item " << i << ", not reported";
  }
}

TEST(Bvh, QueryIsCompleteOnScatteredBoxes) {
  std::mt19937_64 rng(1);
  ExpectQueriesComplete(RandomBoxes(rng, 1000), 2, 11);
}

TEST(Bvh, QueryIsCompleteOnOverlappingRods) { ExpectQueriesComplete(Rods(9), 2, 12); }

TEST(Bvh, QueryIsCompleteOnCoincidentBoxes) {
  const std::vector<Bounds3> same(300, Bounds3(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
  ExpectQueriesComplete(same, 2, 13);
}

TEST(Bvh, FloatNodesKeepRaysInTheFacePlanesOfTheirItems) {
  // The nodes hold their boxes in floats, rounded outwards: items at coordinates no float
  // holds (tenths, 1e-9 apart), far beyond the float range, and rays running exactly in their
  // faces' planes, which the items' own boxes (in doubles) still touch.
  std::vector<Bounds3> items;
  for (int k = 0; k < 64; ++k) {
    const double x = 0.1 + k * 1e-9, y = -0.3 - k * 1e-9;
    items.emplace_back(Vec3(x, y, 0.7), Vec3(x + 1e-9, y + 0.1, 0.7 + 1e-9));
  }
  items.emplace_back(Vec3(1e39, -1, -1), Vec3(2e39, 1, 1));
  items.emplace_back(Vec3(-2e39, -1, -1), Vec3(-1e39, 1, 1));
  const Bvh bvh(items);
  std::vector<uint32_t> out;
  size_t checked = 0;
  for (uint32_t i = 0; i < items.size(); ++i) {
    const Bounds3& b = items[i];
    // Along x, in the planes y = lo, y = hi, z = lo and z = hi, from beyond the box.
    for (const double y : {b.lo.y(), b.hi.y()})
      for (const double z : {b.lo.z(), b.hi.z()}) {
        for (const double dir : {1.0, -1.0}) {
          const Ray r{Vec3(dir > 0 ? -4e39 : 4e39, y, z), Vec3(dir, 0, 0)};
          if (!b.IntersectP(r, TRange{0, kInf}, nullptr, nullptr)) continue;
          out.clear();
          bvh.Query(r, TRange{0, kInf}, out);
          ASSERT_TRUE(std::count(out.begin(), out.end(), i)) << "item " << i;
          ++checked;
        }
      }
  }
  EXPECT_GT(checked, 4 * items.size());
}

TEST(Bvh, GeometricSizesStayWithinTheTraversalStack) {
  const std::vector<Bounds3> items = Geometric(1000);
  const Bvh bvh(items);
  EXPECT_LE(bvh.Depth(), 64u + 12);  // 1000 levels deep without the median fallback
  ExpectQueriesComplete(items, 4, 14);
}

TEST(Bvh, UnboundedAndEmptyItems) {
  std::mt19937_64 rng(2);
  std::vector<Bounds3> items = RandomBoxes(rng, 50);
  items[7] = Bounds3::Infinite();
  items[9] = Bounds3();  // empty: never reported
  const Bvh bvh(items);
  std::vector<uint32_t> out;
  bvh.Query(Ray{Vec3(50, 50, 50), Vec3(1, 0, 0)}, TRange{0, kInf}, out);
  EXPECT_EQ(out, std::vector<uint32_t>{7});
  ExpectQueriesComplete(items, 2, 15);
}

// Traverse visits each touched item once, boxes entered nearer first along a chain of disjoint
// boxes (one per leaf, so the order is the tree's), and stops when the visitor says so.
TEST(Bvh, TraverseVisitsNearFirstAndStops) {
  std::vector<Bounds3> chain;
  for (int i = 0; i < 64; ++i) chain.emplace_back(Vec3(i, 0, 0), Vec3(i + 0.5, 1, 1));
  std::shuffle(chain.begin(), chain.end(), std::mt19937_64(3));
  const Bvh bvh(chain, 1);
  const Ray r{Vec3(-1, 0.5, 0.5), Vec3(1, 0, 0)};
  TRange range{0, kInf};
  std::vector<double> entries;
  bvh.Traverse(r, &range, [&](uint32_t i, double) {
    entries.push_back(chain[i].lo.x());
    return true;
  });
  ASSERT_EQ(entries.size(), 64u);
  EXPECT_TRUE(std::is_sorted(entries.begin(), entries.end()));
  int visited = 0;
  range = TRange{0, kInf};
  bvh.Traverse(r, &range, [&](uint32_t, double) { return ++visited < 5; });
  EXPECT_EQ(visited, 5);
}

// A padded traversal (what a mesh uses for its rounding bound) reports exactly the items whose
// boxes grown by pad the ray touches: the brute-force slab test on the grown boxes.
TEST(Bvh, PaddedTraverseSeesBoxesGrownByThePad) {
  std::mt19937_64 rng(4);
  const std::vector<Bounds3> items = RandomBoxes(rng, 400);
  const Bvh bvh(items, 4);
  std::uniform_real_distribution<double> u(-1, 1);
  size_t grownOnly = 0;
  for (int k = 0; k < 500; ++k) {
    const double ox = 5 * u(rng), oy = 5 * u(rng), oz = 5 * u(rng);
    const double tx = u(rng), ty = u(rng), tz = u(rng);
    const Ray r{Vec3(ox, oy, oz), Vec3(tx - ox, ty - oy, tz - oz)};  // towards the boxes
    const double pad = k % 2 ? 0.05 : 0.3;
    std::set<uint32_t> want, plain;
    for (uint32_t i = 0; i < items.size(); ++i) {
      const Vec3 g = Vec3::Constant(pad);
      if (Bounds3(items[i].lo - g, items[i].hi + g)
              .IntersectP(r, TRange{0, kInf}, nullptr, nullptr))
        want.insert(i);
      if (items[i].IntersectP(r, TRange{0, kInf}, nullptr, nullptr)) plain.insert(i);
    }
    std::set<uint32_t> got;
    TRange range{0, kInf};
    bvh.Traverse(
        r, &range,
        [&](uint32_t i, double) {
          EXPECT_TRUE(got.insert(i).second) << "item " << i << " visited twice";
          return true;
        },
        pad);
    // Every item the grown box test wants is visited (leaf-mates may come along too).
    for (uint32_t i : want) EXPECT_TRUE(got.count(i)) << "ray " << k << " missed item " << i;
    grownOnly += want.size() - plain.size();
  }
  EXPECT_GT(grownOnly, 100u);  // the pad mattered
}

}  // namespace
}  // namespace csgrt
