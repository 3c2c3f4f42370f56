// The renderer traces primary rays and their first shadow rays in packets: every pixel must be
// what the scalar path (Shader::Trace on the pixel's camera ray) gives, bit for bit, on scenes
// with shadows, several lights, transparent blockers, mirrors and glass, patterns, surfaces, back
// faces and the MIT 6.837 conventions.
#include <gtest/gtest.h>

#include <string>

#include "render/readers/scene_load.h"
#include "render/renderer.h"
#include "render/shading.h"

namespace csgrt {
namespace {

void ExpectScalarPixels(const std::string& relativePath, int width, int height) {
  const Scene scene = LoadScene(std::string(CSGRT_SOURCE_DIR) + "/" + relativePath);
  const CsgTree tree = CompileSceneTree(scene);
  RenderSettings rs;
  rs.width = width;  // partial tiles at the right and the bottom
  rs.height = height;
  rs.tileSize = 16;
  rs.samples = 1;  // one centred sample: the pixel is the trace of its camera ray
  rs.sampler = SamplerKind::kUniform;
  rs.threads = 2;
  const Renderer renderer(scene, tree, rs);
  const Image img = renderer.Render();
  const ViewCamera& cam = renderer.camera();
  const Shader shader(scene, tree, ShadeOptions{rs.shadows, rs.bounces, rs.weight});
  TraceScratch s;
  int lit = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Vec3 want = shader.Trace(cam.Generate(x + 0.5, y + 0.5), cam.TMin(), s);
      const float* got = img.At(x, y);
      lit += want != scene.background;
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(got[c], static_cast<float>(want[c]))
            << relativePath << " pixel " << x << ", " << y << " channel " << c;
    }
  EXPECT_GT(lit, width * height / 20) << relativePath;  // the scene is in view
}

TEST(PacketRender, ClassicEqualsTheScalarTrace) {
  ExpectScalarPixels("examples/classic.json", 53, 41);
}

TEST(PacketRender, GlassAndMirrorEqualsTheScalarTrace) {
  // Transparent blockers (light through the glass), reflected and refracted rays.
  ExpectScalarPixels("examples/glass_and_mirror.json", 61, 45);
}

TEST(PacketRender, CubeMinusSpheresAndTorusEqualTheScalarTrace) {
  ExpectScalarPixels("examples/cube_minus_spheres.json", 47, 39);
  ExpectScalarPixels("examples/torus.json", 47, 39);
  ExpectScalarPixels("examples/all_primitives.json", 47, 39);
}

TEST(PacketRender, MitScenesEqualTheScalarTrace) {
  // The course's conventions: highlights from lights behind, black back faces, any blocker
  // opaque; textures (patterns), triangles and planes (surfaces).
  for (const char* f :
       {"phong_shadows.txt", "mirror_glass.txt", "textures.txt", "grid.txt", "inside_sphere.txt"})
    ExpectScalarPixels(std::string("tests/data/mit/") + f, 37, 29);
}

}  // namespace
}  // namespace csgrt
