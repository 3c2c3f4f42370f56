// FirstHit and Occluded against the full spans they shortcut: on random trees (every operator,
// BVH and non-BVH nodes, transforms, boxes on a coarse grid so faces coincide and ties happen)
// and thousands of random rays, both must give exactly what reading Spans gives.
#include <gtest/gtest.h>

#include <random>

#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

namespace csgrt {
namespace {

// What the renderer reads from full spans (render/shading.cpp FindVisibleHit): the first span's
// in, or its out when the ray starts inside.
bool FirstHitFromSpans(const CsgTree& tree, const Ray& r, TRange range, EvalScratch& s,
                       Boundary* hit) {
  SpanList l;
  tree.Spans(r, range, l, s);
  if (l.empty()) return false;
  if (l.front().in.IsSurface()) {
    *hit = l.front().in;
    return true;
  }
  if (l.front().out.IsSurface()) {
    *hit = l.front().out;
    return true;
  }
  return false;
}

// The shadow rule written out on full spans over [-inf, tLight] (render/shading.h TraceShadow):
// the origin's crossing is the boundary nearest t_c, the crossing of ownLeaf's own spans (the
// leaf alone) nearest t = 0: ownLeaf's own boundary, or where the leaf's face coincides with
// another operand's that bounds the result, that one; every other boundary in (0, tLight) blocks.
bool OccludedFromSpans(const CsgTree& tree, const Ray& r, double tLight, uint32_t ownLeaf,
                       EvalScratch& s) {
  const CompiledLeaf& leaf = tree.Leaves()[ownLeaf];
  SpanList own;
  leaf.primitive->Spans(leaf.identity ? r : leaf.objectFromWorld.Apply(r), TRange{-kInf, kInf},
                        ownLeaf, own);
  double tc = kInf;
  for (size_t k = 0; k < 2 * own.size(); ++k)
    if (std::abs(own.BoundaryAt(k).t) < std::abs(tc)) tc = own.BoundaryAt(k).t;
  SpanList l;
  tree.Spans(r, TRange{-kInf, tLight}, l, s);
  const size_t nb = 2 * l.size();
  size_t ownK = nb;
  double ownDist = kInf;
  for (size_t k = 0; k < nb; ++k)
    if (std::abs(l.BoundaryAt(k).t - tc) < ownDist) {
      ownDist = std::abs(l.BoundaryAt(k).t - tc);
      ownK = k;
    }
  for (size_t k = 0; k < nb; ++k) {
    const Boundary& b = l.BoundaryAt(k);
    if (k != ownK && b.IsSurface() && b.t > 0 && b.t < tLight) return true;
  }
  return false;
}

class RandomTrees {
 public:
  explicit RandomTrees(uint64_t seed) : rng_(seed) {}

  NodePtr Tree(int depth) {
    std::uniform_int_distribution<int> kind(0, 9);
    const int k = depth <= 0 ? 0 : kind(rng_);
    NodePtr n;
    if (k < 3) {
      n = Leaf();
    } else {
      // Wide nodes get a BVH (4 or more children); some differences get more than 16
      // subtrahends, the united-subtrahends path.
      std::uniform_int_distribution<int> count(2, k == 9 ? 24 : 6);
      const int c = count(rng_);
      std::vector<NodePtr> kids;
      for (int i = 0; i < c; ++i) kids.push_back(Tree(i == 0 ? depth - 1 : depth - 2));
      const NodeKind op = k < 6   ? NodeKind::kUnion
                          : k < 8 ? NodeKind::kIntersection
                                  : NodeKind::kDifference;
      n = MakeOperator(op, std::move(kids));
    }
    if (Uniform(0, 1) < 0.15)
      n = Transformed(std::move(n),
                      Transform::Rotate(Vec3(Uniform(-1, 1), Uniform(-1, 1), 1), Uniform(-90, 90)) *
                          Transform::Scale(Vec3(1, Uniform(0.5, 2), 1)));
    return n;
  }

  double Uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  // Coordinates on a grid of quarters: boxes share faces with each other and with rays' starts.
  double Grid(int lo, int hi) {
    return 0.25 * std::uniform_int_distribution<int>(4 * lo, 4 * hi)(rng_);
  }
  std::mt19937_64& rng() { return rng_; }

 private:
  NodePtr Leaf() {
    if (Uniform(0, 1) < 0.5)
      return MakePrimitive(std::make_shared<Sphere>(
          Vec3(Uniform(-1.5, 1.5), Uniform(-1.5, 1.5), Uniform(-1.5, 1.5)), Uniform(0.2, 1.2)));
    Vec3 lo, hi;
    for (int i = 0; i < 3; ++i) {
      lo[i] = Grid(-2, 1);
      hi[i] = lo[i] + 0.25 * std::uniform_int_distribution<int>(1, 8)(rng_);
    }
    return MakePrimitive(std::make_shared<Box>(lo, hi));
  }

  std::mt19937_64 rng_;
};

std::string Describe(bool found, const Boundary& b) {
  if (!found) return "none";
  std::ostringstream o;
  o.precision(17);
  o << "t=" << b.t << " leaf=" << b.leaf << " face=" << b.face << (b.flipped ? " flipped" : "");
  return o.str();
}

Ray RandomRay(RandomTrees& g) {
  // Half the rays start far outside, the rest anywhere in the scene (many inside a solid); some
  // run along grid lines, so they graze and run through shared faces.
  Vec3 o, d;
  if (g.Uniform(0, 1) < 0.5) {
    o = Vec3(g.Uniform(-3, 3), g.Uniform(-3, 3), -6);
    d = Vec3(g.Uniform(-0.5, 0.5), g.Uniform(-0.5, 0.5), 1);
  } else {
    o = Vec3(g.Grid(-2, 2), g.Grid(-2, 2), g.Grid(-2, 2));
    d = Vec3(g.Uniform(-1, 1), g.Uniform(-1, 1), g.Uniform(-1, 1));
  }
  if (g.Uniform(0, 1) < 0.2) {
    const int axis = std::uniform_int_distribution<int>(0, 2)(g.rng());
    d = Vec3::Zero();
    d[axis] = g.Uniform(0, 1) < 0.5 ? -1 : 1;
    o = Vec3(g.Grid(-2, 2), g.Grid(-2, 2), g.Grid(-2, 2));
    o[axis] = -6 * d[axis];
  }
  return Ray{o, d};
}

TEST(FirstHit, EqualsTheFirstBoundaryOfTheFullSpans) {
  size_t rays = 0, hits = 0, inside = 0;
  for (uint64_t seed = 1; seed <= 120; ++seed) {
    RandomTrees g(seed);
    NodePtr root = g.Tree(4);
    const CsgTree tree(*root);
    EvalScratch s;
    for (int i = 0; i < 200; ++i) {
      const Ray r = RandomRay(g);
      const TRange range{g.Uniform(0, 1) < 0.8 ? 0.0 : g.Uniform(-2, 4), kInf};
      Boundary want, got;
      const bool fw = FirstHitFromSpans(tree, r, range, s, &want);
      const bool fg = tree.FirstHit(r, range, &got, s);
      ++rays;
      hits += fw;
      SpanList l;
      tree.Spans(r, range, l, s);
      inside += !l.empty() && !l.front().in.IsSurface();
      ASSERT_EQ(fg, fw) << "seed " << seed << " ray " << i << ": want " << Describe(fw, want)
                        << ", got " << Describe(fg, got);
      if (!fw) continue;
      ASSERT_EQ(got.t, want.t) << "seed " << seed << " ray " << i;
      ASSERT_EQ(got.leaf, want.leaf) << "seed " << seed << " ray " << i;
      ASSERT_EQ(got.face, want.face) << "seed " << seed << " ray " << i;
      ASSERT_EQ(got.flipped, want.flipped) << "seed " << seed << " ray " << i;
    }
  }
  // The checks above must have seen both outcomes, and rays starting inside.
  EXPECT_GT(hits, rays / 10);
  EXPECT_LT(hits, rays);
  EXPECT_GT(inside, 100u);
}

TEST(FirstHit, TiesBetweenChildrenResolveAsInTheSpans) {
  // Unions (with and without a BVH) and differences of boxes whose entry faces coincide: the
  // ray enters several children at the same t, and the boundary must be the one Spans keeps.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> cell(-4, 4), count(2, 12);
  size_t ties = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = count(rng);
    std::vector<NodePtr> kids;
    for (int i = 0; i < n; ++i) {
      const Vec3 lo(0.25 * cell(rng), 0.25 * cell(rng), 0);
      kids.push_back(
          MakePrimitive(std::make_shared<Box>(lo, lo + Vec3(1.5, 1.5, 0.25 * (5 + cell(rng))))));
    }
    const NodeKind op = trial % 3 == 2 ? NodeKind::kDifference : NodeKind::kUnion;
    const CsgTree tree(*MakeOperator(op, std::move(kids)));
    EvalScratch s;
    for (int i = 0; i < 50; ++i) {
      const Ray r{Vec3(0.125 * cell(rng), 0.125 * cell(rng), -3), Vec3(0, 0, 1)};
      Boundary want, got;
      const bool fw = FirstHitFromSpans(tree, r, TRange{0, kInf}, s, &want);
      ASSERT_EQ(tree.FirstHit(r, TRange{0, kInf}, &got, s), fw);
      if (!fw) continue;
      ties += want.t == 3;
      ASSERT_EQ(got.t, want.t);
      ASSERT_EQ(got.leaf, want.leaf) << "trial " << trial << " ray " << i;
      ASSERT_EQ(got.face, want.face);
      ASSERT_EQ(got.flipped, want.flipped);
    }
  }
  EXPECT_GT(ties, 1000u);
}

TEST(FirstHit, UnionSkipsChildrenBeyondTheNearestHit) {
  // A row of 64 balls along the ray: the first one hides the rest.
  std::vector<NodePtr> balls;
  for (int i = 0; i < 64; ++i)
    balls.push_back(MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 3.0 * i), 1)));
  const CsgTree tree(*MakeUnion(std::move(balls)));
  EvalScratch full, first;
  SpanList l;
  tree.Spans(Ray{Vec3(0, 0, -5), Vec3(0, 0, 1)}, TRange{0, kInf}, l, full);
  Boundary b;
  ASSERT_TRUE(tree.FirstHit(Ray{Vec3(0, 0, -5), Vec3(0, 0, 1)}, TRange{0, kInf}, &b, first));
  EXPECT_EQ(b.t, 4);
  EXPECT_EQ(full.counters.primitiveTests, 64u);
  EXPECT_LE(first.counters.primitiveTests, 2u);
}

TEST(FirstHit, DifferenceEvaluatesOnlyTheSubtrahendsNearTheEntry) {
  // A long bar minus 200 small balls spread along it: the visible hit is at the bar's entry.
  std::vector<NodePtr> kids;
  kids.push_back(MakePrimitive(std::make_shared<Box>(Vec3(-1, -1, 0), Vec3(1, 1, 400))));
  for (int i = 0; i < 200; ++i)
    kids.push_back(MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 2.0 * i + 1), 0.5)));
  const CsgTree tree(*MakeDifference(std::move(kids)));
  EvalScratch full, first;
  const Ray r{Vec3(0, 0, -5), Vec3(0, 0, 1)};
  SpanList l;
  tree.Spans(r, TRange{0, kInf}, l, full);
  Boundary b;
  ASSERT_TRUE(tree.FirstHit(r, TRange{0, kInf}, &b, first));
  EXPECT_EQ(b.t, 5);
  EXPECT_EQ(full.counters.primitiveTests, 201u);
  EXPECT_LT(first.counters.primitiveTests, 40u);
}

TEST(Occluded, MatchesTheShadowRuleOnFullSpans) {
  size_t queries = 0, blocked = 0;
  for (uint64_t seed = 1; seed <= 120; ++seed) {
    RandomTrees g(1000 + seed);
    NodePtr root = g.Tree(4);
    const CsgTree tree(*root);
    EvalScratch s;
    for (int i = 0; i < 200; ++i) {
      const Ray r = RandomRay(g);
      Boundary hit;
      if (!tree.FirstHit(r, TRange{0, kInf}, &hit, s)) continue;
      const Vec3 p = r.At(hit.t);
      // Point lights around and inside the scene (t = 1 at the light), and directional ones.
      for (int j = 0; j < 3; ++j) {
        Vec3 light(g.Uniform(-4, 4), g.Uniform(-4, 4), g.Uniform(-4, 4));
        Ray shadow{p, light - p};
        double tLight = 1;
        if (j == 2) {
          shadow.d = Vec3(g.Uniform(-1, 1), g.Uniform(-1, 1), g.Uniform(-1, 1));
          tLight = kInf;
        }
        const bool want = OccludedFromSpans(tree, shadow, tLight, hit.leaf, s);
        const bool got = tree.Occluded(shadow, tLight, hit.leaf, s);
        ++queries;
        blocked += want;
        ASSERT_EQ(got, want) << "seed " << 1000 + seed << " ray " << i << " light " << j;
      }
    }
  }
  EXPECT_GT(queries, 5000u);
  EXPECT_GT(blocked, queries / 10);
  EXPECT_LT(blocked, queries * 9 / 10);
}

TEST(Occluded, WideUnionsMatchTheShadowRuleOnFullSpans) {
  // A shadow ray that leaves a union stops at the first operand it crosses: on wide unions
  // (a BVH; overlapping spheres and boxes sharing faces on the grid) that must still be what
  // the rule on the full spans says.
  size_t queries = 0, blocked = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    RandomTrees g(7000 + seed);
    std::vector<NodePtr> kids;
    const int count = 4 + static_cast<int>(seed % 5) * 10;
    for (int i = 0; i < count; ++i) kids.push_back(g.Tree(i % 4 == 0 ? 2 : 0));
    const CsgTree tree(*MakeUnion(std::move(kids)));
    EvalScratch s;
    for (int i = 0; i < 150; ++i) {
      const Ray r = RandomRay(g);
      Boundary hit;
      if (!tree.FirstHit(r, TRange{0, kInf}, &hit, s)) continue;
      const Vec3 p = r.At(hit.t);
      for (int j = 0; j < 3; ++j) {
        Ray shadow{p, Vec3(g.Uniform(-4, 4), g.Uniform(-4, 4), g.Uniform(-4, 4)) - p};
        double tLight = 1;
        if (j == 2) {
          shadow.d = Vec3(g.Uniform(-1, 1), g.Uniform(-1, 1), g.Uniform(-1, 1));
          tLight = kInf;
        }
        const bool want = OccludedFromSpans(tree, shadow, tLight, hit.leaf, s);
        ++queries;
        blocked += want;
        ASSERT_EQ(tree.Occluded(shadow, tLight, hit.leaf, s), want)
            << "seed " << 7000 + seed << " ray " << i << " light " << j;
      }
    }
  }
  EXPECT_GT(queries, 3000u);
  EXPECT_GT(blocked, queries / 10);
  EXPECT_LT(blocked, queries * 9 / 10);
}

TEST(Occluded, AShadowRayThroughAUnionStopsAtTheFirstBlocker) {
  // 200 spheres in a row: a shadow ray from the first one's far side along the row is blocked
  // by the second; the others are never tested.
  std::vector<NodePtr> balls;
  for (int i = 0; i < 200; ++i)
    balls.push_back(MakePrimitive(std::make_shared<Sphere>(Vec3(3.0 * i, 0, 0), 1.0)));
  const CsgTree tree(*MakeUnion(std::move(balls)));
  EvalScratch s;
  Boundary hit;
  ASSERT_TRUE(tree.FirstHit(Ray{Vec3(0.6, 0, 5), Vec3(0, 0, -1)}, TRange{0, kInf}, &hit, s));
  const Vec3 p = Ray{Vec3(0.6, 0, 5), Vec3(0, 0, -1)}.At(hit.t);  // (0.6, 0, 0.8) on the first ball
  ASSERT_EQ(hit.leaf, 0u);
  s.counters = {};
  EXPECT_TRUE(tree.Occluded(Ray{p, Vec3(1000, 0, 0)}, 1, hit.leaf, s));
  EXPECT_LE(s.counters.primitiveTests, 4u);
  // Lit the other way: nothing stands between it and the light.
  s.counters = {};
  EXPECT_FALSE(tree.Occluded(Ray{p, Vec3(0, 0, 10)}, 1, hit.leaf, s));
  EXPECT_LE(s.counters.primitiveTests, 4u);
}

TEST(Occluded, LightInsideTheSolidLightsItsInnerWall) {
  // Inside a hollow box the inner wall is lit by a light in the cavity, and a ball in the
  // cavity casts a shadow.
  auto hollow =
      MakeDifference(Nodes(MakePrimitive(std::make_shared<Box>(Vec3(-2, -2, -2), Vec3(2, 2, 2))),
                           MakePrimitive(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1)))));
  const CsgTree tree(*MakeUnion(
      Nodes(std::move(hollow), MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 0), 0.25)))));
  EvalScratch s;
  Boundary wall;
  ASSERT_TRUE(tree.FirstHit(Ray{Vec3(0.5, 0.5, 0.5), Vec3(1, 0, 0)}, TRange{0, kInf}, &wall, s));
  const Vec3 p(1, 0.5, 0.5);
  EXPECT_EQ(wall.t, 0.5);
  EXPECT_FALSE(tree.Occluded(Ray{p, Vec3(0.5, 0.5, 0.5) - p}, 1, wall.leaf, s));
  EXPECT_TRUE(tree.Occluded(Ray{p, Vec3(-0.6, 0, 0) - p}, 1, wall.leaf, s));
}

}  // namespace
}  // namespace csgrt
