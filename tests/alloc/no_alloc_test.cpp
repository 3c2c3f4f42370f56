// No heap allocation per ray: a counting global operator new, and CsgTree::Spans over many rays
// after one warm-up pass. This binary replaces the global allocator, so it is its own suite.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace csgrt {
namespace {

// A 2-unit cube minus n seeded random spheres, with a union of spheres inside an intersection,
// so every operator and the BVH paths are exercised.
NodePtr CubeMinusSpheres(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-1, 1), rad(0.05, 0.2);
  std::vector<NodePtr> kids;
  kids.push_back(
      MakeIntersection(Nodes(MakePrimitive(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1))),
                             MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 0), 1.35)))));
  for (int i = 0; i < n; ++i)
    kids.push_back(
        MakePrimitive(std::make_shared<Sphere>(Vec3(pos(rng), pos(rng), pos(rng)), rad(rng))));
  std::vector<NodePtr> blobs;
  for (int i = 0; i < 20; ++i)
    blobs.push_back(MakePrimitive(std::make_shared<Sphere>(Vec3(pos(rng), 1.2, pos(rng)), 0.3)));
  return MakeUnion(Nodes(MakeDifference(std::move(kids)), MakeUnion(std::move(blobs))));
}

TEST(NoAllocation, SpansPerRayAfterWarmUp) {
  for (int n : {3, 300, 3000}) {
    NodePtr root = CubeMinusSpheres(n, 42);
    CsgTree tree(*root);
    EvalScratch scratch;
    SpanList out;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    std::vector<Ray> rays;
    for (int i = 0; i < 20000; ++i)
      rays.push_back(Ray{Vec3(u(rng), u(rng), -4), Vec3(u(rng) * 0.1, u(rng) * 0.1, 1)});
    for (const Ray& r : rays) tree.Spans(r, TRange{0, kInf}, out, scratch);  // warm-up
    const long before = g_allocations.load();
    size_t spans = 0;
    for (const Ray& r : rays) {
      tree.Spans(r, TRange{0, kInf}, out, scratch);
      spans += out.size();
    }
    const long allocations = g_allocations.load() - before;
    EXPECT_EQ(allocations, 0) << n << " spheres, " << rays.size() << " rays";
    EXPECT_GT(spans, 0u);
  }
}

TEST(NoAllocation, FirstHitAndOccludedPerRayAfterWarmUp) {
  for (int n : {3, 300, 3000}) {
    NodePtr root = CubeMinusSpheres(n, 43);
    CsgTree tree(*root);
    EvalScratch scratch;
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    std::vector<Ray> rays;
    for (int i = 0; i < 20000; ++i)
      rays.push_back(Ray{Vec3(u(rng), u(rng), -4), Vec3(u(rng) * 0.1, u(rng) * 0.1, 1)});
    const Vec3 light(3, 5, -4);
    auto trace = [&] {
      size_t blocked = 0;
      for (const Ray& r : rays) {
        Boundary b;
        if (!tree.FirstHit(r, TRange{0, kInf}, &b, scratch)) continue;
        const Vec3 p = r.At(b.t);
        blocked += tree.Occluded(Ray{p, light - p}, 1, b.leaf, scratch);
      }
      return blocked;
    };
    trace();  // warm-up
    const long before = g_allocations.load();
    const size_t blocked = trace();
    EXPECT_EQ(g_allocations.load() - before, 0) << n << " spheres";
    EXPECT_GT(blocked, 0u);
  }
}

}  // namespace
}  // namespace csgrt
