// The extrusions' tessellations of non-convex profiles (stars, holes, islands in holes), twisted
// and scaled extrusions, and their rings and caps: every mesh closed and consistently oriented,
// volumes against the exact solid's, the stated deviation against the true surface.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "primitives/linear_extrude.h"
#include "primitives/profile/profile_rings.h"
#include "primitives/rotate_extrude.h"
#include "primitives/tessellate.h"
#include "primitives/test_meshes.h"
#include "primitives/test_util.h"

namespace csgrt {
namespace {

using testing::ClosedAndOriented;
using testing::SurfaceDistanceAlong;
using testing::Volume;

const Bounds3 kClip(Vec3(-10, -10, -10), Vec3(10, 10, 10));

// A five-pointed star, outer radius 2, inner 0.8, centred at c.
std::vector<Vec2> Star(const Vec2& c = Vec2(0, 0)) {
  std::vector<Vec2> p;
  for (int k = 0; k < 10; ++k) {
    const double a = kPi / 2 + k * kPi / 5, r = k % 2 == 0 ? 2 : 0.8;
    p.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  return p;
}

double Area(const std::vector<Vec2>& ring) {
  double a = 0;
  for (size_t i = 0; i < ring.size(); ++i) {
    const Vec2& p = ring[i];
    const Vec2& q = ring[(i + 1) % ring.size()];
    a += p.x() * q.y() - p.y() * q.x();
  }
  return std::abs(a) / 2;
}

// An outline, a hole in it (given the same way round as the outline), and an island in the hole.
Profile2D FrameWithIsland() {
  return Profile2D::Polygon({{{-3, -3}, {3, -3}, {3, 3}, {-3, 3}},
                             {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}},
                             {{-1, -1}, {1, -1}, {0, 1}}});
}
constexpr double kFrameArea = 36 - 16 + 2;

TEST(ProfileRings, OrientsByNestingAndTriangulatesTheRegion) {
  ProfileRings r;
  std::string why;
  ASSERT_TRUE(PolygonProfileRings(FrameWithIsland(), &r, &why)) << why;
  ASSERT_EQ(r.rings.size(), 3u);
  EXPECT_DOUBLE_EQ(r.Area(), kFrameArea);
  double capArea = 0;
  std::vector<Vec2> all;
  for (const auto& ring : r.rings) all.insert(all.end(), ring.begin(), ring.end());
  for (const auto& t : r.cap) {
    const Vec2 a = all[t[0]], b = all[t[1]], c = all[t[2]];
    const double twice = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    EXPECT_GT(twice, 0);  // counter-clockwise
    capArea += twice / 2;
    // The centroid is in the region (the cap covers the region, not the hole).
    EXPECT_TRUE(FrameWithIsland().Contains((a + b + c) / 3));
  }
  EXPECT_NEAR(capArea, kFrameArea, 1e-12);
  EXPECT_FALSE(r.touching);
  // Crossing paths are refused with the reason (touching ones: extrude_touching_collapse_test).
  EXPECT_FALSE(PolygonProfileRings(Profile2D::Polygon({{{0, 0}, {4, 0}, {4, 4}, {2, -1}, {0, 3}}}),
                                   &r, &why));
  EXPECT_NE(why.find("cross"), std::string::npos) << why;
  EXPECT_FALSE(PolygonProfileRings(Profile2D::Union({Profile2D::Rectangle(Vec2(0, 0), Vec2(2, 2)),
                                                     Profile2D::Rectangle(Vec2(1, 1), Vec2(3, 3))}),
                                   &r, &why));
  EXPECT_EQ(why, "a composite profile");
}

TEST(LinearExtrudeTessellation, StarsAndHolesAreExact) {
  const double starArea = Area(Star());
  struct Case {
    LinearExtrude solid;
    double volume;
  };
  const std::vector<Case> cases = {
      {LinearExtrude(Profile2D::Polygon({Star()}), 2), starArea * 2},
      {LinearExtrude(Profile2D::Polygon({Star()}), 2, true, Vec2(0.5, 0.5)),
       starArea * 2 * 1.75 / 3},
      {LinearExtrude(Profile2D::Polygon({Star()}), 3, false, Vec2(0, 0)), starArea},
      {LinearExtrude(FrameWithIsland(), 1.5), kFrameArea * 1.5},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.solid.ToString());
    for (TessellationSide side :
         {TessellationSide::kOnSurface, TessellationSide::kInner, TessellationSide::kOuter}) {
      const Tessellation t = Tessellate(c.solid, 2, side, kClip);
      EXPECT_TRUE(ClosedAndOriented(t.mesh));
      EXPECT_NEAR(Volume(t.mesh), c.volume, 1e-12 * c.volume);
      EXPECT_LE(t.deviation, 1e-14);
      for (const Vec3& v : t.mesh.vertices) EXPECT_TRUE(c.solid.Bounds().Contains(v));
    }
  }
}

// Points inside each triangle (its centroid and three more) within the deviation of the true
// surface. (On the mesh's edges the normal line of a cap may run in the cap's plane.)
double WorstSampledDistance(const Primitive& p, const PolyMesh& m) {
  double worst = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    for (const Vec3& x : {Vec3((a + b + c) / 3), Vec3(0.6 * a + 0.2 * b + 0.2 * c),
                          Vec3(0.2 * a + 0.6 * b + 0.2 * c), Vec3(0.2 * a + 0.2 * b + 0.6 * c)})
      worst = std::max(worst, SurfaceDistanceAlong(p, x, n));
  }
  return worst;
}

TEST(LinearExtrudeTessellation, TwistedAndScaledSlicesConvergeWithinTheDeviation) {
  const double starArea = Area(Star());
  struct Case {
    LinearExtrude solid;
    double volume;  // exact: the sections' area integrated over the height
  };
  const double ax = 0.5 - 1, ay = 1.5 - 1;
  const std::vector<Case> cases = {
      // A turn keeps every section's area.
      {LinearExtrude(Profile2D::Polygon({Star()}), 4, false, Vec2(1, 1), 120), starArea * 4},
      {LinearExtrude(Profile2D::Polygon({Star(Vec2(0.5, 0.2))}), 2, true, Vec2(0.3, 0.3), -90),
       starArea * 2 * (1 + 0.3 + 0.09) / 3},
      {LinearExtrude(Profile2D::Polygon({Star()}), 2, false, Vec2(0.5, 1.5)),
       starArea * 2 * (1 + (ax + ay) / 2 + ax * ay / 3)},
      {LinearExtrude(FrameWithIsland(), 1, false, Vec2(1, 1), 45), kFrameArea},
      {LinearExtrude(Profile2D::Polygon({Star()}), 3, false, Vec2(0, 0), 200), starArea},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.solid.ToString());
    double error[2] = {0, 0}, deviation[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      const int level = 1 + 2 * i;
      const Tessellation t = Tessellate(c.solid, level, TessellationSide::kOnSurface, kClip);
      EXPECT_TRUE(ClosedAndOriented(t.mesh));
      EXPECT_FALSE(t.exact);
      EXPECT_GT(t.deviation, 0);
      error[i] = std::abs(Volume(t.mesh) - c.volume);
      deviation[i] = t.deviation;
      EXPECT_LE(WorstSampledDistance(c.solid, t.mesh), t.deviation);
    }
    // Two levels finer: a deviation at least 8 times smaller (O(step^2): 16), and the volume
    // closer.
    EXPECT_LT(deviation[1], deviation[0] / 8);
    EXPECT_LT(error[1], error[0] / 4 + 1e-12 * c.volume);
    EXPECT_LT(error[1], 1e-2 * c.volume);
    // Inner and outer meshes of a sliced solid are not claimed.
    EXPECT_THROW(Tessellate(c.solid, 1, TessellationSide::kInner, kClip), std::invalid_argument);
  }
  // A twisted ellipse: its ring's and its slices' deviations add up.
  const LinearExtrude ellipse(Profile2D::Ellipse(Vec2(1, 0), Mat2{{1.5, 0.2}, {0, 0.7}}), 2, false,
                              Vec2(1, 1), 90);
  const Tessellation t = Tessellate(ellipse, 3, TessellationSide::kOnSurface, kClip);
  EXPECT_TRUE(ClosedAndOriented(t.mesh));
  EXPECT_LE(WorstSampledDistance(ellipse, t.mesh), t.deviation);
  EXPECT_NEAR(Volume(t.mesh), kPi * 1.5 * 0.7 * 2, 8 * t.deviation * 2 * kPi * 1.5);
  // A top collapsed to a segment: extrude_touching_collapse_test.
}

TEST(RotateExtrudeTessellation, NonConvexProfilesWithHoles) {
  // An L with a square hole, in the x > 0 half-plane: Pappus gives the revolved volume.
  const std::vector<Vec2> outline = {{1, 0}, {4, 0}, {4, 1}, {2, 1}, {2, 4}, {1, 4}};
  const std::vector<Vec2> hole = {{1.25, 1.25}, {1.75, 1.25}, {1.75, 3}, {1.25, 3}};
  const Profile2D profile = Profile2D::Polygon({outline, hole});
  // Area and centroid x of the region: the L (3 + 3) minus the hole (0.5 * 1.75).
  const double area = 3 * 1 + 1 * 3 - 0.5 * 1.75;
  const double moment = 3 * 2.5 + 3 * 1.5 - 0.5 * 1.75 * 1.5;  // integral of x over the region
  for (double angle : {360.0, 250.0, -90.0}) {
    const RotateExtrude solid(profile, angle);
    SCOPED_TRACE(solid.ToString());
    const double volume = std::abs(angle) * kPi / 180 * moment;
    double error[2];
    for (int i = 0; i < 2; ++i) {
      const Tessellation t = Tessellate(solid, 1 + 2 * i, TessellationSide::kOnSurface, kClip);
      EXPECT_TRUE(ClosedAndOriented(t.mesh));
      EXPECT_LE(WorstSampledDistance(solid, t.mesh), t.deviation);
      error[i] = std::abs(Volume(t.mesh) - volume);
    }
    EXPECT_LT(error[1], error[0] / 8);
    EXPECT_LT(error[1], 1e-2 * volume);
    EXPECT_THROW(Tessellate(solid, 1, TessellationSide::kInner, kClip), std::invalid_argument);
  }
  (void)area;
  // A star touching the axis with one vertex, revolved: closed, the axis vertex shared.
  std::vector<Vec2> star = Star(Vec2(2, 0));
  const RotateExtrude starRing(Profile2D::Polygon({star}));
  const Tessellation t = Tessellate(starRing, 2, TessellationSide::kOnSurface, kClip);
  EXPECT_TRUE(ClosedAndOriented(t.mesh));
  EXPECT_NEAR(Volume(t.mesh), 2 * kPi * 2 * Area(star), 0.05 * 2 * kPi * 2 * Area(star));
}

}  // namespace
}  // namespace csgrt

namespace csgrt {
namespace {

// The tree's top and its operands, for callers that compute a profile's region by other means
// (the OpenSCAD reader's hull and minkowski): sub-profiles with the same membership.
TEST(ProfileTree, OperandsAndUnionPartsKeepTheRegion) {
  const Profile2D square = Profile2D::Rectangle(Vec2(0, 0), Vec2(3, 3));
  const Profile2D disc = Profile2D::Circle(Vec2(3, 3), 1);
  const Profile2D cut = Profile2D::Difference({Profile2D::Rectangle(Vec2(4, 0), Vec2(8, 2)), disc});
  const Profile2D all = Profile2D::Union({square, Profile2D::Union({disc, cut})});
  EXPECT_EQ(all.TopOp(), Profile2D::Op::kUnion);
  EXPECT_EQ(all.Operands().size(), 2u);
  const std::vector<Profile2D> parts = all.UnionParts();
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].TopOp(), Profile2D::Op::kLeaf);
  EXPECT_EQ(parts[1].TopOp(), Profile2D::Op::kLeaf);
  EXPECT_EQ(parts[2].TopOp(), Profile2D::Op::kDifference);
  EXPECT_EQ(parts[2].Operands().size(), 2u);
  EXPECT_EQ(square.UnionParts().size(), 1u);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 9);
  for (int i = 0; i < 2000; ++i) {
    const Vec2 p(u(rng), 0.6 * u(rng));
    bool any = false;
    for (const Profile2D& part : parts) any = any || part.Contains(p);
    EXPECT_EQ(any, all.Contains(p)) << p.transpose();
    EXPECT_EQ(parts[2].Contains(p), cut.Contains(p));
  }
}

}  // namespace
}  // namespace csgrt
