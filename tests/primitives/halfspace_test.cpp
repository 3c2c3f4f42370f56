// Half-space: crossings from both sides, parallel rays, unbounded ends, bounds, and the shared
// property check (on a finite region around the plane).
#include "primitives/halfspace.h"

#include <gtest/gtest.h>

#include "csg/tree.h"
#include "primitives/property_check.h"
#include "primitives/sphere.h"

namespace csgrt {
namespace {

SpanList Shoot(const Primitive& p, const Ray& r, TRange range) {
  SpanList s;
  p.Spans(r, range, 5, s);
  return s;
}

const HalfSpace kBelow(Vec3(0, 1, 0), 1);  // y <= 1

TEST(HalfSpace, LeavingAndEnteringThroughThePlane) {
  SpanList s = Shoot(kBelow, Ray{Vec3(0, -2, 0), Vec3(0, 1, 0)}, TRange{-kInf, kInf});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, -kInf);
  EXPECT_FALSE(s[0].in.IsSurface());
  EXPECT_EQ(s[0].out.t, 3);
  EXPECT_EQ(s[0].out.leaf, 5u);
  s = Shoot(kBelow, Ray{Vec3(0, 4, 0), Vec3(0, -2, 0)}, TRange{0, kInf});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1.5);
  EXPECT_TRUE(s[0].in.IsSurface());
  EXPECT_EQ(s[0].out.t, kInf);
  EXPECT_FALSE(s[0].out.IsSurface());
  // Starting inside, leaving: clipped to [0, 3].
  s = Shoot(kBelow, Ray{Vec3(0, -2, 0), Vec3(0, 1, 0)}, TRange{0, kInf});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 0);
  EXPECT_FALSE(s[0].in.IsSurface());
  // The plane behind the window: nothing.
  EXPECT_TRUE(Shoot(kBelow, Ray{Vec3(0, 4, 0), Vec3(0, 1, 0)}, TRange{0, kInf}).empty());
  EXPECT_EQ(kBelow.Normal(Vec3(0, 1, 0), 0), Vec3(0, 1, 0));
}

TEST(HalfSpace, ParallelRays) {
  // Below the plane: inside everywhere; above: nowhere; in the plane: nothing (regularized).
  SpanList s = Shoot(kBelow, Ray{Vec3(0, 0, 0), Vec3(1, 0, 0)}, TRange{-kInf, kInf});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, -kInf);
  EXPECT_EQ(s[0].out.t, kInf);
  EXPECT_TRUE(Shoot(kBelow, Ray{Vec3(0, 2, 0), Vec3(1, 0, 0)}, TRange{-kInf, kInf}).empty());
  EXPECT_TRUE(Shoot(kBelow, Ray{Vec3(0, 1, 0), Vec3(1, 0, 0)}, TRange{-kInf, kInf}).empty());
}

TEST(HalfSpace, AxisAlignedNormalBoundsOneAxis) {
  const Bounds3 b = kBelow.Bounds();
  EXPECT_EQ(b.lo.y(), -kInf);
  EXPECT_GE(b.hi.y(), 1);
  EXPECT_LT(b.hi.y(), 1 + 1e-15);
  EXPECT_EQ(b.hi.x(), kInf);
  const Bounds3 tilted = HalfSpace(Vec3(1, 1, 0), 0).Bounds();
  EXPECT_FALSE(tilted.IsFinite());
  EXPECT_EQ(tilted.hi.y(), kInf);
  const Bounds3 neg = HalfSpace(Vec3(0, 0, -3), 1).Bounds();  // z >= -1/3
  EXPECT_LE(neg.lo.z(), -1.0 / 3);
  EXPECT_EQ(neg.hi.z(), kInf);
}

TEST(HalfSpace, RejectsInvalidParameters) {
  EXPECT_THROW(HalfSpace(Vec3(0, 0, 0), 1), std::invalid_argument);
  EXPECT_THROW(HalfSpace(Vec3(0, kInf, 0), 1), std::invalid_argument);
  EXPECT_THROW(HalfSpace(Vec3(0, 1, 0), std::nan("")), std::invalid_argument);
}

TEST(HalfSpace, CutsASphereInATree) {
  // A unit ball cut by y <= 0.5: a ray along y gives [-1, 0.5].
  auto root = MakeIntersection(Nodes(MakePrimitive(std::make_shared<Sphere>(Vec3::Zero(), 1)),
                                     MakePrimitive(std::make_shared<HalfSpace>(Vec3(0, 2, 0), 1))));
  CsgTree tree(*root);
  EvalScratch scratch;
  SpanList s;
  tree.Spans(Ray{Vec3(0, -5, 0), Vec3(0, 1, 0)}, TRange{0, kInf}, s, scratch);
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 4);
  EXPECT_EQ(s[0].out.t, 5.5);
  EXPECT_EQ(tree.WorldNormal(Ray{Vec3(0, -5, 0), Vec3(0, 1, 0)}, s[0].out), Vec3(0, 1, 0));
}

TEST(HalfSpaceProperty, RandomRaysAndTransforms) {
  const Bounds3 region(Vec3(-3, -3, -3), Vec3(3, 3, 3));
  EXPECT_TRUE(testing::CheckSolidPrimitive(kBelow, 31, 4000, &region));
  EXPECT_TRUE(testing::CheckSolidPrimitive(HalfSpace(Vec3(0.3, -1, 2), 0.7), 32, 4000, &region));
  EXPECT_TRUE(testing::CheckSolidPrimitive(HalfSpace(Vec3(0, 0, -1), 0), 33, 4000, &region));
}

}  // namespace
}  // namespace csgrt
