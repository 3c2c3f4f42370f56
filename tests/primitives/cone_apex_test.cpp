// Lines through a cone's apex (to rounding: the origin is the apex minus 3 d in doubles). The
// side's quadratic has a double root at the apex: solved around the midpoint of the axis its
// roots split by sqrt(eps), a spurious span ~3e-8 long for lines outside the cone's angle
// (csg/stability's cone_rays_through_apex). Checked against the closed form: outside the angle
// at most a rounding-sized touch at the apex, inside it the chord from the apex to the base cap.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "primitives/cone.h"
#include "primitives/test_util.h"

namespace csgrt {
namespace {

using testing::EndpointTol;

void ExpectApexRays(const Vec3& base, const Vec3& apex, double radius, bool apexFirst,
                    uint64_t seed) {
  const Cone cone = apexFirst ? Cone(apex, base, 0, radius) : Cone(base, apex, radius, 0);
  const Vec3 axis = (apex - base).normalized();  // base -> apex
  const double h = (apex - base).norm();
  const double size = h + radius;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n;
  int outside = 0, inside = 0;
  for (int i = 0; i < 2000; ++i) {
    Vec3 d(n(rng), n(rng), n(rng));
    d.normalize();
    const Ray r{apex - 3 * d, d};
    // The angle to the axis against the half-angle atan(radius / h), with a margin for the
    // rounding of d and o (lines within it of a generator are left out: ill-conditioned).
    const double along = d.dot(axis), across = (d - along * axis).norm();
    const double margin = across * h - std::abs(along) * radius;  // > 0: outside the angle
    if (std::abs(margin) < 1e-6) continue;
    SpanList s;
    cone.Spans(r, TRange{-kInf, kInf}, 0, s);
    // Near the apex: a line within rounding (delta) of it meets the side over ~delta / sin of
    // its angle to the nearest generator; margin / |(h, radius)| is about that sine.
    const double tol = EndpointTol(r, 3, size, std::abs(margin) / std::hypot(h, radius));
    if (margin > 0) {
      ++outside;
      double length = 0;
      for (const Span& x : s) length += x.out.t - x.in.t;
      EXPECT_LE(length, tol) << i << ": " << s.ToString();
    } else {
      ++inside;
      // The nappe that holds the cone is on the base's side of the apex: from the apex to the
      // base's plane, along the ray in whichever order it meets them.
      const double tBase = 3 + (base - apex).dot(axis) / along;
      ASSERT_EQ(s.size(), 1u) << i << ": " << s.ToString();
      const double cosBase = std::abs(along);
      const double tIn = std::min(3.0, tBase), tOut = std::max(3.0, tBase);
      EXPECT_NEAR(s[0].in.t, tIn, tIn == 3 ? tol : EndpointTol(r, tIn, size, cosBase)) << i;
      EXPECT_NEAR(s[0].out.t, tOut, tOut == 3 ? tol : EndpointTol(r, tOut, size, cosBase)) << i;
    }
  }
  EXPECT_GT(outside, 500);
  EXPECT_GT(inside, 20);
}

TEST(ConeApex, LinesThroughTheApexOfAnAxisAlignedCone) {
  // The stability case's cone (apex at p1), and the same with the apex at p0.
  ExpectApexRays(Vec3(0, 0, -1), Vec3(0, 0, 1), 1, false, 54);
  ExpectApexRays(Vec3(0, 0, -1), Vec3(0, 0, 1), 1, true, 55);
}

TEST(ConeApex, LinesThroughTheApexOfAnObliqueCone) {
  ExpectApexRays(Vec3(0.3, -0.2, 0.1), Vec3(1.1, 0.7, -0.4), 0.6, false, 56);
  ExpectApexRays(Vec3(12.5, 3.25, -7), Vec3(11.75, 4.5, -5.5), 0.4, true, 57);
}

TEST(ConeApex, TheStabilityCasesRay) {
  const Cone cone(Vec3(0, 0, -1), Vec3(0, 0, 1), 1, 0);
  const Ray r{{-0.28126210200298479, 1.4236576902270228, 3.6256599953219992},
              {0.093754034000994926, -0.47455256340900759, -0.87521999844066645}};
  SpanList s;
  cone.Spans(r, TRange{0, kInf}, 0, s);
  // Was [3.0000000000000004, 3.0000000343549589].
  double length = 0;
  for (const Span& x : s) length += x.out.t - x.in.t;
  EXPECT_LE(length, EndpointTol(r, 3, 2)) << s.ToString();
}

}  // namespace
}  // namespace csgrt
