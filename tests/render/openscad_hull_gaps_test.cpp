// hull() and minkowski() of three extrusions the exact mode used to refuse or take a minute over:
// a region whose hole touches its outline at a point, a linear_extrude whose top collapses to a
// segment, and a twisted non-convex profile summed with a sphere. Each against membership written
// from the definition (distances to the solids), and the faceted mode against openscad's STL.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "csg/reference/convex_decomposition.h"
#include "csg/tree.h"
#include "primitives/profile/profile2d.h"  // Vec2, which openscad_exact_rays.h uses
#include "render/openscad_exact_rays.h"
#include "render/openscad_test_helpers.h"

namespace csgrt {
namespace {

// The distance from p to the closed segment ab.
double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - a - s * d).norm();
}

// The distance from p to the region of the paths (even-odd): 0 inside.
double RegionDistance(const std::vector<std::vector<Vec2>>& paths, const Vec2& p) {
  bool inside = false;
  double best = kInf;
  for (const auto& path : paths) {
    inside ^= InPolygon(path, p);
    for (size_t k = 0; k < path.size(); ++k)
      best = std::min(best, SegmentDistance(p, path[k], path[(k + 1) % path.size()]));
  }
  return inside ? 0 : best;
}

// The deviation a warning of the scene states ("... (deviation X)"); 0 without one.
double StatedDeviation(const Scene& scene) {
  double d = 0;
  for (const Warning& w : scene.warnings) {
    const size_t at = w.message.find("(deviation ");
    if (at != std::string::npos) d = std::max(d, std::stod(w.message.substr(at + 11)));
  }
  return d;
}

// The minimum over lambda in [0, 1] of a convex function (ternary search).
double MinOverLambda(const std::function<double(double)>& f) {
  double a = 0, b = 1;
  for (int k = 0; k < 100; ++k) {
    const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
    if (f(m1) < f(m2))
      b = m2;
    else
      a = m1;
  }
  return std::min({f(0.5 * (a + b)), f(0), f(1)});
}

// csgrt's solid against a function F of the point that is at most `tolerance` wherever the true
// solid is within the stated deviation of it, and at least -tolerance wherever the true solid's
// complement is (a distance to the solid minus a radius, say): every sampled point csgrt has
// inside must have F <= tolerance, every one outside F >= -tolerance, and every span end (a point
// of csgrt's surface) |F| <= tolerance. Rays through the box [lo, hi].
void ExpectWithinOfTheDefinition(const Scene& scene, const std::function<double(const Vec3&)>& F,
                                 const Vec3& lo, const Vec3& hi, double tolerance, int rays) {
  const CsgTree tree = CompileSceneTree(scene);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 size = hi - lo;
  const double scale = size.norm();
  EvalScratch scratch;
  SpanList spans;
  int inside = 0, samples = 0, ends = 0;
  for (int i = 0; i < rays; ++i) {
    const Vec3 target = lo + size.cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    const Vec3 dir = (Vec3(u(rng), u(rng), u(rng)) - Vec3::Constant(0.5)).normalized();
    const Ray r{target - scale * dir, dir};
    tree.Spans(r, TRange{0, 2 * scale}, spans, scratch);
    for (size_t k = 0; k < 2 * spans.size(); ++k) {
      const double t = spans.BoundaryAt(k).t;
      if (!(t > 0 && t < 2 * scale)) continue;
      ++ends;
      EXPECT_LE(std::abs(F(r.At(t))), tolerance) << "ray " << i << " end " << k;
    }
    for (int k = 0; k < 24; ++k) {
      const double t = 2 * scale * (k + u(rng)) / 24;
      bool in = false;
      for (const Span& s : spans) in |= s.in.t < t && t < s.out.t;
      const double f = F(r.At(t));
      ++samples;
      inside += in;
      if (in)
        EXPECT_LE(f, tolerance) << "ray " << i << " t " << t;
      else
        EXPECT_GE(f, -tolerance) << "ray " << i << " t " << t;
    }
  }
  EXPECT_GT(inside, samples / 20) << "too few samples inside the solid";
  EXPECT_GT(ends, rays / 2) << "too few rays hit the solid";
}

const std::vector<std::vector<Vec2>> kNotch = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}},
                                               {{5, 0}, {7, 4}, {3, 4}}};
const char* kNotchCsg =
    "linear_extrude(height = 2, center = false) { polygon(points = [[0, 0], [10, 0], [10, 10], "
    "[0, 10], [5, 0], [7, 4], [3, 4]], paths = [[0, 1, 2, 3], [4, 5, 6]]); }";

TEST(OpenScadHullGaps, MinkowskiOfAHoleTouchingItsOutline) {
  if (!ConvexDecompositionAvailable()) GTEST_SKIP() << "built without the CGAL reference";
  const std::string model = std::string("minkowski() { ") + kNotchCsg + " sphere(r = 0.5); }";
  const Scene scene = Csg(model);
  EXPECT_EQ(StatedDeviation(scene), 0);  // convex prisms and an exact sphere: exact
  // Within 0.5 of the notched prism.
  auto inside = [](const Vec3& p) {
    const double dz = std::max({0.0, -p.z(), p.z() - 2});
    return std::hypot(RegionDistance(kNotch, Vec2(p.x(), p.y())), dz) <= 0.5;
  };
  ExpectExactAlongRays(model, inside, Vec3(-0.6, -0.6, -0.6), Vec3(10.6, 10.6, 2.6), 1e-6, 240, 3);
  // openscad's own mesh of this region pinches where the hole touches (openscad: "The given mesh
  // is not closed"); the faceted mode refuses it too, with the reason, rather than crash CGAL.
  try {
    Csg(model, OpenScadFacets::kOpenScad);
    ADD_FAILURE() << "the faceted mode took a pinched mesh";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("not a manifold"), std::string::npos) << e.what();
  }
}

TEST(OpenScadHullGaps, HullOfAHoleTouchingItsOutline) {
  const std::string model =
      std::string("hull() { ") + kNotchCsg +
      " multmatrix([[1, 0, 0, 5], [0, 1, 0, -3], [0, 0, 1, 1], [0, 0, 0, 1]]) "
      "{ sphere(r = 1); } }";
  // The hull of the box [0, 10]^2 x [0, 2] and the ball B(c, 1) (the notch changes nothing): the
  // union over lambda of lambda box + (1 - lambda) ball, so p is in it iff the distance from
  // p - (1 - lambda) c to lambda box is at most 1 - lambda for some lambda (convex in lambda).
  auto F = [](const Vec3& p) {
    auto f = [&](double lambda) {
      const Vec3 c(5, -3, 1), q = p - (1 - lambda) * c;
      const Vec3 lo = lambda * Vec3(0, 0, 0), hi = lambda * Vec3(10, 10, 2);
      const Vec3 d = (lo - q).cwiseMax(q - hi).cwiseMax(Vec3::Zero());
      return d.norm() - (1 - lambda);
    };
    return MinOverLambda(f);
  };
  const Scene scene = Csg(model);
  EXPECT_EQ(StatedDeviation(scene), 0);
  ExpectWithinOfTheDefinition(scene, F, Vec3(-0.5, -4.5, -0.5), Vec3(10.5, 10.5, 2.5), 1e-7, 150);
}

// The wedge linear_extrude(height = 5, scale = [0, 1]) square(4, center = true): x within
// 2 (1 - z / 5), |y| <= 2, 0 <= z <= 5. Its distance: y apart, and a triangle's in the xz plane.
double WedgeDistance(const Vec3& p) {
  const Vec2 q(p.x(), p.z());
  const std::vector<Vec2> triangle = {{-2, 0}, {2, 0}, {0, 5}};
  const double dxz = RegionDistance({triangle}, q);
  return std::hypot(std::max(0.0, std::abs(p.y()) - 2), dxz);
}

TEST(OpenScadHullGaps, HullOfATopCollapsedToASegment) {
  const std::string model =
      "hull() { linear_extrude(height = 5, center = false, scale = [0, 1]) { square(size = [4, 4], "
      "center = true); } multmatrix([[1, 0, 0, 8], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) { "
      "sphere(r = 1); } }";
  const Scene scene = Csg(model);
  const double deviation = StatedDeviation(scene);
  EXPECT_LT(deviation, 1e-2);
  // The hull of the wedge W and the ball B(c, 1): p is in it iff for some lambda in [0, 1]
  // dist(p - (1 - lambda) c, lambda W) <= 1 - lambda, a convex function of lambda (its
  // minimum, a Lipschitz-1 function of p, is <= 0 exactly in the hull).
  auto F = [](const Vec3& p) {
    const Vec3 c(8, 0, 0);
    auto f = [&](double lambda) {
      const Vec3 q = p - (1 - lambda) * c;
      const double toWedge = lambda > 0 ? lambda * WedgeDistance(q / lambda) : q.norm();
      return toWedge - (1 - lambda);
    };
    return MinOverLambda(f);
  };
  ExpectWithinOfTheDefinition(scene, F, Vec3(-2.5, -2.5, -1.5), Vec3(9.5, 2.5, 5.5),
                              deviation + 1e-9, 150);
  // A point top (scale 0), turned: hulled through its tessellation too.
  const Scene pyramid = Csg(
      "hull() { linear_extrude(height = 5, center = false, scale = 0, twist = 90) { "
      "square(size = [4, 4], center = true); } multmatrix([[1, 0, 0, 8], [0, 1, 0, 0], [0, 0, 1, "
      "0], [0, 0, 0, 1]]) { sphere(r = 1); } }");
  EXPECT_GT(StatedDeviation(pyramid), 0);
}

TEST(OpenScadHullGaps, MinkowskiOfATwistedNonConvexProfileIsFast) {
  const std::string model =
      "minkowski() { linear_extrude(height = 5, center = false, twist = 90, slices = 10) { "
      "polygon(points = [[0, 0], [4, 0], [4, 4], [2, 1.5], [0, 4]]); } sphere(r = 0.5); }";
  const Scene scene = Csg(model);
  const double deviation = StatedDeviation(scene);
  EXPECT_GT(deviation, 0);
  EXPECT_LT(deviation, 1e-2);
  const std::vector<std::vector<Vec2>> profile = {{{0, 0}, {4, 0}, {4, 4}, {2, 1.5}, {0, 4}}};
  // The distance to the twisted solid: over the heights z' of its sections (the profile turned
  // by -90 z' / 5 degrees), sampled every 1e-3. The samples overestimate it by at most half a
  // step times the Lipschitz bound 1 + (pi / 2 / 5) |q|max (|q|max = sqrt(32)).
  const double step = 1e-3, overestimate = 0.5 * step * (1 + kPi / 10 * std::sqrt(32.0));
  auto F = [&](const Vec3& p) {
    const double zlo = std::max(0.0, p.z() - 0.6), zhi = std::min(5.0, p.z() + 0.6);
    if (zlo > zhi) return std::min(std::abs(p.z()), std::abs(p.z() - 5));  // > 0.6: outside
    double best = kInf;
    for (double z = zlo; z <= zhi + 0.5 * step; z += step) {
      const double zc = std::min(z, zhi), turn = kPi / 2 * zc / 5;  // undo the -turn
      const Vec2 q(std::cos(turn) * p.x() - std::sin(turn) * p.y(),
                   std::sin(turn) * p.x() + std::cos(turn) * p.y());
      best = std::min(best, std::hypot(p.z() - zc, RegionDistance(profile, q)));
    }
    return best - 0.5;
  };
  ExpectWithinOfTheDefinition(scene, F, Vec3(-1, -5, -0.6), Vec3(6.2, 4.6, 5.6),
                              deviation + overestimate, 60);
}

TEST_F(OpenScadFacetedTest, HullAndMinkowskiGapsMatchOpenScad) {
  Compare(
      "hull() { linear_extrude(height=5, scale=[0,1]) square(4, center=true); "
      "translate([8,0,0]) sphere(1); }",
      400);
  Compare(
      "hull() { linear_extrude(height=5, scale=0, twist=90, slices=6) square(4, center=true); "
      "translate([8,0,0]) sphere(1); }",
      400);
  if (!ConvexDecompositionAvailable()) return;
  Compare(
      "minkowski() { linear_extrude(height=5, twist=90, slices=4) "
      "polygon([[0,0],[4,0],[4,4],[2,1.5],[0,4]]); sphere(0.5, $fn=8); }",
      400);
}

}  // namespace
}  // namespace csgrt
