// Triangle: the seed's Cramer's-rule intersection, both sides, edges and vertices, parallel
// rays, and as a surface in a CsgTree.
#include "primitives/triangle.h"

#include <gtest/gtest.h>

#include <random>

#include "csg/tree.h"
#include "primitives/test_util.h"

namespace csgrt {
namespace {

const Triangle kTri(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));

TEST(Triangle, HitFromBothSides) {
  double t;
  uint32_t face = 9;
  ASSERT_TRUE(kTri.Hit(Ray{Vec3(0.25, 0.25, 2), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &face));
  EXPECT_EQ(t, 2);
  EXPECT_EQ(face, 0u);
  ASSERT_TRUE(kTri.Hit(Ray{Vec3(0.25, 0.25, -3), Vec3(0, 0, 2)}, TRange{0, kInf}, &t, &face));
  EXPECT_EQ(t, 1.5);
  // The right-hand rule of the vertex order: +z.
  EXPECT_EQ(kTri.Normal(Vec3(0.25, 0.25, 0), 0), Vec3(0, 0, 1));
  EXPECT_EQ(Triangle(Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0)).Normal(Vec3::Zero(), 0),
            Vec3(0, 0, -1));
}

TEST(Triangle, BarycentricCoordinates) {
  double beta, gamma, t;
  ASSERT_TRUE(kTri.Solve(Ray{Vec3(0.2, 0.3, 1), Vec3(0, 0, -1)}, &beta, &gamma, &t));
  // p = a + beta (b - a) + gamma (c - a).
  EXPECT_NEAR(beta, 0.2, 4 * kMachineEpsilon);
  EXPECT_NEAR(gamma, 0.3, 4 * kMachineEpsilon);
  EXPECT_EQ(t, 1);
}

TEST(Triangle, MissesAndRange) {
  double t;
  uint32_t face;
  EXPECT_FALSE(kTri.Hit(Ray{Vec3(0.75, 0.75, 1), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &face));
  EXPECT_FALSE(kTri.Hit(Ray{Vec3(-0.1, 0.5, 1), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &face));
  // Behind the origin, or beyond the window.
  EXPECT_FALSE(kTri.Hit(Ray{Vec3(0.2, 0.2, 1), Vec3(0, 0, 1)}, TRange{0, kInf}, &t, &face));
  EXPECT_FALSE(kTri.Hit(Ray{Vec3(0.2, 0.2, 1), Vec3(0, 0, -1)}, TRange{0, 0.5}, &t, &face));
  // Parallel to the plane, in it or not.
  EXPECT_FALSE(kTri.Hit(Ray{Vec3(-1, 0.2, 0), Vec3(1, 0, 0)}, TRange{-kInf, kInf}, &t, &face));
  EXPECT_FALSE(kTri.Hit(Ray{Vec3(-1, 0.2, 1), Vec3(1, 0, 0)}, TRange{-kInf, kInf}, &t, &face));
}

TEST(Triangle, EdgesAndVerticesCount) {
  double t;
  uint32_t face;
  // Exactly on an edge and at a vertex (exact coordinates): closed triangle, a hit.
  EXPECT_TRUE(kTri.Hit(Ray{Vec3(0.5, 0, 1), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &face));
  EXPECT_TRUE(kTri.Hit(Ray{Vec3(0.5, 0.5, 1), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &face));
  EXPECT_TRUE(kTri.Hit(Ray{Vec3(1, 0, 1), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &face));
}

TEST(Triangle, IsASurfaceNotASolid) {
  EXPECT_FALSE(kTri.IsSolid());
  EXPECT_FALSE(kTri.Contains(Vec3(0.2, 0.2, 0)));
  SpanList s;
  s.Append(Boundary{0}, Boundary{1});
  kTri.Spans(Ray{Vec3(0.2, 0.2, 1), Vec3(0, 0, -1)}, TRange{0, kInf}, 0, s);
  EXPECT_TRUE(s.empty());
  EXPECT_STREQ(kTri.Name(), "triangle");
}

TEST(Triangle, RejectsDegenerateTriangles) {
  EXPECT_THROW(Triangle(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)), std::invalid_argument);
  EXPECT_THROW(Triangle(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 1, 0)), std::invalid_argument);
  EXPECT_THROW(Triangle(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, kInf, 0)), std::invalid_argument);
}

TEST(Triangle, RandomRaysAgreeWithThePlaneAndInsideTest) {
  // For random triangles and rays: a hit lies on the plane and inside the triangle (by a 2-D
  // test in the plane), and a miss of the plane point means outside.
  std::mt19937_64 rng(0x7121);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Triangle tri(a, b, c);
    const Vec3 target = a + 0.7 * (u(rng) + 1) * (b - a) + 0.7 * (u(rng) + 1) * (c - a) * 0.5;
    const Ray r{Vec3(3 * u(rng), 3 * u(rng), 3 * u(rng)), Vec3::Zero()};
    const Ray ray{r.o, target - r.o};
    double t;
    uint32_t face;
    const bool hit = tri.Hit(ray, TRange{-kInf, kInf}, &t, &face);
    // Reference: the barycentric coordinates of the plane point by least squares.
    const Vec3 n = tri.Normal(Vec3::Zero(), 0);
    const double tp = n.dot(a - ray.o) / n.dot(ray.d);
    const Vec3 p = ray.At(tp);
    Eigen::Matrix<double, 3, 2> m;
    m.col(0) = b - a;
    m.col(1) = c - a;
    const Eigen::Vector2d bg = m.colPivHouseholderQr().solve(p - a);
    // Skip points within 2^-30 of an edge in barycentric terms: far above the rounding of
    // either computation, so the two must agree on every other point.
    const double margin = std::ldexp(1.0, -30);
    const double minCoord = std::min({bg[0], bg[1], 1 - bg[0] - bg[1]});
    if (std::abs(minCoord) < margin) continue;
    ASSERT_EQ(hit, minCoord > 0) << "seed 0x7121 ray " << i;
    if (hit) {
      ++hits;
      EXPECT_NEAR(
          t, tp, testing::EndpointTol(ray, t, 1, std::abs(n.normalized().dot(ray.d.normalized()))));
    }
  }
  EXPECT_GT(hits, 2000);
}

TEST(Triangle, RendersAsASurfaceInATree) {
  auto root =
      MakePrimitive(std::make_shared<Triangle>(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0)));
  CsgTree tree(*Transformed(std::move(root), Transform::Translate(Vec3(0, 0, 1))));
  double t;
  uint32_t leaf, face;
  ASSERT_TRUE(
      tree.SurfaceHit(Ray{Vec3(0.5, 0.5, 5), Vec3(0, 0, -1)}, TRange{0, kInf}, &t, &leaf, &face));
  EXPECT_EQ(t, 4);
  EXPECT_FALSE(tree.Contains(Vec3(0.5, 0.5, 1)));
}

}  // namespace
}  // namespace csgrt
