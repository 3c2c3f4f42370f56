// Samplers and reconstruction filters (render/sampling.h) with the MIT 6.837 course's definitions:
// the samplers' positions, the filters' weights and supports, filtered images against coverage
// computed here, independence from threads and tiles, the course's pictures, and bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "golden/test_scenes.h"
#include "render/renderer.h"
#include "render/sampling.h"
#include "render/test_images.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using namespace testscenes;

// ---- samplers -----------------------------------------------------------------------------------

TEST(Sampling, UniformSamplerIsARegularGridAtTheCellsCentres) {
  for (int root : {1, 2, 3, 6}) {
    const PixelSampler s(SamplerKind::kUniform, root * root);
    ASSERT_EQ(s.count(), root * root);
    std::vector<double> xy(2 * s.count());
    for (uint64_t pixel : {0ull, 17ull, 123456ull}) {
      s.Offsets(pixel, xy.data());
      for (int j = 0; j < root; ++j)
        for (int i = 0; i < root; ++i) {
          const int k = j * root + i;
          EXPECT_DOUBLE_EQ(xy[2 * k], (i + 0.5) / root);
          EXPECT_DOUBLE_EQ(xy[2 * k + 1], (j + 0.5) / root);
        }
    }
  }
}

TEST(Sampling, JitteredSamplerPutsOneSampleInEachCell) {
  for (int root : {1, 2, 3, 5}) {
    const int n = root * root;
    const PixelSampler s(SamplerKind::kJittered, n);
    std::vector<double> xy(2 * n);
    bool moved = false;
    for (uint64_t pixel = 0; pixel < 500; ++pixel) {
      s.Offsets(pixel, xy.data());
      std::vector<int> inCell(n, 0);
      for (int k = 0; k < n; ++k) {
        const double x = xy[2 * k], y = xy[2 * k + 1];
        ASSERT_GE(x, 0);
        ASSERT_LT(x, 1);
        ASSERT_GE(y, 0);
        ASSERT_LT(y, 1);
        ++inCell[static_cast<int>(y * root) * root + static_cast<int>(x * root)];
        const int i = k % root;
        moved |= std::abs(x - (i + 0.5) / root) > 1e-3;
      }
      for (int c = 0; c < n; ++c) ASSERT_EQ(inCell[c], 1) << "pixel " << pixel << " cell " << c;
    }
    EXPECT_TRUE(moved) << "jitter never moved a sample from its cell's centre";
  }
  // For a square count the course's jittered sampler and csgrt's stratified default are one.
  std::vector<double> a(32), b(32);
  PixelSampler(SamplerKind::kJittered, 16).Offsets(99, a.data());
  PixelSampler(SamplerKind::kStratified, 16).Offsets(99, b.data());
  EXPECT_EQ(a, b);
}

TEST(Sampling, RandomSamplerIsUniformAndAFunctionOfThePixel) {
  const PixelSampler s(SamplerKind::kRandom, 5);
  ASSERT_EQ(s.count(), 5);  // exactly N: no grid to round up to
  std::vector<double> a(10), b(10), c(10);
  s.Offsets(7, a.data());
  s.Offsets(7, b.data());
  s.Offsets(8, c.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum = 0;
  int left = 0;
  for (uint64_t p = 0; p < 4000; ++p) {
    s.Offsets(p, a.data());
    for (double v : a) {
      ASSERT_GE(v, 0);
      ASSERT_LT(v, 1);
      sum += v;
    }
    left += a[0] < 0.5;
  }
  EXPECT_NEAR(sum / (4000 * 10), 0.5, 0.01);
  EXPECT_NEAR(left / 4000.0, 0.5, 0.03);
}

TEST(Sampling, SampleCountsAreChecked) {
  EXPECT_EQ(CheckSampleCount(SamplerKind::kStratified, 5), "");
  EXPECT_EQ(CheckSampleCount(SamplerKind::kRandom, 7), "");
  EXPECT_EQ(CheckSampleCount(SamplerKind::kUniform, 9), "");
  EXPECT_NE(CheckSampleCount(SamplerKind::kUniform, 8).find("square"), std::string::npos);
  EXPECT_NE(CheckSampleCount(SamplerKind::kJittered, 2).find("square"), std::string::npos);
  EXPECT_NE(CheckSampleCount(SamplerKind::kRandom, 0), "");
  EXPECT_THROW(PixelSampler(SamplerKind::kUniform, 10), std::invalid_argument);
}

// ---- filters ------------------------------------------------------------------------------------

FilterSpec Spec(FilterKind k, double p) { return FilterSpec{k, p}; }

TEST(Sampling, FilterWeightsAreTheCoursesDefinitions) {
  const ReconstructionFilter box(Spec(FilterKind::kBox, 0.7));
  EXPECT_EQ(box.Weight(0, 0), 1);
  EXPECT_EQ(box.Weight(0.69, -0.69), 1);  // a square, not a disc
  EXPECT_EQ(box.Weight(0.71, 0), 0);
  EXPECT_EQ(box.SupportRadius(), 1);

  const ReconstructionFilter tent(Spec(FilterKind::kTent, 1.5));
  EXPECT_DOUBLE_EQ(tent.Weight(0, 0), 1);
  EXPECT_DOUBLE_EQ(tent.Weight(0.6, 0.8), 1 - 1.0 / 1.5);  // d = 1
  EXPECT_EQ(tent.Weight(1.2, 0.9), 0);                     // d = 1.5
  EXPECT_EQ(tent.SupportRadius(), 1);

  const ReconstructionFilter gauss(Spec(FilterKind::kGaussian, 0.8));
  EXPECT_DOUBLE_EQ(gauss.Weight(0, 0), 1);
  EXPECT_DOUBLE_EQ(gauss.Weight(0.8, 0), std::exp(-0.5));
  EXPECT_NEAR(gauss.Weight(0, 1.59), std::exp(-1.59 * 1.59 / (2 * 0.64)), 1e-15);
  EXPECT_EQ(gauss.Weight(1.6, 0.01), 0);  // cut off at 2 sigma
  EXPECT_EQ(gauss.Extent(), 1.6);
  EXPECT_EQ(gauss.SupportRadius(), 2);  // a sample two pixels away can lie 1.5 from the centre

  // No filter is the per-pixel box.
  const ReconstructionFilter none{FilterSpec{}};
  EXPECT_EQ(none.SupportRadius(), 0);
  EXPECT_EQ(none.Weight(0.49, 0.49), 1);
  EXPECT_EQ(none.Weight(0.5, 0), 0);
}

TEST(Sampling, FilterSupportIsExact) {
  // No sample outside the support radius has weight, and the support is not wider than needed.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (const FilterSpec& f :
       {Spec(FilterKind::kBox, 0.5), Spec(FilterKind::kBox, 1.2), Spec(FilterKind::kTent, 0.9),
        Spec(FilterKind::kTent, 2.5), Spec(FilterKind::kGaussian, 0.3),
        Spec(FilterKind::kGaussian, 1.0), Spec(FilterKind::kGaussian, 1.6)}) {
    const ReconstructionFilter filter(f);
    const int r = filter.SupportRadius();
    bool reachesEdge = false;
    for (int k = 0; k < 20000; ++k) {
      // A sample of the pixel (qx, qy) away, seen from the centre pixel's centre.
      const int qx = static_cast<int>(u(rng) * (2 * r + 5)) - (r + 2);
      const int qy = static_cast<int>(u(rng) * (2 * r + 5)) - (r + 2);
      const double w = filter.Weight(qx + u(rng) - 0.5, qy + u(rng) - 0.5);
      if (std::max(std::abs(qx), std::abs(qy)) > r) {
        ASSERT_EQ(w, 0) << ToString(f) << " at pixel offset " << qx << "," << qy;
      } else if (std::max(std::abs(qx), std::abs(qy)) == r && w > 0) {
        reachesEdge = true;
      }
    }
    EXPECT_TRUE(reachesEdge) << ToString(f) << ": support radius " << r << " is wider than needed";
  }
}

TEST(Sampling, ParsesFilterSpecs) {
  FilterSpec f;
  std::string why;
  ASSERT_TRUE(ParseFilterSpec("gaussian:1.25", &f, &why));
  EXPECT_EQ(f, Spec(FilterKind::kGaussian, 1.25));
  ASSERT_TRUE(ParseFilterSpec("box:0.5", &f, &why));
  EXPECT_EQ(ToString(f), "box:0.5");
  ASSERT_TRUE(ParseFilterSpec("none", &f, &why));
  EXPECT_EQ(f.kind, FilterKind::kNone);
  for (const char* bad : {"box", "box:", "box:0", "tent:-1", "gaussian:nan", "gaussian:1x",
                          "sinc:1", "box:inf", "gaussian:9"}) {
    EXPECT_FALSE(ParseFilterSpec(bad, &f, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

// ---- filtered images ----------------------------------------------------------------------------

// An orthographic view one world unit per pixel (image x = world x + w/2), of a box covering
// world x < edge: the normal view's blue channel is 1 where a sample hits it and 0 where it
// misses, so a pixel's blue is the filter-weighted coverage of its samples.
Scene EdgeScene(int size, double edgeImageX) {
  Scene s;
  s.camera.kind = Camera::Kind::kOrthographic;
  s.camera.eye = Vec3(0, 0, 10);
  s.camera.direction = Vec3(0, 0, -1);
  s.camera.up = Vec3(0, 1, 0);
  s.camera.size = size;
  s.camera.hitsBehindEye = true;
  s.cameraGiven = true;
  s.width = s.height = size;
  s.root = BoxNode(Vec3(-1000, -1000, -1), Vec3(edgeImageX - size / 2.0, 1000, 0));
  return s;
}

TEST(Sampling, FilteredEdgeMatchesItsCoverage) {
  const Scene scene = EdgeScene(20, 10.3);  // the edge 0.3 into pixel column 10
  RenderSettings s;
  s.sampler = SamplerKind::kUniform;
  s.samples = 100;  // columns at 0.05, 0.15, ...: exactly 3 of 10 left of the edge
  // No filter: the pixel's own coverage.
  Image img = RenderImage(scene, RenderMode::kNormal, s);
  EXPECT_NEAR(img.At(10, 10)[2], 0.3, 1e-6);
  EXPECT_NEAR(img.At(9, 10)[2], 1, 1e-6);
  EXPECT_NEAR(img.At(11, 10)[2], 0, 1e-6);
  // A box of radius 1.5 spans pixels 9..11: 1.3 of its 3 units of width are covered.
  s.filter = Spec(FilterKind::kBox, 1.5);
  img = RenderImage(scene, RenderMode::kNormal, s);
  EXPECT_NEAR(img.At(10, 10)[2], 1.3 / 3, 1e-6);
  EXPECT_NEAR(img.At(11, 10)[2], 0.3 / 3, 1e-6);
  EXPECT_NEAR(img.At(12, 10)[2], 0, 1e-6);
  // A tent and a gaussian: their continuous coverage, integrated here on a fine grid, which the
  // 10 x 10 samples per pixel approach within a small error.
  for (const FilterSpec& f : {Spec(FilterKind::kTent, 1.7), Spec(FilterKind::kGaussian, 0.7)}) {
    s.filter = f;
    img = RenderImage(scene, RenderMode::kNormal, s);
    const ReconstructionFilter filter(f);
    for (int px : {8, 9, 10, 11}) {
      double covered = 0, total = 0;
      const int steps = 600;
      const double e = filter.Extent();
      for (int a = 0; a < steps; ++a)
        for (int b = 0; b < steps; ++b) {
          const double dx = -e + (a + 0.5) * 2 * e / steps, dy = -e + (b + 0.5) * 2 * e / steps;
          const double w = filter.Weight(dx, dy);
          total += w;
          if (px + 0.5 + dx < 10.3) covered += w;
        }
      EXPECT_NEAR(img.At(px, 10)[2], covered / total, 0.01) << ToString(f) << " pixel " << px;
    }
  }
}

TEST(Sampling, FiltersReproduceAConstantImage) {
  // Every sample misses (the sphere is far outside the view): every sample is the background,
  // and so is every pixel, at the image's edges too, whatever the weights.
  Scene scene = OrthoSphere(0.1, 4, 24);
  scene.root = SphereNode(Vec3(50, 0, 0), 0.1);
  scene.background = Vec3(0.3, 0.6, 0.9);
  for (const FilterSpec& f :
       {Spec(FilterKind::kBox, 0.5), Spec(FilterKind::kBox, 2.2), Spec(FilterKind::kTent, 1.3),
        Spec(FilterKind::kGaussian, 0.4), Spec(FilterKind::kGaussian, 2.0)})
    for (SamplerKind k : {SamplerKind::kRandom, SamplerKind::kJittered}) {
      RenderSettings s;
      s.sampler = k;
      s.samples = 9;
      s.filter = f;
      s.tileSize = 7;
      const Image img = RenderImage(scene, RenderMode::kColor, s);
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
          for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(img.At(x, y)[c], scene.background[c], 1e-6)
                << ToString(f) << " " << ToString(k) << " at " << x << "," << y;
    }
}

TEST(Sampling, NormalizedWeightsSumToOne) {
  // A linear ramp of radiance in x is reproduced at each pixel's centre by any symmetric filter
  // over the regular grid (the weights sum to one and their first moment is zero): the distance
  // view of a tilted plane is such a ramp.
  Scene scene = EdgeScene(16, 1000);  // the box covers the whole view
  scene.root = MakePrimitive(std::make_shared<HalfSpace>(Vec3(-0.2, 0, 1).normalized(), -0.5));
  RenderSettings s;
  s.sampler = SamplerKind::kUniform;
  s.samples = 16;
  s.depthRangeGiven = true;
  s.depthNear = 0;
  s.depthFar = 40;
  const Image plain = RenderImage(scene, RenderMode::kDistance, s);
  for (const FilterSpec& f : {Spec(FilterKind::kTent, 1.4), Spec(FilterKind::kGaussian, 0.9)}) {
    s.filter = f;
    const Image img = RenderImage(scene, RenderMode::kDistance, s);
    const int r = ReconstructionFilter(f).SupportRadius();
    for (int y = r; y < 16 - r; ++y)
      for (int x = r; x < 16 - r; ++x)
        EXPECT_NEAR(img.At(x, y)[0], plain.At(x, y)[0], 1e-6) << ToString(f) << " " << x;
  }
}

TEST(Sampling, ImagesAreTheSameForEveryThreadCountAndTileSize) {
  Scene scene = Classic();
  scene.width = 61;
  scene.height = 45;
  RenderSettings s;
  s.samples = 4;
  s.sampler = SamplerKind::kRandom;
  s.filter = Spec(FilterKind::kGaussian, 2.0);  // reaches 4 pixels into the neighbours
  RenderStats stats;
  s.threads = 1;
  s.tileSize = 64;  // one tile: no margins
  const Image one = RenderImage(scene, RenderMode::kColor, s, &stats);
  EXPECT_EQ(stats.marginSamples, 0u);
  for (auto [threads, tile] : {std::pair{2, 7}, std::pair{3, 16}, std::pair{2, 1}}) {
    s.threads = threads;
    s.tileSize = tile;
    const Image img = RenderImage(scene, RenderMode::kColor, s, &stats);
    EXPECT_GT(stats.marginSamples, 0u);
    EXPECT_EQ(img.pixels, one.pixels) << threads << " threads, tiles of " << tile;
  }
}

TEST(Sampling, BoxOfHalfAPixelIsThePlainAverage) {
  Scene scene = Classic();
  scene.width = 40;
  scene.height = 30;
  RenderSettings s;
  s.samples = 9;
  const Image plain = RenderImage(scene, RenderMode::kColor, s);
  s.filter = Spec(FilterKind::kBox, 0.5);
  const Image box = RenderImage(scene, RenderMode::kColor, s);
  ASSERT_EQ(plain.pixels.size(), box.pixels.size());
  for (size_t i = 0; i < plain.pixels.size(); ++i)
    ASSERT_NEAR(plain.pixels[i], box.pixels[i], 1e-6) << i;
  // The course's jittered sampler at a square count is the default's stratified one.
  s.filter = FilterSpec{};
  s.sampler = SamplerKind::kJittered;
  EXPECT_EQ(RenderImage(scene, RenderMode::kColor, s).pixels, plain.pixels);
}

TEST(Sampling, TooNarrowAFilterFallsBackAndSaysSo) {
  const Scene scene = EdgeScene(8, 4.3);
  RenderSettings s;
  s.sampler = SamplerKind::kUniform;
  s.samples = 4;  // at 0.25 and 0.75: none within 0.1 of the centre
  s.filter = Spec(FilterKind::kBox, 0.1);
  RenderStats stats;
  const Image img = RenderImage(scene, RenderMode::kNormal, s, &stats);
  EXPECT_EQ(stats.unweightedPixels, 64u);
  EXPECT_NEAR(img.At(4, 4)[2], 0.5, 1e-6);  // its own samples: 2 of 4 left of x = 4.3
}

// ---- the course's pictures ----------------------------------------------------------------------

TEST(Sampling, SamplesPictureDrawsEachSampleWhereTheCourseDoes) {
  Scene scene = OrthoSphere(0.1, 4, 3);
  scene.root = SphereNode(Vec3(50, 0, 0), 0.1);  // every sample: the background
  scene.background = Vec3(0.9, 0.1, 0.1);
  const CsgTree tree(*scene.root);
  RenderSettings s;
  s.width = s.height = 3;
  s.sampler = SamplerKind::kUniform;
  s.samples = 4;
  const Image img = Renderer(scene, tree, s).RenderSamples(10);
  ASSERT_EQ(img.width, 30);
  ASSERT_EQ(img.height, 30);
  int red = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x) {
      const float* p = img.At(x, y);
      if (p[0] == 0.9f) {
        ++red;
        // floor((i + 0.25) * 10) = 10 i + 2, floor((i + 0.75) * 10) = 10 i + 7; rows are the
        // course's (counted from the bottom, 30 - 1 - that).
        EXPECT_TRUE(x % 10 == 2 || x % 10 == 7) << x;
        EXPECT_TRUE((29 - y) % 10 == 2 || (29 - y) % 10 == 7) << y;
      } else {
        // The checkerboard: grey where the course's (i + j) is even.
        const int i = x / 10, j = (29 - y) / 10;
        EXPECT_EQ(p[1], (i + j) % 2 == 0 ? 0.2f : 0.0f) << x << "," << y;
      }
    }
  EXPECT_EQ(red, 9 * 4);
}

TEST(Sampling, FilterPictureShowsTheWeightsAroundTheCentrePixel) {
  Scene scene = OrthoSphere(1, 4, 9);
  const CsgTree tree(*scene.root);
  RenderSettings s;
  s.width = s.height = 9;
  s.filter = Spec(FilterKind::kTent, 1.0);
  const Image img = Renderer(scene, tree, s).RenderFilter(10);
  ASSERT_EQ(img.width, 91);
  ASSERT_EQ(img.height, 91);
  const ReconstructionFilter tent(s.filter);
  for (int y = 0; y < 91; ++y)
    for (int x = 0; x < 91; ++x) {
      const float* p = img.At(x, y);
      const int yUp = 90 - y;
      if (x % 10 == 0 || yUp % 10 == 0) {  // the grid
        EXPECT_EQ(p[2], 1.0f);
        EXPECT_EQ(p[0], 0.0f);
        continue;
      }
      const int i = x / 10, j = yUp / 10;
      if (std::abs(i - 4) > 1 || std::abs(j - 4) > 1) {  // beyond the support: medium blue
        EXPECT_EQ(p[2], 0.5f) << x << "," << y;
        continue;
      }
      const double w = tent.Weight(x / 10.0 - 4.5, yUp / 10.0 - 4.5);
      EXPECT_FLOAT_EQ(p[0], static_cast<float>(w)) << x << "," << y;
      EXPECT_EQ(p[0], p[2]);
    }
  // The centre of the centre pixel is white.
  EXPECT_EQ(img.At(45, 45)[0], 1.0f);
}

// ---- the command line ---------------------------------------------------------------------------

struct CmdRun {
  int status;
  std::string err;
};

CmdRun Csgrt(const fs::path& dir, const std::string& args) {
  const std::string binary = std::string(CSGRT_BINARY_DIR) + "/csgrt";
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && '" + binary + "' " + args +
                          " > /dev/null 2> '" + err.string() + "'";
  const int raw = std::system(cmd.c_str());
  std::ifstream f(err);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1,
          std::string(std::istreambuf_iterator<char>(f), {})};
}

#define EXPECT_HAS(haystack, needle)                    \
  EXPECT_NE((haystack).find(needle), std::string::npos) \
      << "missing \"" << (needle) << "\" in: " << (haystack)

const char kJson[] =
    "{\"camera\": {\"eye\": [0, 0, 5], \"look_at\": [0, 0, 0]},\n"
    " \"image\": {\"width\": 16, \"height\": 12%s},\n"
    " \"scene\": {\"sphere\": {\"radius\": 1}}}\n";

std::string JsonScene(const fs::path& dir, const std::string& name, const std::string& image) {
  char buf[512];
  std::snprintf(buf, sizeof buf, kJson, image.c_str());
  std::ofstream(dir / name) << buf;
  return name;
}

const char kMit[] =
    "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n"
    "Background { color 0.1 0.1 0.1 }\n"
    "Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }\n"
    "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n";

TEST(SamplingCommand, RefusesBadSamplingInput) {
  const fs::path dir = FreshTestDir("sampling", "errors");
  const std::string scene = JsonScene(dir, "s.json", "");
  for (const char* bad :
       {"--filter box:0", "--filter tent:-1", "--filter gaussian:x", "--filter lanczos:2",
        "--samples 0", "--samples 8 --sampler uniform", "--samples 2 --sampler jittered",
        "--sampler halton", "--render-samples p.png 0", "--mode id --filter box:1"}) {
    const CmdRun r = Csgrt(dir, "render " + scene + " -o out.png " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << bad;
  }
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  std::ofstream(dir / "m.txt") << kMit;
  for (const char* bad : {"-uniform_samples 5", "-jittered_samples 3", "-box_filter 0",
                          "-tent_filter -2", "-gaussian_filter 0", "-random_samples 0"}) {
    const CmdRun r = Csgrt(dir, std::string("-input m.txt -size 8 8 -output o.tga ") + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
  }
  // JSON: located errors.
  const CmdRun f =
      Csgrt(dir, "render " + JsonScene(dir, "f.json", ", \"filter\": \"box:-1\"") + " -o out.png");
  EXPECT_EQ(f.status, 2);
  EXPECT_HAS(f.err, "f.json:2:");
  EXPECT_HAS(f.err, "radius");
  const CmdRun u = Csgrt(
      dir, "render " + JsonScene(dir, "u.json", ", \"samples\": 3, \"sampler\": \"uniform\"") +
               " -o out.png");
  EXPECT_EQ(u.status, 2);
  EXPECT_HAS(u.err, "u.json:2:");
  EXPECT_HAS(u.err, "square");
}

TEST(SamplingCommand, FlagsJsonKeysAndTheCoursesFlagsAgree) {
  const fs::path dir = FreshTestDir("sampling", "agree");
  const std::string plain = JsonScene(dir, "p.json", "");
  const std::string keyed = JsonScene(
      dir, "k.json", ", \"samples\": 4, \"sampler\": \"random\", \"filter\": \"gaussian:0.8\"");
  ASSERT_EQ(Csgrt(dir, "render " + plain +
                           " -o a.exr --mode normal --samples 4 --sampler random --filter "
                           "gaussian:0.8")
                .status,
            0);
  ASSERT_EQ(Csgrt(dir, "render " + keyed + " -o b.exr --mode normal").status, 0);
  const Image a = ReadImageOnAThread((dir / "a.exr").string());
  const Image b = ReadImageOnAThread((dir / "b.exr").string());
  EXPECT_EQ(a.pixels, b.pixels);
  // Each option changes the image: the sampler alone, the filter alone.
  ASSERT_EQ(Csgrt(dir, "render " + plain + " -o c.exr --mode normal --samples 4").status, 0);
  ASSERT_EQ(
      Csgrt(dir, "render " + plain + " -o d.exr --mode normal --samples 4 --sampler random").status,
      0);
  ASSERT_EQ(Csgrt(dir, "render " + plain + " -o e.exr --mode normal --samples 4 --filter tent:1.5")
                .status,
            0);
  const Image c = ReadImageOnAThread((dir / "c.exr").string());
  EXPECT_NE(ReadImageOnAThread((dir / "d.exr").string()).pixels, c.pixels);
  EXPECT_NE(ReadImageOnAThread((dir / "e.exr").string()).pixels, c.pixels);
  // The course's command line: an image and both pictures from one run; the pictures alone
  // without -output.
  std::ofstream(dir / "m.txt") << kMit;
  const CmdRun r =
      Csgrt(dir,
            "-input m.txt -size 9 9 -output o.tga -jittered_samples 9 -tent_filter 1.5 "
            "-render_samples s.tga 20 -render_filter f.tga 20");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image s = ReadImageOnAThread((dir / "s.tga").string());
  const Image f = ReadImageOnAThread((dir / "f.tga").string());
  EXPECT_EQ(s.width, 180);
  EXPECT_EQ(f.width, 181);
  ASSERT_EQ(
      Csgrt(dir, "-input m.txt -size 9 9 -render_samples s2.tga 20 -jittered_samples 9").status, 0);
  EXPECT_EQ(ReadImageOnAThread((dir / "s2.tga").string()).pixels, s.pixels);
}

}  // namespace
}  // namespace csgrt
