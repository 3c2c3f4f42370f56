// The packet queries against the scalar ones, lane by lane, bit for bit: FirstHit's boundary and
// Occluded's answer on random trees (every primitive, transforms, wide unions and differences
// with BVHs, groups, tall chains), random and camera-like rays, partial packets.
#include "csg/packet/packet_tracer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "csg/random_trees.h"
#include "csg/tree.h"

namespace csgrt {
namespace {

const Bounds3 kRegion(Vec3(-4, -4, -4), Vec3(4, 4, 4));

::testing::AssertionResult SameBoundary(const Boundary& a, const Boundary& b) {
  if (std::memcmp(&a.t, &b.t, sizeof a.t) == 0 && a.leaf == b.leaf && a.face == b.face &&
      a.flipped == b.flipped && a.coincident == b.coincident && a.sensitivity == b.sensitivity &&
      std::memcmp(&a.err, &b.err, sizeof a.err) == 0)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "packet t " << a.t << " leaf " << a.leaf << " face " << a.face << " flipped "
         << a.flipped << " err " << a.err << " vs scalar t " << b.t << " leaf " << b.leaf
         << " face " << b.face << " flipped " << b.flipped << " err " << b.err;
}

// Compares both queries on one packet; counts the lanes that hit and that were blocked.
struct Checker {
  explicit Checker(const CsgTree& t) : tree(t), packets(t) {}
  const CsgTree& tree;
  PacketTracer packets;
  EvalScratch packetScratch, scalarScratch;
  PacketScratch ps;
  size_t hits = 0, blocked = 0, lanes = 0;

  void Check(const simd::RayPacket& rays, uint32_t active, const std::string& where) {
    Boundary got[kPacketLanes];
    const uint32_t found = packets.FirstHit(rays, active, got, packetScratch, ps);
    ASSERT_EQ(found & ~active, 0u) << where;
    simd::RayPacket shadows;
    uint32_t own[kPacketLanes] = {};
    std::mt19937_64 rng(active);
    std::uniform_real_distribution<double> u(-1, 1);
    for (size_t i = 0; i < rays.count; ++i) {
      if (!(active >> i & 1)) {
        shadows.Add(rays.RayAt(i), TRange{0, 1});
        continue;
      }
      ++lanes;
      Boundary want;
      const bool hit = tree.FirstHit(rays.RayAt(i), rays.RangeAt(i), &want, scalarScratch);
      ASSERT_EQ(hit, (found >> i & 1) != 0) << where << " lane " << i;
      if (hit) {
        ++hits;
        ASSERT_TRUE(SameBoundary(got[i], want)) << where << " lane " << i;
      }
      // A shadow ray from the hit (or from the ray's origin, on a miss) to a light somewhere
      // around the region, or a directional one.
      const Ray r = rays.RayAt(i);
      const Vec3 p = hit ? r.At(want.t) : r.o;
      own[i] = hit ? want.leaf : kNoLeaf;
      const bool directional = u(rng) < -0.6;
      const Vec3 light(5 * u(rng), 5 * u(rng), 5 * u(rng));
      shadows.Add(Ray{p, directional ? Vec3(u(rng), u(rng), 1) : (light - p).eval()},
                  TRange{0, directional ? kInf : 1});
    }
    const uint32_t shadowed = packets.Occluded(shadows, active, own, packetScratch, ps);
    ASSERT_EQ(shadowed & ~active, 0u) << where;
    for (size_t i = 0; i < shadows.count; ++i) {
      if (!(active >> i & 1)) continue;
      const bool want =
          tree.Occluded(shadows.RayAt(i), shadows.tMax[i], own[i], scalarScratch, nullptr);
      ASSERT_EQ(want, (shadowed >> i & 1) != 0) << where << " shadow lane " << i;
      blocked += want;
    }
  }

  // Packets of random rays, then camera-like packets (a 4 x 4 block of rays from one eye).
  void Run(std::mt19937_64& rng, int packetsEach, const std::string& where) {
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < packetsEach; ++k) {
      simd::RayPacket rays;
      const size_t count = 1 + rng() % kPacketLanes;
      for (size_t i = 0; i < count; ++i) {
        const Ray r = testing::RandomRay(rng, kRegion);
        rays.Add(r, testing::RandomRange(rng, r, kRegion));
      }
      const uint32_t active = (k % 3 == 0 ? static_cast<uint32_t>(rng()) : ~0u) &
                              ((count == 32 ? 0u : 1u << count) - 1);
      Check(rays, active, where + " random packet " + std::to_string(k));
      if (::testing::Test::HasFatalFailure()) return;
    }
    for (int k = 0; k < packetsEach; ++k) {
      simd::RayPacket rays;
      const Vec3 eye(6 * u(rng), 6 * u(rng), 8);
      const Vec3 aim(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
      const double spread = 0.002 + 0.05 * (u(rng) + 1);
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
          const Vec3 d = aim - eye + spread * Vec3(x - 1.5, y - 1.5, 0);
          rays.Add(Ray{eye, d}, TRange{k % 2 ? 0.0 : 0.5, kInf});
        }
      Check(rays, 0xffffu, where + " camera packet " + std::to_string(k));
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
};

TEST(PacketTracer, RandomTreesAgreeWithTheScalarQueries) {
  const uint64_t seed = 0x9ac7;
  std::mt19937_64 rng(seed);
  size_t hits = 0, blocked = 0, lanes = 0;
  for (int t = 0; t < 300; ++t) {
    const NodePtr root = testing::RandomTree(rng, 3);
    const CsgTree tree(*root);
    Checker c(tree);
    c.Run(rng, 8, "seed " + std::to_string(seed) + " tree " + std::to_string(t));
    if (HasFatalFailure()) return;
    hits += c.hits;
    blocked += c.blocked;
    lanes += c.lanes;
  }
  // Not vacuous: many lanes hit something, and some shadow rays are blocked.
  EXPECT_GT(hits, lanes / 10);
  EXPECT_GT(blocked, lanes / 50);
}

TEST(PacketTracer, WideNodesGroupsAndTallTreesAgreeWithTheScalarQueries) {
  const uint64_t seed = 0x51de;
  std::mt19937_64 rng(seed);
  for (int t = 0; t < 60; ++t) {
    NodePtr root = testing::RandomTree(rng, 2, t % 2 ? 24 : 8);  // BVHs; > 16 subtrahends
    if (t % 5 == 0) {
      std::vector<NodePtr> parts;
      parts.push_back(std::move(root));
      parts.push_back(testing::RandomTree(rng, 2));
      root = MakeGroup(std::move(parts));
    }
    if (t % 7 == 0) {
      // A right-nested chain taller than the recursion limit: A - (B - (C - ...)).
      NodePtr chain = testing::RandomLeaf(rng);
      for (int k = 0; k < 600; ++k) {
        std::vector<NodePtr> pair;
        pair.push_back(testing::RandomLeaf(rng));
        pair.push_back(std::move(chain));
        chain = MakeDifference(std::move(pair));
      }
      std::vector<NodePtr> parts;
      parts.push_back(std::move(root));
      parts.push_back(std::move(chain));
      root = MakeUnion(std::move(parts));
    }
    const CsgTree tree(*root);
    Checker c(tree);
    c.Run(rng, 6, "seed " + std::to_string(seed) + " tree " + std::to_string(t));
    if (HasFatalFailure()) return;
  }
}

TEST(PacketTracer, CountsTheSameWork) {
  // The packet walk visits the same nodes, tests the same primitives and merges the same spans
  // as the scalar queries (what --stats reports).
  std::mt19937_64 rng(0xc0de);
  std::vector<NodePtr> cuts;
  cuts.push_back(MakePrimitive(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1))));
  for (int k = 0; k < 3; ++k)
    cuts.push_back(
        MakePrimitive(std::make_shared<Cylinder>(Vec3(-2, 0, 0), Vec3(2, 0, 0), 0.4 + 0.1 * k)));
  const CsgTree tree(*MakeDifference(std::move(cuts)));
  PacketTracer packets(tree);
  EvalScratch a, b;
  PacketScratch ps;
  for (int k = 0; k < 50; ++k) {
    simd::RayPacket rays;
    for (int i = 0; i < 16; ++i) {
      const Ray r = testing::RandomRay(rng, kRegion);
      rays.Add(r, TRange{0, kInf});
      Boundary hit;
      tree.FirstHit(r, TRange{0, kInf}, &hit, b);
    }
    Boundary hits[kPacketLanes];
    packets.FirstHit(rays, 0xffffu, hits, a, ps);
  }
  EXPECT_EQ(a.counters.rays, b.counters.rays);
  EXPECT_EQ(a.counters.nodesVisited, b.counters.nodesVisited);
  EXPECT_EQ(a.counters.boundsCulled, b.counters.boundsCulled);
  EXPECT_EQ(a.counters.primitiveTests, b.counters.primitiveTests);
  EXPECT_EQ(a.counters.merges, b.counters.merges);
  EXPECT_GT(a.counters.primitiveTests, 100u);
}

}  // namespace
}  // namespace csgrt
