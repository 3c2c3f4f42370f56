// The MIT 6.837 scene as the course means it: a Group is a set of surfaces (the nearest hit
// wins), a Plane is a two-sided infinite plane, and every material field lands in csgrt's
// Material; bad material input is refused at its location.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "csg/base/input_error.h"
#include "csg/tree.h"
#include "render/located_errors.h"
#include "render/readers/mit6837.h"
#include "render/readers/scene_load.h"
#include "render/renderer.h"
#include "render/shading.h"

namespace csgrt {
namespace {

Scene Mit(const std::string& text) { return ReadMit6837Scene(text, "scene.txt"); }

Image Render(const Scene& scene, int size, RenderMode mode = RenderMode::kColor) {
  const CsgTree tree = CompileSceneTree(scene);
  RenderSettings s;
  s.width = s.height = size;
  s.mode = mode;
  return Renderer(scene, tree, s).Render();
}

Vec3 Pixel(const Image& img, int i, int j) {
  const float* p = img.At(i, j);
  return Vec3(p[0], p[1], p[2]);
}

void ExpectNear(const Vec3& got, const Vec3& want, const std::string& where) {
  EXPECT_LT((got - want).norm(), 1e-5)
      << where << ": " << ToString(got) << " vs " << ToString(want);
}

// A camera at the centre of a big red sphere that holds a small green one in front of it
// (no Lights: flat colour, ambient white).
const char* kInside =
    "PerspectiveCamera { center 0 0 0 direction 0 0 -1 up 0 1 0 angle 40 }\n"
    "Background { color 0 0 1 }\n"
    "Materials { numMaterials 2 Material { diffuseColor 1 0 0 } "
    "Material { diffuseColor 0 1 0 } }\n"
    "Group { numObjects 2\n"
    "  MaterialIndex 0 Sphere { center 0 0 0 radius 10 }\n"
    "  MaterialIndex 1 Sphere { center 0 0 -5 radius 1 } }\n";

TEST(Mit6837Group, CameraInsideASphereSeesTheSphereInside) {
  Scene s = Mit(kInside);
  const Image off = Render(s, 21);
  // The centre pixel looks at the small sphere; a corner at the big one's inner wall, a back
  // face: black unless -shade_back, then its own colour.
  ExpectNear(Pixel(off, 10, 10), Vec3(0, 1, 0), "centre");
  ExpectNear(Pixel(off, 0, 0), Vec3(0, 0, 0), "corner, no -shade_back");
  s.shadeBack = true;
  const Image on = Render(s, 21);
  ExpectNear(Pixel(on, 10, 10), Vec3(0, 1, 0), "centre, -shade_back");
  ExpectNear(Pixel(on, 0, 0), Vec3(1, 0, 0), "corner, -shade_back");
  // The distance to the centre pixel's hit is the small sphere's near side, 5 - 1 = 4 (raw t
  // along the unit ray through the pixel centre, which is the axis here).
  RenderSettings rs;
  rs.width = rs.height = 21;
  rs.mode = RenderMode::kDistance;
  rs.rawDistance = true;
  const CsgTree tree = CompileSceneTree(s);
  const Image d = Renderer(s, tree, rs).Render();
  EXPECT_NEAR(d.At(10, 10)[0], 4, 1e-5);
}

TEST(Mit6837Group, OverlappingSpheresShowTheNearerSurface) {
  // Two overlapping unit spheres seen along -z by an orthographic camera: each pixel shows the
  // sphere whose front is nearer there (computed here from the two closed forms).
  const Scene s =
      Mit("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }\n"
          "Background { color 0 0 0 }\n"
          "Materials { numMaterials 2 Material { diffuseColor 1 0 0 } "
          "Material { diffuseColor 0 1 0 } }\n"
          "Group { numObjects 2 MaterialIndex 0 Sphere { center -0.5 0 0 radius 1 }\n"
          "  MaterialIndex 1 Sphere { center 0.5 0 0.6 radius 1 } }\n");
  const int n = 40;
  const Image img = Render(s, n);
  int red = 0, green = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -2 + 4 * (i + 0.5) / n, y = 2 - 4 * (j + 0.5) / n;
      const double a = 1 - (x + 0.5) * (x + 0.5) - y * y, b = 1 - (x - 0.5) * (x - 0.5) - y * y;
      const double za = a > 0 ? std::sqrt(a) : -kInf, zb = b > 0 ? 0.6 + std::sqrt(b) : -kInf;
      if (std::abs(a) < 0.05 || std::abs(b) < 0.05 || std::abs(za - zb) < 0.02) continue;
      Vec3 want(0, 0, 0);
      if (za > zb) want = Vec3(1, 0, 0), ++red;
      if (zb > za) want = Vec3(0, 1, 0), ++green;
      ExpectNear(Pixel(img, i, j), want, "pixel " + std::to_string(i) + "," + std::to_string(j));
    }
  EXPECT_GT(red, 50);
  EXPECT_GT(green, 50);
}

TEST(Mit6837Group, ShadowsInsideAGroup) {
  // A point light at the centre of a big sphere; the small sphere between it and the wall
  // casts a shadow there (a union would swallow the small sphere and cast none). The camera
  // looks from inside along -z at the wall behind the small sphere, -shade_back lighting the
  // inner wall.
  Scene s =
      Mit("PerspectiveCamera { center 0 3 0 direction 0 -0.3 -1 up 0 1 0 angle 60 }\n"
          "Lights { numLights 1 PointLight { position 0 0 0 color 1 1 1 } }\n"
          "Background { color 0 0 0 ambientLight 0 0 0 }\n"
          "Materials { numMaterials 1 Material { diffuseColor 1 1 1 } }\n"
          "Group { numObjects 2 MaterialIndex 0 Sphere { center 0 0 0 radius 10 }\n"
          "  Sphere { center 0 0 -5 radius 1 } }\n");
  s.shadeBack = true;
  const CsgTree tree = CompileSceneTree(s);
  const Shader shader(s, tree, true);
  TraceScratch ts;
  auto shade = [&](const Vec3& wallPoint) {
    const Vec3 eye = s.camera.eye;
    const Ray r{eye, wallPoint - eye};
    Boundary hit;
    EXPECT_TRUE(FindVisibleHit(tree, r, 0, ts, &hit));
    EXPECT_NEAR(hit.t, 1, 1e-9);  // the wall itself, not the small sphere
    return shader.Shade(r, hit, ts);
  };
  // (0, 0, -10) lies behind the small sphere as seen from the light; the segment from (0, 6, -8)
  // to the light passes the small sphere's centre plane z = -5 at y = 3.75, well above it.
  ExpectNear(shade(Vec3(0, 0, -10)), Vec3::Zero(), "in the shadow");
  // Lit: the inner wall's normal points to the light (cosine 1), no falloff.
  ExpectNear(shade(Vec3(0, 6, -8)), Vec3::Ones(), "lit");
}

// A floor y = 0 under a directional light from above, a sphere below it.
const char* kFloor =
    "Lights { numLights 1 DirectionalLight { direction 0 -1 0 color 0.5 0.5 0.5 } }\n"
    "Background { color 0 0 1 ambientLight 0.2 0.2 0.2 }\n"
    "Materials { numMaterials 2 Material { diffuseColor 1 1 1 } "
    "Material { diffuseColor 1 0 0 } }\n"
    "Group { numObjects 2 MaterialIndex 0 Plane { normal 0 1 0 offset 0 }\n"
    "  MaterialIndex 1 Sphere { center 0 -3 0 radius 1 } }\n";

TEST(Mit6837Plane, SeenFromBothSides) {
  const std::string above =
      "OrthographicCamera { center 0.5 5 0 direction 0 -1 0 up 0 0 -1 size 2 }\n";
  const std::string below =
      "OrthographicCamera { center 0.5 -10 0 direction 0 1 0 up 0 0 -1 size 4 }\n";
  // From above: lit, ambient + Lambert (cosine 1), 0.2 + 0.5; the sphere below is hidden.
  const Scene a = Mit(above + kFloor);
  const Image ia = Render(a, 9);
  ExpectNear(Pixel(ia, 4, 4), Vec3::Constant(0.7), "above");
  ExpectNear(Pixel(ia, 0, 0), Vec3::Constant(0.7), "above, corner");
  // From below: the sphere is not inside anything (a half-space would have swallowed it) and is
  // seen; around it the plane's back, black without -shade_back, ambient only with it (the
  // light is on the other side).
  Scene b = Mit(below + kFloor);
  const Image ib = Render(b, 9);
  // The sphere's underside faces away from the light (which the floor blocks anyway): red,
  // ambient only.
  ExpectNear(Pixel(ib, 4, 4), Vec3(0.2, 0, 0), "below, the sphere");
  ExpectNear(Pixel(ib, 0, 0), Vec3::Zero(), "below, the plane's back");
  b.shadeBack = true;
  const Image ibb = Render(b, 9);
  ExpectNear(Pixel(ibb, 0, 0), Vec3::Constant(0.2), "below, -shade_back");
  // The plane is a surface, not a solid: nothing is inside it.
  const CsgTree t = CompileSceneTree(b);
  EXPECT_FALSE(t.Contains(Vec3(5, -1, 0)));
  EXPECT_EQ(t.Stats().surfaces, 1u);
  EXPECT_STREQ(t.Leaves()[0].primitive->Name(), "plane");
}

TEST(Mit6837Plane, NormalAsWrittenUnderATransform) {
  // n . p = offset with n as given: normal 0 2 0 offset 4 is y = 2; translated up by 1: y = 3.
  const Scene s =
      Mit("Group { numObjects 1 Transform { Translate 0 1 0 Plane { normal 0 2 0 offset 4 } } }");
  const CsgTree t = CompileSceneTree(s);
  double th;
  uint32_t leaf, face;
  const Ray r{Vec3(0.3, 10, 0.2), Vec3(0, -1, 0)};
  ASSERT_TRUE(t.SurfaceHit(r, TRange{0, kInf}, &th, &leaf, &face));
  EXPECT_NEAR(th, 7, 1e-12);
  EXPECT_LT((t.WorldNormal(r, Boundary{th, leaf, face, false}) - Vec3(0, 1, 0)).norm(), 1e-12);
  // Seen from below too.
  ASSERT_TRUE(t.SurfaceHit(Ray{Vec3(0, -1, 0), Vec3(0, 1, 0)}, TRange{0, kInf}, &th, &leaf, &face));
  EXPECT_NEAR(th, 4, 1e-12);
}

TEST(Mit6837Materials, EveryFieldLandsInItsMaterialField) {
  const Scene s =
      Mit("Materials { numMaterials 7\n"
          "  PhongMaterial { diffuseColor 0.1 0.2 0.3 specularColor 0.4 0.5 0.6 exponent 7\n"
          "    reflectiveColor 0.7 0.8 0.9 transparentColor 0.2 0.3 0.4 indexOfRefraction 1.5 }\n"
          "  Material { shininess 30 }\n"
          "  Checkerboard { Transform { Translate 1 0 0 UniformScale 2 } materialIndex 0 "
          "materialIndex 1 }\n"
          "  Noise { materialIndex 1 materialIndex 2 octaves 3 }\n"
          "  Marble { Transform { XRotate 90 } materialIndex 3 materialIndex 0 octaves 4 "
          "frequency 2.5 amplitude 0.75 }\n"
          "  Wood { amplitude 3 frequency 6 octaves 2 materialIndex 0 materialIndex 0 }\n"
          "  PhongMaterial { }\n"
          "}\n"
          "Group { numObjects 0 }\n");
  ASSERT_EQ(s.materials.size(), 7u);
  const Material& p = s.materials[0];
  EXPECT_EQ(p.diffuse, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(p.specular, Vec3(0.4, 0.5, 0.6));
  EXPECT_EQ(p.shininess, 7);
  EXPECT_EQ(p.reflective, Vec3(0.7, 0.8, 0.9));
  EXPECT_EQ(p.transparent, Vec3(0.2, 0.3, 0.4));
  EXPECT_EQ(p.indexOfRefraction, 1.5);
  EXPECT_FALSE(p.IsPattern());
  EXPECT_EQ(s.materials[1].shininess, 30);
  EXPECT_EQ(s.materials[1].diffuse, Vec3::Ones());  // the course's default
  using P = Material::Pattern;
  const Material& c = s.materials[2];
  EXPECT_EQ(c.pattern, P::kCheckerboard);
  EXPECT_EQ(c.first, 0);
  EXPECT_EQ(c.second, 1);
  // The texture point is M p for the world point p, M composed as an object's xforms (the
  // first listed applied last): scale by 2, then translate by 1 in x.
  EXPECT_LT((c.patternFromWorld.Point(Vec3(1, 1, 1)) - Vec3(3, 2, 2)).norm(), 1e-15);
  // Noise, Marble and Wood weight the course's material1 by their value v (v material1 +
  // (1 - v) material2); csgrt's mix weights `second` by it, so material1 is stored second.
  const Material& n = s.materials[3];
  EXPECT_EQ(n.pattern, P::kNoise);
  EXPECT_EQ(n.first, 2);
  EXPECT_EQ(n.second, 1);
  EXPECT_EQ(n.octaves, 3);
  EXPECT_TRUE(n.patternFromWorld.IsIdentity());
  const Material& m = s.materials[4];
  EXPECT_EQ(m.pattern, P::kMarble);
  EXPECT_EQ(m.first, 0);
  EXPECT_EQ(m.second, 3);
  EXPECT_EQ(m.octaves, 4);
  EXPECT_EQ(m.frequency, 2.5);
  EXPECT_EQ(m.amplitude, 0.75);
  EXPECT_LT((m.patternFromWorld.Point(Vec3(0, 1, 0)) - Vec3(0, 0, 1)).norm(), 1e-15);
  const Material& w = s.materials[5];
  EXPECT_EQ(w.pattern, P::kWood);
  EXPECT_EQ(w.frequency, 6);
  EXPECT_EQ(w.amplitude, 3);
  EXPECT_EQ(w.octaves, 2);
  const Material& d = s.materials[6];  // every default
  EXPECT_EQ(d.diffuse, Vec3::Ones());
  EXPECT_EQ(d.specular, Vec3::Zero());
  EXPECT_EQ(d.shininess, 1);
  EXPECT_EQ(d.reflective, Vec3::Zero());
  EXPECT_EQ(d.transparent, Vec3::Zero());
  EXPECT_EQ(d.indexOfRefraction, 1);
  // Rendered fields give no "not rendered" warning any more.
  EXPECT_TRUE(s.warnings.empty());
}

void ExpectError(const std::string& text, int line, int col, const std::string& part) {
  testing::ExpectInputErrorAt([&] { Mit(text); }, text, line, col, part);
}

// The course's Marble is v material1 + (1 - v) material2 with v = sin(frequency x + amplitude
// N): at x = pi/2 (the texture's Translate puts the sphere's front there) and amplitude 0, v = 1,
// so the centre pixel is material1's colour alone (flat: no Lights, ambient white).
TEST(Mit6837Materials, MarbleWeightsItsFirstMaterialByItsValue) {
  const Scene s =
      Mit("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 3 }\n"
          "Materials { numMaterials 3 Material { diffuseColor 1 0 0 } "
          "Material { diffuseColor 0 0 1 }\n"
          "  Marble { Transform { Translate 1.5707963267948966 0 0 } materialIndex 0 "
          "materialIndex 1 octaves 1 frequency 1 amplitude 0 } }\n"
          "Group { numObjects 1 MaterialIndex 2 Sphere { center 0 0 0 radius 1 } }\n");
  ExpectNear(Pixel(Render(s, 21), 10, 10), Vec3(1, 0, 0), "centre: material1 alone");
}

// The course's PhongMaterial::Shade adds ks L max(0, n.h)^e for a light behind the surface too
// (only the diffuse is clamped at 0): the centre of a sphere facing the camera, lit from
// behind and above, shows the highlight alone. No shadows (-shadows not given).
TEST(Mit6837Materials, HighlightFromALightBehindTheSurface) {
  const Scene s =
      Mit("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 3 }\n"
          "Lights { numLights 1 DirectionalLight { direction 0 -1 0.2 color 1 1 1 } }\n"
          "Materials { numMaterials 1 PhongMaterial { diffuseColor 1 1 1 "
          "specularColor 0.5 0.5 0.5 exponent 2 } }\n"
          "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n");
  const CsgTree tree = CompileSceneTree(s);
  RenderSettings rs;
  rs.width = rs.height = 21;
  rs.shadows = false;
  const Image img = Renderer(s, tree, rs).Render();
  // n = v = +z at the centre, l = (0, 1, -0.2)/|.|: n.l < 0, h = (l + v)/|l + v|.
  const Vec3 l = Vec3(0, 1, -0.2).normalized();
  const double nh = (l + Vec3(0, 0, 1)).normalized().z();
  ExpectNear(Pixel(img, 10, 10), Vec3::Constant(0.5 * nh * nh), "centre: the highlight alone");
}

// -weight compares the product of the colours' magnitudes (the course's traceRay multiplies by
// reflectiveColor.Length()): a grey mirror of 0.5 has weight |(0.5, 0.5, 0.5)| = 0.87, so
// -weight 0.6 still traces its reflection (the white background straight back), 0.9 does not.
TEST(Mit6837Materials, WeightIsTheReflectiveColoursLength) {
  const Scene s =
      Mit("OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 3 }\n"
          "Background { color 1 1 1 ambientLight 0 0 0 }\n"
          "Lights { numLights 0 }\n"
          "Materials { numMaterials 1 PhongMaterial { diffuseColor 0 0 0 "
          "reflectiveColor 0.5 0.5 0.5 } }\n"
          "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n");
  const CsgTree tree = CompileSceneTree(s);
  RenderSettings rs;
  rs.width = rs.height = 21;
  rs.bounces = 1;
  rs.weight = 0.6;
  ExpectNear(Pixel(Renderer(s, tree, rs).Render(), 10, 10), Vec3::Constant(0.5), "weight 0.6");
  rs.weight = 0.9;
  ExpectNear(Pixel(Renderer(s, tree, rs).Render(), 10, 10), Vec3::Zero(), "weight 0.9");
}

// --bounces / --weight on a scene with nothing reflective or transparent change nothing: a
// warning says so; one mirror (a plain material, even if only a pattern uses it) silences it.
TEST(Mit6837Materials, RecursionOptionsWithoutMirrorsOrGlassWarn) {
  const std::string head =
      "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 3 }\n"
      "Materials { numMaterials 2 PhongMaterial { diffuseColor 1 0 0 } ";
  const std::string tail =
      "}\nGroup { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n";
  const Scene dull = Mit(head + "PhongMaterial { specularColor 1 1 1 }" + tail);
  EXPECT_EQ(UnusedRecursionWarning(dull, false, false), "");
  EXPECT_NE(UnusedRecursionWarning(dull, true, false).find("--bounces changes nothing"),
            std::string::npos);
  EXPECT_NE(UnusedRecursionWarning(dull, false, true).find("--weight changes nothing"),
            std::string::npos);
  EXPECT_NE(UnusedRecursionWarning(dull, true, true).find("--bounces and --weight change"),
            std::string::npos);
  const Scene mirror = Mit(head + "PhongMaterial { reflectiveColor 0.5 0.5 0.5 }" + tail);
  EXPECT_TRUE(HasRecursiveMaterial(mirror));
  EXPECT_EQ(UnusedRecursionWarning(mirror, true, true), "");
  const Scene glass = Mit(head + "PhongMaterial { transparentColor 0 0.1 0 }" + tail);
  EXPECT_EQ(UnusedRecursionWarning(glass, true, false), "");
}

TEST(Mit6837Materials, BadInputIsLocated) {
  const std::string two =
      "Materials { numMaterials 2 Material { } Material { } }\n";  // indices 0 and 1
  // Two plain materials, the pattern on line 2 is material 2.
  const std::string open3 = "Materials { numMaterials 3 Material { } Material { }\n";
  // k == numMaterials: the course's off-by-one let it through.
  ExpectError(two + "Group { numObjects 1 MaterialIndex 2 Sphere { center 0 0 0 radius 1 } }", 2,
              36, "MaterialIndex 2 is out of range (2 materials, 0..1)");
  ExpectError("Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }", 1, 36,
              "the Materials block must come before the Group");
  ExpectError("Materials { numMaterials 1\n  Material { indexOfRefraction -1.5 } }", 2, 32,
              "indexOfRefraction must be positive");
  ExpectError("Materials { numMaterials 1\n  Material { indexOfRefraction 0 } }", 2, 32,
              "indexOfRefraction must be positive");
  ExpectError("Materials { numMaterials 1\n  Material { exponent -2 } }", 2, 23,
              "exponent must be >= 0");
  ExpectError("Materials { numMaterials 1\n  Material { glossiness 2 } }", 2, 14,
              "expected diffuseColor, specularColor");
  // Patterns: itself, a later material, a negative one.
  ExpectError(open3 + "Checkerboard { materialIndex 0 materialIndex 2 } }", 2, 46,
              "is this Checkerboard itself");
  ExpectError(
      "Materials { numMaterials 3 Material { }\n"
      "  Noise { materialIndex 0 materialIndex 2 octaves 1 } Material { } }",
      2, 41, "names a later material: this Noise is material 1");
  ExpectError(open3 + "Checkerboard { materialIndex -1 materialIndex 0 } }", 2, 30,
              "materialIndex");
  // Unknown or misplaced keywords.
  ExpectError(open3 + "Checkerboard { materialIndex 0 materialIndex 1 octaves 2 } }", 2, 48,
              "expected Transform, materialIndex in Checkerboard, found 'octaves'");
  ExpectError(open3 + "Noise { materialIndex 0 materialIndex 1 octaves 2 frequency 1 } }", 2, 51,
              "expected Transform, materialIndex or octaves in Noise, found 'frequency'");
  ExpectError(open3 +
                  "Marble { materialIndex 0 materialIndex 1 octaves 2 frequency 1 "
                  "amplitude 1 turbulence 3 } }",
              2, 76, "found 'turbulence'");
  ExpectError(open3 + "Stripes { materialIndex 0 materialIndex 1 } }", 2, 1,
              "expected Material, PhongMaterial, Checkerboard, Noise, Marble or Wood");
  // Missing and repeated fields.
  ExpectError(open3 + "Checkerboard { materialIndex 0 } }", 2, 1,
              "Checkerboard needs two materialIndex");
  ExpectError(open3 + "Checkerboard { materialIndex 0 materialIndex 1 materialIndex 1 } }", 2, 48,
              "a third materialIndex");
  ExpectError(open3 + "Noise { materialIndex 0 materialIndex 1 } }", 2, 1, "Noise needs octaves");
  ExpectError(open3 + "Wood { materialIndex 0 materialIndex 1 octaves 2 frequency 1 } }", 2, 1,
              "Wood needs frequency and amplitude");
  ExpectError(open3 + "Noise { materialIndex 0 materialIndex 1 octaves -1 } }", 2, 49,
              "expected octaves (a whole number from 0");
  ExpectError(open3 + "Noise { octaves 1 materialIndex 0 materialIndex 1 octaves 2 } }", 2, 51,
              "octaves is given twice");
  ExpectError(
      open3 + "Checkerboard { Transform { Scale 1 0 1 } materialIndex 0 materialIndex 1 } }", 2, 16,
      "the texture's Transform is singular");
  // Too many mixed materials: each checkerboard of the one before doubles the mix.
  std::string deep = "Materials { numMaterials 7 Material { } Material { }\n";
  deep += "Checkerboard { materialIndex 0 materialIndex 1 }\n";  // 2
  for (int i = 3; i < 6; ++i)                                    // 4, 8, 16
    deep += "Checkerboard { materialIndex " + std::to_string(i - 1) + " materialIndex " +
            std::to_string(i - 1) + " }\n";
  EXPECT_NO_THROW(Mit(deep.substr(0, deep.size()) + "Material { } }"));
  ExpectError(deep + "Checkerboard { materialIndex 5 materialIndex 5 } }", 6, 1,
              "mixes more than 16 plain materials");
}

}  // namespace
}  // namespace csgrt
