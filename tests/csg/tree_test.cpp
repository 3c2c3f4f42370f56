#include <gtest/gtest.h>

#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

namespace csgrt {
namespace {

TEST(CsgTree, ClassicFigureAlongAnAxis) {
  // (cube n sphere) - cylinder-like box along x: a ray along z through the centre.
  auto cube = MakePrimitive(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
  auto ball = MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 0), 1.3));
  auto hole = MakePrimitive(std::make_shared<Box>(Vec3(-2, -0.5, -0.5), Vec3(2, 0.5, 0.5)));
  auto root = MakeDifference(
      Nodes(MakeIntersection(Nodes(std::move(cube), std::move(ball))), std::move(hole)));
  CsgTree tree(*root);
  EvalScratch s;
  SpanList out;
  tree.Spans(Ray{Vec3(0, 0, -5), Vec3(0, 0, 1)}, TRange{0, kInf}, out, s);
  ASSERT_EQ(out.size(), 2u) << out.ToString();
  EXPECT_DOUBLE_EQ(out[0].in.t, 4);
  EXPECT_DOUBLE_EQ(out[0].out.t, 4.5);
  EXPECT_TRUE(out[0].out.flipped);
  EXPECT_DOUBLE_EQ(out[1].in.t, 5.5);
  EXPECT_DOUBLE_EQ(out[1].out.t, 6);
  EXPECT_TRUE(tree.Contains(Vec3(0, 0, 0.9)));
  EXPECT_FALSE(tree.Contains(Vec3(0, 0, 0)));
}

TEST(CsgTree, DeepDifferenceChainFlattens) {
  NodePtr n = MakePrimitive(std::make_shared<Box>(Vec3(0, -1, -1), Vec3(20000, 1, 1)));
  for (int i = 0; i < 10000; ++i)
    n = MakeDifference(
        Nodes(std::move(n), MakePrimitive(std::make_shared<Sphere>(Vec3(2 * i + 1, 0, 0), 0.5))));
  CsgTree tree(*n);
  EXPECT_LE(tree.Depth(), 3u);
  EvalScratch s;
  SpanList out;
  tree.Spans(Ray{Vec3(-1, 0, 0), Vec3(1, 0, 0)}, TRange{0, kInf}, out, s);
  EXPECT_EQ(out.size(), 10001u);
}

}  // namespace
}  // namespace csgrt
