// The extrusions' tessellations of profiles whose paths touch (a hole meeting its outline at a
// point, rings sharing a vertex, a path through one point twice) and of linear_extrudes whose top
// collapses to a segment or a point: the rings and the cap against the even-odd region, the
// convex pieces, and every mesh closed, oriented, of the solid's volume and within its deviation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "primitives/linear_extrude.h"
#include "primitives/profile/profile_rings.h"
#include "primitives/tessellate.h"
#include "primitives/test_meshes.h"
#include "primitives/test_util.h"

namespace csgrt {
namespace {

using testing::ClosedAndOriented;
using testing::SurfaceDistanceAlong;
using testing::Volume;

const Bounds3 kClip(Vec3(-20, -20, -20), Vec3(20, 20, 20));

double Twice(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Every directed edge as often as its reverse, and no triangle of zero area.
::testing::AssertionResult ClosedAsMultiset(const PolyMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const auto& t : m.triangles) {
    const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    if (!(n.norm() > 0)) return ::testing::AssertionFailure() << "a degenerate triangle";
    for (int i = 0; i < 3; ++i) ++edges[{t[i], t[(i + 1) % 3]}];
  }
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    if (back == edges.end() || back->second != n)
      return ::testing::AssertionFailure() << "edge " << e.first << "-" << e.second;
  }
  return ::testing::AssertionSuccess();
}

struct TouchingCase {
  const char* name;
  Profile2D profile;
  double area;  // of the even-odd region, worked out by hand
};

std::vector<TouchingCase> TouchingCases() {
  return {
      // A triangular hole whose apex touches the bottom edge inside it (openscad's example).
      {"notch",
       Profile2D::Polygon({{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{5, 0}, {7, 4}, {3, 4}}}),
       100 - 8},
      // A hole sharing a corner with its outline.
      {"corner hole",
       Profile2D::Polygon({{{0, 0}, {6, 0}, {6, 6}, {0, 6}}, {{0, 0}, {2, 1}, {1, 2}}}), 36 - 1.5},
      // A hole touching the outline's side at its rightmost vertex (spliced in there).
      {"right notch",
       Profile2D::Polygon({{{0, 0}, {6, 0}, {6, 6}, {0, 6}}, {{6, 3}, {3, 4}, {3, 2}}}), 36 - 3},
      // Two squares touching at a corner, and a triangle touching a square's side from outside.
      {"two squares",
       Profile2D::Polygon({{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {{2, 2}, {4, 2}, {4, 4}, {2, 4}}}), 8},
      {"attached triangle",
       Profile2D::Polygon({{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {{2, 1}, {3, 0}, {3, 2}}}), 4 + 1},
      // One path through (2, 2) twice: a bow tie of two triangles meeting at a point.
      {"bow tie", Profile2D::Polygon({{{0, 0}, {2, 2}, {4, 0}, {4, 4}, {2, 2}, {0, 4}}}), 8},
      // Two holes touching each other and the outline.
      {"two holes",
       Profile2D::Polygon(
           {{{0, 0}, {8, 0}, {8, 8}, {0, 8}}, {{4, 0}, {6, 3}, {4, 4}}, {{4, 4}, {2, 5}, {3, 2}}}),
       64 - 0.5 * std::abs(Twice({4, 0}, {6, 3}, {4, 4})) -
           0.5 * std::abs(Twice({4, 4}, {2, 5}, {3, 2}))},
  };
}

TEST(TouchingProfileRings, TheCapCoversTheEvenOddRegion) {
  for (const TouchingCase& c : TouchingCases()) {
    SCOPED_TRACE(c.name);
    ProfileRings r;
    std::string why;
    ASSERT_TRUE(PolygonProfileRings(c.profile, &r, &why)) << why;
    EXPECT_TRUE(r.touching);
    EXPECT_NEAR(r.Area(), c.area, 1e-12 * c.area);
    std::vector<Vec2> all;
    for (const auto& ring : r.rings) all.insert(all.end(), ring.begin(), ring.end());
    double capArea = 0;
    for (const auto& t : r.cap) {
      const double twice = Twice(all[t[0]], all[t[1]], all[t[2]]);
      EXPECT_GE(twice, 0);
      capArea += twice / 2;
      if (twice > 0) {
        EXPECT_TRUE(c.profile.Contains((all[t[0]] + all[t[1]] + all[t[2]]) / 3));
      }
    }
    EXPECT_NEAR(capArea, c.area, 1e-12 * c.area);
    // The convex pieces: convex, counter-clockwise, in the region, of its area.
    double piecesArea = 0;
    for (const auto& piece : ConvexPieces(r)) {
      Vec2 centroid = Vec2::Zero();
      for (size_t k = 0; k < piece.size(); ++k) {
        EXPECT_GE(Twice(piece[k], piece[(k + 1) % piece.size()], piece[(k + 2) % piece.size()]), 0);
        piecesArea += Twice(Vec2::Zero(), piece[k], piece[(k + 1) % piece.size()]) / 2;
        centroid += piece[k] / double(piece.size());
      }
      EXPECT_TRUE(c.profile.Contains(centroid));
    }
    EXPECT_NEAR(piecesArea, c.area, 1e-12 * c.area);
  }
  // Paths that cross, or overlap along an edge, are still refused.
  ProfileRings r;
  std::string why;
  EXPECT_FALSE(PolygonProfileRings(Profile2D::Polygon({{{0, 0}, {4, 0}, {4, 4}, {2, -1}, {0, 3}}}),
                                   &r, &why));
  EXPECT_NE(why.find("cross"), std::string::npos) << why;
  EXPECT_FALSE(PolygonProfileRings(
      Profile2D::Polygon({{{0, 0}, {2, 0}, {2, 2}, {0, 2}}, {{1, 0}, {3, -1}, {3, 1}, {2, 0}}}), &r,
      &why));
}

TEST(TouchingProfileRings, ExtrusionsAreClosedWithTheRegionsVolume) {
  for (const TouchingCase& c : TouchingCases()) {
    SCOPED_TRACE(c.name);
    const LinearExtrude straight(c.profile, 2);
    const Tessellation t = Tessellate(straight, 2, TessellationSide::kOnSurface, kClip);
    // One vertex where rings touch: the edges along it have four faces (the solid pinches).
    EXPECT_TRUE(ClosedAsMultiset(t.mesh));
    EXPECT_NEAR(Volume(t.mesh), 2 * c.area, 1e-12 * c.area);
    EXPECT_TRUE(t.exact);
    const LinearExtrude twisted(c.profile, 2, false, Vec2(0.5, 0.5), 60);
    const Tessellation tw = Tessellate(twisted, 2, TessellationSide::kOnSurface, kClip);
    EXPECT_TRUE(ClosedAsMultiset(tw.mesh));
    // The sections' area is the profile's times sigma^2, sigma from 1 to 0.5.
    const double volume = 2 * c.area * (1 + 0.5 + 0.25) / 3;
    // Within the deviation of the surface: the volume within deviation times the area.
    double surface = 0;
    for (const auto& tri : tw.mesh.triangles)
      surface += 0.5 * (tw.mesh.vertices[tri[1]] - tw.mesh.vertices[tri[0]])
                           .cross(tw.mesh.vertices[tri[2]] - tw.mesh.vertices[tri[0]])
                           .norm();
    EXPECT_NEAR(Volume(tw.mesh), volume, tw.deviation * surface);
  }
}

TEST(LinearExtrudeTessellation, ACollapsedTopClosesTheWalls) {
  const Profile2D square = Profile2D::Rectangle(Vec2(-2, -2), Vec2(2, 2));
  const Profile2D notched = Profile2D::Polygon({{{0, 0}, {4, 0}, {4, 4}, {2, 1.5}, {0, 4}}});
  const double notchedArea = 16 - 0.5 * 4 * 2.5;
  struct Case {
    LinearExtrude solid;
    double volume;  // the sections' area sigma_x sigma_y A integrated over the height
    bool pinched;
  };
  const std::vector<Case> cases = {
      {LinearExtrude(square, 5, false, Vec2(0, 1)), 16 * 5 / 2.0, false},  // a wedge
      {LinearExtrude(square, 5, true, Vec2(1, 0)), 16 * 5 / 2.0, false},
      {LinearExtrude(notched, 3, false, Vec2(0, 1)), notchedArea * 3 / 2, true},
      {LinearExtrude(notched, 3, false, Vec2(1, 0)), notchedArea * 3 / 2, false},
      {LinearExtrude(notched, 2, false, Vec2(0, 2)), notchedArea * 2 * 2 / 3, true},
      // A point: a pyramid, turned.
      {LinearExtrude(notched, 3, false, Vec2(0, 0), 90), notchedArea * 3 / 3, false},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.solid.ToString());
    const Tessellation t = Tessellate(c.solid, 3, TessellationSide::kOnSurface, kClip);
    // A notched profile's top folds on the segment: the two fins either side of the notch meet
    // along it, so those edges have four faces (the solid pinches there): closed as a multiset.
    EXPECT_TRUE(c.pinched ? ClosedAsMultiset(t.mesh) : ClosedAndOriented(t.mesh));
    EXPECT_NEAR(Volume(t.mesh), c.volume, 1e-2 * c.volume);
    // Points sampled on the triangles are no farther from the solid's surface than the deviation.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (const auto& tri : t.mesh.triangles) {
      const Vec3 a = t.mesh.vertices[tri[0]], b = t.mesh.vertices[tri[1]],
                 d = t.mesh.vertices[tri[2]];
      double s = u(rng), r = u(rng);
      if (s + r > 1) s = 1 - s, r = 1 - r;
      const Vec3 x = a + s * (b - a) + r * (d - a);
      // Each line's nearest surface point bounds the distance: the best of a few lines.
      double best = SurfaceDistanceAlong(c.solid, x, (b - a).cross(d - a));
      for (const Vec3& n :
           {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0), Vec3(1, -1, 0),
            Vec3(1, 0, 1), Vec3(0, 1, 1), Vec3(1, 0, -1), Vec3(0, 1, -1)})
        best = std::min(best, SurfaceDistanceAlong(c.solid, x, n));
      EXPECT_LE(best, t.deviation + 1e-9) << ToString(x);
    }
  }
}

}  // namespace
}  // namespace csgrt
