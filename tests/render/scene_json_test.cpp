// The JSON scene reader: every error path names FILE:LINE:COL and what was expected; every
// example scene parses; the scene it builds means what the format says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "csg/base/input_error.h"
#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/sphere.h"
#include "primitives/triangle.h"
#include "render/located_errors.h"
#include "render/readers/scene_json.h"
#include "render/readers/scene_load.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using testing::LineColumnOf;

std::optional<InputError> ErrorOf(const std::string& text, const LoadOptions& options = {}) {
  try {
    ReadJsonScene(text, "t.json", options);
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// Expects an InputError whose location is the first occurrence of `at` in the text (or, for an
// empty `at`, the last line) and whose message contains `part`.
void ExpectErrorAt(const std::string& text, const std::string& at, const std::string& part,
                   const LoadOptions& options = {}) {
  SCOPED_TRACE(text);
  const auto e = ErrorOf(text, options);
  ASSERT_TRUE(e.has_value()) << "no error";
  EXPECT_EQ(e->file(), "t.json");
  auto [line, column] = LineColumnOf(text, at);
  ASSERT_GT(line, 0) << "test bug: " << at << " not in the text";
  if (at.empty()) line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
  EXPECT_EQ(e->line(), line) << e->what();
  if (!at.empty()) {
    EXPECT_EQ(e->column(), column) << e->what();
  }
  EXPECT_NE(e->message().find(part), std::string::npos) << e->what();
  EXPECT_EQ(std::string(e->what()).rfind("t.json:" + std::to_string(line) + ":", 0), 0)
      << e->what();
}
#define EXPECT_ERROR_AT(text, at, part) \
  do {                                  \
    SCOPED_TRACE("here");               \
    ExpectErrorAt(text, at, part);      \
  } while (0)

std::string Sphere1() { return R"({"sphere": {"radius": 1}})"; }

// ---- syntax
// --------------------------------------------------------------------------------------

TEST(SceneJson, CommentsAreAllowed) {
  const Scene s = ReadJsonScene(R"(// line comment
{ /* block
     comment */ "scene": {"sphere": {"radius": 2}} // trailing
})",
                                "t.json");
  ASSERT_TRUE(s.root);
  EXPECT_EQ(s.format, "json");
  EXPECT_STREQ(s.root->primitive->Name(), "sphere");
}

TEST(SceneJson, SyntaxErrorHasLineAndColumn) {
  EXPECT_ERROR_AT("{\n  \"scene\": {\"sphere\": {\"radius\": 1}}\n  \"image\": {}\n}", "\"image\"",
                  "syntax error");
  EXPECT_ERROR_AT("{\n\n  \"scene\" {}\n}", "{}", "expected ':'");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": tru}}}", "tru", "invalid literal");
  EXPECT_ERROR_AT("{\"scene\": [1,, 2]}", ", 2", "syntax error");
  EXPECT_ERROR_AT("{\"scene\": ", "", "unexpected end of input");
  EXPECT_ERROR_AT("{\"scene\": NaN}", "NaN", "syntax error");  // JSON has no NaN
  EXPECT_ERROR_AT("{\"scene\": \"\\q\"}", "\"\\q", "after backslash");
}

TEST(SceneJson, OverflowingNumberIsRejectedAtItsStart) {
  EXPECT_ERROR_AT("{\n  \"scene\": {\"sphere\": {\"radius\": 1e999}}\n}", "1e999", "out of range");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"center\": [0, -1e400, 0], \"radius\": 1}}}",
                  "-1e400", "found \"-1e400\", which is out of range");
}

TEST(SceneJson, OffsetToLineColumn) {
  const std::string t = "ab\ncd\n\nx";
  int l, c;
  OffsetToLineColumn(t, 0, &l, &c);
  EXPECT_EQ(std::make_pair(l, c), std::make_pair(1, 1));
  OffsetToLineColumn(t, 4, &l, &c);
  EXPECT_EQ(std::make_pair(l, c), std::make_pair(2, 2));
  OffsetToLineColumn(t, 7, &l, &c);
  EXPECT_EQ(std::make_pair(l, c), std::make_pair(4, 1));
}

// ---- keys and types
// ------------------------------------------------------------------------------

TEST(SceneJson, UnknownKeyNamesItAndItsLine) {
  EXPECT_ERROR_AT("{\n \"scene\": {\"sphere\": {\n    \"radiu\": 1}}\n}", "\"radiu\"",
                  "unknown key \"radiu\" in sphere; did you mean \"radius\"?");
  EXPECT_ERROR_AT("{\"scene\": " + Sphere1() + ",\n \"lightz\": []}", "\"lightz\"",
                  "unknown key \"lightz\" in the scene file; did you mean \"lights\"?");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": 1}, \"colour\": \"x\"}}", "\"colour\"",
                  "unknown key \"colour\" in node");
  EXPECT_ERROR_AT("{\"scene\": {\"union\": []}, \"camera\": {\"eye\": [0, 0, 1], \"at\": 1}}",
                  "\"at\"", "unknown key \"at\" in camera");
}

TEST(SceneJson, DuplicateKey) {
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": 1,\n \"radius\": 2}}}", "\"radius\": 2",
                  "duplicate key \"radius\"");
  EXPECT_ERROR_AT("{\"materials\": {\"a\": {}, \"a\": {}}, \"scene\": []}", "\"a\": {}}",
                  "duplicate material \"a\"");
}

TEST(SceneJson, WrongTypes) {
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": \"1\"}}}", "\"1\"",
                  "\"radius\" must be a number, got a string");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"center\": [1, 2], \"radius\": 1}}}", "[1, 2]",
                  "must be an array of 3 numbers, got an array of 2");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"center\": [1, true, 2], \"radius\": 1}}}", "true",
                  "\"center[1]\" must be a number, got a boolean");
  EXPECT_ERROR_AT("{\"scene\": [1]}", "1]", "a scene node must be an object");
  EXPECT_ERROR_AT("{\"scene\": {\"union\": {}}}", "{}", "\"union\" must be an array of nodes");
  EXPECT_ERROR_AT("[]", "[", "the scene file must be an object");
  EXPECT_ERROR_AT("{\"scene\": [], \"lights\": {}}", "{}", "\"lights\" must be an array");
  EXPECT_ERROR_AT("{\"scene\": [], \"ambient\": \"grey\"}", "\"grey\"", "must be a color");
}

TEST(SceneJson, MissingRequiredFields) {
  EXPECT_ERROR_AT("{\n  \"scene\": {\"sphere\": {}}}", "{}",
                  "sphere is missing the required key \"radius\"");
  EXPECT_ERROR_AT("{\"scene\": {\"box\": {\"min\": [0, 0, 0]}}}", "{\"min\"",
                  "box is missing the required key \"max\"");
  EXPECT_ERROR_AT("{\"image\": {}}", "{\"image\"", "missing the required key \"scene\"");
  EXPECT_ERROR_AT("{\"scene\": {\"material\": \"x\"}}", "{\"material\"",
                  "needs one shape or operator");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": 1}, \"box\": {}}}", "{}}",
                  "both \"sphere\" and \"box\"");
  EXPECT_ERROR_AT("{\"scene\": [], \"lights\": [{\"point\": {\"intensity\": 1}}]}",
                  "{\"intensity\"", "lights[0].point is missing the required key \"position\"");
}

// ---- values
// --------------------------------------------------------------------------------------

// The primitives' constructors check their geometry; the reader reports their message at the
// shape's body instead of repeating the checks field by field.
TEST(SceneJson, NonPositiveRadii) {
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": -1}}}", "{\"radius\"",
                  "sphere: radius must be positive");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": 0}}}", "{\"radius\"",
                  "sphere: radius must be positive");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"cylinder\": {\"p0\": [0,0,0], \"p1\": [0,0,1], \"radius\": -0.5}}}",
      "{\"p0\"", "radii must be finite and not negative");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"cone\": {\"p0\": [0,0,0], \"p1\": [0,0,1], \"r0\": -1, \"r1\": 0}}}",
      "{\"p0\"", "radii must be finite and not negative");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"cone\": {\"p0\": [0,0,0], \"p1\": [0,0,1], \"r0\": 0, \"r1\": 0}}}",
      "{\"p0\"", "at most one radius may be 0");
  EXPECT_ERROR_AT("{\"scene\": {\"torus\": {\"major\": 1, \"minor\": 0}}}", "{\"major\"",
                  "radii must be positive");
  EXPECT_ERROR_AT("{\"scene\": {\"torus\": {\"major\": -2, \"minor\": 1}}}", "{\"major\"",
                  "radii must be positive");
  // The cylinder's own form: a negative height would flip it, so the format refuses it.
  EXPECT_ERROR_AT("{\"scene\": {\"cylinder\": {\"height\": -1, \"radius\": 1}}}", "-1",
                  "\"height\" must be positive");
}

TEST(SceneJson, DegenerateShapes) {
  EXPECT_ERROR_AT("{\"scene\":\n {\"box\": {\"min\": [0, 0, 0], \"max\": [1, 0, 1]}}}", "{\"min\"",
                  "degenerate box");
  EXPECT_ERROR_AT("{\"scene\": {\"box\": {\"min\": [2, 0, 0], \"max\": [1, 1, 1]}}}", "{\"min\"",
                  "min must be below max");
  EXPECT_ERROR_AT("{\"scene\": {\"cylinder\": {\"p0\": [1,1,1], \"p1\": [1,1,1], \"radius\": 1}}}",
                  "{\"p0\"", "p0 and p1 must differ");
  EXPECT_ERROR_AT("{\"scene\": {\"triangle\": {\"vertices\": [[0,0,0], [1,1,1], [2,2,2]]}}}",
                  "{\"vertices\"", "collinear");
  EXPECT_ERROR_AT("{\"scene\": {\"halfspace\": {\"normal\": [0, 0, 0]}}}", "{\"normal\"",
                  "non-zero");
  EXPECT_ERROR_AT("{\"scene\": {\"box\": {\"size\": [1, 0, 1]}}}", "{\"size\"", "degenerate box");
}

TEST(SceneJson, AlternativeFormsMayNotBeMixed) {
  EXPECT_ERROR_AT("{\"scene\": {\"box\": {\"size\": 1, \"min\": [0,0,0]}}}", "[0", "not both");
  EXPECT_ERROR_AT("{\"scene\": {\"cylinder\": {\"height\": 1, \"p0\": [0,0,0], \"radius\": 1}}}",
                  "[0", "not both");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"cylinder\": {\"axis\": [0,0,1], \"p0\": [0,0,0], \"p1\": [0,0,1], "
      "\"radius\": 1}}}",
      "[0,0,1]", "goes with \"height\"");
}

TEST(SceneJson, UnknownMaterialListsTheDefinedOnes) {
  EXPECT_ERROR_AT(
      "{\"materials\": {\"red\": {}, \"blue\": {}},\n \"scene\": {\"sphere\": {\"radius\": 1}, "
      "\"material\": \"green\"}}",
      "\"green\"", "unknown material \"green\" (defined: blue, red)");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": 1}, \"material\": \"x\"}}", "\"x\"",
                  "defines none");
  EXPECT_ERROR_AT("{\"materials\": {\"m\": {\"diffuse\": [1, -1, 0]}}, \"scene\": {\"union\": []}}",
                  "[1, -1", "must not be negative");
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": 1}, \"material\": 3}}", "3}",
                  "\"material\" must be a string");
}

TEST(SceneJson, CutMaterialOnlyOnDifferences) {
  EXPECT_ERROR_AT("{\"scene\": {\"sphere\": {\"radius\": 1}, \"cut_material\": \"minuend\"}}",
                  "\"minuend\"", "applies to a \"difference\" only");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"difference\": [{\"sphere\": {\"radius\": 1}}], \"cut_material\": "
      "\"mine\"}}",
      "\"mine\"", "\"minuend\" or \"cutter\"");
}

TEST(SceneJson, TrianglesAreNotCsgOperands) {
  const std::string tri = R"({"triangle": {"vertices": [[0,0,0], [1,0,0], [0,1,0]]}})";
  EXPECT_ERROR_AT("{\"scene\": {\"difference\": [\n  " + Sphere1() + ",\n  " + tri + "]}}",
                  "{\"triangle\"", "a triangle is a surface, not a solid");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"intersection\": [" + Sphere1() + ",\n {\"union\": [" + tri + "]}]}}",
      "{\"triangle\"", "not a solid");
  // A triangle in a plain union is a surface that renders.
  const Scene s = ReadJsonScene("{\"scene\": {\"union\": [" + Sphere1() + ", " + tri + "]}}", "t");
  EXPECT_NO_THROW(CompileSceneTree(s));
}

TEST(SceneJson, TreeErrorsBecomeInputErrorsAtTheNodesOrigin) {
  Scene s;
  s.path = "dir/x.json";
  NodePtr tri =
      MakePrimitive(std::make_shared<Triangle>(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)));
  tri->origin = SourceLoc{"dir/x.json", 7, 3};
  s.root = MakeDifference(
      Nodes(MakePrimitive(std::make_shared<Sphere>(Vec3::Zero(), 1.0)), std::move(tri)));
  try {
    CompileSceneTree(s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "dir/x.json");
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.column(), 3);
    EXPECT_NE(e.message().find("surface"), std::string::npos) << e.what();
  }
}

TEST(SceneJson, SingularTransforms) {
  EXPECT_ERROR_AT(
      "{\"scene\": {\"sphere\": {\"radius\": 1},\n \"transform\": [{\"scale\": [1, 0, 1]}]}}",
      "[1, 0", "singular");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"sphere\": {\"radius\": 1}, \"transform\": {\"matrix\": "
      "[1,0,0,0, 0,1,0,0, 0,0,0,0, 0,0,0,1]}}}",
      "[1,0", "singular");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"sphere\": {\"radius\": 1}, \"transform\": {\"matrix\": "
      "[1,0,0,0, 0,1,0,0, 0,0,1,0, 1,0,0,1]}}}",
      "[1,0", "affine");
  // Each step is fine alone; together they underflow to a singular map.
  EXPECT_ERROR_AT(
      "{\"scene\": {\"sphere\": {\"radius\": 1}, \"transform\": [{\"scale\": 1e-100}, "
      "{\"scale\": 1e-100}]}}",
      "{\"scale\": 1e-100}]", "singular");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"sphere\": {\"radius\": 1}, \"transform\": [{\"translate\": [1, 0, 0], "
      "\"scale\": 2}]}}",
      "{\"translate\"", "exactly one");
  EXPECT_ERROR_AT(
      "{\"scene\": {\"sphere\": {\"radius\": 1}, \"transform\": [{\"rotate\": {\"axis\": [0, 0, "
      "0], \"degrees\": 5}}]}}",
      "[0, 0, 0]", "non-zero");
}

TEST(SceneJson, BadCameras) {
  const std::string tail = ", \"scene\": {\"union\": []}}";
  EXPECT_ERROR_AT(
      "{\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0],\n \"up\": [0, 0, 1]}" + tail,
      "[0, 0, 1]", "parallel to the view direction");
  EXPECT_ERROR_AT("{\"camera\": {\"eye\": [1, 2, 3], \"look_at\": [1, 2, 3]}" + tail, "[1, 2, 3]}",
                  "must differ from \"eye\"");
  EXPECT_ERROR_AT("{\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov\": 180}" + tail,
                  "180", "between 0 and 180");
  EXPECT_ERROR_AT("{\"camera\": {\"type\": \"fisheye\", \"eye\": [0, 0, 5]}" + tail, "\"fisheye\"",
                  "\"perspective\" or \"orthographic\"");
  EXPECT_ERROR_AT("{\"camera\": {\"eye\": [0, 0, 5]}" + tail, "{\"eye\"", "\"look_at\"");
  EXPECT_ERROR_AT(
      "{\"camera\": {\"type\": \"orthographic\", \"eye\": [0, 0, 5], \"direction\": [0, 0, -1], "
      "\"size\": -2}" +
          tail,
      "-2", "\"size\" must be positive");
  EXPECT_ERROR_AT("{\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0], \"size\": 2}" + tail,
                  "2}", "\"size\" is for orthographic cameras");
}

TEST(SceneJson, ImageLimits) {
  const std::string tail = ", \"scene\": {\"union\": []}}";
  EXPECT_ERROR_AT("{\"image\": {\"width\": 100000}" + tail, "100000",
                  "\"width\" is 100000: limit maxWidth = 16384 exceeded (raise with --limit "
                  "maxWidth=...)");
  EXPECT_ERROR_AT("{\"image\": {\"samples\": 100000}" + tail, "100000", "maxSamples");
  EXPECT_ERROR_AT("{\"image\": {\"width\": 10.5}" + tail, "10.5", "whole number");
  EXPECT_EQ(ReadJsonScene("{\"image\": {\"width\": 10.0}" + tail, "t").width, 10);
  EXPECT_ERROR_AT("{\"image\": {\"height\": 0}" + tail, "0}", "at least 1");
  EXPECT_ERROR_AT("{\"image\": {\"width\": 16384, \"height\": 16384}" + tail, "{\"width\"",
                  "maxPixels");

  LoadOptions small;
  small.limits.maxWidth = 100;
  small.limits.maxSamples = 8;
  EXPECT_NO_THROW(ReadJsonScene("{\"image\": {\"width\": 100, \"samples\": 8}" + tail, "t", small));
  ExpectErrorAt("{\"image\": {\"width\": 101}" + tail, "101", "limit maxWidth = 100 exceeded",
                small);
  ExpectErrorAt("{\"image\": {\"samples\": 9}" + tail, "9", "limit maxSamples = 8 exceeded", small);
}

TEST(SceneJson, NestingAndNodeLimits) {
  // A hostile document: 100000 nested arrays. Refused at the limit, without deep recursion.
  const std::string deep =
      "{\"scene\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const auto e = ErrorOf(deep);
  ASSERT_TRUE(e);
  EXPECT_NE(e->message().find("maxDepth"), std::string::npos) << e->what();
  EXPECT_EQ(e->column(), 11 + 999);  // the root object is level 1; the 1000th array is refused
  // Deep but legal: a 300-level chain of differences (600 JSON levels of node and array).
  std::string chain = Sphere1();
  for (int i = 0; i < 300; ++i) chain = "{\"difference\": [" + chain + ", " + Sphere1() + "]}";
  EXPECT_NO_THROW(ReadJsonScene("{\"scene\": " + chain + "}", "t"));

  // Many values: refused at the first value past the limit (the object and the array count).
  LoadOptions tenValues;
  tenValues.limits.maxJsonValues = 10;
  ExpectErrorAt("{\"scene\": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]}", "9,", "maxJsonValues",
                tenValues);

  LoadOptions few;
  few.limits.maxNodes = 3;
  const std::string four =
      "{\"scene\": {\"union\": [" + Sphere1() + ", " + Sphere1() + ", " + Sphere1() + "]}}";
  const auto n = ErrorOf(four, few);
  ASSERT_TRUE(n);
  EXPECT_NE(n->message().find("maxNodes"), std::string::npos) << n->what();
  few.limits.maxNodes = 4;
  EXPECT_NO_THROW(ReadJsonScene(four, "t", few));
}

TEST(SceneJson, LightErrors) {
  const std::string tail = ", \"scene\": {\"union\": []}}";
  EXPECT_ERROR_AT("{\"lights\": [{\"directional\": {\"direction\": [0, 0, 0]}}]" + tail, "[0, 0",
                  "non-zero");
  EXPECT_ERROR_AT(
      "{\"lights\": [{\"point\": {\"position\": [0, 0, 0], \"attenuation\": [0, 0, 0]}}]" + tail,
      "[0, 0, 0]}", "not all zero");
  EXPECT_ERROR_AT("{\"lights\": [{\"point\": {}, \"directional\": {}}]" + tail, "{}}", "not both");
  EXPECT_ERROR_AT("{\"lights\": [{\"spot\": {}}]" + tail, "\"spot\"", "unknown key \"spot\"");
  EXPECT_ERROR_AT("{\"lights\": [{}]" + tail, "{}", "must hold \"point\" or \"directional\"");
  EXPECT_ERROR_AT("{\"lights\": [{\"point\": {\"position\": [0, 0, 0], \"intensity\": -1}}]" + tail,
                  "-1", "must not be negative");
}

// ---- meaning
// -------------------------------------------------------------------------------------

TEST(SceneJson, FullSceneMeansWhatItSays) {
  const Scene s = ReadJsonScene(R"({
    "camera": {"type": "perspective", "eye": [3, 3, -4], "look_at": [0, 0, 0], "up": [0, 1, 0],
               "fov": 40},
    "image": {"width": 320, "height": 200, "samples": 4},
    "background": [0.5, 0.25, 0],
    "ambient": 0.2,
    "lights": [
      {"point": {"position": [5, 10, -10], "intensity": [150, 150, 150]}},
      {"directional": {"direction": [-1, -1, 1], "color": [1, 1, 1]}}],
    "materials": {"red": {"diffuse": [1, 0, 0]}, "shiny": {"specular": 1, "shininess": 20}},
    "scene": {"difference": [{"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}},
                             {"sphere": {"radius": 1.2}, "material": "shiny"}],
              "material": "red", "cut_material": "minuend"}
  })",
                                "t.json");
  EXPECT_TRUE(s.cameraGiven);
  EXPECT_EQ(s.camera.kind, Camera::Kind::kPerspective);
  EXPECT_EQ(s.camera.direction, Vec3(-3, -3, 4));
  EXPECT_EQ(s.camera.fovDegrees, 40);
  EXPECT_FALSE(s.camera.hitsBehindEye);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 200);
  EXPECT_EQ(s.samples, 4);
  EXPECT_EQ(s.background, Vec3(0.5, 0.25, 0));
  EXPECT_EQ(s.ambient, Vec3::Constant(0.2));
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].kind, Light::Kind::kPoint);
  EXPECT_EQ(s.lights[0].color, Vec3::Constant(150));
  EXPECT_EQ(s.lights[0].attenuation, Vec3(0, 0, 1));
  EXPECT_EQ(s.lights[1].kind, Light::Kind::kDirectional);
  EXPECT_EQ(s.lights[1].direction, Vec3(-1, -1, 1));
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "red");
  EXPECT_EQ(s.materials[1].specular, Vec3::Ones());
  EXPECT_EQ(s.materials[1].shininess, 20);
  ASSERT_TRUE(s.root);
  EXPECT_EQ(s.root->kind, NodeKind::kDifference);
  EXPECT_EQ(s.root->material, 0);
  EXPECT_TRUE(s.root->cutsTakeMinuendMaterial);
  EXPECT_EQ(s.root->origin.ToString(), "t.json:11:14");
  ASSERT_EQ(s.root->children.size(), 2u);
  EXPECT_EQ(s.root->children[0]->material, kNoMaterial);  // inherits red through the tree
  EXPECT_EQ(s.root->children[1]->material, 1);
  EXPECT_EQ(s.root->children[1]->origin.ToString(), "t.json:12:30");
}

TEST(SceneJson, NearestMaterialWinsAndInlineMaterials) {
  const Scene s = ReadJsonScene(R"({"materials": {"a": {}, "b": {}},
    "scene": {"union": [{"sphere": {"radius": 1}, "material": "b"},
                        {"sphere": {"center": [3, 0, 0], "radius": 1},
                         "material": {"diffuse": [0, 1, 0]}},
                        {"sphere": {"center": [6, 0, 0], "radius": 1}}],
              "material": "a"}})",
                                "t.json");
  const CsgTree tree = CompileSceneTree(s);
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[2].diffuse, Vec3(0, 1, 0));
  // Leaves in order: the nearest material wins.
  ASSERT_EQ(tree.Leaves().size(), 3u);
  EXPECT_EQ(tree.Leaves()[0].material, 1);
  EXPECT_EQ(tree.Leaves()[1].material, 2);
  EXPECT_EQ(tree.Leaves()[2].material, 0);
}

TEST(SceneJson, TransformsApplyInTheOrderListed) {
  auto transformOf = [](const std::string& t) {
    const Scene s = ReadJsonScene(
        "{\"scene\": {\"sphere\": {\"radius\": 1}, \"transform\": " + t + "}}", "t.json");
    return s.root->transform;
  };
  auto near = [](const Vec3& a, const Vec3& b) { return (a - b).norm() <= 1e-15 * 4; };
  // First scale, then translate.
  EXPECT_EQ(transformOf(R"([{"scale": 2}, {"translate": [1, 0, 0]}])").Point(Vec3(1, 0, 0)),
            Vec3(3, 0, 0));
  EXPECT_EQ(transformOf(R"([{"translate": [1, 0, 0]}, {"scale": 2}])").Point(Vec3(1, 0, 0)),
            Vec3(4, 0, 0));
  EXPECT_EQ(transformOf(R"({"scale": [1, 2, 3]})").Point(Vec3(1, 1, 1)), Vec3(1, 2, 3));
  EXPECT_TRUE(
      near(transformOf(R"({"rotate": {"axis": [0, 0, 1], "degrees": 90}})").Point(Vec3(1, 0, 0)),
           Vec3(0, 1, 0)));
  // Euler angles: about x first, then y, then z (OpenSCAD, POV-Ray): y -> z -> x.
  EXPECT_TRUE(near(transformOf(R"({"rotate": [90, 90, 0]})").Point(Vec3(0, 1, 0)), Vec3(1, 0, 0)));
  EXPECT_TRUE(near(transformOf(R"({"rotate": 90})").Point(Vec3(1, 0, 0)), Vec3(0, 1, 0)));
  // Row-major, acting on column vectors: the last column translates.
  EXPECT_EQ(transformOf(R"({"matrix": [1,0,0,5, 0,1,0,6, 0,0,1,7, 0,0,0,1]})").Point(Vec3::Zero()),
            Vec3(5, 6, 7));
  EXPECT_EQ(transformOf(R"({"matrix": [[2,0,0,0], [0,1,0,0], [0,0,1,0], [0,0,0,1]]})")
                .Point(Vec3(1, 1, 1)),
            Vec3(2, 1, 1));
}

TEST(SceneJson, OrthographicCameraAndDefaults) {
  const Scene s = ReadJsonScene(R"({"camera": {"type": "orthographic", "eye": [0, 0, 10],
      "direction": [0, 0, -1], "size": 4}, "scene": [{"sphere": {"radius": 1}}]})",
                                "t.json");
  EXPECT_EQ(s.camera.kind, Camera::Kind::kOrthographic);
  EXPECT_TRUE(s.camera.hitsBehindEye);
  EXPECT_EQ(s.camera.size, 4);
  EXPECT_EQ(s.camera.up, Vec3(0, 1, 0));
  EXPECT_EQ(s.width, 800);                    // the Scene's defaults
  EXPECT_EQ(s.root->kind, NodeKind::kUnion);  // an array of nodes is their union

  const Scene n = ReadJsonScene(R"({"scene": {"union": []}})", "t.json");
  EXPECT_FALSE(n.cameraGiven);
}

TEST(SceneJson, AlternativeShapeForms) {
  const Scene s = ReadJsonScene(R"({"scene": {"union": [
      {"box": {"size": [2, 4, 6], "center": [1, 1, 1]}},
      {"cylinder": {"center": [0, 0, 0], "axis": [0, 2, 0], "height": 4, "radius": 1}}]}})",
                                "t.json");
  const auto& box = dynamic_cast<const Box&>(*s.root->children[0]->primitive);
  EXPECT_EQ(box.lo(), Vec3(0, -1, -2));
  EXPECT_EQ(box.hi(), Vec3(2, 3, 4));
  const CsgTree tree = CompileSceneTree(s);
  EXPECT_TRUE(tree.Contains(Vec3(0, 1.9, 0)));
  EXPECT_FALSE(tree.Contains(Vec3(-0.5, 2.1, -0.5)));
  EXPECT_TRUE(tree.Contains(Vec3(0.3, -1.9, 0.3)));
}

// ---- files
// ---------------------------------------------------------------------------------------

class SceneFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("csgrt_scene_json_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "sub");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(SceneFiles, MissingMeshFileIsRelativeToTheScene) {
  // The mesh exists next to the scene, not in the working directory.
  Write("sub/tetra.off",
        "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
        "3 1 2 3\n");
  const std::string ok = Write("sub/ok.json", R"({"scene": {"mesh": {"file": "tetra.off"}}})");
  const Scene s = LoadScene(ok);
  ASSERT_TRUE(s.root);
  EXPECT_STREQ(s.root->primitive->Name(), "mesh");

  const std::string bad = Write("sub/bad.json", "{\"scene\": {\"difference\": [\n  " + Sphere1() +
                                                    ",\n  {\"mesh\": {\"file\": \"nope.obj\"}}]}}");
  try {
    LoadScene(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 21);
    EXPECT_NE(e.message().find("\"nope.obj\" not found"), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("nope.obj\" not found (looked for \"/"), std::string::npos)
        << e.what();
  }
}

TEST_F(SceneFiles, BadMeshFileNamesTheMeshAndTheScene) {
  Write("open.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");  // one triangle: not closed
  const std::string scene = Write("s.json", "{\"scene\":\n {\"mesh\": {\"file\": \"open.off\"}}}");
  try {
    LoadScene(scene);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("open.off"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(scene + ":2:20"), std::string::npos) << e.what();
  }
}

TEST_F(SceneFiles, LoadSceneDispatch) {
  // By content: a JSON scene with another extension.
  const std::string txt = Write("scene.txt", "// hi\n{\"scene\": {\"sphere\": {\"radius\": 1}}}");
  EXPECT_NO_THROW(LoadScene(txt));
  const std::string junk = Write("scene.xyz", "hello world");
  try {
    LoadScene(junk);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), junk);
    EXPECT_NE(e.message().find("json"), std::string::npos) << e.what();
  }
  LoadOptions bogus;
  bogus.format = "bogus";
  try {
    LoadScene(txt, bogus);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("\"bogus\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadScene((dir_ / "absent.json").string()), InputError);
  EXPECT_THROW(LoadScene(dir_.string()), InputError);  // a folder
  LoadOptions tiny;
  tiny.limits.maxFileBytes = 10;
  EXPECT_THROW(LoadScene(txt, tiny), InputError);
}

// ---- the shipped scenes
// --------------------------------------------------------------------------

TEST(SceneJson, EveryExampleAndTestSceneParses) {
  size_t count = 0;
  for (const char* dir : {"examples", "tests/data/scenes"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(CSGRT_SOURCE_DIR) / dir)) {
      if (entry.path().extension() != ".json") continue;
      const std::string name = entry.path().filename().string();
      if (name.rfind("bad_", 0) == 0 || name.rfind("missing_", 0) == 0) {
        EXPECT_THROW(LoadScene(entry.path().string()), InputError) << name;
        continue;
      }
      SCOPED_TRACE(name);
      Scene s;
      ASSERT_NO_THROW(s = LoadScene(entry.path().string()));
      ASSERT_TRUE(s.root);
      const CsgTree tree = CompileSceneTree(s);
      EXPECT_FALSE(tree.Empty());
      ++count;
    }
  }
  EXPECT_GE(count, 7u);
}

TEST(SceneJson, ClassicExampleIsTheClassicFigure) {
  const Scene s = LoadScene(std::string(CSGRT_SOURCE_DIR) + "/examples/classic.json");
  const CsgTree tree = CompileSceneTree(s);
  EXPECT_TRUE(s.cameraGiven);
  EXPECT_FALSE(s.lights.empty());
  EXPECT_FALSE(tree.Contains(Vec3(0.95, 0.95, 0.6)));  // the sphere trims the cube's corners
  EXPECT_TRUE(tree.Contains(Vec3(0.8, 0.8, 0.2)));
  EXPECT_TRUE(tree.Contains(Vec3(0.7, 0.7, 0)));
  EXPECT_FALSE(tree.Contains(Vec3(0, 0, 0.9)));  // drilled along z
  EXPECT_FALSE(tree.Contains(Vec3(0.9, 0, 0)));  // and along x
}

TEST(SceneJson, CubeMinusSpheresHasThreeHundredSpheres) {
  const Scene s = LoadScene(std::string(CSGRT_SOURCE_DIR) + "/examples/cube_minus_spheres.json");
  ASSERT_EQ(s.root->kind, NodeKind::kDifference);
  ASSERT_EQ(s.root->children.size(), 2u);
  const Node& holes = *s.root->children[1];
  ASSERT_EQ(holes.children.size(), 300u);
  for (const NodePtr& h : holes.children) {
    const auto& sphere = dynamic_cast<const Sphere&>(*h->primitive);
    EXPECT_GE(sphere.radius(), 0.05);
    EXPECT_LE(sphere.radius(), 0.2);
  }
}

}  // namespace
}  // namespace csgrt
