// Golden images of the deterministic views (distance, normal, surface id), compared with
// OpenImageIO's ImageBufAlgo::compare.
//
// Each case renders one view at 160x120 with one ray per pixel centre, writes it as PNG to
// BUILD/test-out/golden/NAME.png and compares it with tests/golden/ref/NAME.png (golden_compare.h).
// A pixel fails when a channel differs by more than 2/255 (rounding of a value near a byte step
// on another compiler or libm); a case fails when more than its stated fraction of pixels fail (a
// ray that grazes a silhouette or a CSG seam may land on the other side elsewhere). On failure
// the test also writes NAME-diff.png (the absolute difference, scaled by 8) beside the output.
//
// Regenerate the references after an intended change, then look at them:
//   CSGRT_UPDATE_GOLDEN=1 ./build/tests/csgrt_golden_tests
#include <gtest/gtest.h>

#include <functional>

#include "golden/golden_compare.h"
#include "golden/test_scenes.h"
#include "render/readers/scene_load.h"
#include "render/renderer.h"

namespace csgrt {
namespace {

using namespace testscenes;

struct GoldenCase {
  std::string name;
  std::function<Scene()> scene;
  RenderMode mode;
  double allowedFailFraction;  // of the pixels
};

Scene FromExample(const char* file) {
  Scene s = LoadScene(std::string(CSGRT_SOURCE_DIR) + "/examples/" + file);
  s.width = 160;
  s.height = 120;
  return s;
}

std::vector<GoldenCase> Cases() {
  std::vector<GoldenCase> c;
  const RenderMode modes[] = {RenderMode::kDistance, RenderMode::kNormal, RenderMode::kId};
  struct SceneEntry {
    const char* name;
    std::function<Scene()> make;
    double fraction;
  };
  const SceneEntry scenes[] = {
      {"classic", Classic, 0.002},
      {"cube-minus-spheres", [] { return CubeMinusSpheres(120); }, 0.005},
      {"torus-floor", TorusOnFloor, 0.005},
      {"ortho-sphere", [] { return OrthoSphere(1.0, 2.5, 120); }, 0.002},
      {"example-classic", [] { return FromExample("classic.json"); }, 0.002},
      // Helicoidal walls (twist with scale) found by root isolation, and a revolved profile.
      {"openscad-twisted-vase", [] { return FromExample("openscad/twisted_vase.csg"); }, 0.005},
      // Text through fontconfig, HarfBuzz and FreeType, engraved in a cube and standing on it.
      {"openscad-lettered-block", [] { return FromExample("openscad/lettered_block.csg"); }, 0.005},
  };
  for (const SceneEntry& s : scenes)
    for (RenderMode m : modes)
      c.push_back({std::string(s.name) + "-" + ToString(m), s.make, m, s.fraction});
  return c;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesReference) {
  const GoldenCase& gc = GetParam();
  const Scene scene = gc.scene();
  const CsgTree tree(*scene.root);
  RenderSettings rs;
  rs.width = scene.width;
  rs.height = scene.height;
  rs.mode = gc.mode;
  rs.samples = 1;
  const Image img = Renderer(scene, tree, rs).Render();

  golden::ExpectMatchesReference(gc.name, img, PixelEncoding::kLinear, gc.allowedFailFraction);
}

INSTANTIATE_TEST_SUITE_P(Views, Golden, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<GoldenCase>& p) {
                           std::string n = p.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace csgrt
