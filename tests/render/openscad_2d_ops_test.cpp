// The OpenSCAD reader's 2-D hull() and minkowski() (and the other 2-D operations of this file's
// kind): the exact mode against point membership written from the definitions (a convex
// combination of the parts, a distance to a set), found along rays by sampling and bisection
// without the span code; the faceted mode against the meshes openscad exports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/tree.h"
#include "primitives/profile/profile2d.h"
#include "render/openscad_exact_rays.h"
#include "render/openscad_test_helpers.h"
#include "render/readers/mesh_io.h"
#include "render/readers/openscad_csg.h"
#include "render/readers/openscad_scad.h"
#include "render/readers/scene_load.h"
#include "render/with_openscad.h"

namespace csgrt {
namespace {

// Random rays through [lo, hi]; every span end of csgrt's tree is a crossing of `inside`.
void ExpectExact(const std::string& csg, const Membership& inside, const Vec3& lo, const Vec3& hi,
                 double tolerance, int rays = 300) {
  ExpectExactAlongRays(csg, inside, lo, hi, tolerance, rays, 7);
}

// The minimum of a convex function on [0, 1] (golden-section search to the doubles).
double ConvexMin(const std::function<double(double)>& f) {
  double a = 0, b = 1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200 && b - a > 1e-16; ++i) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    (f(c) <= f(d) ? b : a) = f(c) <= f(d) ? d : c;
  }
  return std::min({f(a), f(b), f(0.5 * (a + b))});
}

double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - t * ab).norm();
}

// Within r of the polygon (inside it, or near an edge).
bool NearPolygon(const std::vector<Vec2>& poly, const Vec2& p, double r) {
  if (InPolygon(poly, p)) return true;
  for (size_t i = 0; i < poly.size(); ++i)
    if (SegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]) <= r) return true;
  return false;
}

bool Slab(const Vec3& p, double h) { return p.z() >= 0 && p.z() <= h; }

TEST(OpenScad2DOps, SlotIsWithinItsRadiusOfTheSegment) {
  ExpectExact(
      "linear_extrude(height = 2) hull() { circle(r = 1); translate([5, 0]) circle(r = 1); }",
      [](const Vec3& p) {
        return Slab(p, 2) && SegmentDistance(p.head<2>(), Vec2(0, 0), Vec2(5, 0)) <= 1;
      },
      Vec3(-2, -2, -1), Vec3(7, 2, 3), 1e-9);
}

TEST(OpenScad2DOps, HullOfUnequalCirclesIsTheirConvexCombinations) {
  // hull(D1 u D2) = the union over t of the disk at (1 - t) c1 + t c2 of radius (1 - t) r1 + t r2;
  // the distance to it less its radius is convex in t.
  const Vec2 c1(0, 0), c2(5, 1.5);
  const double r1 = 2, r2 = 0.75;
  ExpectExact(
      "linear_extrude(height = 1) hull() { circle(r = 2); translate([5, 1.5]) circle(r = 0.75); }",
      [&](const Vec3& p) {
        if (!Slab(p, 1)) return false;
        const Vec2 q = p.head<2>();
        return ConvexMin([&](double t) {
                 return (q - ((1 - t) * c1 + t * c2)).norm() - ((1 - t) * r1 + t * r2);
               }) <= 0;
      },
      Vec3(-3, -3, -0.5), Vec3(6.5, 3, 1.5), 1e-8, 120);
}

TEST(OpenScad2DOps, HullOfAnEllipseAndAPointIsTheirConvexCombinations) {
  // p is in hull(E u {q}) when p - t q lies in (1 - t) E for some t: |M^-1 (p - c - t (q - c))|
  // - (1 - t) <= 0, convex in t.
  const Vec2 q(6, 2);
  ExpectExact(
      "linear_extrude(height = 1) hull() { rotate(30) scale([2, 1]) circle(r = 1); "
      "translate([6, 2]) polygon([[0, 0], [0.000001, 0], [0, 0.000001]]); }",
      [&](const Vec3& p) {
        if (!Slab(p, 1)) return false;
        const double a = 30 * kPi / 180;
        Mat2 m;
        m << 2 * std::cos(a), -std::sin(a), 2 * std::sin(a), std::cos(a);
        const Mat2 inv = m.inverse();
        const Vec2 x = p.head<2>();
        return ConvexMin([&](double t) { return (inv * (x - t * q)).norm() - (1 - t); }) <= 1e-7;
      },
      Vec3(-2.5, -2, -0.5), Vec3(6.5, 2.5, 1.5), 1e-5, 120);
}

TEST(OpenScad2DOps, MinkowskiOfASquareAndACircleIsWithinTheRadiusOfTheSquare) {
  ExpectExact(
      "linear_extrude(height = 2) minkowski() { square([4, 2]); circle(r = 1); }",
      [](const Vec3& p) {
        const Vec2 d = (p.head<2>() - Vec2(2, 1)).cwiseAbs() - Vec2(2, 1);
        return Slab(p, 2) && d.cwiseMax(0.0).norm() <= 1;
      },
      Vec3(-2, -2, -1), Vec3(6, 4, 3), 1e-9);
}

TEST(OpenScad2DOps, MinkowskiOfANonConvexPolygonAndACircle) {
  const std::vector<Vec2> poly = {{0, 0}, {6, 0}, {6, 6}, {3, 2}, {0, 6}};
  ExpectExact(
      "linear_extrude(height = 1) minkowski() { polygon([[0, 0], [6, 0], [6, 6], [3, 2], "
      "[0, 6]]); circle(r = 0.5); }",
      [&](const Vec3& p) { return Slab(p, 1) && NearPolygon(poly, p.head<2>(), 0.5); },
      Vec3(-1, -1, -0.5), Vec3(7, 7, 1.5), 1e-9);
}

TEST(OpenScad2DOps, MinkowskiOfTwoCirclesAndAUnionOfSquares) {
  // Sums distribute over the union, and two circles sum to one of the radii's sum.
  ExpectExact(
      "linear_extrude(height = 1) minkowski() { union() { square(2); translate([4, 0]) "
      "square(2); } circle(r = 0.25); circle(r = 0.5); }",
      [](const Vec3& p) {
        if (!Slab(p, 1)) return false;
        for (double x0 : {0.0, 4.0}) {
          const Vec2 d = (p.head<2>() - Vec2(x0 + 1, 1)).cwiseAbs() - Vec2(1, 1);
          if (d.cwiseMax(0.0).norm() <= 0.75) return true;
        }
        return false;
      },
      Vec3(-1, -1, -0.5), Vec3(7, 3, 1.5), 1e-9);
}

TEST(OpenScad2DOps, RotateExtrudedSlotIsARoundedTube) {
  ExpectExact(
      "rotate_extrude() translate([3, 0]) hull() { circle(r = 0.5); translate([0, 2]) "
      "circle(r = 0.5); }",
      [](const Vec3& p) {
        const Vec2 q(std::hypot(p.x(), p.y()), p.z());
        return SegmentDistance(q, Vec2(3, 0), Vec2(3, 2)) <= 0.5;
      },
      Vec3(-4, -4, -1), Vec3(4, 4, 3), 1e-8);
}

TEST(OpenScad2DOps, HullOfPolygonsIsTheHullOfTheirVertices) {
  const std::vector<Vec2> hull = {{0, 0}, {2, 0}, {4, 3}, {4, 4}, {3, 4}, {0, 2}};
  ExpectExact(
      "linear_extrude(height = 1) hull() { square(2); translate([3, 3]) square(1); }",
      [&](const Vec3& p) { return Slab(p, 1) && InPolygon(hull, p.head<2>()); }, Vec3(-1, -1, -0.5),
      Vec3(5, 5, 1.5), 1e-9);
}

TEST(OpenScad2DOps, EmptyAsOpenScadMakesIt) {
  for (OpenScadFacets f : {OpenScadFacets::kExact, OpenScadFacets::kOpenScad})
    for (const char* empty : {"linear_extrude(1) minkowski() { circle(1); square(0); }",
                              "linear_extrude(1) hull() { square(0); }",
                              "linear_extrude(1) hull() { polygon([[0, 0], [1, 1], [2, 2]]); }",
                              "linear_extrude(1) hull() { }"})
      EXPECT_FALSE(Csg(empty, f).root) << empty;
}

// resize() measures the child as openscad tessellates it, in the exact mode too: a circle of
// radius 1 at $fs = 2 is openscad's pentagon (vertices at 72 i degrees), whose box is
// [cos 144, 1] x [sin 288, sin 72]; the exact circle gets the scale that box gives.
TEST(OpenScad2DOps, ResizeScalesByTheTessellatedBox) {
  const double d = kPi / 180;
  const double w = 1 - std::cos(144 * d), h = std::sin(72 * d) - std::sin(288 * d);
  const double sx = 4 / w, sy = 2 / h;
  ExpectExact(
      "linear_extrude(height = 1) resize(newsize = [4, 2, 0], auto = [0, 0, 0]) circle($fn = 0, "
      "$fa = 12, $fs = 2, r = 1);",
      [&](const Vec3& p) {
        return Slab(p, 1) && std::pow(p.x() / sx, 2) + std::pow(p.y() / sy, 2) <= 1;
      },
      Vec3(-2.5, -1.5, -0.5), Vec3(2.5, 1.5, 1.5), 1e-9);
  // A sphere of radius 1 at $fs = 2: 3 rings, the middle one that pentagon; auto takes x's
  // scale for y, z keeps 1.
  const double s = 3 / w;
  ExpectExact(
      "resize(newsize = [3, 0, 0], auto = [1, 1, 0]) sphere($fn = 0, $fa = 12, $fs = 2, r = 1);",
      [&](const Vec3& p) {
        return std::pow(p.x() / s, 2) + std::pow(p.y() / s, 2) + p.z() * p.z() <= 1;
      },
      Vec3(-2, -2, -1.2), Vec3(2, 2, 1.2), 1e-9);
  ExpectExact(
      "resize([8, 4, 2]) cube(1);",
      [](const Vec3& p) {
        return p.x() >= 0 && p.x() <= 8 && p.y() >= 0 && p.y() <= 4 && p.z() >= 0 && p.z() <= 2;
      },
      Vec3(-1, -1, -1), Vec3(9, 5, 3), 1e-9);
}

TEST(OpenScad2DOps, ResizeRefusesNegativeSizes) {
  try {
    Csg("cube(1);\nresize(newsize = [-1, 0, 0]) cube(1);");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(e.message().find("newsize"), std::string::npos) << e.what();
  }
}

// OpenSCAD's rotate([x, y, 0]) = Ry(y) Rx(x).
Mat3 RotXY(double xDeg, double yDeg) {
  const double x = xDeg * kPi / 180, y = yDeg * kPi / 180;
  Mat3 rx, ry;
  rx << 1, 0, 0, 0, std::cos(x), -std::sin(x), 0, std::sin(x), std::cos(x);
  ry << std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y);
  return ry * rx;
}

TEST(OpenScad2DOps, ProjectionCutOfASphereIsItsCircle) {
  // Cut 1 above its centre: the circle of radius sqrt(9 - 1).
  ExpectExact(
      "linear_extrude(height = 1) projection(cut = true) translate([0, 0, 1]) sphere(3);",
      [](const Vec3& p) { return Slab(p, 1) && p.head<2>().squaredNorm() <= 8; },
      Vec3(-3.5, -3.5, -0.5), Vec3(3.5, 3.5, 1.5), 1e-9);
}

TEST(OpenScad2DOps, ProjectionCutOfACubeMinusASphere) {
  const Mat3 r = RotXY(30, 20);
  ExpectExact(
      "linear_extrude(height = 1) projection(cut = true) rotate([30, 20, 0]) difference() { "
      "cube(4, center = true); sphere(2.3); }",
      [&](const Vec3& p) {
        const Vec3 q = r.transpose() * Vec3(p.x(), p.y(), 0);
        return Slab(p, 1) && q.cwiseAbs().maxCoeff() <= 2 && p.head<2>().squaredNorm() > 2.3 * 2.3;
      },
      Vec3(-3.5, -3.5, -0.5), Vec3(3.5, 3.5, 1.5), 1e-9);
}

TEST(OpenScad2DOps, ProjectionOutlinesOfAnEllipsoidAndABox) {
  // A point is in the shadow when its vertical line meets the solid: for the ellipsoid
  // |B (x - p0)| <= 1 the least |B ((p, 0) - p0) + z B e_z| over z; for the box, the three slab
  // intervals in z overlap.
  const Mat3 r = RotXY(30, 20);
  Mat3 a = r * Vec3(1, 2, 3).asDiagonal();
  const Mat3 b = a.inverse();
  const Vec3 p0 = r * Vec3(6, 0, 0);
  ExpectExact(
      "linear_extrude(height = 1) projection() rotate([30, 20, 0]) union() { cube([4, 2, 1]); "
      "translate([6, 0, 0]) scale([1, 2, 3]) sphere(1); }",
      [&](const Vec3& p) {
        if (!Slab(p, 1)) return false;
        const Vec3 v = b * (Vec3(p.x(), p.y(), 0) - p0), w = b * Vec3::UnitZ();
        if (v.squaredNorm() - std::pow(v.dot(w), 2) / w.squaredNorm() <= 1) return true;
        const Vec3 o = r.transpose() * Vec3(p.x(), p.y(), 0), d = r.transpose() * Vec3::UnitZ();
        const Vec3 hi(4, 2, 1);
        double lo = -kInf, up = kInf;
        for (int i = 0; i < 3; ++i) {
          if (d[i] == 0) {
            if (o[i] < 0 || o[i] > hi[i]) return false;
            continue;
          }
          const double t0 = (0 - o[i]) / d[i], t1 = (hi[i] - o[i]) / d[i];
          lo = std::max(lo, std::min(t0, t1));
          up = std::min(up, std::max(t0, t1));
        }
        return lo <= up;
      },
      Vec3(-2, -4, -0.5), Vec3(9, 4, 1.5), 1e-9);
}

TEST(OpenScad2DOps, ProjectionCutsOfCylinders) {
  // Tilted: the side's ellipse between the caps' lines; the caps cut it in the second.
  for (const auto& [deg, z0, h, ylo, yhi] :
       {std::tuple{60.0, -3.0, 6.0, -4.5, 4.5}, {80.0, 0.5, 2.0, -3.0, 0.0}}) {
    const Mat3 r = RotXY(deg, 0);
    const std::string csg = "linear_extrude(height = 1) projection(cut = true) rotate([" +
                            std::to_string(deg) + ", 0, 0]) translate([0, 0, " +
                            std::to_string(z0) + "]) cylinder(h = " + std::to_string(h) +
                            ", r = 2);";
    ExpectExact(
        csg,
        [&](const Vec3& p) {
          const Vec3 q = r.transpose() * Vec3(p.x(), p.y(), 0);
          return Slab(p, 1) && q.head<2>().squaredNorm() <= 4 && q.z() >= z0 && q.z() <= z0 + h;
        },
        Vec3(-2.5, ylo, -0.5), Vec3(2.5, yhi, 1.5), 1e-9);
  }
  // The axis along y, 0.5 above it: a rectangle of half-width sqrt(1 - 0.25).
  ExpectExact(
      "linear_extrude(height = 1) projection(cut = true) translate([0, 0, 0.5]) rotate([90, 0, "
      "0]) cylinder(h = 4, r = 1, center = true);",
      [](const Vec3& p) {
        return Slab(p, 1) && std::abs(p.x()) <= std::sqrt(0.75) && std::abs(p.y()) <= 2;
      },
      Vec3(-1.5, -2.5, -0.5), Vec3(1.5, 2.5, 1.5), 1e-9);
}

TEST(OpenScad2DOps, ProjectionOutlineOfATiltedCone) {
  // In the shadow when, along the vertical line, the least of |q.xy| - (2 - q.z / 5) over the
  // part with 0 <= q.z <= 5 (q = R^T x) is <= 0: convex in z.
  const Mat3 r = RotXY(0, 70);
  const Vec3 dz = r.transpose() * Vec3::UnitZ();
  ExpectExact(
      "linear_extrude(height = 1) projection() rotate([0, 70, 0]) cylinder(h = 5, r1 = 2, r2 = "
      "1);",
      [&](const Vec3& p) {
        if (!Slab(p, 1)) return false;
        const Vec3 o = r.transpose() * Vec3(p.x(), p.y(), 0);
        // q.z = o.z + z dz.z in [0, 5]
        const double za = (0 - o.z()) / dz.z(), zb = (5 - o.z()) / dz.z();
        const double lo = std::min(za, zb), hi = std::max(za, zb);
        return ConvexMin([&](double t) {
                 const Vec3 q = o + (lo + t * (hi - lo)) * dz;
                 return q.head<2>().norm() - (2 - q.z() / 5);
               }) <= 0;
      },
      Vec3(-2.5, -2.5, -0.5), Vec3(7, 2.5, 1.5), 1e-7, 120);
}

// ---- traced projections: outlines of cut solids, sections of cones ----

using Region = std::function<bool(const Vec2&)>;

// Whether some point within `radius` of p (32 directions, and p) disagrees with p: p is near
// the boundary of `inside`, where a traced polygon may differ from it.
bool NearBoundary(const Region& inside, const Vec2& p, double radius) {
  const bool here = inside(p);
  for (int k = 0; k < 32; ++k) {
    const double a = 2 * kPi * k / 32;
    for (double f : {0.5, 1.0})
      if (inside(p + f * radius * Vec2(std::cos(a), std::sin(a))) != here) return true;
  }
  return false;
}

// csgrt's linear_extrude(1) of a 2-D object at z = 0.5 against `want` on an n x n grid over
// [lo, hi], except at points within `deviation` of want's boundary.
void ExpectRegion(const Scene& scene, const Region& want, const Vec2& lo, const Vec2& hi,
                  double deviation, int n = 160) {
  const CsgTree tree = CompileSceneTree(scene);
  int compared = 0, in = 0, skipped = 0;
  EvalScratch scratch;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 p = lo + (hi - lo).cwiseProduct(Vec2((i + 0.5) / n, (j + 0.5) / n));
      if (NearBoundary(want, p, deviation)) {
        ++skipped;
        continue;
      }
      ++compared;
      const bool w = want(p);
      in += w;
      SpanList spans;
      tree.Spans(Ray{Vec3(p.x(), p.y(), -1), Vec3(1e-7, 0, 1)}, TRange{0, 3}, spans, scratch);
      ASSERT_EQ(!spans.empty(), w) << "at " << ToString(Vec3(p.x(), p.y(), 0));
    }
  EXPECT_GT(compared, n * n * 9 / 10);
  EXPECT_GT(in, compared / 10);
  EXPECT_LT(in, compared * 9 / 10) << "the region fills the whole window: widen it";
}

// The z-interval where a vertical line meets a solid, empty when lo > hi.
struct ZInterval {
  double lo = kInf, hi = -kInf;
  bool Empty() const { return lo > hi; }
};
ZInterval Cube(const Vec2& p, double half) {
  if (std::abs(p.x()) > half || std::abs(p.y()) > half) return {};
  return {-half, half};
}
ZInterval Ball(const Vec2& p, const Vec3& c, double r) {
  const double q = r * r - (p - c.head<2>()).squaredNorm();
  if (q < 0) return {};
  return {c.z() - std::sqrt(q), c.z() + std::sqrt(q)};
}
// The line meets a minus b when a reaches beyond b below or above.
bool Minus(const ZInterval& a, const ZInterval& b) {
  if (a.Empty()) return false;
  return b.Empty() || a.lo < b.lo || a.hi > b.hi;
}

double Cell(double extent) { return extent / 1024; }

TEST(OpenScad2DOps, ProjectionOutlinesOfACubeMinusACylinder) {
  // Vertical: the cylinder's interval is the whole line inside its disk: a square with a hole.
  const Scene vertical =
      Csg("linear_extrude(height = 1) projection() difference() { cube(4, center = true); "
          "cylinder(h = 6, r = 1.2, center = true); }");
  ExpectRegion(
      vertical,
      [](const Vec2& p) {
        const ZInterval c = p.squaredNorm() <= 1.44 ? ZInterval{-3, 3} : ZInterval{};
        return Minus(Cube(p, 2), c);
      },
      Vec2(-2.5, -2.5), Vec2(2.5, 2.5), 2 * Cell(4));
  // Horizontal (along x): |z| <= sqrt(1.44 - y^2) is left out, the rest of the column remains:
  // the full square.
  const Scene horizontal =
      Csg("linear_extrude(height = 1) projection() difference() { cube(4, center = true); "
          "rotate([0, 90, 0]) cylinder(h = 6, r = 1.2, center = true); }");
  ExpectRegion(
      horizontal,
      [](const Vec2& p) {
        const double q = 1.44 - p.y() * p.y();
        const ZInterval c =
            q >= 0 && std::abs(p.x()) <= 3 ? ZInterval{-std::sqrt(q), std::sqrt(q)} : ZInterval{};
        return Minus(Cube(p, 2), c);
      },
      Vec2(-3, -3), Vec2(3, 3), 2 * Cell(4));
  // The tracer's deviation is stated in a warning.
  bool warned = false;
  for (const Warning& w : vertical.warnings)
    warned |= w.ToString().find("traced on a grid") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(OpenScad2DOps, ProjectionOutlineOfALens) {
  // Two spheres of radius 3 whose centres are 2 apart along z: the lens's rim has radius
  // sqrt(9 - 1); the vertical line meets it where both intervals overlap.
  const Scene lens =
      Csg("linear_extrude(height = 1) projection() translate([1, 0.5, 0]) intersection() { "
          "sphere(3); translate([0, 0, 2]) sphere(3); }");
  const double rim = std::sqrt(8.0);
  ExpectRegion(
      lens,
      [](const Vec2& p) {
        const Vec2 q = p - Vec2(1, 0.5);
        const ZInterval a = Ball(q, Vec3(0, 0, 0), 3), b = Ball(q, Vec3(0, 0, 2), 3);
        return !a.Empty() && !b.Empty() && std::max(a.lo, b.lo) <= std::min(a.hi, b.hi);
      },
      Vec2(1 - 3.5, 0.5 - 3.5), Vec2(1 + 3.5, 0.5 + 3.5), 2 * Cell(6));
  // And the closed form: the circle of the rim's radius.
  ExpectRegion(
      lens, [&](const Vec2& p) { return (p - Vec2(1, 0.5)).norm() <= rim; },
      Vec2(1 - 3.5, 0.5 - 3.5), Vec2(1 + 3.5, 0.5 + 3.5), 2 * Cell(6));
}

TEST(OpenScad2DOps, ProjectionCutOfATiltedCone) {
  // The plane z = 0 cuts a cone (r1 = 2, r2 = 1, h = 5) tilted by 60 degrees about x, moved
  // down by 2: q = R^T x + (0, 0, 2) is in it when 0 <= q.z <= 5 and |q.xy| <= 2 - q.z / 5
  // (an ellipse piece clipped by a cap's line).
  const Mat3 r = RotXY(60, 0);
  const Scene cone =
      Csg("linear_extrude(height = 1) projection(cut = true) rotate([60, 0, 0]) translate([0, 0, "
          "-2]) cylinder(h = 5, r1 = 2, r2 = 1);");
  ExpectRegion(
      cone,
      [&](const Vec2& p) {
        const Vec3 q = r.transpose() * Vec3(p.x(), p.y(), 0) + Vec3(0, 0, 2);
        return q.z() >= 0 && q.z() <= 5 && q.head<2>().norm() <= 2 - q.z() / 5;
      },
      Vec2(-3, -6), Vec2(3, 6), 2 * Cell(10));
}

using OpenScad2DOpsFaceted = OpenScadFacetedTest;

TEST_F(OpenScad2DOpsFaceted, Hulls) {
  Compare("linear_extrude(2) hull() { circle(1); translate([5, 0]) circle(1); }");
  Compare("linear_extrude(2) hull() { circle(2, $fn = 7); translate([5, 1.5]) circle(0.75); }");
  Compare(
      "linear_extrude(1) hull() { rotate(30) scale([2, 1]) circle(1); translate([6, 2]) "
      "square(0.5); }");
  Compare(
      "rotate_extrude() translate([3, 0]) hull() { circle(0.5); translate([0, 2]) square(1); }");
  Compare(
      "linear_extrude(1) rotate(20) hull() { for (i = [0 : 3]) translate([i, i * i]) circle(0.5); "
      "}");
}

TEST_F(OpenScad2DOpsFaceted, MinkowskiSums) {
  Compare("linear_extrude(2) minkowski() { square([4, 2]); circle(1); }");
  Compare(
      "linear_extrude(1) minkowski() { polygon([[0, 0], [6, 0], [6, 6], [3, 2], [0, 6]]); "
      "circle(0.5); }");
  Compare(
      "linear_extrude(1) minkowski() { difference() { square(6); translate([2, 2]) square(2); } "
      "rotate(45) square(0.5, center = true); circle(0.3, $fn = 6); }");
  Compare("linear_extrude(1) translate([2, 1]) minkowski() { square(3); circle(1); }");
}

TEST_F(OpenScad2DOpsFaceted, Projections) {
  Compare("linear_extrude(1) projection(cut = true) translate([0, 0, 1]) sphere(3);");
  Compare(
      "linear_extrude(1) projection() rotate([30, 20, 0]) union() { cube([4, 2, 1]); "
      "translate([6, 0, 0]) scale([1, 2, 3]) sphere(1); }");
  Compare(
      "linear_extrude(1) projection(cut = true) rotate([30, 20, 0]) difference() { cube(4, center "
      "= true); sphere(2.3); }");
  Compare(
      "linear_extrude(1) projection(cut = true) rotate([60, 0, 0]) cylinder(h = 6, r = 1, "
      "center = true);");
  Compare("linear_extrude(1) projection() rotate([0, 90, 0]) cylinder(h = 5, r1 = 2, r2 = 1);");
}

// A traced outline of the faceted tree against openscad's STL of the same model: membership
// at z = 0.5 on a grid, except within two cells of the STL's boundary.
// openscad evaluates a difference or intersection to a mesh and unites its triangles' shadows;
// csgrt's --facets=openscad does the same (CGAL's corefinement), so the outline is openscad's.
TEST_F(OpenScad2DOpsFaceted, OutlinesOfBooleans) {
  Compare(
      "linear_extrude(1) projection() difference() { cube(10, center = true); cylinder(h = 12, "
      "r = 3, center = true); }");
  Compare(
      "linear_extrude(1) projection() rotate([30, 20, 0]) intersection() { sphere(4); "
      "translate([0, 0, 3]) sphere(4); }");
  Compare(
      "linear_extrude(1) projection() rotate([90, 0, 0]) difference() { cube([8, 8, 2], center = "
      "true); cylinder(h = 3, r = 2, center = true); translate([0, 0, -2]) cube([2, 9, 4]); }");
  Compare(
      "linear_extrude(2) projection() { difference() { sphere(5); cube(6, center = true); } "
      "translate([12, 0, 0]) intersection() { cube(4, center = true); rotate([45, 45, 0]) "
      "cube(4, center = true); } }");
}

TEST_F(OpenScad2DOpsFaceted, Resizes) {
  Compare("resize([10, 0, 0], auto = true) sphere(2);");
  Compare("linear_extrude(1) resize([4, 3]) circle(1);");
  Compare("resize([5, 0, 2]) union() { cube(1); translate([2, 0, 0]) cube(1); }");
  Compare("resize([6, 6, 6]) cylinder(h = 2, r = 1, $fn = 12);");
  Compare("resize([0, 3, 0], auto = [true, false, true]) rotate([0, 0, 30]) cube([1, 2, 3]);");
}

}  // namespace
}  // namespace csgrt
