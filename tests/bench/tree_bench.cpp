// The CSG tree on the whole-render benchmark's shapes and on each operator alone: full Spans
// against FirstHit for primary rays, and Occluded for the shadow rays of the hits, through a
// 1920x1080 pinhole camera (rays sampled on a coarser grid so an iteration is short; the
// counters are per ray); the same queries on packets of 16 rays (csg/packet) once per Highway
// target this CPU runs.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "csg/packet/packet_tracer.h"
#include "csg/tree.h"
#include "hwy/highway.h"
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

// Each operator alone on two overlapping spheres (the union, the lens, the bitten ball).
NodePtr TwoSpheres(NodeKind op) {
  return MakeOperator(op, Nodes(Prim(std::make_shared<Sphere>(Vec3(-0.3, 0, 0), 1)),
                                Prim(std::make_shared<Sphere>(Vec3(0.4, 0.1, 0), 0.8))));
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

const Vec3 kLight(5, 8, 6);

enum class Query { kSpans, kFirstHit, kFirstHitAndShadow };

void RunTree(benchmark::State& state, NodePtr root, const Vec3& eye, Query q) {
  const CsgTree tree(*root);
  const std::vector<Ray> rays = PrimaryRays(MakeView(eye));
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
        blocked += tree.Occluded(Ray{p, kLight - p}, 1, b.leaf, s);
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

// FirstHit and a shadow ray per hit, 16 rays at a time: BM_PacketTree/<shape>/<target>, items =
// rays (primary and shadow), comparable with BM_Tree<shape>/2 and BM_Operator<op>/2.
void RunPacketTree(benchmark::State& state, int64_t target, const NodePtr& root, const Vec3& eye) {
  hwy::SetSupportedTargetsForTest(target);
  const CsgTree tree(*root);
  const PacketTracer packets(tree);
  const std::vector<Ray> rays = PrimaryRays(MakeView(eye));
  std::vector<simd::RayPacket> primary(rays.size() / kPacketLanes);
  for (size_t i = 0; i < primary.size() * kPacketLanes; ++i)
    primary[i / kPacketLanes].Add(rays[i], TRange{0, kInf});
  EvalScratch s;
  PacketScratch ps;
  uint64_t hits = 0, blocked = 0;
  for (auto _ : state) {
    for (const simd::RayPacket& p : primary) {
      Boundary b[kPacketLanes];
      const uint32_t found = packets.FirstHit(p, (1u << p.count) - 1, b, s, ps);
      simd::RayPacket shadows;
      uint32_t own[kPacketLanes] = {};
      for (size_t i = 0; i < p.count; ++i) {
        const Vec3 q = found >> i & 1 ? p.RayAt(i).At(b[i].t) : p.RayAt(i).o;
        own[i] = found >> i & 1 ? b[i].leaf : kNoLeaf;
        shadows.Add(Ray{q, kLight - q}, TRange{0, 1});
      }
      hits += static_cast<uint64_t>(__builtin_popcount(found));
      blocked +=
          static_cast<uint64_t>(__builtin_popcount(packets.Occluded(shadows, found, own, s, ps)));
    }
  }
  state.SetLabel(simd::DispatchedTargetName());
  hwy::SetSupportedTargetsForTest(0);
  const double n = static_cast<double>(s.counters.rays);
  state.SetItemsProcessed(static_cast<int64_t>(s.counters.rays));
  state.counters["nodes/ray"] = s.counters.nodesVisited / n;
  state.counters["prims/ray"] = s.counters.primitiveTests / n;
  state.counters["hit%"] = 100.0 * hits / (state.iterations() * primary.size() * kPacketLanes);
  benchmark::DoNotOptimize(blocked);
}

const bool kPacketTreeBenchmarks = [] {
  struct Shape {
    const char* name;
    NodePtr (*make)();
    Vec3 eye;
  };
  static const Shape shapes[] = {
      {"classic", [] { return Classic(); }, Vec3(3.6, 2.8, 4.4)},
      {"cube_minus_300", [] { return CubeMinusSpheres(300); }, kCubeEye},
      {"union_10000", [] { return UnionOfSpheres(10000); }, 1.5 * kCubeEye},
      {"union", [] { return TwoSpheres(NodeKind::kUnion); }, kCubeEye},
      {"intersection", [] { return TwoSpheres(NodeKind::kIntersection); }, kCubeEye},
      {"difference", [] { return TwoSpheres(NodeKind::kDifference); }, kCubeEye},
  };
  for (const Shape& shape : shapes)
    for (int64_t target : hwy::SupportedAndGeneratedTargets())
      benchmark::RegisterBenchmark(
          ("BM_PacketTree/" + std::string(shape.name) + "/" + hwy::TargetName(target)).c_str(),
          [&shape, target](benchmark::State& st) {
            RunPacketTree(st, target, shape.make(), shape.eye);
          })
          ->Unit(benchmark::kMillisecond);
  return true;
}();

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
void BM_OperatorUnion(benchmark::State& s) {
  RunTree(s, TwoSpheres(NodeKind::kUnion), kCubeEye, static_cast<Query>(s.range(0)));
}
void BM_OperatorIntersection(benchmark::State& s) {
  RunTree(s, TwoSpheres(NodeKind::kIntersection), kCubeEye, static_cast<Query>(s.range(0)));
}
void BM_OperatorDifference(benchmark::State& s) {
  RunTree(s, TwoSpheres(NodeKind::kDifference), kCubeEye, static_cast<Query>(s.range(0)));
}
// Arg: 0 full Spans, 1 FirstHit, 2 FirstHit and a shadow ray per hit.
BENCHMARK(BM_TreeClassic)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeCubeMinus300)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeCubeMinus3000)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TreeUnion10000)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OperatorUnion)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OperatorIntersection)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OperatorDifference)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace csgrt
