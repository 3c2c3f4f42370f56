// The OpenSCAD reader's 2-D objects and extrusions: the exact mode against point membership
// written out in the test (crossings found by sampling and bisection, without the span code), the
// faceted mode against the meshes openscad exports, and the warnings and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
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

double DegreesOf(double y, double x) {
  double a = std::atan2(y, x) * 180 / kPi;
  return a < 0 ? a + 360 : a;
}

struct ExactCase {
  std::string csg;
  Membership inside;
  Bounds3 box;       // a box around the solid
  double tolerance;  // on t along unit rays (the flattened curves' deviation, or rounding)
};

// Random rays through the box; each span end of csgrt's tree equals a crossing of the membership
// function (openscad_exact_rays.h).
void ExpectExact(const ExactCase& c, int rays = 400, uint32_t seed = 1) {
  ExpectExactAlongRays(c.csg, c.inside, c.box.lo, c.box.hi, c.tolerance, rays, seed);
}

Bounds3 Box(const Vec3& lo, const Vec3& hi) {
  Bounds3 b;
  b.lo = lo;
  b.hi = hi;
  return b;
}

TEST(OpenScad2D, LinearExtrudeOfSquareMinusCircle) {
  ExpectExact(
      {"linear_extrude(height = 10, center = false, convexity = 1, scale = [1, 1], $fn = "
       "0, $fa = 12, $fs = 2) { difference() { square(size = [10, 10], center = true); "
       "circle($fn = 0, $fa = 12, $fs = 2, r = 2); } }",
       [](const Vec3& p) {
         return std::fabs(p.x()) <= 5 && std::fabs(p.y()) <= 5 &&
                p.x() * p.x() + p.y() * p.y() >= 4 && p.z() >= 0 && p.z() <= 10;
       },
       Box(Vec3(-6, -6, -1), Vec3(6, 6, 11)), 1e-9});
}

TEST(OpenScad2D, LinearExtrudeCentredWithScaleIsAFrustum) {
  ExpectExact({"linear_extrude(height = 6, center = true, scale = 0.5) square(4, center = true);",
               [](const Vec3& p) {
                 if (p.z() < -3 || p.z() > 3) return false;
                 const double sigma = 1 - 0.5 * (p.z() + 3) / 6;
                 return std::fabs(p.x()) <= 2 * sigma && std::fabs(p.y()) <= 2 * sigma;
               },
               Box(Vec3(-3, -3, -4), Vec3(3, 3, 4)), 1e-9});
}

TEST(OpenScad2D, LinearExtrudeUnequalScaleOfACircle) {
  ExpectExact({"linear_extrude(height = 4, scale = [2, 0.5]) translate([1, 0]) circle(r = 2);",
               [](const Vec3& p) {
                 if (p.z() < 0 || p.z() > 4) return false;
                 const double f = p.z() / 4, sx = 1 + f, sy = 1 - 0.5 * f;
                 const Vec2 q(p.x() / sx - 1, p.y() / sy);
                 return q.squaredNorm() <= 4;
               },
               Box(Vec3(-5, -3, -1), Vec3(7, 3, 5)), 1e-8});
}

TEST(OpenScad2D, LinearExtrudeTwistTurnsClockwise) {
  // Positive twist turns the section clockwise seen from +z: the point at height z lands in the
  // profile when turned back counter-clockwise by twist * z / height.
  ExpectExact({"linear_extrude(height = 5, twist = 90, slices = 3) square([4, 2]);",
               [](const Vec3& p) {
                 if (p.z() < 0 || p.z() > 5) return false;
                 const double a = 90 * p.z() / 5 * kPi / 180;
                 const double x = std::cos(a) * p.x() - std::sin(a) * p.y();
                 const double y = std::sin(a) * p.x() + std::cos(a) * p.y();
                 return x >= 0 && x <= 4 && y >= 0 && y <= 2;
               },
               Box(Vec3(-4.5, -4.5, -1), Vec3(4.5, 4.5, 6)), 1e-7});
}

TEST(OpenScad2D, RotateExtrudeWedgeOfACircleIsATorusPart) {
  ExpectExact(
      {"rotate_extrude(angle = 270, convexity = 2, $fn = 0, $fa = 12, $fs = 2) { "
       "multmatrix([[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) { "
       "circle(r = 2); } }",
       [](const Vec3& p) {
         const double r = std::hypot(p.x(), p.y());
         return (r - 5) * (r - 5) + p.z() * p.z() <= 4 && DegreesOf(p.y(), p.x()) <= 270;
       },
       Box(Vec3(-8, -8, -3), Vec3(8, 8, 3)), 1e-7});
}

TEST(OpenScad2D, RotateExtrudeOfAPolygonAndANegativeAngle) {
  const std::vector<Vec2> tri = {{1, 0}, {3, 0}, {2, 2}};
  ExpectExact({"rotate_extrude(angle = -120) polygon(points = [[1, 0], [3, 0], [2, 2]]);",
               [tri](const Vec3& p) {
                 const double a = DegreesOf(p.y(), p.x());
                 return InPolygon(tri, Vec2(std::hypot(p.x(), p.y()), p.z())) &&
                        (a == 0 || a >= 240);
               },
               Box(Vec3(-3.5, -3.5, -1), Vec3(3.5, 3.5, 3)), 1e-8});
}

TEST(OpenScad2D, PolygonPathsWithHolesAndSelfIntersectionsFillEvenOdd) {
  // A bow tie (crossing itself) and a square with a hole from paths.
  const std::vector<Vec2> bow = {{0, 0}, {4, 4}, {4, 0}, {0, 4}};
  const std::vector<Vec2> outer = {{6, 0}, {10, 0}, {10, 4}, {6, 4}};
  const std::vector<Vec2> hole = {{7, 1}, {9, 1}, {9, 3}, {7, 3}};
  ExpectExact(
      {"linear_extrude(2) { polygon(points = [[0, 0], [4, 4], [4, 0], [0, 4]]); "
       "polygon(points = [[6, 0], [10, 0], [10, 4], [6, 4], [7, 1], [9, 1], [9, 3], [7, 3]], "
       "paths = [[0, 1, 2, 3], [4, 5, 6, 7]], convexity = 2); }",
       [=](const Vec3& p) {
         const Vec2 q(p.x(), p.y());
         if (p.z() < 0 || p.z() > 2) return false;
         return InPolygon(bow, q) || (InPolygon(outer, q) && !InPolygon(hole, q));
       },
       Box(Vec3(-1, -1, -1), Vec3(11, 5, 3)), 1e-9});
}

TEST(OpenScad2D, TransformsOfTwoDObjectsActOnThePlane) {
  // rotate + non-uniform scale make an ellipse; the matrix's z row and translation are ignored.
  ExpectExact(
      {"linear_extrude(3) multmatrix([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 7], [0, 0, 0, "
       "1]]) rotate(30) scale([3, 1]) circle(1);",
       [](const Vec3& p) {
         if (p.z() < 0 || p.z() > 3) return false;
         const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
         const double x = p.x() - 2, y = p.y();
         const double u = c * x + s * y, v = -s * x + c * y;  // undo the rotation
         return (u / 3) * (u / 3) + v * v <= 1;
       },
       Box(Vec3(-2, -3, -1), Vec3(6, 3, 4)), 1e-9});
}

TEST(OpenScad2D, SmallExplicitFnIsOpenScadsPolygon) {
  // cylinder($fn = 6) is a hexagonal prism and circle($fn = 4) a diamond, vertex 0 on +x.
  auto hexagon = [](const Vec2& q, double r) {
    std::vector<Vec2> poly;
    for (int i = 0; i < 6; ++i)
      poly.emplace_back(r * std::cos(i * kPi / 3), r * std::sin(i * kPi / 3));
    return InPolygon(poly, q);
  };
  ExpectExact(
      {"cylinder(h = 2, r = 3, $fn = 6);",
       [&](const Vec3& p) { return p.z() >= 0 && p.z() <= 2 && hexagon(Vec2(p.x(), p.y()), 3); },
       Box(Vec3(-4, -4, -1), Vec3(4, 4, 3)), 1e-9});
  ExpectExact({"linear_extrude(1) circle(r = 2, $fn = 4);",
               [](const Vec3& p) {
                 return p.z() >= 0 && p.z() <= 1 && std::fabs(p.x()) + std::fabs(p.y()) <= 2;
               },
               Box(Vec3(-3, -3, -1), Vec3(3, 3, 2)), 1e-9});
  // Above the threshold the circle is round.
  ExpectExact(
      {"linear_extrude(1) circle(r = 2, $fn = 64);",
       [](const Vec3& p) { return p.z() >= 0 && p.z() <= 1 && p.x() * p.x() + p.y() * p.y() <= 4; },
       Box(Vec3(-3, -3, -1), Vec3(3, 3, 2)), 1e-9});
}

TEST(OpenScad2D, OffsetRoundIsWithinItsStatedDeviation) {
  // offset(r = 1) of a 2 x 2 square: the points within 1 of it. The exact mode flattens the arcs
  // to a millionth of the extent (4 here), so crossings move by at most that over the cosine.
  ExpectExact({"linear_extrude(1) offset(r = 1) square(2);",
               [](const Vec3& p) {
                 if (p.z() < 0 || p.z() > 1) return false;
                 const double dx = std::fmax(0, std::fabs(p.x() - 1) - 1);
                 const double dy = std::fmax(0, std::fabs(p.y() - 1) - 1);
                 return dx * dx + dy * dy <= 1;
               },
               Box(Vec3(-2, -2, -1), Vec3(4, 4, 2)), 2e-3});
}

// ---- Warnings and errors -------------------------------------------------------------------

std::vector<std::string> Warnings(const std::string& text) {
  std::vector<std::string> out;
  for (const Warning& w : Csg(text).warnings) out.push_back(w.ToString());
  return out;
}

bool Has(const std::vector<std::string>& v, const std::string& part) {
  for (const std::string& s : v)
    if (s.find(part) != std::string::npos) return true;
  return false;
}

TEST(OpenScad2D, MixedDimensionsWarnAndDropAsOpenScadDoes) {
  // The first non-empty child decides the dimension.
  const Scene s = Csg("union() {\n cube(1);\n square(3);\n}");
  ASSERT_TRUE(s.root);
  std::vector<std::string> w;
  for (const Warning& x : s.warnings) w.push_back(x.ToString());
  EXPECT_TRUE(Has(w, "t.csg:1:1: warning: Mixing 2D and 3D objects is not supported"))
      << ::testing::PrintToString(w);
  EXPECT_TRUE(Has(w, "t.csg:3:2: warning: Ignoring 2D child object for 3D operation"));
  // A 3-D child of an extrusion is dropped; nothing is left.
  const Scene e = Csg("linear_extrude(2) cube(1);");
  EXPECT_FALSE(e.root);
  EXPECT_TRUE(Has(Warnings("linear_extrude(2) cube(1);"),
                  "t.csg:1:19: warning: Ignoring 3D child object for 2D operation"));
}

TEST(OpenScad2D, WarningsForWhatOpenScadDrops) {
  EXPECT_TRUE(Has(Warnings("cube(1) sphere(1);"),
                  "t.csg:1:9: warning: module cube() does not support child modules"));
  EXPECT_TRUE(Has(Warnings("multmatrix([[1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0]]) cube(1);"),
                  "the matrix is singular"));
  EXPECT_TRUE(Has(Warnings("linear_extrude(1) scale([0, 1]) square(1);"),
                  "Scaling a 2D object with 0 - removing object"));
  // A 2-D model is drawn as OpenSCAD's preview draws it, and says so.
  const Scene plate = Csg("square(2);");
  ASSERT_TRUE(plate.root);
  const std::vector<std::string> w = Warnings("square(2);");
  EXPECT_TRUE(Has(w, "the model is 2-D")) << ::testing::PrintToString(w);
}

TEST(OpenScad2D, EmptyAsOpenScadMakesIt) {
  for (const char* empty :
       {"linear_extrude(height = 0) square(1);",
        "rotate_extrude(angle = 0) translate([1, 0]) "
        "square(1);",
        "linear_extrude(1) square(-1);", "linear_extrude(1) circle(0);",
        "linear_extrude(1) difference() { circle(0); square(1); }",
        "linear_extrude(1) intersection() { square(1); circle(0); }",
        "linear_extrude(1) intersection() { square(1); translate([5, 0]) square(1); }",
        "rotate_extrude() intersection() { translate([1, 0]) square(1); translate([5, 0]) "
        "square(1); }"})
    EXPECT_FALSE(Csg(empty).root) << empty;
}

TEST(OpenScad2D, ErrorsAreLocated) {
  ExpectCsgError("cube(1);\nrotate_extrude() translate([-1, 0]) square([2, 1]);", 2, 1,
                 "rotate_extrude");
  ExpectCsgError("linear_extrude(file = \"a.dxf\") square(1);", 1, 1, "extrude a child import()");
  ExpectCsgError(
      "linear_extrude(1) polygon(points = [[0, 0], [1, 0], [0, 1]], paths = [[0, 1, 3]]);", 1, 78,
      "a path index must be a whole number from 0 to 3 - 1");
  ExpectCsgError("linear_extrude(height = inf) square(1);", 1, 1, "the height must be finite");
  ExpectCsgError("linear_extrude(1) text(\"a\", halign = 3);", 1, 38,
                 "expected a string for halign");
}

// ---- The faceted mode against openscad's own STL ------------------------------------------

using OpenScad2DFaceted = OpenScadFacetedTest;

TEST_F(OpenScad2DFaceted, LinearExtrudeForms) {
  Compare("linear_extrude(10) square(5);");
  Compare("linear_extrude(height = 6, center = true, scale = [2, 0.5]) circle(3);");
  Compare("linear_extrude(height = 5, twist = 90, slices = 3) square([4, 2]);");
  Compare(
      "linear_extrude(height = 8, twist = -200, scale = 0.3, $fn = 9) translate([1, 0]) "
      "circle(2);");  // slices chosen by openscad
  Compare("linear_extrude(height = 4, scale = 0) square(3, center = true);");
}

TEST_F(OpenScad2DFaceted, RotateExtrudeForms) {
  Compare("rotate_extrude($fn = 7) translate([3, 0]) circle(1, $fn = 5);");
  Compare("rotate_extrude(angle = 90, $fn = 12) translate([5, 0]) square([1, 2]);");
  Compare("rotate_extrude(angle = -135) polygon([[1, 0], [4, 0], [2, 3]]);");
  Compare("rotate_extrude() translate([-6, 0]) circle(2);");  // the x <= 0 side
}

TEST_F(OpenScad2DFaceted, TwoDBooleansPolygonsAndOffsets) {
  Compare(
      "linear_extrude(2) difference() { square(10, center = true); circle(3); "
      "translate([4, 4]) circle(2); }");
  Compare("linear_extrude(2) intersection() { square(6); translate([3, 3]) circle(4); }");
  Compare(
      "linear_extrude(2) polygon([[0, 0], [6, 0], [6, 6], [0, 6], [2, 2], [4, 2], [4, 4], "
      "[2, 4]], paths = [[0, 1, 2, 3], [4, 5, 6, 7]]);");
  // (A self-crossing bow tie is compared in polygons_test.cpp against openscad's SVG: its STL
  // has two triangles meeting at one point, which is not a closed solid to compare spans with.)
  Compare("linear_extrude(2) offset(r = 1, $fn = 8) square(4);");
  Compare("linear_extrude(2) offset(delta = 1) polygon([[0, 0], [5, 0], [2, 4]]);");
  Compare("linear_extrude(2) offset(delta = 1, chamfer = true) square(4);");
  Compare("linear_extrude(2) offset(r = -1) square(6);");
  Compare("linear_extrude(2) rotate(30) scale([2, 1]) circle(2, $fn = 10);");
}

}  // namespace
}  // namespace csgrt
