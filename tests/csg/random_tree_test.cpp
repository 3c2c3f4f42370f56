// Random CSG trees (union / intersection / difference, random transforms with non-uniform
// scale, shear and mirror, every solid primitive): the tree's spans against its own Contains
// along random rays, and the laws on trees (A u B = B u A, A - A = empty, De Morgan through
// Complement, the tree's merges equal to the list merges of its operands).
#include <gtest/gtest.h>

#include <random>

#include "csg/random_trees.h"
#include "csg/span_checks.h"
#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/property_check.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"

namespace csgrt {
namespace {

using testing::SameSet;

const Bounds3 kRegion(Vec3(-4, -4, -4), Vec3(4, 4, 4));

TEST(RandomTrees, SpansAgreeWithContains) {
  const uint64_t seed = 0x7ee5;
  std::mt19937_64 rng(seed);
  EvalScratch scratch;
  SpanList s;
  size_t spans = 0;
  for (int t = 0; t < 1000; ++t) {
    const NodePtr root = testing::RandomTree(rng, 3);
    const CsgTree tree(*root);
    for (int i = 0; i < 100; ++i) {
      const Ray r = testing::RandomRay(rng, kRegion);
      const TRange range = testing::RandomRange(rng, r, kRegion);
      tree.Spans(r, range, s, scratch);
      spans += s.size();
      auto res = testing::CheckRaySpans(
          s, r, range, kNoLeaf, kRegion, [&](const Vec3& p) { return tree.Contains(p); },
          [&](const Boundary& b) { return tree.WorldNormal(r, b); }, rng);
      ASSERT_TRUE(res) << "seed " << seed << " tree " << t << " ray " << i << " "
                       << tree.ToString();
    }
  }
  EXPECT_GT(spans, 15000u);  // the trees are not mostly empty (about 0.25 spans per ray)
}

TEST(RandomTrees, Laws) {
  const uint64_t seed = 0x1a55;
  std::mt19937_64 rng(seed);
  EvalScratch scratch;
  SpanList sa, sb, x, y, ca, cb, tmp;
  int nonEmpty = 0;
  for (int t = 0; t < 200; ++t) {
    const NodePtr a = testing::RandomTree(rng, 2), b = testing::RandomTree(rng, 2);
    const CsgTree ta(*a), tb(*b);
    const CsgTree ab(*MakeUnion(Nodes(a->Clone(), b->Clone())));
    const CsgTree ba(*MakeUnion(Nodes(b->Clone(), a->Clone())));
    const CsgTree aMinusA(*MakeDifference(Nodes(a->Clone(), a->Clone())));
    const CsgTree aMinusB(*MakeDifference(Nodes(a->Clone(), b->Clone())));
    const CsgTree aAndB(*MakeIntersection(Nodes(a->Clone(), b->Clone())));
    for (int i = 0; i < 50; ++i) {
      const Ray r = testing::RandomRay(rng, kRegion);
      const TRange range = testing::RandomRange(rng, r, kRegion);
      const auto where = [&] {
        return "seed " + std::to_string(seed) + " tree " + std::to_string(t) + " ray " +
               std::to_string(i) + " " + testing::Describe(r, range);
      };
      ta.Spans(r, range, sa, scratch);
      tb.Spans(r, range, sb, scratch);
      nonEmpty += !sa.empty();
      // Commutativity.
      ab.Spans(r, range, x, scratch);
      ba.Spans(r, range, y, scratch);
      ASSERT_TRUE(SameSet(x, y)) << "A u B != B u A; " << where();
      // The tree's union equals the list union of its operands.
      Union(sa, sb, y);
      ASSERT_TRUE(SameSet(x, y)) << "tree(A u B) != A u B; " << where();
      // A - A is empty.
      aMinusA.Spans(r, range, x, scratch);
      ASSERT_TRUE(x.empty()) << "A - A = " << x.ToString() << "; " << where();
      // De Morgan: A u B = not(not A n not B).
      Complement(sa, range, ca);
      Complement(sb, range, cb);
      Intersection(ca, cb, tmp);
      Complement(tmp, range, x);
      ASSERT_TRUE(SameSet(x, y)) << "De Morgan; " << where();
      // A - B = A n not B, through the tree.
      aMinusB.Spans(r, range, x, scratch);
      Intersection(sa, cb, y);
      ASSERT_TRUE(SameSet(x, y)) << "tree(A - B) != A n not B; " << where();
      aAndB.Spans(r, range, x, scratch);
      Intersection(sa, sb, y);
      ASSERT_TRUE(SameSet(x, y)) << "tree(A n B) != A n B; " << where();
    }
  }
  EXPECT_GT(nonEmpty, 1000);
}

}  // namespace
}  // namespace csgrt
