// Trees far deeper than the call stack allows one frame per level: a right-nested difference
// A - (B - (C - ...)) does not flatten, so compilation, evaluation (Spans, FirstHit, Occluded),
// Contains and destruction must not recurse once per level.
#include <gtest/gtest.h>

#include <memory>

#include "csg/node.h"
#include "csg/tree.h"
#include "primitives/box.h"

namespace csgrt {
namespace {

// n copies of the box [0, 1]^3 + (2, 0, 0) nested as A - (A - (A - ...)): A when n is odd,
// empty when n is even (each A - A is exact: the same floats on both sides). Every level's
// window is the whole box, so an axis ray goes all the way down.
NodePtr RightNestedSameBox(int n) {
  auto box = [] { return MakePrimitive(std::make_shared<Box>(Vec3(2, 0, 0), Vec3(3, 1, 1))); };
  NodePtr node = box();
  for (int k = 2; k <= n; ++k) node = MakeDifference(Nodes(box(), std::move(node)));
  return node;
}

void ExpectChain(int n) {
  SCOPED_TRACE(n);
  const CsgTree tree(*RightNestedSameBox(n));
  EXPECT_EQ(tree.Depth(), size_t(n));
  EXPECT_EQ(tree.Stats().flattened, 0u);
  const bool odd = n % 2 == 1;
  const Ray r{Vec3(0, 0.5, 0.5), Vec3(1, 0, 0)};
  EvalScratch s;
  SpanList out;
  tree.Spans(r, TRange{0, kInf}, out, s);
  ASSERT_EQ(out.size(), odd ? 1u : 0u);
  if (odd) {
    EXPECT_EQ(out[0].in.t, 2);
    EXPECT_EQ(out[0].out.t, 3);
  }
  // Every level was visited: the chain's n boxes were all tested.
  EXPECT_EQ(s.counters.primitiveTests, uint64_t(n));

  Boundary hit;
  EXPECT_EQ(tree.FirstHit(r, TRange{0, kInf}, &hit, s), odd);
  if (odd) {
    EXPECT_EQ(hit.t, 2);
    // A windowed range: the clipped start is not a surface, so the visible wall is the exit.
    ASSERT_TRUE(tree.FirstHit(r, TRange{2.5, kInf}, &hit, s));
    EXPECT_EQ(hit.t, 3);
  }
  EXPECT_EQ(tree.Contains(Vec3(2.5, 0.5, 0.5)), odd);
  EXPECT_FALSE(tree.Contains(Vec3(1.5, 0.5, 0.5)));
  // A shadow ray from beyond the box back to the light at x = 0 crosses it when it is there.
  const Ray shadow{Vec3(4, 0.5, 0.5), Vec3(-1, 0, 0)};
  EXPECT_EQ(tree.Occluded(shadow, 4, uint32_t(-1), s), odd);
}

TEST(DeepTree, RightNestedDifference1e5) {
  ExpectChain(100000);
  ExpectChain(100001);
}

TEST(DeepTree, RightNestedDifferenceAroundTheRecursionLimit) {
  for (int n : {2, 3, 511, 512, 513, 514, 1025}) ExpectChain(n);
}

TEST(DeepTree, AlternatingUnionIntersection1e5) {
  // U(A, I(B, U(A, I(B, ...)))) with A = [0, 1], B = [0.5, 2] along x does not flatten; its
  // value is A u (B n (A u (B n ...))) = A u (B n A) = A at every depth, ending in A.
  auto box = [](double lo, double hi) {
    return MakePrimitive(std::make_shared<Box>(Vec3(lo, 0, 0), Vec3(hi, 1, 1)));
  };
  NodePtr node = box(0, 1);
  for (int k = 0; k < 100000; ++k)
    node = k % 2 ? MakeUnion(Nodes(box(0, 1), std::move(node)))
                 : MakeIntersection(Nodes(box(0.5, 2), std::move(node)));
  const CsgTree tree(*node);
  EvalScratch s;
  SpanList out;
  tree.Spans(Ray{Vec3(-1, 0.5, 0.5), Vec3(1, 0, 0)}, TRange{0, kInf}, out, s);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].in.t, 1);
  EXPECT_EQ(out[0].out.t, 2);
  EXPECT_TRUE(tree.Contains(Vec3(0.75, 0.5, 0.5)));
  EXPECT_FALSE(tree.Contains(Vec3(1.5, 0.5, 0.5)));
}

TEST(DeepTree, CloneAndDestroy1e5) {
  NodePtr chain = RightNestedSameBox(100000);
  NodePtr copy = chain->Clone();
  chain.reset();
  EXPECT_EQ(CsgTree(*copy).Depth(), 100000u);
}

}  // namespace
}  // namespace csgrt
