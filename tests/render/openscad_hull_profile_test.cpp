// hull() and minkowski() in the exact mode of extrusions whose profile is a 2-D boolean or a
// self-intersecting polygon: against openscad's own STL (polygon profiles, where both are exact),
// and against membership written from the definitions (a hull: the convex hull of dense samples
// of the solid; a Minkowski sum with a ball: the distance to the solid), with the stated
// deviation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "csg/reference/convex_decomposition.h"
#include "csg/reference/convex_hull.h"
#include "csg/tree.h"
#include "render/openscad_test_helpers.h"
#include "render/readers/openscad_csg.h"
#include "render/readers/openscad_scad.h"
#include "render/readers/shapes2d/profile_region.h"
#include "render/with_openscad.h"

namespace csgrt {
namespace {

// Along random rays through the box, every sample point farther than `tol` inside (dist < -tol)
// is in the scene's spans and every one farther than tol outside is not; `dist` is a signed
// distance (or any function with that sign and slope at most 1).
void ExpectMembership(const Scene& scene, const std::function<double(const Vec3&)>& dist,
                      const Bounds3& b, double tol) {
  const CsgTree tree = CompileSceneTree(scene);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  EvalScratch scratch;
  SpanList spans;
  int inside = 0, checked = 0;
  const double reach = b.Diagonal().norm();
  for (int i = 0; i < 300; ++i) {
    const Vec3 target = b.Center() + 0.5 * b.Diagonal().cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Ray r{target - reach * dir, dir};
    tree.Spans(r, TRange{0, 2 * reach}, spans, scratch);
    for (int k = 0; k < 200; ++k) {
      const double t = 2 * reach * (k + 0.5) / 200;
      const double d = dist(r.At(t));
      if (std::abs(d) <= tol) continue;
      bool in = false;
      for (const Span& s : spans) in = in || (s.in.t < t && t < s.out.t);
      ++checked;
      inside += in;
      ASSERT_EQ(in, d < 0) << ToString(r.o) << " " << ToString(r.d) << " t " << t << " dist " << d;
    }
  }
  EXPECT_GT(inside, checked / 20);
}

// The signed distance to the convex hull of `pts` (CGAL's hull of the samples): the largest
// plane value, which has the distance's sign and slope 1.
std::function<double(const Vec3&)> HullOfSamples(const std::vector<Vec3>& pts) {
  const PolyMesh hull = ConvexHullMesh(pts);
  std::vector<std::pair<Vec3, double>> planes;
  for (const auto& t : hull.triangles) {
    const Vec3 a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() == 0) continue;
    planes.emplace_back(n.normalized(), n.normalized().dot(a));
  }
  return [planes](const Vec3& p) {
    double d = -kInf;
    for (const auto& [n, off] : planes) d = std::max(d, n.dot(p) - off);
    return d;
  };
}

TEST(OpenScadHullOfProfiles, HullOfAUnionOfSquaresIsExact) {
  const Scene scene =
      Csg("hull() { linear_extrude(height = 2, center = false) { union() { square(size = [3, 3]); "
          "multmatrix([[1,0,0,2],[0,1,0,2],[0,0,1,0],[0,0,0,1]]) square(size = [3, 3]); } } }");
  EXPECT_TRUE(scene.warnings.empty());  // the union's operands are polygons: exact
  // The hull is the prism of the hexagon (0,0) (3,0) (5,2) (5,5) (2,5) (0,3).
  std::vector<Vec3> corners;
  for (const Vec2& v : {Vec2(0, 0), Vec2(3, 0), Vec2(5, 2), Vec2(5, 5), Vec2(2, 5), Vec2(0, 3)})
    for (double z : {0.0, 2.0}) corners.emplace_back(v.x(), v.y(), z);
  ExpectMembership(scene, HullOfSamples(corners), Bounds3(Vec3(-1, -1, -1), Vec3(6, 6, 3)), 1e-9);
}

TEST(OpenScadHullOfProfiles, HullOfASelfIntersectingPolygonRevolved) {
  // A bow-tie (even-odd: two triangles meeting at (2, 1)) revolved through 270 degrees.
  const Scene scene = Csg(
      "hull() { rotate_extrude(angle = 270) { polygon(points = [[1, 0], [3, 2], [3, 0], [1, 2]], "
      "paths = undef, convexity = 1); } }");
  // The hull of the revolved triangles: samples of their outlines on dense meridians.
  std::vector<Vec3> pts;
  for (int k = 0; k <= 600; ++k) {
    const double a = 1.5 * kPi * k / 600;
    for (const Vec2& q : {Vec2(1, 0), Vec2(3, 0), Vec2(3, 2), Vec2(1, 2), Vec2(2, 1)})
      pts.emplace_back(q.x() * std::cos(a), q.x() * std::sin(a), q.y());
  }
  // The samples' hull lies within 3 (1 - cos(pi / 800)) < 3e-5 of the true one; the mesh's
  // deviation is the warning's.
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].message.find("deviation 0.000"), std::string::npos)
      << scene.warnings[0].message;
  ExpectMembership(scene, HullOfSamples(pts), Bounds3(Vec3(-3.5, -3.5, -1), Vec3(3.5, 3.5, 3)),
                   1e-3);
}

TEST(OpenScadHullOfProfiles, MinkowskiOfASquareMinusACircleIsWithinItsDeviation) {
  if (!ConvexDecompositionAvailable())
    GTEST_SKIP() << "built without the CGAL reference: no convex decomposition";
  const Scene scene =
      Csg("minkowski() { linear_extrude(height = 2, center = false) { difference() { square(size = "
          "[6, 6], center = true); circle(r = 2); } } sphere(r = 0.5); }");
  ASSERT_EQ(scene.warnings.size(), 1u);
  const std::string& w = scene.warnings[0].message;
  const double deviation = std::stod(w.substr(w.find("deviation ") + 10));
  EXPECT_GT(deviation, 0);
  EXPECT_LT(deviation, 2e-3);
  // The distance to the prism of the square [-3, 3]^2 minus the open disc of radius 2, minus 0.5.
  auto dist = [](const Vec3& p) {
    const Vec2 q(p.x(), p.y());
    const Vec2 out = (q.cwiseAbs() - Vec2(3, 3)).cwiseMax(0.0);
    const double d2 = out.norm() > 0 ? out.norm() : std::max(0.0, 2 - q.norm());
    const double dz = std::max({0.0, -p.z(), p.z() - 2});
    return std::hypot(d2, dz) - 0.5;
  };
  ExpectMembership(scene, dist, Bounds3(Vec3(-4, -4, -1), Vec3(4, 4, 3)), deviation + 1e-9);
}

TEST(OpenScadHullOfProfiles, MinkowskiOfABowTiePrismIsTheUnionOfItsTrianglesSums) {
  if (!ConvexDecompositionAvailable())
    GTEST_SKIP() << "built without the CGAL reference: no convex decomposition";
  // The bow-tie's two triangles touch at (1, 1); each triangle's prism plus the cube is the hull
  // of the pairwise vertex sums. (openscad 2021 makes this sum empty.)
  const Scene scene = Csg(
      "minkowski() { linear_extrude(height = 1, center = false) { polygon(points = [[0, 0], [2, "
      "2], [2, 0], [0, 2]], paths = undef, convexity = 1); } cube(size = [0.25, 0.25, 0.25], "
      "center = false); }");
  std::vector<std::function<double(const Vec3&)>> sums;
  for (const auto& tri :
       {std::vector<Vec2>{{0, 0}, {1, 1}, {0, 2}}, std::vector<Vec2>{{2, 0}, {2, 2}, {1, 1}}}) {
    std::vector<Vec3> pts;
    for (const Vec2& v : tri)
      for (int c = 0; c < 16; ++c)
        pts.emplace_back(v.x() + 0.25 * (c & 1), v.y() + 0.25 * ((c >> 1) & 1),
                         (c & 8 ? 1 : 0) + 0.25 * ((c >> 2) & 1));
    sums.push_back(HullOfSamples(pts));
  }
  ExpectMembership(
      scene, [&](const Vec3& p) { return std::min(sums[0](p), sums[1](p)); },
      Bounds3(Vec3(-0.5, -0.5, -0.5), Vec3(2.75, 2.75, 1.75)), 1e-9);
}

TEST(OpenScadHullOfProfiles, RegionDeviationBoundsAnIntersectionOfCircles) {
  // A lens (two discs of radius 2, centres 3 apart): the bracket bounds the polygons' distance
  // from it, which the tangent-free crossing keeps near the discs' own deviation.
  const Profile2D lens =
      Profile2D::Intersection({Profile2D::Circle(Vec2(0, 0), 2), Profile2D::Circle(Vec2(3, 0), 2)});
  const ProfileRegion r = ProfileRegionParts(lens, 64);
  ASSERT_EQ(r.parts.size(), 1u);
  const double own = 2 * (1 / std::cos(kPi / 64) - 1);
  EXPECT_GT(r.deviation, 0.5 * own);
  EXPECT_LT(r.deviation, 8 * own);
  // Every polygon vertex is within the bound of the lens's boundary, and the lens's corners
  // (1.5, +-sqrt(1.75)) are within it of the polygon's vertices.
  double worst = 0, cornerGap = kInf;
  for (const Vec2& v : r.parts[0][0]) {
    worst = std::max(
        worst, std::max(std::abs(v.norm() - 2), 0.0) * (v.norm() < 2 ? 0 : 1));  // outside disc 1
    worst = std::max(worst, (v - Vec2(3, 0)).norm() - 2);
    worst = std::max(worst, v.norm() - 2);
    cornerGap = std::min(cornerGap, (v - Vec2(1.5, std::sqrt(1.75))).norm());
  }
  EXPECT_LE(worst, r.deviation);
  EXPECT_LE(cornerGap, r.deviation);
  // A pentagram drawn as one path: even-odd leaves the five tips, which touch pairwise.
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k)
    star.emplace_back(3 * std::cos(kPi / 2 + 4 * kPi * k / 5),
                      3 * std::sin(kPi / 2 + 4 * kPi * k / 5));
  const ProfileRegion tips = ProfileRegionParts(Profile2D::Polygon({star}), 64);
  EXPECT_EQ(tips.parts.size(), 5u);
  EXPECT_LT(tips.deviation, 1e-9);
}

// The exact mode against openscad's STL where both are exact (polygon profiles; openscad's
// union of the sums is its CGAL result rounded to 6 digits).
class OpenScadHullOfProfilesVsOpenScad : public WithOpenScad {
 protected:
  void Compare(const std::string& model) {
    SCOPED_TRACE(model);
    std::ofstream(Path("m.scad")) << model << "\n";
    ASSERT_TRUE(RunOpenScad("-o " + Path("m.stl") + " " + Path("m.scad")));
    const Scene scene = LoadOpenScadScadFile(Path("m.scad"), OpenScadFacets::kExact);
    CompareWithStl(scene, LoadMesh(Path("m.stl")), 600, 9);
  }
};

TEST_F(OpenScadHullOfProfilesVsOpenScad, PolygonBooleansMatch) {
  Compare("hull() linear_extrude(2) union() { square(3); translate([2, 2]) square(3); }");
  Compare(
      "hull() linear_extrude(3, twist = 0, scale = 0.5) difference() { square(6, center = true); "
      "square(2, center = true); }");
  // A pentagram drawn as one path: its five tips (even-odd). (openscad's minkowski() of it with a
  // cube comes out empty, so only the hull is compared.)
  Compare(
      "hull() linear_extrude(1) polygon([for (k = [0:4]) [3 * cos(90 + 144 * k), 3 * "
      "sin(90 + 144 * k)]]);");
  if (!ConvexDecompositionAvailable()) return;
  Compare(
      "minkowski() { linear_extrude(2) difference() { square(6, center = true); square(2); } "
      "cube([1, 0.5, 0.25]); }");
}

}  // namespace
}  // namespace csgrt
