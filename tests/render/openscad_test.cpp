// The OpenSCAD readers: every .csg construct and modifier, every error, OpenSCAD's tessellation
// against the meshes openscad itself exports, .scad through openscad, and the camera conventions.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/tree.h"
#include "primitives/mesh.h"
#include "render/readers/mesh_io.h"
#include "render/readers/openscad_camera.h"
#include "render/readers/openscad_csg.h"
#include "render/readers/openscad_facets.h"
#include "render/readers/openscad_scad.h"
#include "render/readers/scene_load.h"
#include "render/with_openscad.h"

namespace csgrt {
namespace {

const std::string kData = std::string(CSGRT_SOURCE_DIR) + "/tests/data/openscad/";

Scene Csg(const std::string& text, OpenScadFacets f = OpenScadFacets::kExact) {
  return ReadOpenScadCsg(text, "t.csg", f);
}

// The spans' endpoints along a ray over the whole line.
std::vector<double> Ends(const CsgTree& tree, const Vec3& o, const Vec3& d) {
  EvalScratch scratch;
  SpanList out;
  tree.Spans(Ray{o, d}, TRange{-kInf, kInf}, out, scratch);
  std::vector<double> v;
  for (const Span& s : out) {
    v.push_back(s.in.t);
    v.push_back(s.out.t);
  }
  return v;
}

std::vector<double> EndsOf(const std::string& text, const Vec3& o, const Vec3& d,
                           OpenScadFacets f = OpenScadFacets::kExact) {
  const Scene s = Csg(text, f);
  return Ends(CompileSceneTree(s), o, d);
}

// Expects an InputError at line:col whose message contains `part`.
void ExpectError(const std::string& text, int line, int col, const std::string& part) {
  try {
    Csg(text);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.csg");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), col) << e.what();
    EXPECT_NE(e.message().find(part), std::string::npos) << e.what();
  }
}

void ExpectNear(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size()) << ::testing::PrintToString(got);
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12 * 16) << i;
}

const Vec3 kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

// ---- Constructs -------------------------------------------------------------------------------

TEST(OpenScadCsg, CubeCornerOrCentredScalarOrVector) {
  ExpectNear(EndsOf("cube(size = [1, 2, 3], center = false);", Vec3(-5, 0.5, 0.5), kX), {5, 6});
  ExpectNear(EndsOf("cube(size = [1, 2, 3], center = true);", Vec3(0, 0, -5), kZ), {3.5, 6.5});
  ExpectNear(EndsOf("cube(2);", Vec3(1, 1, -5), kZ), {5, 7});
  ExpectNear(EndsOf("cube();", Vec3(0.5, 0.5, -5), kZ), {5, 6});  // default size 1
  EXPECT_TRUE(EndsOf("cube(size = [0, 1, 1]);", Vec3(0, 0.5, 0.5), kX).empty());
  EXPECT_TRUE(EndsOf("cube(size = -1);", Vec3(-0.5, -0.5, -5), kZ).empty());
}

TEST(OpenScadCsg, SphereRadiusOrDiameter) {
  ExpectNear(EndsOf("sphere($fn = 0, $fa = 12, $fs = 2, r = 2);", Vec3(-5, 0, 0), kX), {3, 7});
  ExpectNear(EndsOf("sphere(d = 2);", Vec3(-5, 0, 0), kX), {4, 6});
  ExpectNear(EndsOf("sphere(3);", Vec3(0, 0, -5), kZ), {2, 8});
  EXPECT_TRUE(EndsOf("sphere(r = 0);", Vec3(-5, 0, 0), kX).empty());
}

TEST(OpenScadCsg, CylinderAndConeForms) {
  const Vec3 up(0.25, 0, -5);
  ExpectNear(EndsOf("cylinder($fn = 0, $fa = 12, $fs = 2, h = 2, r1 = 1, r2 = 1, center = "
                    "false);",
                    up, kZ),
             {5, 7});
  ExpectNear(EndsOf("cylinder(h = 2, r = 1, center = true);", up, kZ), {4, 6});
  ExpectNear(EndsOf("cylinder(h = 4, d = 4);", Vec3(-5, 0, 1), kX), {3, 7});
  // A cone: radius 2 at the bottom, 0 at the top; along x at z = 1 the radius is 1.
  ExpectNear(EndsOf("cylinder(h = 2, r1 = 2, r2 = 0);", Vec3(-5, 0, 1), kX), {4, 6});
  ExpectNear(EndsOf("cylinder(h = 2, d1 = 4, d2 = 0, center = true);", Vec3(-5, 0, 0), kX), {4, 6});
  // d1/d2 override r1/r2, r2 overrides r.
  ExpectNear(EndsOf("cylinder(h = 2, r = 5, r2 = 1, d1 = 2);", Vec3(-5, 0, 1), kX), {4, 6});
  EXPECT_TRUE(EndsOf("cylinder(h = 0, r = 1);", up, kZ).empty());
  EXPECT_TRUE(EndsOf("cylinder(h = 1, r1 = 0, r2 = 0);", up, kZ).empty());
  EXPECT_TRUE(EndsOf("cylinder(h = 1, r = -1);", up, kZ).empty());
}

TEST(OpenScadCsg, PolyhedronClockwiseFacesAnyPolygon) {
  // A unit cube with quad faces, clockwise seen from outside (OpenSCAD's convention).
  const std::string cube =
      "polyhedron(points = [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1],[1,1,1],[0,1,1]], "
      "faces = [[0,1,2,3],[4,5,1,0],[7,6,5,4],[5,6,2,1],[6,7,3,2],[7,4,0,3]], convexity = 1);";
  const Scene s = Csg(cube);
  const CsgTree t = CompileSceneTree(s);
  ExpectNear(Ends(t, Vec3(0.5, 0.5, -5), kZ), {5, 6});
  EXPECT_TRUE(t.Contains(Vec3(0.5, 0.5, 0.5)));
  // Outward normals: faces were reversed to counter-clockwise.
  EvalScratch scratch;
  SpanList out;
  const Ray r{Vec3(0.5, 0.5, -5), kZ};
  t.Spans(r, TRange{0, kInf}, out, scratch);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_LT(t.WorldNormal(r, out[0].in).z(), 0);
  // A non-convex (L-shaped) prism: the L faces need ear clipping, a fan would cover the notch.
  const std::string ell =
      "polyhedron(points = [[0,0,0],[2,0,0],[2,1,0],[1,1,0],[1,2,0],[0,2,0],"
      "[0,0,1],[2,0,1],[2,1,1],[1,1,1],[1,2,1],[0,2,1]], faces = ["
      "[0,1,2,3,4,5], [11,10,9,8,7,6], [0,6,7,1], [1,7,8,2], [2,8,9,3], [3,9,10,4], [4,10,11,5], "
      "[5,11,6,0]]);";
  const Scene l = Csg(ell);
  const CsgTree lt = CompileSceneTree(l);
  EXPECT_TRUE(Ends(lt, Vec3(1.5, 1.5, -5), kZ).empty());  // the notch
  ExpectNear(Ends(lt, Vec3(0.5, 1.5, -5), kZ), {5, 6});
  ExpectNear(Ends(lt, Vec3(1.5, 0.5, -5), kZ), {5, 6});
}

TEST(OpenScadCsg, PolyhedronRepeatedPointsAreMerged) {
  // A tetrahedron whose apex is listed twice: closed once identical points are one vertex.
  const std::string tet =
      "polyhedron(points = [[0,0,0],[1,0,0],[0,1,0],[0,0,1],[0,0,1]], "
      "faces = [[0,1,2],[0,3,1],[0,2,4],[1,3,2]]);";
  const CsgTree t = CompileSceneTree(Csg(tet));
  EXPECT_TRUE(t.Contains(Vec3(0.1, 0.1, 0.1)));
}

TEST(OpenScadCsg, MultmatrixRowMajorAndShorthands) {
  ExpectNear(EndsOf("multmatrix([[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n"
                    "\tcube(size = [1, 1, 1], center = true);\n}\n",
                    Vec3(0, 0, 0), kX),
             {9.5, 10.5});
  // Rotation by 90 degrees about z written as OpenSCAD prints it (exact 0 and 1).
  ExpectNear(EndsOf("multmatrix([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
                    "cube(size = [3, 1, 1]);",
                    Vec3(-0.5, -5, 0.5), kY),
             {5, 8});
  // translate, scale, mirror, rotate (a hand-written file).
  ExpectNear(EndsOf("translate([0, 0, 3]) cube(1);", Vec3(0.5, 0.5, 0), kZ), {3, 4});
  ExpectNear(EndsOf("scale([1, 1, 4]) cube(1);", Vec3(0.5, 0.5, -1), kZ), {1, 5});
  ExpectNear(EndsOf("scale(2) cube(1);", Vec3(1.5, 1.5, -1), kZ), {1, 3});
  ExpectNear(EndsOf("mirror([0, 0, 1]) cube(1);", Vec3(0.5, 0.5, -5), kZ), {4, 5});
  ExpectNear(EndsOf("rotate([90, 0, 0]) cube([1, 1, 2]);", Vec3(0.5, 0, 0.5), -kY), {0, 2});
  ExpectNear(EndsOf("rotate(a = 90, v = [1, 0, 0]) cube([1, 1, 2]);", Vec3(0.5, 0, 0.5), -kY),
             {0, 2});
  ExpectNear(EndsOf("rotate(90) cube([2, 1, 1]);", Vec3(-0.5, -5, 0.5), kY), {5, 7});
  // A singular matrix flattens its children to nothing.
  EXPECT_TRUE(EndsOf("multmatrix([[1, 0, 0, 0], [0, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
                     "cube(1);",
                     Vec3(0.5, -5, 0.5), kY)
                  .empty());
}

TEST(OpenScadCsg, BooleansAndGroups) {
  const std::string two =
      "cube(size = [2, 2, 2], center = true);\n"
      "multmatrix([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
      "{ cube(size = [2, 2, 2], center = true); }";
  ExpectNear(EndsOf("union() {" + two + "}", Vec3(-5, 0, 0), kX), {4, 7});
  ExpectNear(EndsOf("group() {" + two + "}", Vec3(-5, 0, 0), kX), {4, 7});
  ExpectNear(EndsOf("render(convexity = 2) {" + two + "}", Vec3(-5, 0, 0), kX), {4, 7});
  ExpectNear(EndsOf(two, Vec3(-5, 0, 0), kX), {4, 7});  // top level: an implicit union
  ExpectNear(EndsOf("intersection() {" + two + "}", Vec3(-5, 0, 0), kX), {5, 6});
  ExpectNear(EndsOf("difference() {" + two + "}", Vec3(-5, 0, 0), kX), {4, 5});
  // Difference: first child minus all the others.
  ExpectNear(EndsOf("difference() { cube(size = [10, 1, 1]); cube(size = [1, 1, 1]); "
                    "multmatrix([[1, 0, 0, 9], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) "
                    "cube(size = [1, 1, 1]); }",
                    Vec3(-5, 0.5, 0.5), kX),
             {6, 14});
  // Empty children: nothing to subtract from, nothing to intersect with, group(); = empty.
  EXPECT_TRUE(EndsOf("difference() { group(); cube(1); }", Vec3(0.5, 0.5, -5), kZ).empty());
  EXPECT_TRUE(EndsOf("intersection() { cube(1); group(); }", Vec3(0.5, 0.5, -5), kZ).empty());
  EXPECT_TRUE(EndsOf("group();", Vec3(0.5, 0.5, -5), kZ).empty());
  EXPECT_TRUE(EndsOf("", Vec3(0.5, 0.5, -5), kZ).empty());
  ExpectNear(EndsOf("{ cube(1); }", Vec3(0.5, 0.5, -5), kZ), {5, 6});  // a bare block
}

TEST(OpenScadCsg, ColorBecomesMaterialNearestWins) {
  const Scene s =
      Csg("color([1, 0, 0, 1]) {\n"
          "\tcube(size = [1, 1, 1]);\n"
          "\tcolor([0, 0, 1, 0.5]) { multmatrix([[1,0,0,5],[0,1,0,0],[0,0,1,0],[0,0,0,1]]) "
          "cube(1); }\n"
          "}\n"
          "multmatrix([[1,0,0,10],[0,1,0,0],[0,0,1,0],[0,0,0,1]]) cube(1);\n"
          "color(\"lime\") multmatrix([[1,0,0,20],[0,1,0,0],[0,0,1,0],[0,0,0,1]]) cube(1);\n"
          "color(\"#00f\") multmatrix([[1,0,0,30],[0,1,0,0],[0,0,1,0],[0,0,0,1]]) cube(1);\n");
  const CsgTree t = CompileSceneTree(s);
  std::map<long, std::string> byX;
  for (const CompiledLeaf& l : t.Leaves()) {
    ASSERT_GE(l.material, 0);
    byX[std::lround(l.worldBounds.Center().x() - 0.5)] = s.materials[l.material].name;
  }
  EXPECT_EQ(byX[0], "rgba(1, 0, 0, 1)");
  EXPECT_EQ(byX[5], "rgba(0, 0, 1, 0.5)");  // the inner colour wins
  EXPECT_EQ(byX[10], "openscad-default");   // OpenSCAD's yellow
  EXPECT_EQ(byX[20], "rgba(0, 1, 0, 1)");
  EXPECT_EQ(byX[30], "rgba(0, 0, 1, 1)");
  // One material per distinct colour.
  std::set<std::string> names;
  for (const Material& m : s.materials) EXPECT_TRUE(names.insert(m.name).second) << m.name;
  EXPECT_EQ(s.materials[0].diffuse, Vec3(0xf9, 0xd7, 0x2c) / 255.0);
}

TEST(OpenScadCsg, NumbersAsOpenScadPrintsThem) {
  // 6 significant digits, exponents, inf (here: an infinite size makes nothing), comments.
  ExpectNear(EndsOf("/* block */ cube(size = [1e+01, 2.5e-01, 1], center = true); // line",
                    Vec3(-10, 0, 0), kX),
             {5, 15});
  EXPECT_TRUE(EndsOf("cube(size = [inf, 1, 1]);", Vec3(0, 0.5, 0.5), kX).empty());
  ExpectNear(EndsOf("multmatrix([[1, 0, 0, -2.5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1],]) "
                    "cube(1, true);",
                    Vec3(-10, 0, 0), kX),
             {7, 8});
}

// ---- Modifiers --------------------------------------------------------------------------------

TEST(OpenScadCsg, BackgroundIsNotPartOfTheResult) {
  EXPECT_TRUE(EndsOf("%cube(1);", Vec3(0.5, 0.5, -5), kZ).empty());
  // As the first child of a difference, it is not the minuend: the next child is.
  ExpectNear(EndsOf("difference() { %cube(10, center = true); sphere(1); }", Vec3(-5, 0, 0), kX),
             {4, 6});
  // In an intersection it is not an operand.
  ExpectNear(EndsOf("intersection() { cube(2, center = true); %sphere(0.5); }", Vec3(-5, 0, 0), kX),
             {4, 6});
}

TEST(OpenScadCsg, HighlightIsPartOfTheResult) {
  ExpectNear(EndsOf("difference() { cube(2, center = true); #cube([4, 1, 1], center = true); }",
                    Vec3(0, 0.75, -5), kZ),
             {4, 6});
  ExpectNear(EndsOf("difference() { cube(2, center = true); #cube([4, 1, 1], center = true); }",
                    Vec3(0, 0, -5), kZ),
             {4, 4.5, 5.5, 6});
}

TEST(OpenScadCsg, DisableDropsTheSubtree) {
  EXPECT_TRUE(EndsOf("*cube(1);", Vec3(0.5, 0.5, -5), kZ).empty());
  ExpectNear(EndsOf("difference() { cube(2, center = true); *cube(4, center = true); }",
                    Vec3(0, 0, -5), kZ),
             {4, 6});
}

TEST(OpenScadCsg, RootKeepsOnlyItsSubtreeWithoutAncestors) {
  // As OpenSCAD's own dump of "translate([10,0,0]) !rotate(...) cube(1);": the translate is gone
  // (the checked-in expectation below was made by openscad 2021.01).
  const std::string text =
      "cube(5);\n"
      "multmatrix([[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n"
      "\t!multmatrix([[1, 0, 0, 0], [0, 1, 0, 2], [0, 0, 1, 0], [0, 0, 0, 1]]) {\n"
      "\t\tcube(size = [1, 1, 1], center = false);\n"
      "\t}\n"
      "}\n"
      "!sphere(100);\n";  // a second root is ignored (OpenSCAD warns)
  ExpectNear(EndsOf(text, Vec3(0.5, -5, 0.5), kY), {7, 8});
  // A root inside a disabled subtree is never instantiated.
  ExpectNear(EndsOf("*union() { !cube(50); } cube(1);", Vec3(0.5, 0.5, -5), kZ), {5, 6});
}

// ---- Errors -----------------------------------------------------------------------------------

TEST(OpenScadCsg, UnsupportedNodesNameTheNodeAndLine) {
  for (const char* node : {"roof", "fill"}) {
    ExpectError(std::string("cube(1);\n  ") + node + "() { cube(1); }", 2, 3,
                std::string("unsupported OpenSCAD node '") + node + "' on line 2");
  }
  ExpectError("group() {\n\tfrobnicate(1);\n}", 2, 2, "unknown OpenSCAD node 'frobnicate'");
}

TEST(OpenScadCsg, SyntaxErrorsSayWhatWasExpected) {
  ExpectError("cube(1)", 1, 8, "expected ';' or '{' after cube(...)");
  ExpectError("cube(size = [1, 2, 3;", 1, 21, "expected ']' to close the vector");
  ExpectError("group() {\n cube(1);\n", 1, 9, "never closed");
  ExpectError("cube size;", 1, 6, "expected '(' after 'cube'");
  ExpectError("cube(size = );", 1, 13, "expected a value");
  ExpectError("cube(size = foo);", 1, 13, "found 'foo'");
  ExpectError("cube(1) ? ", 1, 9, "unexpected character '?'");
  ExpectError("cube(\"abc);", 1, 6, "unterminated string");
  ExpectError("/* never closed", 1, 1, "unterminated comment");
  ExpectError("$fn = 10;", 1, 1, "assignments");
  ExpectError("sphere(r = -\"a\");", 1, 13, "a sign must be followed by a number");
}

TEST(OpenScadCsg, BadArgumentsNameTheParameter) {
  ExpectError("cube(sise = 1);", 1, 6, "cube() has no parameter 'sise' (expected size, center)");
  ExpectError("cube(1, true, 3);", 1, 15, "at most 2 unnamed argument(s)");
  ExpectError("sphere(r = \"big\");", 1, 12, "sphere(): expected a number for r");
  ExpectError("cube(size = [1, 2]);", 1, 13, "expected 3 numbers for size, got 2");
  ExpectError("cube(center = \"yes\");", 1, 15, "expected true or false for center");
  ExpectError("color(\"notacolour\") cube(1);", 1, 7, "unknown colour name");
  ExpectError("multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]) cube(1);", 1, 1,
              "projective");
  // $-variables OpenSCAD may add ($fe) are accepted.
  EXPECT_NO_THROW(Csg("sphere($fn = 8, $fe = 0.1, $fa = 12, $fs = 2, r = 1);"));
}

TEST(OpenScadCsg, BadPolyhedraAreErrors) {
  ExpectError("polyhedron(points = [[0,0,0],[1,0,0],[0,1,0]], faces = [[0,1,5]]);", 1, 62,
              "a face index must be a whole number from 0 to 3 - 1");
  // Closed, but one face turned against the others (an open one is a surface: see
  // openscad_import3d_test.cpp).
  ExpectError(
      "polyhedron(points = [[0,0,0],[1,0,0],[0,1,0],[0,0,1]], "
      "faces = [[0,1,2],[0,3,1],[1,3,2],[0,3,2]]);",
      1, 1, "polyhedron() is not a closed solid");
  ExpectError("polyhedron(faces = [[0,1,2]]);", 1, 1, "points are missing");
  ExpectError("polyhedron(points = [[0,0]], faces = []);", 1, 22, "expected 3 numbers");
}

TEST(OpenScadCsg, LimitsAreEnforced) {
  SceneLimits limits;
  limits.maxDepth = 5;
  std::string deep;
  for (int i = 0; i < 10; ++i) deep += "group() {";
  deep += "cube(1);";
  for (int i = 0; i < 10; ++i) deep += "}";
  EXPECT_THROW(ReadOpenScadCsg(deep, "t.csg", OpenScadFacets::kExact, limits), InputError);
  limits = SceneLimits{};
  limits.maxNodes = 3;
  EXPECT_THROW(ReadOpenScadCsg("cube(1); cube(1); cube(1); cube(1);", "t.csg",
                               OpenScadFacets::kExact, limits),
               InputError);
}

// ---- OpenSCAD's tessellation ------------------------------------------------------------------

TEST(OpenScadFacets, FragmentCountsAsOpenScad2021) {
  OpenScadResolution r;
  r.fn = 7.5;  // 2021 truncates (measured: openscad 2021.01 gives 7)
  EXPECT_EQ(OpenScadFragments(1, r), 7);
  r.fn = 2;
  EXPECT_EQ(OpenScadFragments(1, r), 3);
  r = OpenScadResolution{};  // $fa = 12, $fs = 2: min(30, 2 pi r / 2), at least 5
  EXPECT_EQ(OpenScadFragments(1, r), 5);
  EXPECT_EQ(OpenScadFragments(5, r), 16);  // ceil(15.7)
  EXPECT_EQ(OpenScadFragments(100, r), 30);
  EXPECT_EQ(OpenScadFragments(1e-7, r), 3);  // below GRID_FINE
}

TEST(OpenScadFacets, ExactSinCosAtSpecialAngles) {
  EXPECT_EQ(OpenScadSinDegrees(30), 0.5);
  EXPECT_EQ(OpenScadCosDegrees(60), 0.5);
  EXPECT_EQ(OpenScadCosDegrees(90), 0.0);
  EXPECT_EQ(OpenScadSinDegrees(180), 0.0);
  EXPECT_EQ(OpenScadCosDegrees(270), 0.0);
  EXPECT_EQ(OpenScadSinDegrees(-90), -1.0);
  EXPECT_EQ(OpenScadSinDegrees(45), std::sqrt(0.5));
  // Elsewhere they agree with the library functions to the rounding of a * pi / 180 (which
  // grows with |a|: OpenSCAD reduces the angle first, the reference here does not).
  for (double a = -720; a <= 720; a += 7.25) {
    const double tol = 4 * kMachineEpsilon * (1 + std::abs(a) * kPi / 180);
    EXPECT_NEAR(OpenScadSinDegrees(a), std::sin(a * kPi / 180), tol) << a;
    EXPECT_NEAR(OpenScadCosDegrees(a), std::cos(a * kPi / 180), tol) << a;
  }
}

TEST(OpenScadFacets, SphereRingLayout) {
  OpenScadResolution r;
  r.fn = 6;
  const PolyMesh m = OpenScadSphereMesh(2, r);
  // (6 + 1) / 2 = 3 rings of 6 at polar angles 30, 90, 150 degrees: no pole vertices.
  ASSERT_EQ(m.vertices.size(), 18u);
  std::set<double> zs;
  for (const Vec3& v : m.vertices) zs.insert(v.z());
  const double c30 = OpenScadCosDegrees(30);
  EXPECT_EQ(zs, (std::set<double>{-2 * c30, 0.0, 2 * c30}));
  EXPECT_EQ(m.vertices[0], Vec3(2 * 0.5, 0, 2 * c30));  // vertex i at 360 i / n
  EXPECT_NO_THROW(Mesh{m});                             // closed and oriented
  const Mesh solid(m);
  EXPECT_FALSE(solid.Reoriented());
}

// Runs openscad with the given arguments; true on success.
// The vertices openscad writes for a lone primitive are our tessellation's, to the 6 digits it
// prints.
TEST_F(WithOpenScad, PrimitiveVerticesMatchOpenScadsStl) {
  struct Case {
    std::string model;
    PolyMesh mesh;
  };
  OpenScadResolution r;
  std::vector<Case> cases;
  r.fn = 9;
  cases.push_back({"sphere(r = 3, $fn = 9);", OpenScadSphereMesh(3, r)});
  r.fn = 7.5;
  cases.push_back({"sphere(r = 1.5, $fn = 7.5);", OpenScadSphereMesh(1.5, r)});
  r = OpenScadResolution{};
  cases.push_back({"sphere(r = 10);", OpenScadSphereMesh(10, r)});
  r.fs = 0.5;
  r.fa = 5;
  cases.push_back({"cylinder(h = 4, r1 = 2, r2 = 1, $fa = 5, $fs = 0.5);",
                   OpenScadCylinderMesh(4, 2, 1, false, r)});
  r = OpenScadResolution{};
  r.fn = 12;
  cases.push_back({"cylinder(h = 3, r1 = 0, r2 = 2, center = true, $fn = 12);",
                   OpenScadCylinderMesh(3, 0, 2, true, r)});
  for (const Case& c : cases) {
    std::ofstream(Path("m.scad")) << c.model << "\n";
    ASSERT_TRUE(RunOpenScad("-o " + Path("m.stl") + " " + Path("m.scad"))) << c.model;
    const PolyMesh stl = LoadMesh(Path("m.stl"));
    ASSERT_EQ(stl.vertices.size(), c.mesh.vertices.size()) << c.model;
    // Each printed vertex is ours rounded to 6 significant digits: within 5e-6 relative to
    // the largest coordinate of the model (the printing's whole error), and matched uniquely.
    const double tol = 5e-6 * c.mesh.Bounds().Diagonal().cwiseAbs().maxCoeff();
    std::vector<bool> used(stl.vertices.size(), false);
    for (const Vec3& v : c.mesh.vertices) {
      size_t found = stl.vertices.size();
      for (size_t i = 0; i < stl.vertices.size(); ++i)
        if (!used[i] && (stl.vertices[i] - v).cwiseAbs().maxCoeff() <= tol) found = i;
      ASSERT_LT(found, stl.vertices.size()) << c.model << ": no match for " << ToString(v);
      used[found] = true;
    }
  }
}

TEST_F(WithOpenScad, ModelSpansMatchOpenScadsStl) {
  const std::string scad = kData + "all_nodes_check.scad";
  ASSERT_TRUE(RunOpenScad("-o " + Path("model.stl") + " " + scad));
  const Scene scene = LoadOpenScadScadFile(scad, OpenScadFacets::kOpenScad);
  CompareWithStl(scene, LoadMesh(Path("model.stl")), 3000, 7);
}

TEST_F(WithOpenScad, CsgFileSpansMatchOpenScadsStlOfTheSameFile) {
  // openscad reads .csg too: the same file through both.
  const std::string csg = kData + "all_nodes.csg";
  ASSERT_TRUE(RunOpenScad("-o " + Path("nodes.stl") + " " + csg));
  const Scene scene = LoadOpenScadCsgFile(csg, OpenScadFacets::kOpenScad);
  CompareWithStl(scene, LoadMesh(Path("nodes.stl")), 3000, 11);
}

TEST_F(WithOpenScad, ScadIsConvertedAndTheTemporaryFileRemoved) {
  std::ofstream(Path("a.scad")) << "difference() { cube(10, center = true); "
                                   "translate([0, 0, 5]) sphere(4, $fn = 64); }\n";
  // A temporary folder of this test's own: other tests running at the same time convert models
  // too, in the shared one.
  const std::filesystem::path tmp = dir_ / "tmp";
  std::filesystem::create_directories(tmp);
  const char* oldTmp = std::getenv("TMPDIR");
  const std::string savedTmp = oldTmp ? oldTmp : "";
  ::setenv("TMPDIR", tmp.c_str(), 1);
  auto tempCsgs = [&] {
    size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(tmp))
      if (e.path().filename().string().rfind("csgrt-", 0) == 0 && e.path().extension() == ".csg")
        ++n;
    return n;
  };
  const size_t before = tempCsgs();
  LoadOptions opts;
  const Scene s = LoadScene(Path("a.scad"), opts);
  const size_t after = tempCsgs();
  if (oldTmp)
    ::setenv("TMPDIR", savedTmp.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
  EXPECT_EQ(before, 0u);
  EXPECT_EQ(after, 0u);
  EXPECT_EQ(s.format, "openscad");
  EXPECT_EQ(s.path, Path("a.scad"));
  const CsgTree t = CompileSceneTree(s);
  ExpectNear(Ends(t, Vec3(0, 0, 20), -kZ), {19, 25});  // 4 deep hole from the top
}

TEST_F(WithOpenScad, ScadErrorsAreReported) {
  std::ofstream(Path("bad.scad")) << "cube(1\n";
  try {
    LoadOpenScadScadFile(Path("bad.scad"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), Path("bad.scad"));
    EXPECT_NE(e.message().find("openscad could not convert the model"), std::string::npos)
        << e.what();
  }
  // A node csgrt refuses survives the conversion and is named, with the .csg's line.
  std::ofstream(Path("sum.scad")) << "cube(1);\nminkowski() { linear_extrude(1, scale = [0, 1]) "
                                     "polygon([[0, 0], [4, 0], [4, 4], "
                                     "[2, 1.5], [0, 4]]); sphere(1); }\n";
  try {
    LoadOpenScadScadFile(Path("sum.scad"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), Path("sum.scad") + " (as .csg)");
    // (a notched profile's top collapsed to a segment pinches: no convex decomposition)
    EXPECT_NE(e.message().find("linear_extrude is not available"), std::string::npos) << e.what();
  }
}

TEST(OpenScadScad, MissingOpenScadIsOneLine) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", "/nonexistent-folder", 1);
  try {
    LoadOpenScadScadFile(kData + "all_nodes_check.scad");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("'openscad' is not on the PATH"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  ::setenv("PATH", saved.c_str(), 1);
}

// ---- Camera conventions -----------------------------------------------------------------------

TEST(OpenScadCamera, DefaultViewFramesTheModelAsOpenScadDoes) {
  const Scene s = Csg("cube(size = [10, 20, 30]);");
  EXPECT_TRUE(s.cameraGiven);
  EXPECT_EQ(s.width, 512);
  EXPECT_EQ(s.height, 512);
  const Camera& c = s.camera;
  EXPECT_EQ(c.kind, Camera::Kind::kPerspective);
  EXPECT_EQ(c.fovDegrees, 22.5);
  // autocenter: looks at the box centre; viewall: distance from the bounding sphere.
  const Vec3 center(5, 10, 15);
  const double dist = (Vec3(10, 20, 30).norm() / 2) / std::sin(11.25 * kPi / 180);
  EXPECT_NEAR((c.eye - center).norm(), dist, 1e-9 * dist);
  // $vpr = [55, 0, 25]: the eye is 35 degrees above the horizon, 25 degrees from -y towards +x.
  const Vec3 toEye = (c.eye - center).normalized();
  EXPECT_NEAR(std::asin(toEye.z()) * 180 / kPi, 35, 1e-9);
  EXPECT_NEAR(std::atan2(toEye.x(), -toEye.y()) * 180 / kPi, 25, 1e-9);
  EXPECT_NEAR(c.direction.normalized().dot(-toEye), 1, 1e-12);
  EXPECT_GT(c.up.z(), 0);  // +Z up
  EXPECT_NEAR(c.up.dot(c.direction), 0, 1e-12);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.background, Vec3(0xff, 0xff, 0xe5) / 255.0);
}

TEST(OpenScadCamera, VectorAndGimbalForms) {
  Scene s = Csg("cube(1);");
  OpenScadView v;
  v.camera = ParseOpenScadCamera("10,-20,30,1,2,3");
  ApplyOpenScadView(v, NodeTreeBounds(*s.root), s, true);
  EXPECT_NEAR((s.camera.eye - Vec3(10, -20, 30)).norm(), 0, 1e-12);
  EXPECT_NEAR(s.camera.direction.normalized().dot((Vec3(1, 2, 3) - Vec3(10, -20, 30)).normalized()),
              1, 1e-12);
  // Gimbal: $vpr = [0, 0, 0] looks straight down with +Y up on screen.
  v.camera = ParseOpenScadCamera("1,2,3,0,0,0,50");
  ApplyOpenScadView(v, NodeTreeBounds(*s.root), s, true);
  EXPECT_NEAR((s.camera.eye - Vec3(1, 2, 53)).norm(), 0, 1e-12);
  EXPECT_NEAR((s.camera.up - kY).norm(), 0, 1e-12);
  // [90, 0, 0] looks along +y from -y (the front view).
  v.camera = ParseOpenScadCamera("0,0,0,90,0,0,10");
  ApplyOpenScadView(v, NodeTreeBounds(*s.root), s, true);
  EXPECT_NEAR((s.camera.eye - Vec3(0, -10, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((s.camera.up - kZ).norm(), 0, 1e-12);
  // --viewall keeps the direction and refits the distance; --autocenter recentres.
  v.camera = ParseOpenScadCamera("0,0,0,90,0,0,10");
  v.viewall = v.autocenter = true;
  ApplyOpenScadView(v, Bounds3(Vec3(0, 0, 0), Vec3(2, 2, 2)), s, true);
  const double dist = std::sqrt(3.0) / std::sin(11.25 * kPi / 180);
  EXPECT_NEAR((s.camera.eye - Vec3(1, 1 - dist, 1)).norm(), 0, 1e-9);
  // Orthographic: the view's height is 2 dist tan(fov / 2); hits behind the eye count.
  v = OpenScadView{};
  v.camera = ParseOpenScadCamera("0,0,0,90,0,0,10");
  v.orthographic = true;
  ApplyOpenScadView(v, Bounds3(), s, true);
  EXPECT_EQ(s.camera.kind, Camera::Kind::kOrthographic);
  EXPECT_NEAR(s.camera.size, 20 * std::tan(11.25 * kPi / 180), 1e-12);
  EXPECT_TRUE(s.camera.hitsBehindEye);
}

TEST(OpenScadCamera, BadOptions) {
  EXPECT_THROW(ParseOpenScadCamera("1,2,3"), std::invalid_argument);
  EXPECT_THROW(ParseOpenScadCamera("1,2,3,4,5,x"), std::invalid_argument);
  EXPECT_THROW(ParseOpenScadCamera("1,2,3,4,5,6,7,8"), std::invalid_argument);
  EXPECT_TRUE(ParseOpenScadProjectionIsOrtho("o"));
  EXPECT_TRUE(ParseOpenScadProjectionIsOrtho("ortho"));
  EXPECT_FALSE(ParseOpenScadProjectionIsOrtho("p"));
  EXPECT_THROW(ParseOpenScadProjectionIsOrtho("x"), std::invalid_argument);
}

// ---- Dispatch ---------------------------------------------------------------------------------

TEST(OpenScadLoad, ByExtensionWithFacets) {
  LoadOptions opts;
  const Scene exact = LoadScene(kData + "all_nodes.csg", opts);
  EXPECT_EQ(exact.format, "openscad");
  opts.facets = "openscad";
  const Scene faceted = LoadScene(kData + "all_nodes.csg", opts);
  size_t meshes = 0;
  const CsgTree tree = CompileSceneTree(faceted);
  for (const CompiledLeaf& l : tree.Leaves()) meshes += std::string(l.primitive->Name()) == "mesh";
  EXPECT_EQ(meshes, 4u);  // 2 spheres, 1 cone, 1 polyhedron
  opts.facets = "coarse";
  EXPECT_THROW(LoadScene(kData + "all_nodes.csg", opts), InputError);
}

}  // namespace
}  // namespace csgrt
