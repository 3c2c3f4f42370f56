// Cone and cylinder: analytic cases (chords, caps, apex, rays in cap planes, tangents, rays along
// generators, far rays) and the shared property check.
#include "primitives/cone.h"

#include <gtest/gtest.h>

#include "primitives/property_check.h"
#include "primitives/test_util.h"

namespace csgrt {
namespace {

using testing::EndpointTol;

SpanList Shoot(const Primitive& p, const Ray& r, TRange range = TRange{-kInf, kInf}) {
  SpanList s;
  p.Spans(r, range, 3, s);
  return s;
}

TEST(Cylinder, ChordAcrossTheSide) {
  const Cylinder c(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5);
  const SpanList s = Shoot(c, Ray{Vec3(-5, 0, 0), Vec3(1, 0, 0)});
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 4.5);
  EXPECT_EQ(s[0].out.t, 5.5);
  EXPECT_EQ(s[0].in.face, Cone::kSide);
  EXPECT_EQ(s[0].in.leaf, 3u);
  EXPECT_STREQ(c.Name(), "cylinder");
  // An off-centre chord, direction not unit: half-chord sqrt(r^2 - y^2) / |d|.
  const Ray r{Vec3(-5, 0.3, 0.2), Vec3(2, 0, 0)};
  const SpanList s2 = Shoot(c, r);
  ASSERT_EQ(s2.size(), 1u);
  const double h = std::sqrt(0.25 - 0.09) / 2;
  EXPECT_NEAR(s2[0].in.t, 2.5 - h, EndpointTol(r, 2.5, 1, 0.8));
  EXPECT_NEAR(s2[0].out.t, 2.5 + h, EndpointTol(r, 2.5, 1, 0.8));
}

TEST(Cylinder, AlongTheAxisThroughBothCaps) {
  const Cylinder c(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5);
  const SpanList s = Shoot(c, Ray{Vec3(0.2, 0.1, -5), Vec3(0, 0, 2)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 2);
  EXPECT_EQ(s[0].out.t, 3);
  EXPECT_EQ(s[0].in.face, Cone::kCap0);
  EXPECT_EQ(s[0].out.face, Cone::kCap1);
  // Reversed: enters through cap1.
  const SpanList r = Shoot(c, Ray{Vec3(0.2, 0.1, 5), Vec3(0, 0, -1)});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].in.face, Cone::kCap1);
  EXPECT_EQ(r[0].in.t, 4);
  EXPECT_EQ(r[0].out.t, 6);
  EXPECT_EQ(c.Normal(Vec3(0, 0, 1), Cone::kCap1), Vec3(0, 0, 1));
  EXPECT_EQ(c.Normal(Vec3(0, 0, -1), Cone::kCap0), Vec3(0, 0, -1));
  EXPECT_EQ(c.Normal(Vec3(0.5, 0, 0), Cone::kSide), Vec3(1, 0, 0));
}

TEST(Cylinder, MeasureZeroTouchesGetNoSpan) {
  const Cylinder c(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5);
  // In a cap plane.
  EXPECT_TRUE(Shoot(c, Ray{Vec3(-5, 0, 1), Vec3(1, 0, 0)}).empty());
  EXPECT_TRUE(Shoot(c, Ray{Vec3(-5, 0, -1), Vec3(1, 0, 0)}).empty());
  // Just inside a cap plane (p0 at the origin, so the local z is the world z exactly).
  const Cylinder c01(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.5);
  EXPECT_TRUE(Shoot(c01, Ray{Vec3(-5, 0, 1), Vec3(1, 0, 0)}).empty());
  EXPECT_EQ(Shoot(c01, Ray{Vec3(-5, 0, std::nextafter(1.0, 0)), Vec3(1, 0, 0)}).size(), 1u);
  EXPECT_EQ(Shoot(c01, Ray{Vec3(-5, 0, std::nextafter(0.0, 1)), Vec3(1, 0, 0)}).size(), 1u);
  // Tangent to the side.
  EXPECT_TRUE(Shoot(c, Ray{Vec3(-5, 0.5, 0), Vec3(1, 0, 0)}).empty());
  // Along a generator line of the side.
  EXPECT_TRUE(Shoot(c, Ray{Vec3(0.5, 0, -5), Vec3(0, 0, 1)}).empty());
  // Along the rim circle's tangent in the cap plane.
  EXPECT_TRUE(Shoot(c, Ray{Vec3(-5, 0.5, 1), Vec3(1, 0, 0)}).empty());
}

TEST(Cylinder, NearTangentKeepsItsShortChord) {
  const Cylinder c(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5);
  const double y = 0.5 * (1 - 1e-12);
  const Ray r{Vec3(-5, y, 0), Vec3(1, 0, 0)};
  const SpanList s = Shoot(c, r);
  ASSERT_EQ(s.size(), 1u);
  const double h = std::sqrt((0.5 - y) * (0.5 + y));
  // The chord's ends are ill-conditioned: cos = h / r.
  EXPECT_NEAR(s[0].out.t - s[0].in.t, 2 * h, 2 * EndpointTol(r, 5, 1, h / 0.5));
}

TEST(Cylinder, FarRayKeepsFullRelativeAccuracy) {
  const Cylinder c(Vec3(0, 0, -1), Vec3(0, 0, 1), 1);
  for (double D : {1e4, 1e6, 1e8}) {
    const Ray r{Vec3(-D, 0.6, 0.3), Vec3(1, 0, 0)};
    const SpanList s = Shoot(c, r);
    ASSERT_EQ(s.size(), 1u) << D;
    EXPECT_NEAR(s[0].in.t, D - 0.8, EndpointTol(r, D, 1, 0.8)) << D;
    EXPECT_NEAR(s[0].out.t, D + 0.8, EndpointTol(r, D, 1, 0.8)) << D;
  }
}

TEST(Cylinder, ObliqueAxisAlongItsAxis) {
  const Vec3 p0(1, 2, 3), axis = Vec3(1, -2, 2) / 3;  // unit
  const Cylinder c(p0, p0 + 6 * axis, 0.25);
  const Ray r{p0 - 2 * axis, axis};
  const SpanList s = Shoot(c, r);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].in.t, 2, EndpointTol(r, 2, 6));
  EXPECT_NEAR(s[0].out.t, 8, EndpointTol(r, 8, 6));
  EXPECT_EQ(s[0].in.face, Cone::kCap0);
  EXPECT_TRUE(c.Contains(p0 + 3 * axis));
  EXPECT_FALSE(c.Contains(p0 - 0.01 * axis));
}

TEST(Cone, ApexAlongTheAxis) {
  // Base radius 1 at z = 0, apex at z = 2.
  const Cone c(Vec3(0, 0, 0), Vec3(0, 0, 2), 1, 0);
  const SpanList up = Shoot(c, Ray{Vec3(0, 0, -1), Vec3(0, 0, 1)});
  ASSERT_EQ(up.size(), 1u) << up.ToString();
  EXPECT_EQ(up[0].in.t, 1);
  EXPECT_EQ(up[0].in.face, Cone::kCap0);
  EXPECT_EQ(up[0].out.t, 3);
  const SpanList down = Shoot(c, Ray{Vec3(0, 0, 4), Vec3(0, 0, -1)});
  ASSERT_EQ(down.size(), 1u) << down.ToString();
  EXPECT_EQ(down[0].in.t, 2);
  EXPECT_EQ(down[0].out.t, 4);
  EXPECT_EQ(down[0].out.face, Cone::kCap0);
}

TEST(Cone, ChordsAtHeight) {
  const Cone c(Vec3(0, 0, 0), Vec3(0, 0, 2), 1, 0);
  // At z = 1 the radius is 1/2.
  const SpanList s = Shoot(c, Ray{Vec3(-5, 0, 1), Vec3(1, 0, 0)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 4.5);
  EXPECT_EQ(s[0].out.t, 5.5);
  // Normal of the side at (1/2, 0, 1): (1, 0, 1/2) up to length.
  const Vec3 n = c.Normal(Vec3(0.5, 0, 1), Cone::kSide).normalized();
  EXPECT_NEAR(n.dot(Vec3(1, 0, 0.5).normalized()), 1, 4 * kMachineEpsilon);
  // Through the apex level (the cap1 plane, radius 0): nothing.
  EXPECT_TRUE(Shoot(c, Ray{Vec3(-5, 0, 2), Vec3(1, 0, 0)}).empty());
}

TEST(Cone, ThroughTheApex) {
  const Cone c(Vec3(0, 0, 0), Vec3(0, 0, 2), 1, 0);
  // Steeper than the side (radius 0.25 per unit of z, the side has 0.5): inside from the apex
  // down to the base.
  const Ray in{Vec3(-0.25, 0, 3), Vec3(0.25, 0, -1)};
  const SpanList s = Shoot(c, in);
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_NEAR(s[0].in.t, 1, EndpointTol(in, 1, 2));
  EXPECT_EQ(s[0].out.t, 3);
  EXPECT_EQ(s[0].out.face, Cone::kCap0);
  // Shallower than the side: it touches the apex only.
  EXPECT_TRUE(Shoot(c, Ray{Vec3(-1, 0, 3), Vec3(1, 0, -1)}).empty());
}

TEST(Cone, RayParallelToAGenerator) {
  // r0 = 1 at z = 0, r1 = 1/2 at z = 1: generators have direction (-1/2, 0, 1) (a == 0: the
  // quadratic is linear).
  const Cone c(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 0.5);
  const SpanList inside = Shoot(c, Ray{Vec3(1.4, 0, -1), Vec3(-0.5, 0, 1)});
  ASSERT_EQ(inside.size(), 1u) << inside.ToString();
  EXPECT_EQ(inside[0].in.t, 1);
  EXPECT_EQ(inside[0].out.t, 2);
  EXPECT_EQ(inside[0].in.face, Cone::kCap0);
  EXPECT_EQ(inside[0].out.face, Cone::kCap1);
  EXPECT_TRUE(Shoot(c, Ray{Vec3(1.6, 0, -1), Vec3(-0.5, 0, 1)}).empty());
  // Lying on the side: measure zero.
  EXPECT_TRUE(Shoot(c, Ray{Vec3(1.5, 0, -1), Vec3(-0.5, 0, 1)}).empty());
}

TEST(Cone, ApexAtP0AndClipping) {
  const Cone c(Vec3(0, 0, 0), Vec3(0, 0, 1), 0, 1);  // apex down at p0
  const Ray r{Vec3(0, 0, -1), Vec3(0, 0, 1)};
  SpanList s;
  c.Spans(r, TRange{1.5, kInf}, 0, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1.5);
  EXPECT_FALSE(s[0].in.IsSurface());
  EXPECT_EQ(s[0].out.t, 2);
  c.Spans(r, TRange{0, 1}, 0, s);
  EXPECT_TRUE(s.empty());
}

TEST(Cone, RejectsInvalidParameters) {
  const Vec3 a(0, 0, 0), b(0, 0, 1);
  EXPECT_THROW(Cone(a, b, -1, 1), std::invalid_argument);
  EXPECT_THROW(Cone(a, b, 1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(Cone(a, b, 0, 0), std::invalid_argument);
  EXPECT_THROW(Cone(a, a, 1, 1), std::invalid_argument);
  EXPECT_THROW(Cylinder(a, b, 0), std::invalid_argument);
  EXPECT_THROW(Cylinder(a, Vec3(0, kInf, 0), 1), std::invalid_argument);
  EXPECT_NO_THROW(Cone(a, b, 0, 1));
}

TEST(Cone, InvalidRaysGiveNothing) {
  const Cone c(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 0.5);
  EXPECT_TRUE(Shoot(c, Ray{Vec3(0, 0, 0), Vec3(0, 0, 0)}).empty());
  EXPECT_TRUE(Shoot(c, Ray{Vec3(std::nan(""), 0, 0), Vec3(0, 0, 1)}).empty());
}

TEST(ConeProperty, RandomRaysAndTransforms) {
  std::mt19937_64 rng(0xc0ae);
  std::uniform_real_distribution<double> u(-2, 2), rad(0.05, 1.5);
  // Fixed shapes (cylinder, both apex orders, axis along z and oblique) and random ones.
  EXPECT_TRUE(testing::CheckSolidPrimitive(Cylinder(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5), 11));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Cone(Vec3(0, 0, 0), Vec3(0, 0, 2), 1, 0), 12));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Cone(Vec3(1, 2, 3), Vec3(-1, 0, 2), 0, 0.7), 13));
  for (int i = 0; i < 12; ++i) {
    const Vec3 p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng));
    const double r0 = i % 3 == 0 ? 0 : rad(rng), r1 = i % 3 == 1 ? r0 : rad(rng);
    EXPECT_TRUE(testing::CheckSolidPrimitive(Cone(p0, p1, r0, r1), 100 + i, 1500));
  }
}

}  // namespace
}  // namespace csgrt
