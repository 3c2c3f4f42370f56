// The glass and mirror scene's colour image (reflection, refraction through CSG solids, nested
// media, filtered shadows, highlights), compared with tests/golden/ref/glass-and-mirror-color.png
// by golden_compare.h, as golden_test.cpp does: a pixel fails beyond 2/255 in a channel, the case
// when more than 1% of the pixels fail (rays that graze a silhouette or refract near a seam may
// take the other side elsewhere, and a refracted ray carries that difference on).
//
// Regenerate after an intended change, then look at it:
//   CSGRT_UPDATE_GOLDEN=1 ./build/tests/csgrt_golden_tests --gtest_filter='RaysGolden.*'
// The README's image (examples/images/glass_and_mirror.png, 800x600, 4 samples per pixel):
//   CSGRT_WRITE_EXAMPLE_IMAGE=1 ./build/tests/csgrt_golden_tests --gtest_filter='RaysGolden.*'
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "golden/glass_and_mirror_scene.h"
#include "golden/golden_compare.h"
#include "render/renderer.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;

TEST(RaysGolden, GlassAndMirrorColor) {
  const std::string name = "glass-and-mirror-color";
  const Scene scene = testscenes::GlassAndMirror();
  const CsgTree tree(*scene.root);
  RenderSettings rs;
  rs.width = scene.width;
  rs.height = scene.height;
  rs.mode = RenderMode::kColor;
  rs.samples = 1;
  const Image img = Renderer(scene, tree, rs).Render();

  if (std::getenv("CSGRT_WRITE_EXAMPLE_IMAGE")) {
    const Scene big = testscenes::GlassAndMirror(800, 600);
    const CsgTree bigTree(*big.root);
    RenderSettings brs = rs;
    brs.width = 800;
    brs.height = 600;
    brs.samples = 4;
    WriteImage(
        (fs::path(CSGRT_SOURCE_DIR) / "examples" / "images" / "glass_and_mirror.png").string(),
        Renderer(big, bigTree, brs).Render(), PixelEncoding::kSrgb);
  }
  golden::ExpectMatchesReference(name, img, PixelEncoding::kSrgb, 0.01);
}

}  // namespace
}  // namespace csgrt
