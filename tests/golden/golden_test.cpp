// Golden images of the deterministic views (distance, normal, surface id), compared with
// OpenImageIO's ImageBufAlgo::compare.
//
// Each case renders one view at 160x120 with one ray per pixel centre, writes it as PNG to
// BUILD/test-out/golden/NAME.png and compares it with tests/golden/ref/NAME.png. A pixel fails
// when a channel differs by more than 2/255 (rounding of a value near a byte step on another
// compiler or libm); a case fails when more than its stated fraction of pixels fail (a ray that
// grazes a silhouette or a CSG seam may land on the other side elsewhere). On failure the test
// also writes NAME-diff.png (the absolute difference, scaled by 8) beside the output.
//
// Regenerate the references after an intended change, then look at them:
//   CSGRT_UPDATE_GOLDEN=1 ./build/tests/csgrt_golden_tests
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include "golden/test_scenes.h"
#include "render/image/image_io.h"
#include "render/readers/scene_load.h"
#include "render/renderer.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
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

  const fs::path outDir = fs::path(CSGRT_BINARY_DIR) / "test-out" / "golden";
  fs::create_directories(outDir);
  const fs::path actual = outDir / (gc.name + ".png");
  const fs::path ref = fs::path(CSGRT_SOURCE_DIR) / "tests" / "golden" / "ref" / (gc.name + ".png");
  WriteImage(actual.string(), img, PixelEncoding::kLinear);
  if (std::getenv("CSGRT_UPDATE_GOLDEN")) {
    fs::create_directories(ref.parent_path());
    fs::copy_file(actual, ref, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "wrote " << ref;
  }
  ASSERT_TRUE(fs::exists(ref)) << ref << " is missing; see the command at the top of this file";

  OIIO::ImageBuf a(actual.string()), b(ref.string());
  ASSERT_TRUE(a.read() && b.read()) << a.geterror() << b.geterror();
  ASSERT_EQ(a.spec().width, b.spec().width);
  ASSERT_EQ(a.spec().height, b.spec().height);
  ASSERT_EQ(a.nchannels(), b.nchannels());
  const float failThresh = 2.0f / 255, warnThresh = 1.0f / 255;
  const OIIO::ImageBufAlgo::CompareResults cr =
      OIIO::ImageBufAlgo::compare(a, b, failThresh, warnThresh);
  ASSERT_FALSE(cr.error) << a.geterror() << b.geterror();
  const double pixels = static_cast<double>(a.spec().width) * a.spec().height;
  const bool ok = cr.nfail <= gc.allowedFailFraction * pixels;
  if (!ok) {
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
    diff = OIIO::ImageBufAlgo::mul(diff, 8.0f);
    diff.write((outDir / (gc.name + "-diff.png")).string());
  }
  EXPECT_TRUE(ok) << gc.name << ": " << cr.nfail << " pixels differ by more than " << failThresh
                  << " (allowed " << gc.allowedFailFraction * pixels << "), max error "
                  << cr.maxerror << " at " << cr.maxx << "," << cr.maxy << "; diff image in "
                  << outDir;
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
