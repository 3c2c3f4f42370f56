// The CSG tree on the whole-render benchmark's shapes: full Spans against FirstHit for primary
// rays, and Occluded for the shadow rays of the hits, through a 1920x1080 pinhole camera (rays
// sampled on a coarser grid so an iteration is short; the counters are per ray).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/sphere.h"

namespace csgrt {
namespace {

NodePtr Prim(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }

NodePtr Classic() {
  return MakeDifference(Nodes(
      MakeIntersection(Nodes(Prim(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1))),
                             Prim(std::make_shared<Sphere>(Vec3(0, 0, 0), 1.35)))),
      MakeUnion(Nodes(Prim(std::make_shared<Cylinder>(Vec3(-2, 0, 0), Vec3(2, 0, 0), 0.55)),
                      Prim(std::make_shared<Cylinder>(Vec3(0, -2, 0), Vec3(0, 2, 0), 0.55)),
                      Prim(std::make_shared<Cylinder>(Vec3(0, 0, -2), Vec3(0, 0, 2), 0.55))))));
}

// As tests/bench/gen_scenes.py: centres uniform in the cube, radii in [0.05, 0.2] for 300,
// scaled by (300 / n)^(1/3) for n spheres (the same volume removed, in finer grain).
NodePtr CubeMinusSpheres(int n) {
  std::mt19937_64 rng(n);
  const double k = std::cbrt(300.0 / n);
  std::uniform_real_distribution<double> pos(-1, 1), rad(0.05 * k, 0.2 * k);
  std::vector<NodePtr> spheres;
  for (int i = 0; i < n; ++i)
    spheres.push_back(Prim(std::make_shared<Sphere>(Vec3(pos(rng), pos(rng), pos(rng)), rad(rng))));
  return MakeDifference(Nodes(Prim(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1))),
                              MakeUnion(std::move(spheres))));
}

NodePtr UnionOfSpheres(int n) {
  std::mt19937_64 rng(n);
  std::uniform_real_distribution<double> pos(-1.6, 1.6), rad(0.03, 0.12);
  std::vector<NodePtr> spheres;
  for (int i = 0; i < n; ++i)
    spheres.push_back(Prim(std::make_shared<Sphere>(Vec3(pos(rng), pos(rng), pos(rng)), rad(rng))));
  return MakeUnion(std::move(spheres));
}

struct View {
  Vec3 eye, forward, right, up;
  double halfW, halfH;
  Ray Primary(double px, double py) const {
    const double sx = (2 * px / 1920 - 1) * halfW, sy = (1 - 2 * py / 1080) * halfH;
    return Ray{eye, (forward + sx * right + sy * up).normalized()};
  }
};

View MakeView(const Vec3& eye) {
  View v;
  v.eye = eye;
  v.forward = (-eye).normalized();
  v.right = v.forward.cross(Vec3(0, 1, 0)).normalized();
  v.up = v.right.cross(v.forward);
  v.halfH = std::tan(0.5 * 35 * kPi / 180);
  v.halfW = v.halfH * 1920 / 1080;
  return v;
}

// The primary rays of every 8th pixel in x and y of a 1920x1080 image.
std::vector<Ray> PrimaryRays(const View& v) {
  std::vector<Ray> rays;
  for (int y = 0; y < 1080; y += 8)
    for (int x = 0; x < 1920; x += 8) rays.push_back(v.Primary(x + 0.5, y + 0.5));
  return rays;
}

enum class Query { kSpans, kFirstHit, kFirstHitAndShadow };

void RunTree(benchmark::State& state, NodePtr root, const Vec3& eye, Query q) {
  const CsgTree tree(*root);
  const std::vector<Ray> rays = PrimaryRays(MakeView(eye));
  const Vec3 light(5, 8, 6);
  EvalScratch s;
  SpanList l;
  uint64_t hits = 0, blocked = 0;
  for (auto _ : state) {
    for (const Ray& r : rays) {
      if (q == Query::kSpans) {
        tree.Spans(r, TRange{0, kInf}, l, s);
        hits += !l.empty();
        continue;
      }
      Boundary b;
      if (!tree.FirstHit(r, TRange{0, kInf}, &b, s)) continue;
      ++hits;
      if (q == Query::kFirstHitAndShadow) {
        const Vec3 p = r.At(b.t);
        blocked += tree.Occluded(Ray{p, light - p}, 1, b.leaf, s);
      }
    }
  }
  const double n = static_cast<double>(s.counters.rays);
  state.SetItemsProcessed(static_cast<int64_t>(s.counters.rays));
  state.counters["nodes/ray"] = s.counters.nodesVisited / n;
  state.counters["prims/ray"] = s.counters.primitiveTests / n;
  state.counters["merges/ray"] = s.counters.merges / n;
  state.counters["hit%"] = 100.0 * hits / (state.iterations() * rays.size());
  benchmark::DoNotOptimize(blocked);
}

const Vec3 kCubeEye(3.4, 2.6, 4.0);

void BM_TreeClassic(benchmark::State& s) {
  RunTree(s, Classic(), Vec3(3.6, 2.8, 4.4), static_cast<Query>(s.range(0)));
}
void BM_TreeCubeMinus300(benchmark::State& s) {
  RunTree(s, CubeMinusSpheres(300), kCubeEye, static_cast<Query>(s.range(0)));
}
void BM_TreeCubeMinus3000(benchmark::State& s) {
  RunTree(s, CubeMinusSpheres(3000), kCubeEye, static_cast<Query>(s.range(0)));
}
void BM_TreeUnion10000(benchmark::State& s) {
  RunTree(s, UnionOfSpheres(10000), 1.5 * kCubeEye, static_cast<Query>(s.range(0)));
}
// Arg: 0 full Spans, 1 FirstHit, 2 FirstHit and a shadow ray per hit.
BENCHMARK(BM_TreeClassic)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeCubeMinus300)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeCubeMinus3000)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeUnion10000)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace csgrt
