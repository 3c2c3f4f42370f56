// Golden colour images of the MIT 6.837 course's kinds of scene, from scenes written for csgrt in
// the course's format (tests/data/mit/), rendered with the course's flags and compared with
// tests/golden/ref/mit-NAME.png by golden_compare.h, as golden_test.cpp does: a pixel fails beyond
// 2/255 in a channel, the case when more than its stated fraction of the pixels fail.
//
//   phong_shadows  assignment 4: Phong highlights, point and directional lights, -shadows
//   mirror_glass   assignment 4: -shadows -bounces 4 -weight 0.01 -shade_back, a mirror and
//                  glass spheres, a transparent cube mesh
//   textures       assignment 6: Checkerboard, Noise, Marble and Wood
//   sampled        assignment 7: -jittered_samples 9 -tent_filter 1.5 on hard edges
//   grid           assignment 5: -grid 8 8 8 -visualize_grid (the course's grid, not the BVH)
//
// The course writes linear colours (its TGA files), and so do these references. Regenerate after
// an intended change, then look at each image:
//   CSGRT_UPDATE_GOLDEN=1 ./build/tests/csgrt_golden_tests --gtest_filter='MitGolden*'
#include <gtest/gtest.h>

#include <string>

#include "golden/golden_compare.h"
#include "render/mit_grid/grid_view.h"
#include "render/readers/scene_load.h"
#include "render/renderer.h"

namespace csgrt {
namespace {

struct MitCase {
  std::string name;  // tests/data/mit/NAME.txt, reference mit-NAME.png (with '_' as '-')
  int width = 0, height = 0;
  bool shadows = false;  // -shadows
  bool shadeBack = false;
  int bounces = -1, gridCells = 0;  // gridCells > 0: -grid N N N -visualize_grid
  double weight = -1;
  SamplerKind sampler = SamplerKind::kStratified;
  int samples = 1;
  FilterSpec filter;
  double allowedFailFraction = 0.005;
};

MitCase Sized(const char* name, int width, int height) {
  MitCase m;
  m.name = name;
  m.width = width;
  m.height = height;
  return m;
}

std::vector<MitCase> Cases() {
  std::vector<MitCase> c;
  {
    MitCase m = Sized("phong_shadows", 200, 150);
    m.shadows = true;
    c.push_back(m);
  }
  {
    MitCase m = Sized("mirror_glass", 200, 150);
    m.shadows = m.shadeBack = true;
    m.bounces = 4;
    m.weight = 0.01;
    m.allowedFailFraction = 0.01;  // refracted rays near a silhouette carry a difference on
    c.push_back(m);
  }
  {
    MitCase m = Sized("textures", 200, 150);
    m.shadows = true;
    c.push_back(m);
  }
  {
    MitCase m = Sized("sampled", 48, 48);
    m.sampler = SamplerKind::kJittered;
    m.samples = 9;
    m.filter = FilterSpec{FilterKind::kTent, 1.5};
    c.push_back(m);
  }
  {
    MitCase m = Sized("grid", 160, 160);
    m.gridCells = 8;
    c.push_back(m);
  }
  return c;
}

class MitGolden : public ::testing::TestWithParam<MitCase> {};

TEST_P(MitGolden, MatchesReference) {
  const MitCase& mc = GetParam();
  Scene scene = LoadScene(std::string(CSGRT_SOURCE_DIR) + "/tests/data/mit/" + mc.name + ".txt");
  ASSERT_EQ(scene.format, "mit6837");
  if (mc.shadeBack) scene.shadeBack = true;
  RenderSettings rs;
  rs.width = mc.width;
  rs.height = mc.height;
  rs.shadows = mc.shadows;
  rs.bounces = mc.bounces;
  rs.weight = mc.weight;
  rs.sampler = mc.sampler;
  rs.samples = mc.samples;
  rs.filter = mc.filter;
  Image img;
  if (mc.gridCells > 0) {
    const mitgrid::Grid grid =
        mitgrid::BuildSceneGrid(scene, mc.gridCells, mc.gridCells, mc.gridCells);
    img = mitgrid::RenderGridView(scene, grid, rs);
  } else {
    const CsgTree tree = CompileSceneTree(scene);
    img = Renderer(scene, tree, rs).Render();
  }

  std::string file = "mit-" + mc.name;
  for (char& ch : file)
    if (ch == '_') ch = '-';
  golden::ExpectMatchesReference(file, img, PixelEncoding::kLinear, mc.allowedFailFraction);
}

INSTANTIATE_TEST_SUITE_P(Course, MitGolden, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<MitCase>& p) { return p.param.name; });

}  // namespace
}  // namespace csgrt
