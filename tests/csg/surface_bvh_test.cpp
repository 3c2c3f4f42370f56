// The surfaces' BVH (CsgTree::SurfaceHit, CsgTree::SurfaceOccluded) against the loop over every
// surface leaf it replaces: on many triangles mixed with solids, some transformed, some sharing
// planes and edges so that ties happen, and thousands of random rays, the same nearest hit (t,
// leaf, face) and the same occlusion answer.
#include <gtest/gtest.h>

#include <atomic>
#include <random>

#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/sphere.h"
#include "primitives/triangle.h"

namespace csgrt {
namespace {

// The loop the BVH replaces: every surface leaf in leaf order, the range narrowed to each hit
// (a later leaf must be strictly nearer).
bool BruteSurfaceHit(const CsgTree& tree, const Ray& r, TRange range, double* t, uint32_t* leaf,
                     uint32_t* face) {
  bool hit = false;
  const auto& leaves = tree.Leaves();
  for (uint32_t id = 0; id < leaves.size(); ++id) {
    const CompiledLeaf& l = leaves[id];
    if (l.primitive->IsSolid()) continue;
    if (!l.worldBounds.IntersectP(r, range, nullptr, nullptr)) continue;
    double th;
    uint32_t f;
    if (l.primitive->Hit(l.identity ? r : l.objectFromWorld.Apply(r), range, &th, &f)) {
      range.max = th;
      *t = th, *leaf = id, *face = f;
      hit = true;
    }
  }
  return hit;
}

bool BruteSurfaceOccluded(const CsgTree& tree, const Ray& r, double tLight, uint32_t ownLeaf) {
  const auto& leaves = tree.Leaves();
  const TRange range{0, tLight};
  for (uint32_t id = 0; id < leaves.size(); ++id) {
    const CompiledLeaf& l = leaves[id];
    if (l.primitive->IsSolid() || id == ownLeaf) continue;
    if (!l.worldBounds.IntersectP(r, range, nullptr, nullptr)) continue;
    double th;
    uint32_t f;
    if (l.primitive->Hit(l.identity ? r : l.objectFromWorld.Apply(r), range, &th, &f) && th > 0 &&
        th < tLight)
      return true;
  }
  return false;
}

// Triangles on a coarse grid (shared planes, edges and vertices, duplicates: exact ties), some
// under a transform, among spheres and boxes.
NodePtr MixedScene(uint64_t seed, int triangles) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> grid(-8, 8);
  std::uniform_int_distribution<int> pick(0, 9);
  auto point = [&]() -> Vec3 {
    const double x = grid(rng), y = grid(rng), z = grid(rng);
    return 0.5 * Vec3(x, y, z);
  };
  std::vector<NodePtr> kids;
  for (int i = 0; i < triangles; ++i) {
    Vec3 a = point(), b = point(), c = point();
    if ((b - a).cross(c - a).norm() == 0) continue;  // the constructor rejects zero area
    NodePtr n = MakePrimitive(std::make_shared<Triangle>(a, b, c));
    if (pick(rng) == 0)
      n = Transformed(std::move(n), Transform::Rotate(Vec3(1, 2, 3), 30.0 * pick(rng)) *
                                        Transform::Scale(Vec3(1, 0.5, 2)));
    if (pick(rng) < 2)  // now and then the same triangle twice: an exact tie in t
      kids.push_back(MakePrimitive(std::make_shared<Triangle>(a, b, c)));
    kids.push_back(std::move(n));
    if (pick(rng) == 0) kids.push_back(MakePrimitive(std::make_shared<Sphere>(point(), 0.7)));
    if (pick(rng) == 0) {
      const Vec3 p = point();
      kids.push_back(MakePrimitive(std::make_shared<Box>(p, p + Vec3(1, 0.5, 1))));
    }
  }
  return MakeUnion(std::move(kids));
}

TEST(SurfaceBvh, SameNearestHitAndOcclusionAsTheLoop) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const NodePtr root = MixedScene(seed, 600);
    const CsgTree tree(*root);
    ASSERT_GT(tree.Stats().surfaces, 500u);
    std::mt19937_64 rng(seed * 77);
    std::uniform_real_distribution<double> u(-6, 6);
    std::uniform_int_distribution<int> grid(-8, 8);
    size_t hits = 0, ties = 0, blocked = 0;
    for (int k = 0; k < 4000; ++k) {
      // Origins and directions on the grid now and then: rays along shared planes and edges.
      Ray r;
      if (k % 4 == 0) {
        r = Ray{Vec3(grid(rng), grid(rng), grid(rng)) * 0.5, Vec3(grid(rng), grid(rng), grid(rng))};
      } else {
        const double ox = u(rng), oy = u(rng), oz = u(rng);
        const double dx = u(rng), dy = u(rng), dz = u(rng);
        r = Ray{Vec3(ox, oy, oz), Vec3(dx, dy, dz)};
      }
      if (!r.IsValid()) continue;
      const TRange range{k % 3 == 0 ? -kInf : 0, k % 5 == 0 ? 1.5 : kInf};
      double t = -1, bt = -1;
      uint32_t leaf = 0, face = 0, bl = 0, bf = 0;
      const bool got = tree.SurfaceHit(r, range, &t, &leaf, &face);
      const bool want = BruteSurfaceHit(tree, r, range, &bt, &bl, &bf);
      ASSERT_EQ(got, want) << "seed " << seed << " ray " << k;
      if (want) {
        ++hits;
        EXPECT_EQ(t, bt) << "seed " << seed << " ray " << k;
        EXPECT_EQ(leaf, bl) << "seed " << seed << " ray " << k;
        EXPECT_EQ(face, bf);
        // Another surface at the same t (a duplicate): the loop keeps the first in leaf order.
        for (uint32_t id = bl + 1; id < tree.Leaves().size(); ++id) {
          const CompiledLeaf& l = tree.Leaves()[id];
          double t2;
          uint32_t f2;
          if (!l.primitive->IsSolid() &&
              l.primitive->Hit(l.identity ? r : l.objectFromWorld.Apply(r),
                               TRange{range.min, std::nextafter(bt, kInf)}, &t2, &f2) &&
              t2 == bt) {
            ++ties;
            break;
          }
        }
      }
      // The shadow query, from the hit (own leaf skipped) or from the origin.
      const uint32_t own = want ? bl : kNoLeaf;
      const double sx = u(rng), sy = u(rng), sz = u(rng);
      const Ray shadow = want ? Ray{r.At(bt), Vec3(sx, sy, sz)} : r;
      const double tLight = k % 2 ? 1.0 : kInf;
      if (!shadow.IsValid()) continue;
      Boundary blocker;
      const bool occ = tree.SurfaceOccluded(shadow, tLight, own, &blocker);
      ASSERT_EQ(occ, BruteSurfaceOccluded(tree, shadow, tLight, own))
          << "seed " << seed << " ray " << k;
      if (occ) {
        ++blocked;
        // The blocker it names really blocks.
        EXPECT_NE(blocker.leaf, own);
        EXPECT_GT(blocker.t, 0);
        EXPECT_LT(blocker.t, tLight);
        EXPECT_FALSE(tree.Leaves()[blocker.leaf].primitive->IsSolid());
      }
    }
    // The checks saw every case: hits, ties between duplicates, blocked and lit shadow rays.
    EXPECT_GT(hits, 1000u);
    EXPECT_GT(ties, 0u);
    EXPECT_GT(blocked, 500u);
  }
}

// A surface that counts the Hit calls made on it.
class CountingTriangle final : public Primitive {
 public:
  CountingTriangle(const Vec3& a, const Vec3& b, const Vec3& c, std::atomic<int>* calls)
      : tri_(a, b, c), calls_(calls) {}
  const char* Name() const override { return "triangle"; }
  Bounds3 Bounds() const override { return tri_.Bounds(); }
  void Spans(const Ray&, TRange, uint32_t, SpanList& out) const override { out.clear(); }
  bool Contains(const Vec3&) const override { return false; }
  Vec3 Normal(const Vec3& p, uint32_t f) const override { return tri_.Normal(p, f); }
  bool IsSolid() const override { return false; }
  bool Hit(const Ray& r, TRange range, double* t, uint32_t* face) const override {
    ++*calls_;
    return tri_.Hit(r, range, t, face);
  }
  std::string ToString() const override { return tri_.ToString(); }

 private:
  Triangle tri_;
  std::atomic<int>* calls_;
};

// An open height field of 2 * 100 * 100 triangles: a ray meets a handful of them, not all.
TEST(SurfaceBvh, ARayTestsFewOfManySurfaces) {
  std::atomic<int> calls{0};
  std::vector<NodePtr> kids;
  const int n = 100;
  auto z = [](int i, int j) { return 0.1 * std::sin(0.3 * i) * std::cos(0.2 * j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 a(i, j, z(i, j)), b(i + 1, j, z(i + 1, j)), c(i + 1, j + 1, z(i + 1, j + 1)),
          d(i, j + 1, z(i, j + 1));
      kids.push_back(MakePrimitive(std::make_shared<CountingTriangle>(a, b, c, &calls)));
      kids.push_back(MakePrimitive(std::make_shared<CountingTriangle>(a, c, d, &calls)));
    }
  const NodePtr root = MakeUnion(std::move(kids));
  const CsgTree tree(*root);
  ASSERT_EQ(tree.Stats().surfaces, size_t(2 * n * n));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(1, n - 1);
  const int rays = 1000;
  int found = 0;
  for (int k = 0; k < rays; ++k) {
    const double x = u(rng), y = u(rng), sx = u(rng), sy = u(rng);
    const Ray r{Vec3(x, y, 10), Vec3(0.05, -0.03, -1)};
    double t;
    uint32_t leaf, face;
    found += tree.SurfaceHit(r, TRange{0, kInf}, &t, &leaf, &face);
    Boundary b;
    EXPECT_FALSE(tree.SurfaceOccluded(Ray{Vec3(sx, sy, 1), Vec3(0, 0, 1)}, kInf, 0, &b));
  }
  EXPECT_EQ(found, rays);
  // A loop would make 2 * 20000 calls per ray pair; the BVH a few.
  EXPECT_LT(calls.load(), 40 * rays) << calls.load() / rays << " Hit calls per ray";
}

}  // namespace
}  // namespace csgrt
