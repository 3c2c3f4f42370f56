// The renderer: the seed's checks (disc, depth, inverse square, linearity), shadows without acne,
// determinism across threads, and what each view leaves out.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "csg/read_back.h"
#include "golden/test_scenes.h"
#include "render/image/image_io.h"
#include "render/renderer.h"
#include "render/run_csgrt.h"
#include "render/shading.h"
#include "render/shadow_rays.h"
#include "render/test_images.h"

namespace csgrt {
namespace {

using namespace testscenes;
using namespace csgrt::testing;

// The analytic first root of |o + t d - c| = r for unit d (t >= tmin), or inf.
double SphereT(const Ray& r, const Vec3& c, double radius, double tmin) {
  const Vec3 f = r.o - c;
  const double b = f.dot(r.d);
  const double disc = b * b - (f.squaredNorm() - radius * radius);
  if (disc < 0) return kInf;
  const double s = std::sqrt(disc);
  if (-b - s >= tmin) return -b - s;
  if (-b + s >= tmin) return -b + s;
  return kInf;
}

TEST(Render, OrthographicSphereIsADiscOfTheRightRadius) {
  // Radius 1 in a view 4 units high at 200 px: 50 px radius.
  const Scene scene = OrthoSphere(1.0, 4.0, 200);
  RenderSettings s;
  s.rawDistance = true;
  const Image img = RenderImage(scene, RenderMode::kDistance, s);
  const double pxRadius = 1.0 / (4.0 / 200);
  int count = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      const bool hit = std::isfinite(img.At(x, y)[0]);
      count += hit;
      // The pixel centre's distance from the disc's centre decides, except within rounding of
      // the rim (a relative 1e-9 of the radius).
      const double d = std::hypot(x + 0.5 - 100, y + 0.5 - 100);
      if (std::abs(d - pxRadius) > 1e-9 * pxRadius) {
        EXPECT_EQ(hit, d < pxRadius) << x << "," << y;
      }
    }
  // The area, pi r^2 pixels, within the lattice-count error (well under one perimeter's worth).
  EXPECT_NEAR(count, kPi * pxRadius * pxRadius, 0.1 * 2 * kPi * pxRadius);
}

TEST(Render, DepthEqualsTheAnalyticDistance) {
  Scene scene;
  scene.camera = LookAt(Vec3(0.3, 0.2, 6), Vec3(0, 0, 0), 30);
  scene.width = 64;
  scene.height = 48;
  const Vec3 c(0.1, -0.2, 0.3);
  const double radius = 1.2;
  scene.root = SphereNode(c, radius);
  RenderSettings s;
  s.rawDistance = true;
  s.samples = 9;  // ignored by the raw view: one ray through each centre
  const Image img = RenderImage(scene, RenderMode::kDistance, s);
  const ViewCamera cam(scene.camera, 64, 48);
  int hits = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      const double expected = SphereT(cam.Generate(x + 0.5, y + 0.5), c, radius, 0);
      const double got = img.At(x, y)[0];
      if (std::isinf(expected)) {
        EXPECT_TRUE(std::isinf(got) && got > 0) << x << "," << y;
      } else {
        ++hits;
        // float32 output: a relative 2^-23 (plus the double computations, far smaller).
        EXPECT_NEAR(got, expected, 2 * 0x1.0p-24 * expected) << x << "," << y;
      }
    }
  EXPECT_GT(hits, 100);
}

TEST(Render, DepthGreyRampAndInsideCamera) {
  // A camera inside a big sphere sees its inner wall at distance R from the centre.
  Scene scene;
  scene.camera = LookAt(Vec3(0, 0, 0), Vec3(0, 0, -1), 60);
  scene.width = scene.height = 16;
  scene.root = SphereNode(Vec3::Zero(), 3.0);
  RenderSettings s;
  s.depthRangeGiven = true;
  s.depthNear = 1;
  s.depthFar = 5;
  const Image grey = RenderImage(scene, RenderMode::kDistance, s);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) EXPECT_NEAR(grey.At(x, y)[0], (5.0 - 3.0) / (5 - 1), 1e-6);
  s.rawDistance = true;
  const Image raw = RenderImage(scene, RenderMode::kDistance, s);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) EXPECT_NEAR(raw.At(x, y)[0], 3.0, 3 * 0x1.0p-23);
}

TEST(Render, OrthographicCountsHitsBehindTheEye) {
  // The eye at the sphere's centre: with tmin = -inf the front surface is at t = -r.
  Scene scene = OrthoSphere(1.0, 4.0, 8);
  scene.camera.eye = Vec3::Zero();
  RenderSettings s;
  s.rawDistance = true;
  const Image img = RenderImage(scene, RenderMode::kDistance, s);
  const ViewCamera cam(scene.camera, 8, 8);
  const double expected = SphereT(cam.Generate(4.5, 4.5), Vec3::Zero(), 1.0, -kInf);
  EXPECT_LT(expected, 0);
  EXPECT_NEAR(img.At(4, 4)[0], expected, 1e-6);
}

// A flat wall facing +z at z = 0, lit along its normal by one point light at distance d, no
// ambient: the centre pixel's radiance is kd * I / d^2.
Vec3 WallRadiance(double d, bool shadows) {
  Scene scene;
  scene.camera = LookAt(Vec3(0, 0, 3), Vec3(0, 0, 0), 20);
  scene.width = scene.height = 9;
  scene.ambient = Vec3::Zero();
  scene.lights.push_back(PointLight(Vec3(0, 0, d), Vec3(10, 20, 30)));
  scene.root = BoxNode(Vec3(-5, -5, -1), Vec3(5, 5, 0));
  RenderSettings s;
  s.shadows = shadows;
  const Image img = RenderImage(scene, RenderMode::kColor, s);
  const float* p = img.At(4, 4);
  return Vec3(p[0], p[1], p[2]);
}

TEST(Render, ALightTwiceAsFarGivesAQuarter) {
  for (bool shadows : {false, true}) {
    const Vec3 near = WallRadiance(2, shadows), far = WallRadiance(4, shadows);
    const Vec3 kd = Material{}.diffuse;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(near[c], kd[c] * 10 * (c + 1) / 4, 1e-5);
      EXPECT_NEAR(far[c] / near[c], 0.25, 1e-6);
    }
  }
}

TEST(Render, AttenuationCoefficients) {
  // I / (c + l r + q r^2) with (1, 2, 0) at r = 3: I / 7.
  Scene scene;
  scene.camera = LookAt(Vec3(0, 0, 3), Vec3(0, 0, 0), 20);
  scene.width = scene.height = 9;
  scene.ambient = Vec3::Zero();
  Light l = PointLight(Vec3(0, 0, 3), Vec3(7, 7, 7));
  l.attenuation = Vec3(1, 2, 0);
  scene.lights.push_back(l);
  scene.root = BoxNode(Vec3(-5, -5, -1), Vec3(5, 5, 0));
  const Image img = RenderImage(scene, RenderMode::kColor);
  EXPECT_NEAR(img.At(4, 4)[0], Material{}.diffuse[0] * 1.0, 1e-6);
}

TEST(Render, TwoLightsGiveTheSumOfEachImage) {
  Scene base = Classic();
  base.ambient = Vec3(0.1, 0.1, 0.1);
  base.lights.clear();
  const Light a = PointLight(Vec3(5, 8, 6), Vec3(120, 100, 80));
  const Light b = DirectionalLight(Vec3(1, -0.5, -1), Vec3(0.3, 0.5, 0.7));
  auto render = [&](std::vector<Light> lights) {
    Scene s = Classic();
    s.ambient = base.ambient;
    s.lights = std::move(lights);
    RenderSettings rs;
    rs.samples = 4;
    return RenderImage(s, RenderMode::kColor, rs);
  };
  const Image none = render({}), ia = render({a}), ib = render({b}), both = render({a, b});
  double maxErr = 0, maxVal = 0;
  for (size_t i = 0; i < both.pixels.size(); ++i) {
    const double sum = ia.pixels[i] + ib.pixels[i] - none.pixels[i];  // ambient counted once
    maxErr = std::max(maxErr, std::abs(both.pixels[i] - sum));
    maxVal = std::max(maxVal, static_cast<double>(both.pixels[i]));
  }
  EXPECT_GT(maxVal, 0.5);
  EXPECT_LT(maxErr, 4 * 0x1.0p-24 * maxVal);  // float rounding of the stored sums only
}

// The naive test the rule replaces: spans over [0, t_light], any boundary in (0, t_light)
// blocks. It must show self-hits, or the count below proves nothing.
ShadowResult NaiveShadow(const CsgTree& tree, const Vec3& p, const Boundary&, const Vec3& d,
                         double tl, TraceScratch& s) {
  ShadowResult res;
  tree.Spans(Ray{p, d}, TRange{0, tl}, s.spans, s.eval);
  for (size_t k = 0; k < 2 * s.spans.size(); ++k) {
    const Boundary& b = s.spans.BoundaryAt(k);
    if (b.IsSurface() && b.t > 0 && b.t < tl) {
      res.blocked = true;
      res.blocker = b;
      break;
    }
  }
  return res;
}

// Shadow rays from every visible hit point of a scene, toward each light and toward a few more
// directions; a self-hit is a blocker on the ray's own leaf within a hair of the start (real
// re-hits of a leaf, across a hole, are far longer).
TEST(Shadows, NoSelfHits) {
  const std::vector<Vec3> kDirections = {Vec3(1, 2, 3), Vec3(-2, 1, 0.5), Vec3(0.3, -1, 2),
                                         Vec3(0, 0, 1)};
  std::vector<std::pair<const char*, Scene>> scenes;
  scenes.emplace_back("classic", Classic());
  scenes.emplace_back("cube-minus-spheres", CubeMinusSpheres(60));
  scenes.emplace_back("torus-floor", TorusOnFloor());
  Scene far = Classic();  // far from the origin: rounding at 1e4 is 1e4 times coarser
  far.root = Transformed(std::move(far.root), Transform::Translate(Vec3(1e4, -2e4, 3e4)));
  far.camera.eye += Vec3(1e4, -2e4, 3e4);
  far.lights[0].position += Vec3(1e4, -2e4, 3e4);
  scenes.emplace_back("classic-far", std::move(far));
  uint64_t naiveSelfHits = 0;
  for (const auto& [name, scene] : scenes) {
    const ShadowRayCount c =
        CountShadowRays(scene, 120, 90, kDirections, SelfShadowBy::kOwnLeaf, RendererShadow);
    EXPECT_EQ(c.selfShadowed, 0u) << name;
    EXPECT_GT(c.rays, 5000u) << name;
    const ShadowRayCount naive =
        CountShadowRays(scene, 120, 90, kDirections, SelfShadowBy::kOwnLeaf, NaiveShadow);
    naiveSelfHits += naive.selfShadowed;
    std::printf("%-20s %llu shadow rays: %llu self-hits (naive test: %llu), %llu blocked\n", name,
                static_cast<unsigned long long>(c.rays),
                static_cast<unsigned long long>(c.selfShadowed),
                static_cast<unsigned long long>(naive.selfShadowed),
                static_cast<unsigned long long>(c.blocked));
  }
  EXPECT_GT(naiveSelfHits, 100u);  // the count can fail
}

TEST(Shadows, ASphereCastsAShadowOnTheFloor) {
  Scene scene;
  scene.camera = LookAt(Vec3(0, 6, 0.01), Vec3(0, 0, 0), 60);
  scene.width = scene.height = 41;
  scene.ambient = Vec3(0.05, 0.05, 0.05);
  scene.lights.push_back(PointLight(Vec3(0, 4, 0), Vec3(16, 16, 16)));
  scene.root = MakeUnion(Nodes(BoxNode(Vec3(-5, -1, -5), Vec3(5, 0, 5)),
                               SphereNode(Vec3(0.0, 2, 0), 0.5), SphereNode(Vec3(3, 1, 0), 0.2)));
  const CsgTree tree(*scene.root);
  TraceScratch s;
  const std::vector<uint32_t> surfaces = SurfaceLeaves(tree);
  const Boundary floorTop{0, 0, 3, false};  // the box's +y face, leaf 0
  const Vec3 light = scene.lights[0].position;
  // Right under the sphere: blocked by it; far off to the side: lit.
  const ShadowResult under =
      TraceShadow(tree, surfaces, Vec3(0.1, 0, 0.1), floorTop, light - Vec3(0.1, 0, 0.1), 1, s);
  EXPECT_TRUE(under.blocked);
  EXPECT_EQ(under.blocker.leaf, 1u);
  EXPECT_FALSE(
      TraceShadow(tree, surfaces, Vec3(-3, 0, 2), floorTop, light - Vec3(-3, 0, 2), 1, s).blocked);
  // A light below the occluder's far side does not see through it; one between does.
  const Vec3 p(0, 0, 0);
  EXPECT_TRUE(TraceShadow(tree, surfaces, p, floorTop, Vec3(0, 10, 0), kInf, s).blocked);
  EXPECT_FALSE(TraceShadow(tree, surfaces, p, floorTop, Vec3(0, 1.2, 0), 1, s).blocked);
  // The image: the centre (under the sphere) is in shadow, ambient only.
  RenderSettings rs;
  rs.width = rs.height = 41;
  const Image img = Renderer(scene, tree, rs).Render();
  // The camera above sees the floor beyond rho ~ 0.76 around the sphere; the sphere (r 0.5,
  // 2 below the light) shadows the floor within rho = 4 tan(asin(1/4)) ~ 1.03 of the axis.
  const ViewCamera cam(scene.camera, 41, 41);
  int shadowed = 0, lit = 0;
  for (int y = 0; y < 41; ++y)
    for (int x = 0; x < 41; ++x) {
      const Ray r = cam.Generate(x + 0.5, y + 0.5);
      Boundary hit;
      if (!FindVisibleHit(tree, r, 0, s, &hit) || hit.leaf != 0) continue;
      const Vec3 q = r.At(hit.t);
      const double rho = std::hypot(q.x(), q.z());
      const float v = img.At(x, y)[0];
      const double ambientOnly = 0.05 * Material{}.diffuse[0];
      if (rho < 0.95) {
        EXPECT_NEAR(v, ambientOnly, 1e-6) << x << "," << y;
        ++shadowed;
      } else if (rho > 1.1 && rho < 2.5) {  // the small sphere's shadow is further out
        EXPECT_GT(v, 2 * ambientOnly) << x << "," << y;
        ++lit;
      }
    }
  EXPECT_GT(shadowed, 10);
  EXPECT_GT(lit, 100);
}

TEST(Shadows, NoAcneOnALitSphere) {
  // Every pixel of the sphere whose normal faces the light (by more than grazing) is lit:
  // brighter than ambient by at least the light's kd * I cos / r^2 at that point.
  for (const Vec3& center : {Vec3(0, 0, 0), Vec3(3e5, -1e5, 2e5)}) {
    Scene scene;
    scene.camera = LookAt(center + Vec3(0, 0, 5), center, 30);
    scene.width = scene.height = 128;
    scene.ambient = Vec3(0.05, 0.05, 0.05);
    const Vec3 lightPos = center + Vec3(4, 3, 4);
    scene.lights.push_back(PointLight(lightPos, Vec3(40, 40, 40)));
    scene.root = SphereNode(center, 1.0);
    const CsgTree tree(*scene.root);
    RenderSettings rs;
    rs.width = rs.height = 128;
    const Image img = Renderer(scene, tree, rs).Render();
    const ViewCamera cam(scene.camera, 128, 128);
    TraceScratch s;
    int litPixels = 0;
    for (int y = 0; y < 128; ++y)
      for (int x = 0; x < 128; ++x) {
        const Ray r = cam.Generate(x + 0.5, y + 0.5);
        const double t = SphereT(r, center, 1.0, 0);
        if (!std::isfinite(t)) continue;
        const Vec3 p = r.At(t);
        const Vec3 n = (p - center).normalized();
        const Vec3 l = lightPos - p;
        const double cosine = n.dot(l.normalized());
        if (cosine < 0.01) continue;
        ++litPixels;
        const double expected = 0.8 * (0.05 + 40 * cosine / l.squaredNorm());
        EXPECT_NEAR(img.At(x, y)[0], expected, 1e-4 * expected) << x << "," << y;
      }
    EXPECT_GT(litPixels, 2000);
  }
}

TEST(Render, DeterministicAcrossThreadCounts) {
  const Scene scene = CubeMinusSpheres(40);
  RenderSettings rs;
  rs.samples = 4;
  rs.tileSize = 16;
  std::vector<Image> images;
  for (int threads : {1, 2, 3}) {
    rs.threads = threads;
    images.push_back(RenderImage(scene, RenderMode::kColor, rs));
  }
  EXPECT_EQ(images[0].pixels, images[1].pixels);
  EXPECT_EQ(images[0].pixels, images[2].pixels);
}

// A sphere that counts Normal() calls: the distance view must make none.
class CountingSphere final : public Primitive {
 public:
  explicit CountingSphere(std::atomic<uint64_t>* normals) : s_(Vec3::Zero(), 1), n_(normals) {}
  const char* Name() const override { return "sphere"; }
  Bounds3 Bounds() const override { return s_.Bounds(); }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override {
    s_.Spans(r, range, leaf, out);
  }
  bool Contains(const Vec3& p) const override { return s_.Contains(p); }
  Vec3 Normal(const Vec3& p, uint32_t face) const override {
    n_->fetch_add(1);
    return s_.Normal(p, face);
  }
  std::string ToString() const override { return "counting " + s_.ToString(); }

 private:
  Sphere s_;
  std::atomic<uint64_t>* n_;
};

TEST(Render, DistanceViewComputesNoNormalsAndNoShadowRays) {
  std::atomic<uint64_t> normals{0};
  Scene scene;
  scene.camera = LookAt(Vec3(0, 0, 4), Vec3::Zero(), 40);
  scene.width = scene.height = 32;
  scene.lights.push_back(PointLight(Vec3(2, 2, 2), Vec3(10, 10, 10)));
  scene.root = MakePrimitive(std::make_shared<CountingSphere>(&normals));
  RenderStats st;
  RenderImage(scene, RenderMode::kDistance, {}, &st);
  EXPECT_EQ(normals.load(), 0u);
  EXPECT_EQ(st.shadowRays, 0u);
  EXPECT_EQ(st.primaryRays, 32u * 32u);
  RenderImage(scene, RenderMode::kColor, {}, &st);
  EXPECT_GT(normals.load(), 100u);
  EXPECT_GT(st.shadowRays, 100u);
  RenderSettings noShadows;
  noShadows.shadows = false;
  RenderImage(scene, RenderMode::kColor, noShadows, &st);
  EXPECT_EQ(st.shadowRays, 0u);
}

TEST(Render, NormalAndIdViews) {
  const Scene scene = OrthoSphere(1.0, 2.5, 64);
  const Image n = RenderImage(scene, RenderMode::kNormal);
  // The centre faces the camera (+z): (0.5, 0.5, 1).
  EXPECT_NEAR(n.At(32, 32)[0], 0.5, 0.02);
  EXPECT_NEAR(n.At(32, 32)[1], 0.5, 0.02);
  EXPECT_NEAR(n.At(32, 32)[2], 1.0, 1e-3);
  EXPECT_EQ(n.At(0, 0)[0], 0);  // a miss is black
  // The id view: one flat colour per surface, distinct for the classic's leaves.
  const Scene classic = Classic();
  const Image id = RenderImage(classic, RenderMode::kId);
  std::set<std::array<float, 3>> colors;
  for (int y = 0; y < id.height; ++y)
    for (int x = 0; x < id.width; ++x) {
      const float* p = id.At(x, y);
      colors.insert({p[0], p[1], p[2]});
    }
  // Background + at least the box's faces, the sphere and the cylinders' walls that show.
  EXPECT_GE(colors.size(), 6u);
  EXPECT_LE(colors.size(), 1u + 6 + 1 + 3 * 3);
}

// The renderer computes the view-plane coordinates of the pixels' samples once per render when
// every pixel has the same offsets: its rays must still be ViewCamera::Generate's, bit for bit.
// Raw distances (one ray through each centre) and the distance ramp over a uniform 2 x 2 grid
// (the mean of four samples), recomputed here pixel by pixel through Generate.
TEST(Render, PixelRaysAreTheCamerasRaysBitForBit) {
  for (const Scene& scene : {Classic(), OrthoSphere(1.0, 2.5, 40)}) {
    const CsgTree tree(*scene.root);
    RenderSettings rs;
    rs.width = 45;  // tiles of 16 with partial ones at the right and the bottom
    rs.height = 37;
    rs.tileSize = 16;
    rs.mode = RenderMode::kDistance;
    rs.rawDistance = true;
    const Renderer raw(scene, tree, rs);
    const Image t = raw.Render();
    const ViewCamera& cam = raw.camera();
    TraceScratch scratch;
    auto hitT = [&](const Ray& r) {
      Boundary hit;
      return FindVisibleHit(tree, r, cam.TMin(), scratch, &hit) ? hit.t : kInf;
    };
    int hits = 0;
    for (int y = 0; y < rs.height; ++y)
      for (int x = 0; x < rs.width; ++x) {
        const double expected = hitT(cam.Generate(x + 0.5, y + 0.5));
        hits += std::isfinite(expected);
        ASSERT_EQ(t.At(x, y)[0], static_cast<float>(expected)) << x << ", " << y;
      }
    EXPECT_GT(hits, 100);

    rs.rawDistance = false;
    rs.sampler = SamplerKind::kUniform;
    rs.samples = 4;
    const Renderer ramp(scene, tree, rs);
    const Image g = ramp.Render();
    const double near = ramp.depthNear(), far = ramp.depthFar();
    for (int y = 0; y < rs.height; ++y)
      for (int x = 0; x < rs.width; ++x) {
        double sum = 0;
        for (double oy : {0.25, 0.75})
          for (double ox : {0.25, 0.75}) {
            const double tt = hitT(cam.Generate(x + ox, y + oy));
            sum += std::isfinite(tt) ? std::clamp((far - tt) / (far - near), 0.0, 1.0) : 0.0;
          }
        ASSERT_EQ(g.At(x, y)[0], static_cast<float>(sum * (1.0 / 4))) << x << ", " << y;
      }
  }
}

TEST(Render, CancelStopsEarly) {
  const Scene scene = CubeMinusSpheres(20);
  const CsgTree tree(*scene.root);
  std::atomic<bool> cancel{true};
  std::atomic<uint64_t> done{0};
  RenderSettings rs;
  rs.width = 96;
  rs.height = 64;
  rs.cancel = &cancel;
  rs.tilesDone = &done;
  RenderStats st;
  const Image none = Renderer(scene, tree, rs).Render(&st);
  EXPECT_TRUE(st.cancelled);
  EXPECT_EQ(done.load(), 0u);
  // The image is not zeroed before the tiles: the renderer blackens the tiles it never rendered.
  ASSERT_EQ(none.pixels.size(), 96u * 64 * 3);
  EXPECT_TRUE(std::all_of(none.pixels.begin(), none.pixels.end(), [](float v) { return v == 0; }));
  cancel = false;
  Renderer(scene, tree, rs).Render(&st);
  EXPECT_FALSE(st.cancelled);
  EXPECT_EQ(done.load(), Renderer(scene, tree, rs).TileCount());
}

// ------------------------------------------------------------------------------------------------
// The command: csgrt render, run as a process (exit codes, files left behind, SIGINT).
// ------------------------------------------------------------------------------------------------

namespace fs = std::filesystem;

const std::string kCsgrt = std::string(CSGRT_BINARY_DIR) + "/csgrt";

fs::path CliDir(const std::string& name) { return FreshTestDir("render_cli", name); }

int RunCsgrt(const std::vector<std::string>& args) { return WaitForExit(SpawnCsgrt(args)); }

void WriteText(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

const char* kSmallScene = R"({
  "camera": { "type": "perspective", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0],
              "fov": 40 },
  "image": { "width": 40, "height": 30 },
  "lights": [ { "point": { "position": [3, 3, 3], "intensity": [20, 20, 20] } } ],
  "scene": { "sphere": { "center": [0, 0, 0], "radius": 1 } }
})";

TEST(RenderCommand, WritesImagesOfEachType) {
  ASSERT_TRUE(fs::exists(kCsgrt)) << kCsgrt;
  const fs::path d = CliDir("types");
  WriteText(d / "s.json", kSmallScene);
  for (const char* name : {"a.png", "a.tga", "a.jpg", "a.exr"}) {
    EXPECT_EQ(RunCsgrt({"render", (d / "s.json").string(), "-o", (d / name).string()}), 0) << name;
    const Image img = ReadImageOnAThread((d / name).string());
    EXPECT_EQ(img.width, 40);
    EXPECT_EQ(img.height, 30);
  }
  EXPECT_EQ(RunCsgrt({"render", (d / "s.json").string(), "-o", (d / "b.png").string(),
                      "--imgsize=24,12", "--mode", "normal", "--samples", "4", "--threads", "2"}),
            0);
  EXPECT_EQ(ReadImageOnAThread((d / "b.png").string()).width, 24);
  // Raw distances in EXR: the centre sees the sphere at 4, a corner sees nothing (+inf).
  EXPECT_EQ(RunCsgrt({"render", (d / "s.json").string(), "-o", (d / "z.exr").string(), "--mode",
                      "distance"}),
            0);
  const Image z = ReadImageOnAThread((d / "z.exr").string());
  ASSERT_EQ(z.channels, 1);
  EXPECT_NEAR(z.At(20, 15)[0], 4.0, 0.01);
  EXPECT_TRUE(std::isinf(z.At(0, 0)[0]));
  // Nothing else was left in the folder.
  EXPECT_EQ(Listing(d), (std::vector<std::string>{"a.exr", "a.jpg", "a.png", "a.tga", "b.png",
                                                  "s.json", "z.exr"}));
}

TEST(RenderCommand, BadOutputsAndScenesExit2AndKeepEarlierFiles) {
  const fs::path d = CliDir("bad");
  WriteText(d / "s.json", kSmallScene);
  WriteText(d / "broken.json", "{ \"scene\": { \"sphere\": { \"radius\": -1 } } }");
  WriteText(d / "keep.png", "earlier output");
  const std::string scene = (d / "s.json").string();
  EXPECT_EQ(RunCsgrt({"render", scene, "-o", (d / "x.bmpx").string()}), 2);
  EXPECT_EQ(RunCsgrt({"render", scene, "-o", (d / "no" / "x.png").string()}), 2);
  EXPECT_EQ(RunCsgrt({"render", (d / "broken.json").string(), "-o", (d / "keep.png").string()}), 2);
  EXPECT_EQ(RunCsgrt({"render", (d / "missing.json").string(), "-o", (d / "keep.png").string()}),
            2);
  EXPECT_EQ(RunCsgrt({"render", scene, "-o", (d / "keep.png").string(), "--mode", "fancy"}), 2);
  EXPECT_EQ(RunCsgrt({"render", scene, "-o", (d / "keep.png").string(), "--imgsize=0,10"}), 2);
  EXPECT_EQ(RunCsgrt({"render", scene, "-o", (d / "keep.png").string(), "--depth-range", "5,1",
                      "--mode", "distance"}),
            2);
  EXPECT_EQ(Slurp(d / "keep.png"), "earlier output");
  EXPECT_EQ(Listing(d), (std::vector<std::string>{"broken.json", "keep.png", "s.json"}));
}

TEST(RenderCommand, SigintStopsTheRenderAndKeepsTheEarlierOutput) {
  const fs::path d = CliDir("sigint");
  // Far more work than the test waits for: 2000 x 2000 pixels, 64 samples each.
  WriteText(d / "s.json", kSmallScene);
  WriteText(d / "out.png", "earlier output");
  const pid_t pid = SpawnCsgrt({"render", (d / "s.json").string(), "-o", (d / "out.png").string(),
                                "--imgsize=2000,2000", "--samples", "64"});
  ASSERT_GT(pid, 0);
  // The handler is installed once the temporary file exists; wait for it.
  const auto start = std::chrono::steady_clock::now();
  while (Listing(d).size() < 3 &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(Listing(d).size(), 3u) << "no temporary file appeared";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto sent = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  EXPECT_EQ(WaitForExit(pid), 130);
  EXPECT_LT(std::chrono::steady_clock::now() - sent, std::chrono::seconds(10));
  EXPECT_EQ(Slurp(d / "out.png"), "earlier output");
  EXPECT_EQ(Listing(d), (std::vector<std::string>{"out.png", "s.json"}));
}

// ------------------------------------------------------------------------------------------------
// Every flag changes the output, or says (help text or a warning) why it cannot.
// ------------------------------------------------------------------------------------------------

struct Captured {
  int status = -1;
  std::string out, err;
};

// Runs csgrt with stdout and stderr captured (in files of io, a folder of their own).
Captured RunCapturing(const std::vector<std::string>& args, const fs::path& io) {
  const fs::path out = io / "stdout.txt", err = io / "stderr.txt";
  Captured c;
  c.status =
      WaitForExit(SpawnCsgrt(args, {.in = "/dev/null", .out = out.string(), .err = err.string()}));
  c.out = Slurp(out);
  c.err = Slurp(err);
  return c;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A sphere resting on a slab, lit from the side: shadows, silhouettes and a floor.
const char* kFloorScene = R"({
  "camera": { "type": "perspective", "eye": [0, 1, 6], "look_at": [0, 0, 0], "up": [0, 1, 0],
              "fov": 40 },
  "image": { "width": 32, "height": 24 },
  "lights": [ { "point": { "position": [3, 4, 2], "intensity": [30, 30, 30] } } ],
  "scene": { "union": [ { "sphere": { "center": [0, 0.5, 0], "radius": 1 } },
                        { "box": { "min": [-3, -1, -3], "max": [3, -0.5, 3] } } ] }
})";

// The same ball as an OpenSCAD model: --facets decides whether it is round.
const char* kCsgBall = "sphere($fn = 6, $fa = 12, $fs = 2, r = 1);\n";

// A triangle whose front faces away from the camera (its vertices run clockwise seen from +z).
const char* kMitBackFace = R"(OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }
Lights { numLights 1 DirectionalLight { direction 0 0 -1 color 1 1 1 } }
Background { color 0 0 0 ambientLight 0.2 0.2 0.2 }
Materials { numMaterials 1 Material { diffuseColor 1 1 1 } }
Group { numObjects 1 MaterialIndex 0 Triangle { vertex0 -2 -2 0 vertex1 -2 2 0 vertex2 2 -2 0 } }
)";

TEST(RenderCommand, EveryFlagChangesTheImageOrSaysWhyNot) {
  const fs::path d = CliDir("flags"), io = CliDir("flags_io");
  WriteText(d / "s.json", kFloorScene);
  WriteText(d / "ball.csg", kCsgBall);
  WriteText(d / "back.txt", kMitBackFace);
  WriteText(d / "json_named.csg", kFloorScene);
  const std::string scene = (d / "s.json").string();
  int n = 0;
  // Renders with extra flags; the image's bytes, or "" when csgrt failed.
  auto render = [&](const std::string& file, std::vector<std::string> extra,
                    Captured* captured = nullptr) {
    const std::string out = (d / ("r" + std::to_string(n++) + ".png")).string();
    std::vector<std::string> args = {"render", file, "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    const Captured c = RunCapturing(args, io);
    if (captured) *captured = c;
    EXPECT_EQ(c.err.find("warning"), captured ? c.err.find("warning") : std::string::npos)
        << "an unexpected warning: " << c.err;
    return c.status == 0 ? Slurp(out) : std::string();
  };
  const std::string base = render(scene, {});
  ASSERT_FALSE(base.empty());
  // Flags that change the image.
  for (const std::vector<std::string>& flags :
       std::vector<std::vector<std::string>>{{"--no-shadows"},
                                             {"--samples", "4"},
                                             {"--imgsize=16,12"},
                                             {"--mode", "normal"},
                                             {"--mode", "id"},
                                             {"--camera", "0,0,8,0,0,0"},
                                             {"--projection", "o"},
                                             {"--viewall"},
                                             {"--autocenter"}}) {
    const std::string img = render(scene, flags);
    EXPECT_FALSE(img.empty()) << flags[0];
    EXPECT_NE(img, base) << flags[0] << " changed nothing";
  }
  const std::string distance = render(scene, {"--mode", "distance"});
  EXPECT_NE(render(scene, {"--mode", "distance", "--depth-range", "4,7"}), distance);
  // Flags documented as unable to change the image: the thread count (help: the image is the
  // same for any count) and --stats (it adds a report on stderr).
  EXPECT_EQ(render(scene, {"--threads", "1"}), base);
  EXPECT_EQ(render(scene, {"--threads", "2"}), base);
  Captured stats;
  EXPECT_EQ(render(scene, {"--stats"}, &stats), base);
  EXPECT_NE(stats.err.find("rays         "), std::string::npos) << stats.err;
  EXPECT_NE(stats.err.find("time         load"), std::string::npos) << stats.err;
  // --shade-back: MIT 6.837 scenes show back faces black without it; every other format always
  // shades them (the help says so), so a JSON scene is the same.
  const std::string back = render((d / "back.txt").string(), {});
  const std::string shaded = render((d / "back.txt").string(), {"--shade-back"});
  EXPECT_FALSE(back.empty());
  EXPECT_NE(shaded, back);
  EXPECT_EQ(render(scene, {"--shade-back"}), base);
  // --format: a JSON scene behind a .csg name reads only when named.
  EXPECT_EQ(render((d / "json_named.csg").string(), {}), "");
  EXPECT_EQ(render((d / "json_named.csg").string(), {"--format", "json"}), base);
  EXPECT_EQ(render(scene, {"--format", "mit6837"}), "");
  // --facets: round or faceted for OpenSCAD; a JSON scene has no facets to choose, and says so.
  // A $fn = 6 ball is OpenSCAD's polygon in both modes unless --polygon-fn says otherwise.
  const std::string round =
      render((d / "ball.csg").string(), {"--imgsize=32,32", "--polygon-fn=5"});
  const std::string faceted =
      render((d / "ball.csg").string(), {"--imgsize=32,32", "--facets=openscad"});
  EXPECT_FALSE(round.empty());
  EXPECT_NE(faceted, round);
  EXPECT_EQ(render((d / "ball.csg").string(), {"--imgsize=32,32"}), faceted);
  Captured polygonFn;
  EXPECT_EQ(render(scene, {"--polygon-fn=3"}, &polygonFn), base);
  EXPECT_EQ(Count(polygonFn.err, "warning: --polygon-fn applies to OpenSCAD scenes"), 1u)
      << polygonFn.err;
  Captured facets;
  EXPECT_EQ(render(scene, {"--facets=openscad"}, &facets), base);
  EXPECT_EQ(Count(facets.err, "warning: --facets=openscad applies to OpenSCAD scenes"), 1u)
      << facets.err;
  // --limit: too small a limit for the scene names itself; exit 2.
  Captured limited;
  EXPECT_EQ(render(scene, {"--limit", "maxNodes=2"}, &limited), "");
  EXPECT_EQ(limited.status, 2);
  EXPECT_NE(limited.err.find("maxNodes"), std::string::npos) << limited.err;
}

// The MIT 6.837 course's command lines keep working; what they ask for and csgrt does not
// render is said once, on stderr.
TEST(MitCommandLine, UnrenderedFlagsWarnOnceAndLeaveTheImageAsItIs) {
  const fs::path d = CliDir("mit_flags"), io = CliDir("mit_flags_io");
  const std::string scene =
      std::string(CSGRT_SOURCE_DIR) + "/examples/mit6837/axes_and_spheres.txt";
  auto run = [&](const std::string& stem, std::vector<std::string> extra) {
    std::vector<std::string> args = {"-input",
                                     scene,
                                     "-size",
                                     "24",
                                     "24",
                                     "-output",
                                     (d / (stem + ".tga")).string(),
                                     "-depth",
                                     "8",
                                     "20",
                                     (d / (stem + "_depth.tga")).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCapturing(args, io);
  };
  const Captured plain = run("plain", {"-shadows"});
  ASSERT_EQ(plain.status, 0) << plain.err;
  // The scene's fields are all read into the scene: no warning.
  EXPECT_EQ(Count(plain.err, "warning"), 0u) << plain.err;
  const Captured extra = run("extra", {"-shadows", "-bounces", "3", "-weight", "0.01", "-bounces",
                                       "5", "-tessellation", "10", "5", "-gouraud"});
  ASSERT_EQ(extra.status, 0) << extra.err;
  // -bounces and -weight render (this scene has no reflective or transparent material, so the
  // image is the same); the preview's own options cannot change a ray-traced image: no warning.
  EXPECT_EQ(Count(extra.err, "warning"), 0u) << extra.err;
  EXPECT_EQ(Slurp(d / "extra.tga"), Slurp(d / "plain.tga"));
  EXPECT_EQ(Slurp(d / "extra_depth.tga"), Slurp(d / "plain_depth.tga"));
  EXPECT_FALSE(Slurp(d / "plain.tga").empty());
  const Captured gui = run("gui", {"-shadows", "-gui"});
  ASSERT_EQ(gui.status, 0) << gui.err;
  EXPECT_EQ(Count(gui.err, "warning: -gui is not supported"), 1u) << gui.err;
  EXPECT_EQ(Slurp(d / "gui.tga"), Slurp(d / "plain.tga"));
  // A value is still required, and an unknown flag is still a usage error.
  EXPECT_EQ(run("bad", {"-bounces"}).status, 2);
  EXPECT_EQ(run("bad", {"-reflections"}).status, 2);
}

// csgrt stability: --filter picks the cases, --csv and --markdown write the table too.
TEST(StabilityCommand, FilterCsvAndMarkdown) {
  const fs::path d = CliDir("stability"), io = CliDir("stability_io");
  const Captured c = RunCapturing({"stability", "--filter", "^sphere_far_1e", "--csv",
                                   (d / "s.csv").string(), "--markdown", (d / "s.md").string()},
                                  io);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(Count(c.out, "sphere_far_1e"), 3u) << c.out;
  EXPECT_EQ(Count(c.out, "sphere_tiny"), 0u) << c.out;
  EXPECT_EQ(Count(Slurp(d / "s.csv"), "sphere_far_1e"), 3u);
  EXPECT_EQ(Count(Slurp(d / "s.md"), "sphere_far_1e"), 3u);
  EXPECT_EQ(RunCapturing({"stability", "--filter", "^no_such_case$"}, io).status, 2);
}

// `check` reads its scene with the same --format, --facets and --limit as render and spans.
// Skipped when csgrt was built without the CGAL reference (no check subcommand).
TEST(CheckCommand, HonoursTheSharedSceneOptions) {
  const fs::path d = CliDir("check_options"), io = CliDir("check_options_io");
  // `csgrt check --help` exits 0 even where there is no check (the top-level help answers), so
  // ask the subcommand list.
  if (RunCapturing({"--help"}, io).out.find("\n  check ") == std::string::npos)
    GTEST_SKIP() << "csgrt was built without the CGAL reference";
  WriteText(d / "s.json", kFloorScene);
  WriteText(d / "ball.csg", kCsgBall);
  auto check = [&](const std::string& file, const std::string& csv,
                   std::vector<std::string> extra) {
    std::vector<std::string> args = {"check", file,    "--rays",           "40",       "--levels",
                                     "0",     "--csv", (d / csv).string(), "--no-plot"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunCapturing(args, io);
  };
  // --limit: a scene over the limit is refused before any CGAL work, naming the limit.
  const Captured limited = check((d / "s.json").string(), "limited.csv", {"--limit", "maxNodes=2"});
  EXPECT_EQ(limited.status, 2);
  EXPECT_NE(limited.err.find("maxNodes"), std::string::npos) << limited.err;
  EXPECT_FALSE(fs::exists(d / "limited.csv"));
  // A CSV folder that does not exist fails before the check runs, naming the folder.
  const Captured nowhere = check((d / "s.json").string(), "no/such/folder.csv", {});
  EXPECT_EQ(nowhere.status, 2);
  EXPECT_NE(nowhere.err.find("does not exist"), std::string::npos) << nowhere.err;
  EXPECT_EQ(nowhere.out.find("csgrt-analytic"), std::string::npos) << nowhere.out;
  const Captured unknown = check((d / "s.json").string(), "u.csv", {"--limit", "maxNodez=2"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown limit"), std::string::npos) << unknown.err;
  // --format: a JSON scene with a .csg name reads only when named.
  WriteText(d / "json_named.csg", kFloorScene);
  EXPECT_EQ(check((d / "json_named.csg").string(), "n.csv", {}).status, 2);
  EXPECT_EQ(check((d / "json_named.csg").string(), "n.csv", {"--format=json"}).status, 0);
  // --facets=openscad checks the model OpenSCAD would export: its polyhedron is an exact leaf
  // (no tessellation deviation), with OpenSCAD's facets instead of csgrt's icosphere.
  auto csvRow = [&](const std::string& csv, const std::string& method) {
    std::ifstream f(d / csv);
    std::string header, line;
    std::getline(f, header);
    while (std::getline(f, line))
      if (line.rfind(method + ",", 0) == 0) return header + "\n" + line;
    return std::string();
  };
  auto column = [](const std::string& headerAndRow, const std::string& name) {
    std::istringstream lines(headerAndRow);
    std::string header, row;
    std::getline(lines, header);
    std::getline(lines, row);
    std::istringstream h(header), r(row);
    std::string key, value;
    while (std::getline(h, key, ',') && std::getline(r, value, ','))
      if (key == name) return value;
    return std::string("?");
  };
  // (the ball's $fn = 6 would keep OpenSCAD's polygon: --polygon-fn=0 makes it round)
  const Captured exact = check((d / "ball.csg").string(), "exact.csv", {"--polygon-fn=0"});
  ASSERT_EQ(exact.status, 0) << exact.err;
  const Captured faceted = check((d / "ball.csg").string(), "faceted.csv", {"--facets=openscad"});
  ASSERT_EQ(faceted.status, 0) << faceted.err;
  const std::string exactRow = csvRow("exact.csv", "csgrt-polyhedral");
  const std::string facetedRow = csvRow("faceted.csv", "csgrt-polyhedral");
  ASSERT_FALSE(exactRow.empty());
  ASSERT_FALSE(facetedRow.empty());
  EXPECT_EQ(column(exactRow, "facets"), "20");  // a level-0 icosphere
  EXPECT_EQ(column(exactRow, "rays"), "40");
  EXPECT_NE(column(facetedRow, "facets"), "20");
  EXPECT_GT(std::stod(column(exactRow, "deviation")), 0);
  EXPECT_EQ(std::stod(column(facetedRow, "deviation")), 0);
  // The check's own flags. --seed draws other rays (other errors against the analytic ball).
  const Captured seeded =
      check((d / "ball.csg").string(), "seed2.csv", {"--seed", "2", "--polygon-fn=0"});
  ASSERT_EQ(seeded.status, 0) << seeded.err;
  const std::string seededRow = csvRow("seed2.csv", "csgrt-polyhedral");
  EXPECT_NE(column(seededRow, "mean_symdiff_vs_analytic"),
            column(exactRow, "mean_symdiff_vs_analytic"));
  // --levels (added to the 0 above): level 1 is a finer icosphere.
  const Captured level1 =
      check((d / "ball.csg").string(), "level1.csv", {"--levels", "1", "--polygon-fn=0"});
  ASSERT_EQ(level1.status, 0) << level1.err;
  EXPECT_EQ(column(csvRow("level1.csv", "csgrt-polyhedral,1"), "facets"), "80");
  EXPECT_EQ(csvRow("exact.csv", "csgrt-polyhedral,1"), "");
  // --no-bracket: the analytic row is compared with nothing instead of the bracket.
  EXPECT_EQ(column(csvRow("exact.csv", "csgrt-analytic"), "compared_with"), "bracket-L0");
  const Captured noBracket = check((d / "ball.csg").string(), "nob.csv", {"--no-bracket"});
  ASSERT_EQ(noBracket.status, 0) << noBracket.err;
  EXPECT_NE(column(csvRow("nob.csv", "csgrt-analytic"), "compared_with"), "bracket-L0");
  // --no-plot: without it csgrt draws the PNG beside the CSV, or says why it could not.
  EXPECT_FALSE(fs::exists(d / "exact.png"));
  std::vector<std::string> plotted = {
      "check", (d / "ball.csg").string(), "--rays", "40", "--levels", "0",
      "--csv", (d / "plot.csv").string()};
  const Captured plot = RunCapturing(plotted, io);
  ASSERT_EQ(plot.status, 0) << plot.err;
  EXPECT_TRUE(fs::exists(d / "plot.png") || plot.err.find("no plot:") != std::string::npos)
      << plot.err;
  // A JSON scene has no facets to choose: it is checked as it is, with a warning.
  const Captured json = check((d / "s.json").string(), "json.csv", {"--facets=openscad"});
  EXPECT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(Count(json.err, "warning: --facets=openscad applies to OpenSCAD scenes"), 1u)
      << json.err;
}

}  // namespace
}  // namespace csgrt
