// The MIT 6.837 reader: both grammar revisions, MaterialIndex scoping in file order, the xform
// composition order, planes, triangles, meshes, errors, and the rendered colours of a scene
// with nested Transforms.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/tree.h"
#include "render/located_errors.h"
#include "render/readers/mit6837.h"
#include "render/readers/scene_load.h"
#include "render/renderer.h"

namespace csgrt {
namespace {

const std::string kData = std::string(CSGRT_SOURCE_DIR) + "/tests/data/mit/";

Scene Mit(const std::string& text) { return ReadMit6837Scene(text, kData + "t.txt"); }

const char* kHeader =
    "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 10 }\n"
    "Materials { numMaterials 2 Material { diffuseColor 1 0 0 } Material { diffuseColor 0 1 0 } "
    "}\n";

void ExpectError(const std::string& text, int line, int col, const std::string& part) {
  testing::ExpectInputErrorAt([&] { Mit(text); }, text, line, col, part);
}

// The colour of the pixel that sees world point (x, y) through the scene's 10-wide orthographic
// camera looking down -z, rendered at 100 x 100.
class Picture {
 public:
  explicit Picture(const Scene& scene) : scene_(scene), tree_(CompileSceneTree(scene)) {
    RenderSettings s;
    s.width = s.height = 100;
    s.shadows = false;
    img_ = Renderer(scene_, tree_, s).Render();
  }
  Vec3 At(double x, double y) const {
    const int i = static_cast<int>(std::floor((x + 5) * 10));
    const int j = static_cast<int>(std::floor((5 - y) * 10));
    const float* p = img_.At(i, j);
    return Vec3(p[0], p[1], p[2]);
  }

 private:
  const Scene& scene_;
  CsgTree tree_;
  Image img_;
};

TEST(Mit6837, NestedTransformsAndMaterialScopingRenderTheExpectedColours) {
  const Scene s = LoadScene(kData + "scoping.txt");  // detected by content
  EXPECT_EQ(s.format, "mit6837");
  ASSERT_TRUE(s.cameraGiven);
  EXPECT_TRUE(s.camera.hitsBehindEye);
  EXPECT_EQ(s.ambient, Vec3::Ones());  // no Lights: flat colour
  EXPECT_TRUE(s.lights.empty());
  const Picture pic(s);
  const Vec3 red(1, 0, 0), green(0, 1, 0), blue(0, 0, 1), yellow(1, 1, 0), bg(0.1, 0.2, 0.3);
  auto expect = [&](double x, double y, const Vec3& want) {
    const Vec3 got = pic.At(x, y);
    EXPECT_LT((got - want).norm(), 1e-6) << "at (" << x << ", " << y << "): " << ToString(got);
  };
  // Translate -3 1 0, then Scale 1 2 1 applied first: an ellipsoid centred at (-3, 1), y in
  // [-1, 3] (the other order would put it at y in [0, 4]).
  expect(-3.05, -0.55, red);
  expect(-3.05, 2.85, red);
  expect(-3.05, 3.25, bg);
  expect(-4.25, 1.05, bg);
  // ZRotate 90 applied after Translate 3 0 0: the small sphere sits at (0, 3), not (3, 0).
  expect(0.05, 3.05, green);
  expect(3.05, 0.05, bg);
  // MaterialIndex 1, set inside the inner Group, still holds after it: file order, not tree.
  expect(3.05, -2.95, green);
  expect(3.05, 2.55, blue);     // the triangle
  expect(0.05, -3.45, yellow);  // the closed OBJ cube, scaled to 3 x 1
  expect(1.35, -3.15, yellow);
  expect(0.05, -4.15, bg);
  expect(-4.55, 4.55, bg);
}

TEST(Mit6837, ClosedObjIsASolidOpenObjIsSurfaces) {
  const Scene closed =
      Mit(std::string(kHeader) + "Group { numObjects 1 TriangleMesh { obj_file cube.obj } }");
  const CsgTree ct = CompileSceneTree(closed);
  ASSERT_EQ(ct.Leaves().size(), 1u);
  EXPECT_STREQ(ct.Leaves()[0].primitive->Name(), "mesh");
  const Scene open =
      Mit(std::string(kHeader) + "Group { numObjects 1 TriangleMesh { obj_file quad.obj } }");
  const CsgTree ot = CompileSceneTree(open);
  ASSERT_EQ(ot.Leaves().size(), 2u);
  EXPECT_STREQ(ot.Leaves()[0].primitive->Name(), "triangle");
  EXPECT_EQ(ot.Stats().surfaces, 2u);
  double t = 0;
  uint32_t leaf = 0, face = 0;
  EXPECT_TRUE(
      ot.SurfaceHit(Ray{Vec3(0.5, 0.5, 5), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &leaf, &face));
  EXPECT_DOUBLE_EQ(t, 5);
}

TEST(Mit6837, PlaneIsATwoSidedSurface) {
  const Scene s =
      Mit(std::string(kHeader) + "Group { numObjects 1 Plane { normal 0 2 0 offset 4 } }");
  const CsgTree t = CompileSceneTree(s);
  // n . p = offset with n as given: the plane is y = 2, a surface that bounds nothing.
  EXPECT_FALSE(t.Contains(Vec3(0, 1.9, 0)));
  double th;
  uint32_t leaf, face;
  ASSERT_TRUE(t.SurfaceHit(Ray{Vec3(0, 0, 0), Vec3(0, 1, 0)}, TRange{0, kInf}, &th, &leaf, &face));
  EXPECT_EQ(th, 2);
}

TEST(Mit6837, XformsComposeInTheCoursesOrder) {
  auto leafTransform = [](const std::string& xforms) {
    const Scene s = Mit(std::string(kHeader) + "Group { numObjects 1 Transform { " + xforms +
                        " Sphere { center 0 0 0 radius 1 } } }");
    return CompileSceneTree(s).Leaves().at(0).worldFromObject;
  };
  // The first listed is applied last: scale, then translate.
  const Transform a = leafTransform("Translate 5 0 0 Scale 5 0.2 0.2");
  EXPECT_LT((a.Point(Vec3(1, 1, 1)) - Vec3(10, 0.2, 0.2)).norm(), 1e-12);
  const Transform b = leafTransform("XRotate 90");
  EXPECT_LT((b.Point(Vec3(0, 1, 0)) - Vec3(0, 0, 1)).norm(), 1e-12);
  const Transform c = leafTransform("YRotate 90");
  EXPECT_LT((c.Point(Vec3(0, 0, 1)) - Vec3(1, 0, 0)).norm(), 1e-12);
  const Transform d = leafTransform("Rotate { 0 0 1 90 }");
  EXPECT_LT((d.Point(Vec3(1, 0, 0)) - Vec3(0, 1, 0)).norm(), 1e-12);
  // Matrix (row-major) is left-multiplied: applied after the xforms listed before it.
  const Transform e =
      leafTransform("Scale 2 2 2 Matrix { 1 0 0 7  0 1 0 0  0 0 1 0  0 0 0 1 } Scale 3 3 3");
  EXPECT_LT((e.Point(Vec3(1, 0, 0)) - Vec3(13, 0, 0)).norm(), 1e-12);  // (2 * 3 * 1) + 7
  // Matrix4f (later revision) is column-major: the translation is the last four numbers.
  const Transform f = leafTransform("Matrix4f { 1 0 0 0  0 1 0 0  0 0 1 0  2 3 4 1 }");
  EXPECT_LT((f.Point(Vec3::Zero()) - Vec3(2, 3, 4)).norm(), 1e-12);
  // A Transform around a Group applies to all of it.
  const Scene g = Mit(std::string(kHeader) +
                      "Group { numObjects 1 Transform { Translate 0 0 5 Group { numObjects 2 "
                      "Sphere { center 0 0 0 radius 1 } Sphere { center 3 0 0 radius 1 } } } }");
  const CsgTree gt = CompileSceneTree(g);
  for (const CompiledLeaf& l : gt.Leaves()) EXPECT_EQ(l.worldBounds.Center().z(), 5);
}

TEST(Mit6837, LaterRevisionGrammar) {
  const Scene s = LoadScene(kData + "later_revision.txt");
  EXPECT_EQ(s.camera.kind, Camera::Kind::kPerspective);
  EXPECT_EQ(s.camera.fovDegrees, 30);
  EXPECT_FALSE(s.camera.hitsBehindEye);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].kind, Light::Kind::kDirectional);
  EXPECT_LT((s.lights[0].direction - Vec3(-1, -1, -1).normalized()).norm(), 1e-15);
  EXPECT_EQ(s.lights[1].attenuation, Vec3(0, 0, 0.5));  // falloff: I / (a d^2)
  EXPECT_EQ(s.ambient, Vec3::Constant(0.1));
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].shininess, 30);
  EXPECT_EQ(s.materials[0].specular, Vec3::Constant(0.5));
  const CsgTree t = CompileSceneTree(s);
  EXPECT_TRUE(t.Contains(Vec3(2, 3, 4)));
  EXPECT_FALSE(t.Contains(Vec3(0, -2, 0)));  // the plane y = -1 is a surface
  EXPECT_EQ(t.Stats().surfaces, 1u);
}

TEST(Mit6837, F04Defaults) {
  const Scene s =
      Mit("PerspectiveCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 angle 45 }\n"
          "Lights { numLights 1 PointLight { position 1 2 3 color 1 1 1 } }\n"
          "Materials { numMaterials 2 Material { } "
          "Checkerboard { Transform { UniformScale 2 } materialIndex 0 materialIndex 0 } }\n"
          "Group { numObjects 0 }");
  EXPECT_EQ(s.background, Vec3::Constant(0.5));
  EXPECT_EQ(s.ambient, Vec3::Zero());
  EXPECT_EQ(s.lights[0].attenuation, Vec3(1, 0, 0));
  EXPECT_EQ(s.materials[0].diffuse, Vec3::Ones());
  EXPECT_EQ(s.materials[1].pattern, Material::Pattern::kCheckerboard);
  EXPECT_EQ(s.materials[1].first, 0);
  EXPECT_EQ(s.materials[1].second, 0);
  EXPECT_FALSE(s.shadeBack);
  EXPECT_TRUE(s.absNormals);
  EXPECT_EQ(s.root, nullptr);
}

TEST(Mit6837, BackFacesAreBlackUnlessShadeBack) {
  Scene s = LoadScene(kData + "inside_sphere.txt");
  const CsgTree tree = CompileSceneTree(s);
  RenderSettings rs;
  rs.width = rs.height = 8;
  const Image off = Renderer(s, tree, rs).Render();
  EXPECT_EQ(off.At(4, 4)[0], 0.0f);
  s.shadeBack = true;
  const Image on = Renderer(s, tree, rs).Render();
  EXPECT_GT(on.At(4, 4)[0], 0.5f);
}

TEST(Mit6837, Errors) {
  ExpectError("Group { numObjects 2 Sphere { center 0 0 0 radius 1 } }", 1, 1,
              "numObjects 2 but has 1");
  ExpectError(
      "Group { numObjects 1\n Sphere { center 0 0 0 radius 1 }\n Sphere { center 0 0 0 "
      "radius 1 } }",
      3, 2, "numObjects 1 but has more");
  ExpectError(std::string(kHeader) +
                  "Group { numObjects 1 MaterialIndex 2 Sphere { center 0 0 0 "
                  "radius 1 } }",
              3, 36, "MaterialIndex 2 is out of range (2 materials, 0..1)");
  ExpectError("Camera { }", 1, 1, "expected OrthographicCamera, PerspectiveCamera");
  ExpectError("Group { numObjects 1 Cone { } }", 1, 22, "expected an object");
  ExpectError("Group { numObjects 1 Sphere { center 0 0 zero radius 1 } }", 1, 42,
              "expected a number for center, found \"zero\"");
  ExpectError("Group { numObjects 1 Sphere { center 0 0 0 radius 1 }", 1, 1, "never closed");
  ExpectError("Group { numObjects 1 Sphere { center 0 0 0 radius", 1, 44, "unexpected end of file");
  ExpectError("Group { numObjects 1 Sphere { center 0 0 0 radius -1 } }", 1, 22,
              "sphere: radius must be positive");
  ExpectError("Group { numObjects 1 TriangleMesh { obj_file missing.obj } }", 1, 46,
              "mesh file \"missing.obj\" not found");
  ExpectError("Group { numObjects 1 Transform { Scale 0 1 1 Sphere { center 0 0 0 radius 1 } } }",
              1, 22, "the transform is singular");
  ExpectError("Group { numObjects 1 Triangle { vertex0 0 0 0 vertex1 1 1 1 vertex2 2 2 2 } }", 1,
              22, "triangle: the vertices are collinear");
  ExpectError("Lights { numLights 1 SpotLight { } }", 1, 22, "expected DirectionalLight");
  ExpectError("OrthographicCamera { center 0 0 0 direction 0 0 1 up 0 1 0 }", 1, 1,
              "needs center, direction, up and size");
  EXPECT_FALSE(LooksLikeMit6837("{ \"camera\": {} }"));
  EXPECT_TRUE(LooksLikeMit6837("\n  OrthographicCamera {"));
}

}  // namespace
}  // namespace csgrt
