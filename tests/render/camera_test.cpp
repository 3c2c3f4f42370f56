#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "render/camera.h"

namespace csgrt {
namespace {

Camera Ortho(const Vec3& eye, const Vec3& dir, const Vec3& up, double size) {
  Camera c;
  c.kind = Camera::Kind::kOrthographic;
  c.eye = eye;
  c.direction = dir;
  c.up = up;
  c.size = size;
  c.hitsBehindEye = true;
  return c;
}

TEST(Camera, OrthographicRaysAreParallelAndSpanTheView) {
  const ViewCamera cam(Ortho(Vec3(1, 2, 3), Vec3(0, 0, -2), Vec3(0, 1, 0), 4), 200, 100);
  EXPECT_EQ(cam.TMin(), -kInf);
  // Centre of the image: the eye; the view is 4 high and 8 wide (aspect 2).
  const Ray c = cam.Generate(100, 50);
  EXPECT_NEAR((c.o - Vec3(1, 2, 3)).norm(), 0, 1e-15);
  EXPECT_NEAR((c.d - Vec3(0, 0, -1)).norm(), 0, 1e-15);
  const Ray topLeft = cam.Generate(0, 0);
  EXPECT_NEAR((topLeft.o - Vec3(1 - 4, 2 + 2, 3)).norm(), 0, 1e-14);
  EXPECT_NEAR((topLeft.d - c.d).norm(), 0, 0);
  // Pixel centres are size / height apart.
  const Ray a = cam.Generate(10.5, 20.5), b = cam.Generate(11.5, 20.5);
  EXPECT_NEAR((b.o - a.o).norm(), 4.0 / 100, 1e-14);
}

TEST(Camera, OrthographicWithoutBehindEyeStartsAtZero) {
  Camera c = Ortho(Vec3(0, 0, 5), Vec3(0, 0, -1), Vec3(0, 1, 0), 2);
  c.hitsBehindEye = false;
  EXPECT_EQ(ViewCamera(c, 10, 10).TMin(), 0);
}

TEST(Camera, PerspectiveFieldOfViewAndUnitDirections) {
  Camera c;
  c.eye = Vec3(0, 0, 5);
  c.direction = Vec3(0, 0, -3);
  c.up = Vec3(0, 1, 0);
  c.fovDegrees = 60;
  const ViewCamera cam(c, 300, 200);
  EXPECT_EQ(cam.TMin(), 0);
  const Ray centre = cam.Generate(150, 100);
  EXPECT_NEAR((centre.d - Vec3(0, 0, -1)).norm(), 0, 1e-15);
  // The top edge's midpoint is fov/2 above the axis; the left edge's midpoint is the horizontal
  // half angle, atan(aspect * tan(fov/2)), to the left.
  const Ray top = cam.Generate(150, 0);
  EXPECT_NEAR(std::acos(top.d.dot(centre.d)), 30 * kPi / 180, 1e-12);
  EXPECT_GT(top.d.y(), 0);
  const Ray left = cam.Generate(0, 100);
  EXPECT_NEAR(std::acos(left.d.dot(centre.d)), std::atan(1.5 * std::tan(30 * kPi / 180)), 1e-12);
  EXPECT_LT(left.d.x(), 0);
  for (double x : {0.0, 17.25, 299.0})
    for (double y : {0.0, 55.5, 200.0}) EXPECT_NEAR(cam.Generate(x, y).d.norm(), 1, 1e-15);
}

TEST(Camera, UpIsReorthogonalized) {
  Camera c;
  c.eye = Vec3(0, 0, 0);
  c.direction = Vec3(1, 1, 0);
  c.up = Vec3(0, 1, 0);  // not perpendicular to the direction
  const ViewCamera cam(c, 64, 64);
  EXPECT_NEAR(cam.up().dot(cam.forward()), 0, 1e-15);
  EXPECT_NEAR(cam.right().dot(cam.forward()), 0, 1e-15);
  EXPECT_NEAR(cam.right().dot(cam.up()), 0, 1e-15);
  EXPECT_NEAR(cam.up().norm(), 1, 1e-15);
  EXPECT_GT(cam.up().y(), 0);                                   // up keeps its side
  EXPECT_NEAR((cam.right() - Vec3(0, 0, 1)).norm(), 0, 1e-15);  // forward x up
}

TEST(Camera, DegenerateCamerasAreRejected) {
  Camera c;
  c.up = c.direction;
  EXPECT_THROW(ViewCamera(c, 10, 10), std::invalid_argument);
  c = Camera{};
  c.direction = Vec3::Zero();
  EXPECT_THROW(ViewCamera(c, 10, 10), std::invalid_argument);
  c = Camera{};
  c.fovDegrees = 180;
  EXPECT_THROW(ViewCamera(c, 10, 10), std::invalid_argument);
  c = Camera{};
  EXPECT_THROW(ViewCamera(c, 0, 10), std::invalid_argument);
  c = Ortho(Vec3::Zero(), Vec3(0, 0, -1), Vec3(0, 1, 0), 0);
  EXPECT_THROW(ViewCamera(c, 10, 10), std::invalid_argument);
  c.eye = Vec3(kInf, 0, 0);
  c.size = 1;
  EXPECT_THROW(ViewCamera(c, 10, 10), std::invalid_argument);
}

TEST(Camera, DepthRangeOfABox) {
  Camera c;
  c.eye = Vec3(0, 0, 10);
  c.direction = Vec3(0, 0, -1);
  const ViewCamera persp(c, 10, 10);
  double n, f;
  ASSERT_TRUE(persp.DepthRange(Bounds3(Vec3(-1, -1, -1), Vec3(1, 1, 1)), &n, &f));
  EXPECT_DOUBLE_EQ(n, 9);  // the nearest face, not the nearest corner
  EXPECT_DOUBLE_EQ(f, std::sqrt(1 + 1 + 121.0));
  const ViewCamera ortho(Ortho(Vec3(0, 0, 0), Vec3(0, 0, -1), Vec3(0, 1, 0), 2), 10, 10);
  ASSERT_TRUE(ortho.DepthRange(Bounds3(Vec3(-1, -1, -1), Vec3(1, 1, 1)), &n, &f));
  EXPECT_DOUBLE_EQ(n, -1);  // behind the eye counts
  EXPECT_DOUBLE_EQ(f, 1);
  EXPECT_FALSE(persp.DepthRange(Bounds3(), &n, &f));
  EXPECT_FALSE(persp.DepthRange(Bounds3::Infinite(), &n, &f));
}

TEST(Camera, FrameBoundsShowsTheWholeBox) {
  const Bounds3 box(Vec3(10, -2, 3), Vec3(14, 1, 4));
  for (double aspect : {0.5, 1.0, 2.0}) {
    Camera c;
    c.direction = Vec3(-1, -0.5, -2);
    const Camera framed = FrameBounds(c, box, aspect);
    const int h = 100, w = static_cast<int>(h * aspect);
    const ViewCamera cam(framed, w, h);
    // Every corner projects inside the image.
    for (int k = 0; k < 8; ++k) {
      const Vec3 p((k & 1) ? box.hi.x() : box.lo.x(), (k & 2) ? box.hi.y() : box.lo.y(),
                   (k & 4) ? box.hi.z() : box.lo.z());
      const Vec3 v = p - cam.eye();
      const double z = v.dot(cam.forward());
      ASSERT_GT(z, 0);
      const double tanHalf = std::tan(0.5 * framed.fovDegrees * kPi / 180);
      EXPECT_LE(std::abs(v.dot(cam.up()) / z), tanHalf);
      EXPECT_LE(std::abs(v.dot(cam.right()) / z), tanHalf * aspect);
    }
  }
}

TEST(Camera, SampleGridIsStratified) {
  EXPECT_EQ(SampleGrid::For(1).count(), 1);
  EXPECT_EQ(SampleGrid::For(4).nx, 2);
  EXPECT_EQ(SampleGrid::For(4).ny, 2);
  EXPECT_EQ(SampleGrid::For(16).count(), 16);
  EXPECT_EQ(SampleGrid::For(2).count(), 2);
  EXPECT_GE(SampleGrid::For(5).count(), 5);
  // The generator is deterministic and uniform in [0, 1).
  PixelRng a(42), b(42);
  double sum = 0;
  for (int i = 0; i < 10000; ++i) {
    const double u = a.Uniform();
    ASSERT_EQ(u, b.Uniform());
    ASSERT_GE(u, 0);
    ASSERT_LT(u, 1);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

}  // namespace
}  // namespace csgrt
