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

NodePtr UnitBox(double x = 0) {
  return MakePrimitive(std::make_shared<Box>(Vec3(x - 1, -1, -1), Vec3(x + 1, 1, 1)));
}
NodePtr Ball(const Vec3& c, double r, int material = kNoMaterial) {
  return MakePrimitive(std::make_shared<Sphere>(c, r), material);
}

TEST(CsgTree, NodeWhoseBoundsTheRayMissesIsNotEvaluated) {
  CsgTree tree(*MakeUnion(Nodes(UnitBox(0), UnitBox(10), UnitBox(20))));
  EvalScratch s;
  SpanList out;
  tree.Spans(Ray{Vec3(0, 0, -5), Vec3(0, 0, 1)}, TRange{0, kInf}, out, s);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(s.counters.primitiveTests, 1u);  // only the box the ray can touch
}

TEST(CsgTree, DifferenceDoesNotEvaluateSubtrahendWhereMinuendIsEmpty) {
  // The subtrahend's bounds overlap the minuend's, but this ray misses the minuend (a ball),
  // while passing through the subtrahend.
  CsgTree tree(*MakeDifference(Nodes(Ball(Vec3(0, 0, 0), 1), UnitBox(0.5))));
  EvalScratch s;
  SpanList out;
  tree.Spans(Ray{Vec3(0.95, 0.95, -5), Vec3(0, 0, 1)}, TRange{0, kInf}, out, s);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(s.counters.primitiveTests, 1u);
}

TEST(CsgTree, CompileFlattensAndPrunes) {
  // ((A u B) u C) - (far away ball) - D
  auto u = MakeUnion(Nodes(MakeUnion(Nodes(UnitBox(0), UnitBox(1))), UnitBox(2)));
  auto root = MakeDifference(Nodes(MakeDifference(Nodes(std::move(u), Ball(Vec3(100, 0, 0), 1))),
                                   Ball(Vec3(0, 0, 0), 0.5)));
  CsgTree tree(*root);
  EXPECT_EQ(tree.Stats().droppedSubtrahends, 1u);
  EXPECT_GE(tree.Stats().flattened, 2u);
  EXPECT_EQ(tree.Depth(), 3u);  // difference -> union -> leaves

  auto disjoint = MakeIntersection(Nodes(UnitBox(0), UnitBox(5)));
  CsgTree empty(*disjoint);
  EXPECT_TRUE(empty.Empty());
  EXPECT_EQ(empty.Stats().foldedEmpty, 1u);
}

TEST(CsgTree, NearestMaterialWinsAndCutsShowTheCutter) {
  auto root = MakeDifference(Nodes(Ball(Vec3(0, 0, 0), 1, 2), Ball(Vec3(0, 0, -1), 0.5)));
  root->material = 1;
  CsgTree tree(*root);
  EvalScratch s;
  SpanList out;
  tree.Spans(Ray{Vec3(0, 0, -5), Vec3(0, 0, 1)}, TRange{0, kInf}, out, s);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(tree.MaterialOf(out[0].in), 1);   // the cutter inherits the difference's material
  EXPECT_EQ(tree.MaterialOf(out[0].out), 2);  // the ball's own material wins over its parent's

  root->cutsTakeMinuendMaterial = true;
  CsgTree painted(*root);
  painted.Spans(Ray{Vec3(0, 0, -5), Vec3(0, 0, 1)}, TRange{0, kInf}, out, s);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(painted.MaterialOf(out[0].in), 2);
}

TEST(CsgTree, MirroredAndShearedNormalsPointOutward) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = -2;   // mirror and stretch x
  m(0, 1) = 0.5;  // shear
  auto n = Transformed(Ball(Vec3(0, 0, 0), 1), Transform(m));
  CsgTree tree(*n);
  EXPECT_LT(tree.Leaves()[0].worldFromObject.Determinant(), 0);
  EvalScratch s;
  SpanList out;
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.3, -0.2, 1)}) {
    const Ray r{-5 * dir, dir};
    tree.Spans(r, TRange{0, kInf}, out, s);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_LT(tree.WorldNormal(r, out[0].in).dot(dir), 0);   // entering: normal faces the ray
    EXPECT_GT(tree.WorldNormal(r, out[0].out).dot(dir), 0);  // leaving: normal along the ray
  }
}

TEST(CsgTree, RayStartingInsideBeginsAtTmin) {
  CsgTree tree(*Ball(Vec3(0, 0, 0), 1));
  EvalScratch s;
  SpanList out;
  tree.Spans(Ray{Vec3(0, 0, 0), Vec3(0, 0, 1)}, TRange{0, kInf}, out, s);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].in.t, 0);
  EXPECT_FALSE(out[0].in.IsSurface());
  EXPECT_EQ(out[0].out.t, 1);
}

TEST(CsgTree, InvalidRaysGiveNoSpans) {
  CsgTree tree(*Ball(Vec3(0, 0, 0), 1));
  EvalScratch s;
  SpanList out;
  const double nan = std::nan("");
  for (const Ray& r : {Ray{Vec3(nan, 0, 0), Vec3(0, 0, 1)}, Ray{Vec3(0, 0, 0), Vec3(0, 0, 0)},
                       Ray{Vec3(0, 0, -5), Vec3(0, kInf, 1)}}) {
    tree.Spans(r, TRange{0, kInf}, out, s);
    EXPECT_TRUE(out.empty());
  }
}

TEST(Node, DeepTreesAreDestroyedWithoutRecursion) {
  NodePtr n = UnitBox();
  for (int i = 0; i < 200000; ++i) {
    std::vector<NodePtr> v;
    v.push_back(std::move(n));
    n = MakeUnion(std::move(v));
  }
  NodePtr copy = n->Clone();
  n.reset();
  copy.reset();
  SUCCEED();
}

}  // namespace
}  // namespace csgrt
