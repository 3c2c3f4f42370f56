// The seed primitives under the shared property check, plus the analytic cases the check
// cannot see (exact chords, face-plane and edge rays).
#include <gtest/gtest.h>

#include "primitives/box.h"
#include "primitives/property_check.h"
#include "primitives/sphere.h"

namespace csgrt {
namespace {

TEST(SphereProperty, RandomRaysAndTransforms) {
  EXPECT_TRUE(testing::CheckSolidPrimitive(Sphere(Vec3(0, 0, 0), 1), 41));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Sphere(Vec3(3, -1, 2), 0.01), 42, 2000));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Sphere(Vec3(1e4, 0, 0), 5), 43, 2000));
}

TEST(BoxProperty, RandomRaysAndTransforms) {
  EXPECT_TRUE(testing::CheckSolidPrimitive(Box(Vec3(-1, -1, -1), Vec3(1, 1, 1)), 51));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Box(Vec3(0, 2, -3), Vec3(0.01, 5, 3)), 52, 2000));
}

TEST(Sphere, ExactChordAndTangent) {
  const Sphere s(Vec3(0, 0, 0), 1);
  SpanList l;
  s.Spans(Ray{Vec3(-5, 0, 0), Vec3(1, 0, 0)}, TRange{0, kInf}, 2, l);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].in.t, 4);
  EXPECT_EQ(l[0].out.t, 6);
  s.Spans(Ray{Vec3(-5, 1, 0), Vec3(1, 0, 0)}, TRange{0, kInf}, 2, l);
  EXPECT_TRUE(l.empty());
}

TEST(Box, FacePlaneAndEdgeRaysAreEmpty) {
  const Box b(Vec3(0, 0, 0), Vec3(1, 1, 1));
  SpanList l;
  b.Spans(Ray{Vec3(-1, 1, 0.5), Vec3(1, 0, 0)}, TRange{0, kInf}, 0, l);  // B1
  EXPECT_TRUE(l.empty());
  b.Spans(Ray{Vec3(1, 1, 2), Vec3(0, 0, -1)}, TRange{0, kInf}, 0, l);  // B2
  EXPECT_TRUE(l.empty());
  b.Spans(Ray{Vec3(-1, -1, -1), Vec3(1, 1, 1)}, TRange{0, kInf}, 0, l);  // B3
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].in.t, 1);
  EXPECT_EQ(l[0].out.t, 2);
}

}  // namespace
}  // namespace csgrt
