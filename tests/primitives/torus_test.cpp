// Torus: the stress cases of robustness.md A.7 (T1-T6), tangents, spindle tori, and the
// shared property check; roots compared with a long-double reference.
#include "primitives/torus.h"

#include <gtest/gtest.h>

#include "primitives/property_check.h"
#include "primitives/test_util.h"

namespace csgrt {
namespace {

using testing::EndpointTol;

SpanList Shoot(const Primitive& p, const Ray& r, TRange range = TRange{-kInf, kInf}) {
  SpanList s;
  p.Spans(r, range, 1, s);
  return s;
}

const Torus kRing(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 0.25);

TEST(Torus, AlongTheAxisIsEmpty) {  // T4
  EXPECT_TRUE(Shoot(kRing, Ray{Vec3(0, 0, -5), Vec3(0, 0, 1)}).empty());
}

TEST(Torus, EquatorialRayHasTwoSpans) {  // T5
  const Ray r{Vec3(-5, 0, 0), Vec3(1, 0, 0)};
  const SpanList s = Shoot(kRing, r);
  ASSERT_EQ(s.size(), 2u) << s.ToString();
  const double want[4] = {3.75, 4.25, 5.75, 6.25};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.BoundaryAt(i).t, want[i], EndpointTol(r, want[i], 1));
  EXPECT_EQ(s[0].in.leaf, 1u);
}

TEST(Torus, TangentToTheInnerEquatorIsOneSpan) {  // T6: a double root inside the span
  const Ray r{Vec3(-5, 0.75, 0), Vec3(1, 0, 0)};
  const SpanList s = Shoot(kRing, r);
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  // x^2 + (R - r)^2 = (R + r)^2 at the ends: x = +-2 sqrt(R r) = +-1.
  EXPECT_NEAR(s[0].in.t, 4, EndpointTol(r, 4, 1, 0.5));
  EXPECT_NEAR(s[0].out.t, 6, EndpointTol(r, 6, 1, 0.5));
}

TEST(Torus, TangentTouchesVanish) {
  // Over the top of the tube (z = r), and along the outer equator's tangent.
  EXPECT_TRUE(Shoot(kRing, Ray{Vec3(-5, 0, 0.25), Vec3(1, 0, 0)}).empty());
  EXPECT_TRUE(Shoot(kRing, Ray{Vec3(-5, 1.25, 0), Vec3(1, 0, 0)}).empty());
  // Just below the top: two short chords.
  EXPECT_EQ(Shoot(kRing, Ray{Vec3(-5, 0, 0.25 * (1 - 1e-6)), Vec3(1, 0, 0)}).size(), 2u);
}

TEST(Torus, ThroughTheTube) {
  const Ray r{Vec3(1, 0, -5), Vec3(0, 0, 0.5)};  // t in units of |d| = 0.5
  const SpanList s = Shoot(kRing, r);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].in.t, 9.5, EndpointTol(r, 9.5, 1));
  EXPECT_NEAR(s[0].out.t, 10.5, EndpointTol(r, 10.5, 1));
  const Vec3 n = kRing.Normal(r.At(s[0].in.t), 0).normalized();
  EXPECT_NEAR(n.z(), -1, 1e3 * kMachineEpsilon);
}

TEST(Torus, FarOriginKeepsFullRelativeAccuracy) {  // T1
  for (double D : {1e3, 1e5, 1e7}) {
    const Ray r{Vec3(-D, 0, 0.1), Vec3(1, 0, 0)};
    const SpanList s = Shoot(kRing, r);
    ASSERT_EQ(s.size(), 2u) << D << " " << s.ToString();
    const double h = std::sqrt(0.25 * 0.25 - 0.01);
    const double want[4] = {D - 1 - h, D - 1 + h, D + 1 - h, D + 1 + h};
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(s.BoundaryAt(i).t, want[i], EndpointTol(r, D, 1, h / 0.25)) << D << " " << i;
  }
}

TEST(Torus, ThinTorus) {  // T2
  const Torus thin(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 1e-4);
  const Ray r{Vec3(-10, 0, 0), Vec3(1, 0, 0)};
  const SpanList s = Shoot(thin, r);
  ASSERT_EQ(s.size(), 2u) << s.ToString();
  const double want[4] = {9 - 1e-4, 9 + 1e-4, 11 - 1e-4, 11 + 1e-4};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.BoundaryAt(i).t, want[i], EndpointTol(r, 11, 1));
}

TEST(Torus, GrazingRays) {  // T3: z0 = (1 - delta) r, roots 10 +- 1 +- sqrt(r^2 - z0^2)
  for (double delta : {1e-4, 1e-6, 1e-8}) {
    const double z0 = (1 - delta) * 0.25;
    const Ray r{Vec3(-10, 0, z0), Vec3(1, 0, 0)};
    const SpanList s = Shoot(kRing, r);
    ASSERT_EQ(s.size(), 2u) << delta << " " << s.ToString();
    const double h = std::sqrt((0.25 - z0) * (0.25 + z0));
    const double want[4] = {9 - h, 9 + h, 11 - h, 11 + h};
    // Ill-conditioned by 1/cos = r/h (the roots move by length error / cos).
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(s.BoundaryAt(i).t, want[i], EndpointTol(r, 11, 1, h / 0.25)) << delta << " " << i;
  }
}

TEST(Torus, SpindleTorusIsTheSweptBall) {
  // r > R: the solid is (rho - R)^2 + z^2 <= r^2; the inner self-intersecting surface's roots
  // lie inside it and fuse away.
  const Torus spindle(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 1.5);
  const Ray axis{Vec3(0, 0, -5), Vec3(0, 0, 1)};
  const SpanList a = Shoot(spindle, axis);
  ASSERT_EQ(a.size(), 1u) << a.ToString();
  const double h = std::sqrt(1.5 * 1.5 - 1);
  EXPECT_NEAR(a[0].in.t, 5 - h, EndpointTol(axis, 5, 2.5, h / 1.5));
  EXPECT_NEAR(a[0].out.t, 5 + h, EndpointTol(axis, 5, 2.5, h / 1.5));
  const Ray eq{Vec3(-5, 0, 0), Vec3(1, 0, 0)};
  const SpanList e = Shoot(spindle, eq);
  ASSERT_EQ(e.size(), 1u) << e.ToString();
  EXPECT_NEAR(e[0].in.t, 2.5, EndpointTol(eq, 2.5, 2.5));
  EXPECT_NEAR(e[0].out.t, 7.5, EndpointTol(eq, 7.5, 2.5));
  EXPECT_TRUE(spindle.Contains(Vec3(0, 0, 1)));
  EXPECT_TRUE(testing::CheckSolidPrimitive(spindle, 77, 2000));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Torus(Vec3(0, 0, 0), Vec3(1, 1, 0), 1, 1), 78, 2000));
}

TEST(Torus, RejectsInvalidParameters) {
  EXPECT_THROW(Torus(Vec3(0, 0, 0), Vec3(0, 0, 0), 1, 0.5), std::invalid_argument);
  EXPECT_THROW(Torus(Vec3(0, 0, 0), Vec3(0, 0, 1), 0, 0.5), std::invalid_argument);
  EXPECT_THROW(Torus(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, -0.5), std::invalid_argument);
  EXPECT_THROW(Torus(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, std::nan("")), std::invalid_argument);
}

// Reference roots: bracket sign changes of the signed distance on a fine grid in long double,
// then bisect. Only rays whose roots are well separated from each other are used (so the grid
// cannot miss a pair), with the tolerance scaled by each root's conditioning.
struct RefRoot {
  long double t, cosine;
};

int ReferenceRoots(const Torus& tor, const Ray& r, RefRoot* out) {
  using LD = long double;
  auto dist = [&](LD t) {
    const LD x = LD(r.o.x()) + t * LD(r.d.x()), y = LD(r.o.y()) + t * LD(r.d.y()),
             z = LD(r.o.z()) + t * LD(r.d.z());
    const LD rho = std::sqrt(x * x + y * y);
    return std::sqrt((rho - tor.major()) * (rho - tor.major()) + z * z) - tor.minor();
  };
  const LD len = std::sqrt(LD(r.d.squaredNorm()));
  const LD tc = -LD(r.o.dot(r.d)) / (len * len);
  const LD half = (tor.major() + tor.minor()) / len * 1.01L;
  const int steps = 2000;  // cells of ~1e-3: a pair of roots that close has cosines ~1e-3
  int n = 0;
  LD prevT = tc - half, prevF = dist(prevT);
  for (int i = 1; i <= steps && n < 4; ++i) {
    const LD t = tc - half + 2 * half * i / steps;
    const LD f = dist(t);
    if ((f < 0) != (prevF < 0)) {
      LD a = prevT, b = t;
      for (int k = 0; k < 200; ++k) {
        const LD m = 0.5L * (a + b);
        if ((dist(m) < 0) == (prevF < 0))
          a = m;
        else
          b = m;
      }
      const LD root = 0.5L * (a + b), e = 1e-9L * half;
      out[n++] = RefRoot{root, std::abs(dist(root + e) - dist(root - e)) / (2 * e * len)};
    }
    prevT = t;
    prevF = f;
  }
  return n;
}

TEST(TorusProperty, RootsMatchALongDoubleReference) {
  std::mt19937_64 rng(0x7025);
  std::uniform_real_distribution<double> u(-1, 1);
  int compared = 0;
  for (int i = 0; i < 3000; ++i) {
    const Ray r{Vec3(4 * u(rng), 4 * u(rng), 4 * u(rng)), Vec3(u(rng), u(rng), 0.5 * u(rng)) * 3};
    RefRoot ref[4];
    const int n = ReferenceRoots(kRing, r, ref);
    bool separated = true;
    for (int k = 0; k < n; ++k) separated = separated && ref[k].cosine > 0.05;
    if (!separated) continue;
    double t[4];
    const int m = kRing.Roots(r, t);
    ASSERT_EQ(m, n) << "seed 0x7025 ray " << i << " " << testing::Describe(r, {});
    for (int k = 0; k < n; ++k)
      EXPECT_NEAR(t[k], double(ref[k].t), EndpointTol(r, t[k], 1.25, double(ref[k].cosine)))
          << "ray " << i << " root " << k;
    ++compared;
  }
  EXPECT_GT(compared, 1000);
}

TEST(TorusProperty, RandomRaysAndTransforms) {
  EXPECT_TRUE(testing::CheckSolidPrimitive(kRing, 21));
  EXPECT_TRUE(
      testing::CheckSolidPrimitive(Torus(Vec3(1, -2, 0.5), Vec3(1, 2, 3), 2, 0.3), 22, 3000));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Torus(Vec3(0, 0, 0), Vec3(0, 1, 0), 1, 1e-3), 23, 3000));
  EXPECT_TRUE(
      testing::CheckSolidPrimitive(Torus(Vec3(1e3, 0, 0), Vec3(0, 0, 1), 1, 0.9), 24, 3000));
}

}  // namespace
}  // namespace csgrt
