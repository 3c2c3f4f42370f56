// linear_extrude and rotate_extrude: against the independently written cylinder, cone and
// torus where they make the same solid, hand-computed chords, the shared property check
// (point membership at span and gap midpoints, normals' orientation, transformed leaves), and
// the edge cases: rays through vertices and along walls, grazing circles, a profile touching
// the axis, walls 1e-6 thick, solids 1e6 from the origin.
#include <gtest/gtest.h>

#include "primitives/cone.h"
#include "primitives/linear_extrude.h"
#include "primitives/property_check.h"
#include "primitives/rotate_extrude.h"
#include "primitives/tessellate.h"
#include "primitives/test_meshes.h"
#include "primitives/test_util.h"
#include "primitives/torus.h"

namespace csgrt {
namespace {

using testing::CheckSolidPrimitive;
using testing::ClosedAndOriented;
using testing::EndpointTol;
using testing::Volume;

SpanList Shoot(const Primitive& p, const Ray& r, TRange range = TRange{-kInf, kInf}) {
  SpanList s;
  p.Spans(r, range, 1, s);
  return s;
}

Profile2D Square(double lo, double hi) { return Profile2D::Rectangle(Vec2(lo, lo), Vec2(hi, hi)); }

// A profile with every kind of part: a concave polygon with a hole, an ellipse, a difference.
Profile2D Mixed(double x0) {
  Mat2 m;
  m << 0.4, 0.15, -0.1, 0.3;
  return Profile2D::Difference(
      {Profile2D::Union(
           {Profile2D::Polygon(
                {{{x0, -1}, {x0 + 2, -1.2}, {x0 + 1.2, 0}, {x0 + 2, 1}, {x0 + 0.2, 1.1}},
                 {{x0 + 0.4, -0.5}, {x0 + 0.9, -0.5}, {x0 + 0.6, 0.2}}}),
            Profile2D::Ellipse(Vec2(x0 + 2, 0), m)}),
       Profile2D::Circle(Vec2(x0 + 0.5, 0.6), 0.25)});
}

// Compares two primitives' spans on random rays: the ends within a few ulps of the scene.
::testing::AssertionResult SameSpans(const Primitive& a, const Primitive& b, uint64_t seed,
                                     double tol) {
  std::mt19937_64 rng(seed);
  const Bounds3 box = a.Bounds();
  for (int i = 0; i < 3000; ++i) {
    const Ray r = testing::RandomRay(rng, box);
    const SpanList sa = Shoot(a, r), sb = Shoot(b, r);
    bool same = sa.size() == sb.size();
    for (size_t k = 0; same && k < 2 * sa.size(); ++k) {
      const double ta = sa.BoundaryAt(k).t, tb = sb.BoundaryAt(k).t;
      same = std::abs(ta - tb) <= tol * (1 + std::abs(ta)) * (1 + 1 / r.d.norm());
    }
    // A chord shorter than the tolerance may exist in one and not the other.
    if (!same && std::abs(sa.Length() - sb.Length()) < 1e3 * tol) continue;
    if (!same)
      return ::testing::AssertionFailure()
             << "seed " << seed << " ray " << i << " " << testing::Describe(r, TRange{-kInf, kInf})
             << "\n " << a.ToString() << " " << sa.ToString() << "\n " << b.ToString() << " "
             << sb.ToString();
  }
  return ::testing::AssertionSuccess();
}

// --- linear_extrude --------------------------------------------------------------------------

TEST(LinearExtrude, BoxChords) {
  const LinearExtrude e(Square(-1, 1), 2, true);
  SpanList s = Shoot(e, Ray{Vec3(-5, 0.5, 0.25), Vec3(1, 0, 0)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 4);
  EXPECT_EQ(s[0].out.t, 6);
  EXPECT_GE(s[0].in.face, uint32_t(LinearExtrude::kWall));
  EXPECT_EQ(e.Normal(Vec3(-1, 0.5, 0.25), s[0].in.face).normalized(), Vec3(-1, 0, 0));
  s = Shoot(e, Ray{Vec3(0.2, 0.3, -4), Vec3(0, 0, 2)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1.5);
  EXPECT_EQ(s[0].out.t, 2.5);
  EXPECT_EQ(s[0].in.face, uint32_t(LinearExtrude::kBottom));
  EXPECT_EQ(s[0].out.face, uint32_t(LinearExtrude::kTop));
  // Through the vertical edge at (1, 1), diagonally: enters there and leaves at (-1, -1).
  s = Shoot(e, Ray{Vec3(2, 2, 0), Vec3(-1, -1, 0)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 3);
  // In a cap plane, and along a wall: measure zero.
  EXPECT_TRUE(Shoot(e, Ray{Vec3(-5, 0, 1), Vec3(1, 0.1, 0)}).empty());
  s = Shoot(e, Ray{Vec3(1, -5, 0), Vec3(0, 1, 0)});
  EXPECT_TRUE(s.empty() || (s.size() == 1 && s[0].in.t == 4 && s[0].out.t == 6)) << s.ToString();
}

TEST(LinearExtrude, CircleIsTheCylinder) {
  const LinearExtrude e(Profile2D::Circle(Vec2(0.5, -0.25), 1.5), 3);
  const Cylinder c(Vec3(0.5, -0.25, 0), Vec3(0.5, -0.25, 3), 1.5);
  EXPECT_TRUE(SameSpans(e, c, 11, 64 * kMachineEpsilon));
}

TEST(LinearExtrude, ScaledCircleIsTheCone) {
  // (A circle off the axis drifts towards it as it shrinks, scaled about the origin: an oblique
  // cone, which the cone primitive is not; the property check covers it.)
  const LinearExtrude frustum(Profile2D::Circle(Vec2(0, 0), 2), 4, false, Vec2(0.25, 0.25));
  const Cone c(Vec3(0, 0, 0), Vec3(0, 0, 4), 2, 0.5);
  EXPECT_TRUE(SameSpans(frustum, c, 12, 256 * kMachineEpsilon));
  const LinearExtrude cone(Profile2D::Circle(Vec2(0, 0), 1), 2, true, Vec2(0, 0));
  const Cone apex(Vec3(0, 0, -1), Vec3(0, 0, 1), 1, 0);
  EXPECT_TRUE(SameSpans(cone, apex, 13, 256 * kMachineEpsilon));
  const LinearExtrude flare(Profile2D::Circle(Vec2(0, 0), 1), 1, false, Vec2(3, 3));
  EXPECT_TRUE(
      SameSpans(flare, Cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 3), 14, 256 * kMachineEpsilon));
}

TEST(LinearExtrude, PyramidChords) {
  // A square pyramid of height 2 over [-1, 1]^2: at height z the half-width is 1 - z / 2.
  const LinearExtrude p(Square(-1, 1), 2, false, Vec2(0, 0));
  const Ray r{Vec3(-5, 0, 1), Vec3(1, 0, 0)};
  const SpanList s = Shoot(p, r);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].in.t, 4.5, EndpointTol(r, 4.5, 2));
  EXPECT_NEAR(s[0].out.t, 5.5, EndpointTol(r, 5.5, 2));
  // The wall x = -(1 - z / 2) has the outward normal (-2, 0, 1) / sqrt 5.
  const Vec3 n = p.Normal(r.At(s[0].in.t), s[0].in.face).normalized();
  EXPECT_NEAR(n.x(), -2 / std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(n.z(), 1 / std::sqrt(5.0), 1e-15);
  // Down the axis through the apex: the full height.
  const SpanList a = Shoot(p, Ray{Vec3(0, 0, 5), Vec3(0, 0, -1)});
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].in.t, 3);
  EXPECT_EQ(a[0].out.t, 5);
}

TEST(LinearExtrude, PropertyCheck) {
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(-1), 1.5), 21));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(-1), 1.5, true, Vec2(0.3, 0.3)), 22));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(0.2), 2, false, Vec2(0, 0)), 23));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(-1), 0.7, true, Vec2(2.5, 2.5)), 24));
}

TEST(LinearExtrude, ThinWallAndFarAway) {
  // A wall 1e-6 thick: every ray through it gets its sliver.
  const LinearExtrude wall(Profile2D::Rectangle(Vec2(0, -1), Vec2(1e-6, 1)), 1);
  const Ray r{Vec3(-1, 0.1, 0.5), Vec3(1, 0, 0)};
  SpanList s = Shoot(wall, r);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s.Length(), 1e-6, 4 * kMachineEpsilon);
  EXPECT_TRUE(CheckSolidPrimitive(wall, 31, 2000));
  // 1e6 from the origin: ends within a few ulps of 1e6.
  const LinearExtrude far(Profile2D::Circle(Vec2(1e6, 1e6), 1), 2, false, Vec2(1, 1));
  const Ray f{Vec3(0, 1e6, 1), Vec3(1, 0, 0)};
  s = Shoot(far, f);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].in.t, 1e6 - 1, 8 * kMachineEpsilon * 1e6);
  EXPECT_NEAR(s[0].out.t, 1e6 + 1, 8 * kMachineEpsilon * 1e6);
  EXPECT_TRUE(CheckSolidPrimitive(far, 32, 2000));
}

TEST(LinearExtrude, TwistTurnsClockwiseSeenFromAbove) {
  // A thin bar along +x at the bottom is along -y at the top for twist = 90 (the left-hand rule).
  const LinearExtrude bar(Profile2D::Rectangle(Vec2(0, -0.01), Vec2(1, 0.01)), 1, false, Vec2(1, 1),
                          90);
  EXPECT_TRUE(bar.Contains(Vec3(0.5, 0, 0.001)));
  EXPECT_TRUE(bar.Contains(Vec3(0, -0.5, 0.999)));
  EXPECT_FALSE(bar.Contains(Vec3(0, 0.5, 0.999)));
  // Half-way up the section is turned by -45 degrees: a ray along the diagonal x = -y, at
  // z = 0.5, crosses the whole bar.
  const Ray r{Vec3(-1, 1, 0.5), Vec3(1, -1, 0) / std::sqrt(2.0)};
  const SpanList s = Shoot(bar, r);
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_NEAR(s[0].in.t, std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(s[0].out.t, std::sqrt(2.0) + 1, 1e-14);
}

TEST(LinearExtrude, TwistedCircleOnTheAxisIsTheCylinder) {
  // Turning a circle about its centre changes nothing: the helicoid root isolation must find
  // the plain cylinder, with any twist.
  const Cylinder c(Vec3(0, 0, 0), Vec3(0, 0, 2), 1);
  EXPECT_TRUE(SameSpans(LinearExtrude(Profile2D::Circle(Vec2(0, 0), 1), 2, false, Vec2(1, 1), 270),
                        c, 61, 1e-12));
  EXPECT_TRUE(SameSpans(LinearExtrude(Profile2D::Circle(Vec2(0, 0), 1), 2, false, Vec2(1, 1), -1e4),
                        c, 62, 1e-12));
}

TEST(LinearExtrude, TwistedPropertyCheck) {
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(-1), 1.5, false, Vec2(1, 1), 90), 71));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(-1), 2, true, Vec2(0.5, 0.5), -360), 72));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(0.2), 1, false, Vec2(0, 0), 720), 73));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Square(-1, 1), 3, true, Vec2(2, 2), 45), 74));
}

TEST(LinearExtrude, UnequalScales) {
  // [-1, 1]^2 scaled by (0.5, 1) over height 2: at height z the half-width in x is 1 - z / 4.
  const LinearExtrude e(Square(-1, 1), 2, false, Vec2(0.5, 1));
  SpanList s = Shoot(e, Ray{Vec3(0.8, 0.3, -1), Vec3(0, 0, 1)});
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_NEAR(s[0].in.t, 1, 1e-15);
  EXPECT_NEAR(s[0].out.t, 1.8, 1e-15);  // x = 1 - z / 4 at z = 0.8
  EXPECT_EQ(s[0].in.face, uint32_t(LinearExtrude::kBottom));
  const Vec3 n = e.Normal(Vec3(0.8, 0.3, 0.8), s[0].out.face).normalized();
  EXPECT_NEAR(n.x(), 4 / std::sqrt(17.0), 1e-14);  // the wall x = 1 - z / 4: normal (4, 0, 1)
  EXPECT_NEAR(n.z(), 1 / std::sqrt(17.0), 1e-14);
  s = Shoot(e, Ray{Vec3(-5, 0.2, 1), Vec3(1, 0, 0)});  // parallel to the caps, at z = 1
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 4.25);
  EXPECT_EQ(s[0].out.t, 5.75);
  EXPECT_TRUE(CheckSolidPrimitive(e, 81, 2000));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(-1), 1.5, true, Vec2(0.5, 2)), 82));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(-1), 1, false, Vec2(0, 1)), 83));
  EXPECT_TRUE(CheckSolidPrimitive(LinearExtrude(Mixed(0.3), 2, false, Vec2(1.5, 0.3)), 84));
}

TEST(LinearExtrude, ConstructorValidates) {
  EXPECT_THROW(LinearExtrude(Square(0, 1), 1, false, Vec2(1, 1), kInf), std::invalid_argument);
  EXPECT_THROW(LinearExtrude(Square(0, 1), 0), std::invalid_argument);
  EXPECT_THROW(LinearExtrude(Square(0, 1), -1), std::invalid_argument);
  EXPECT_THROW(LinearExtrude(Square(0, 1), kInf), std::invalid_argument);
  EXPECT_THROW(LinearExtrude(Square(0, 1), 1, false, Vec2(-1, -1)), std::invalid_argument);
  EXPECT_THROW(LinearExtrude(Square(0, 1), 1, false, Vec2(1, 2), 30), std::invalid_argument);
  EXPECT_NE(LinearExtrude(Square(0, 1), 1).ToString().find("linear_extrude"), std::string::npos);
}

TEST(LinearExtrude, TessellatesConvexPolygonsAndEllipses) {
  const Bounds3 clip(Vec3(-10, -10, -10), Vec3(10, 10, 10));
  // A frustum over [-1, 1]^2 (clockwise, with a collinear point): V = A h (1 + s + s^2) / 3.
  const LinearExtrude frustum(Profile2D::Polygon({{{-1, -1}, {-1, 1}, {1, 1}, {1, 0}, {1, -1}}}), 2,
                              true, Vec2(0.5, 0.5));
  Tessellation t = Tessellate(frustum, 0, TessellationSide::kOnSurface, clip);
  EXPECT_TRUE(ClosedAndOriented(t.mesh));
  EXPECT_NEAR(Volume(t.mesh), 4 * 2 * 1.75 / 3, 1e-14);
  EXPECT_LE(t.deviation, 1e-15);
  const LinearExtrude pyramid(Square(-1, 1), 3, false, Vec2(0, 0));
  t = Tessellate(pyramid, 0, TessellationSide::kOnSurface, clip);
  EXPECT_TRUE(ClosedAndOriented(t.mesh));
  EXPECT_NEAR(Volume(t.mesh), 4.0, 1e-14);
  EXPECT_TRUE(t.exact);
  // A circle of radius 2: the inner and outer meshes bracket the cylinder, within the bound.
  const LinearExtrude cyl(Profile2D::Circle(Vec2(0.5, 0), 2), 1);
  for (int level : {0, 2}) {
    const int n = 8 << level;
    const Tessellation in = Tessellate(cyl, level, TessellationSide::kInner, clip);
    const Tessellation out = Tessellate(cyl, level, TessellationSide::kOuter, clip);
    EXPECT_TRUE(ClosedAndOriented(in.mesh));
    EXPECT_TRUE(ClosedAndOriented(out.mesh));
    EXPECT_LT(Volume(in.mesh), 4 * kPi);
    EXPECT_GT(Volume(out.mesh), 4 * kPi);
    EXPECT_NEAR(in.deviation, 2 * (1 - std::cos(kPi / n)), 1e-13);
    EXPECT_NEAR(out.deviation, 2 * (1 / std::cos(kPi / n) - 1), 1e-13);
    for (const Vec3& v : in.mesh.vertices)
      EXPECT_LE((v.head<2>() - Vec2(0.5, 0)).norm(), 2 + 1e-15);
  }
  // What has no tessellation yet says so.
  EXPECT_THROW(Tessellate(LinearExtrude(Mixed(-1), 1), 0, TessellationSide::kOnSurface, clip),
               std::invalid_argument);
  // A twisted square has an on-surface mesh only (extrude_tessellation_test.cpp tests more).
  EXPECT_THROW(Tessellate(LinearExtrude(Square(0, 1), 1, false, Vec2(1, 1), 30), 0,
                          TessellationSide::kInner, clip),
               std::invalid_argument);
}

TEST(RotateExtrude, TessellatesConvexPolygonsAndEllipses) {
  const Bounds3 clip(Vec3(-10, -10, -10), Vec3(10, 10, 10));
  struct Case {
    RotateExtrude solid;
    double volume;
  };
  const double R = 2, r = 0.5;
  const std::vector<Case> cases = {
      {RotateExtrude(Profile2D::Rectangle(Vec2(1, 0), Vec2(2, 3))), kPi * 3 * 3},
      {RotateExtrude(Profile2D::Rectangle(Vec2(1, 0), Vec2(2, 3)), 90), kPi * 3 * 3 / 4},
      {RotateExtrude(Profile2D::Rectangle(Vec2(-2, 0), Vec2(-1, 3)), -270), kPi * 3 * 3 * 0.75},
      {RotateExtrude(Profile2D::Circle(Vec2(R, 0), r)), 2 * kPi * kPi * R * r * r},
      {RotateExtrude(Profile2D::Circle(Vec2(R, 0), r), 200), 2 * kPi * kPi * R * r * r * 200 / 360},
      {RotateExtrude(Profile2D::Polygon({{{0, 0}, {1, 0}, {0, 2}}})), kPi * 2 / 3},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.solid.ToString());
    // The angular part of membership is exact by construction (vertices on the wedge planes are
    // boundary points, which rounding may put either side); check the revolved profile.
    const RotateExtrude full(c.solid.profile());
    double gap[2] = {0, 0};
    for (int level : {0, 2}) {
      const Tessellation on = Tessellate(c.solid, level, TessellationSide::kOnSurface, clip);
      EXPECT_TRUE(ClosedAndOriented(on.mesh));
      EXPECT_GT(on.deviation, 0);
      const Tessellation in = Tessellate(c.solid, level, TessellationSide::kInner, clip);
      EXPECT_TRUE(ClosedAndOriented(in.mesh));
      EXPECT_LT(Volume(in.mesh), c.volume);
      for (const Vec3& v : in.mesh.vertices) EXPECT_TRUE(full.Contains(v)) << ToString(v);
      // The cone's outer profile would cross the axis: refused rather than wrong.
      if (c.solid.profile().Bounds().lo.x() == 0) {
        EXPECT_THROW(Tessellate(c.solid, level, TessellationSide::kOuter, clip),
                     std::invalid_argument);
        continue;
      }
      const Tessellation out = Tessellate(c.solid, level, TessellationSide::kOuter, clip);
      EXPECT_TRUE(ClosedAndOriented(out.mesh));
      EXPECT_GT(Volume(out.mesh), c.volume);
      gap[level / 2] = Volume(out.mesh) - Volume(in.mesh);
    }
    // Two levels finer, the bracket is at least 8 times tighter (it is O(edge^2): 16).
    if (gap[0] > 0) {
      EXPECT_LT(gap[1], gap[0] / 8);
    }
  }
  // The deviation bounds the distance to the true surface: for the torus it is computable at
  // every vertex and triangle centroid.
  for (TessellationSide side :
       {TessellationSide::kOnSurface, TessellationSide::kInner, TessellationSide::kOuter}) {
    const Tessellation t = Tessellate(cases[3].solid, 1, side, clip);
    auto dist = [&](const Vec3& p) {
      return std::abs(std::hypot(p.head<2>().norm() - R, p.z()) - r);
    };
    double worst = 0;
    for (const auto& tri : t.mesh.triangles) {
      const Vec3 a = t.mesh.vertices[tri[0]], b = t.mesh.vertices[tri[1]],
                 c = t.mesh.vertices[tri[2]];
      worst = std::max({worst, dist(a), dist((a + b + c) / 3), dist((a + b) / 2)});
    }
    EXPECT_LE(worst, t.deviation);
    EXPECT_GT(worst, t.deviation / 4);  // and is not wildly loose
  }
  EXPECT_THROW(Tessellate(RotateExtrude(Mixed(0.5)), 0, TessellationSide::kOnSurface, clip),
               std::invalid_argument);
}

// --- rotate_extrude --------------------------------------------------------------------------

TEST(RotateExtrude, CircleIsTheTorus) {
  const RotateExtrude e(Profile2D::Circle(Vec2(2, 0.5), 0.5));
  const Torus t(Vec3(0, 0, 0.5), Vec3(0, 0, 1), 2, 0.5);
  EXPECT_TRUE(SameSpans(e, t, 41, 1e-11));
  // A spindle-free thin torus, minor / major = 1e-3.
  const RotateExtrude thin(Profile2D::Circle(Vec2(1, 0), 1e-3));
  EXPECT_TRUE(SameSpans(thin, Torus(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 1e-3), 42, 1e-10));
}

TEST(RotateExtrude, RectangleIsATube) {
  // [1, 2] x [0, 3] revolved: a tube, the cylinder of radius 2 minus the one of radius 1.
  const RotateExtrude tube(Profile2D::Rectangle(Vec2(1, 0), Vec2(2, 3)));
  const Ray r{Vec3(-5, 0, 1), Vec3(1, 0, 0)};
  SpanList s = Shoot(tube, r);
  ASSERT_EQ(s.size(), 2u) << s.ToString();
  const double want[4] = {3, 4, 6, 7};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.BoundaryAt(i).t, want[i], EndpointTol(r, want[i], 2));
  // Leaving into the bore at (-1, 0, 1): the outward normal points at the axis, +x.
  EXPECT_NEAR(tube.Normal(r.At(s[0].out.t), s[0].out.face).normalized().x(), 1, 1e-15);
  // Obliquely through the bore: the annulus caps and both cylinders.
  const Ray o{Vec3(1.5, 0, -1), Vec3(0, 0, 1)};
  s = Shoot(tube, o);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 4);
  EXPECT_TRUE(CheckSolidPrimitive(tube, 43));
}

TEST(RotateExtrude, ProfileTouchingTheAxis) {
  // A half-disc on the axis revolves to a ball; a triangle with an axis edge to a cone.
  const RotateExtrude ball(Profile2D::Intersection(
      {Profile2D::Circle(Vec2(0, 0), 1), Profile2D::Rectangle(Vec2(0, -2), Vec2(2, 2))}));
  const Ray down{Vec3(0, 0, 3), Vec3(0, 0, -1)};
  SpanList s = Shoot(ball, down);
  ASSERT_EQ(s.size(), 1u) << s.ToString();  // the axis edge does not split it
  EXPECT_NEAR(s[0].in.t, 2, 1e-15);
  EXPECT_NEAR(s[0].out.t, 4, 1e-15);
  const Ray across{Vec3(-3, 0, 0), Vec3(1, 0, 0)};  // through the axis, across the equator
  s = Shoot(ball, across);
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_NEAR(s[0].in.t, 2, 1e-15);
  EXPECT_NEAR(s[0].out.t, 4, 1e-15);
  EXPECT_TRUE(CheckSolidPrimitive(ball, 44));
  const RotateExtrude cone(Profile2D::Polygon({{{0, 0}, {1, 0}, {0, 2}}}));
  EXPECT_TRUE(SameSpans(cone, Cone(Vec3(0, 0, 0), Vec3(0, 0, 2), 1, 0), 45, 1e-12));
  EXPECT_TRUE(CheckSolidPrimitive(cone, 46));
}

TEST(RotateExtrude, PropertyCheck) {
  EXPECT_TRUE(CheckSolidPrimitive(RotateExtrude(Mixed(0.5)), 51));
  EXPECT_TRUE(CheckSolidPrimitive(RotateExtrude(Mixed(0.5), 90), 52));
  EXPECT_TRUE(CheckSolidPrimitive(RotateExtrude(Mixed(0.5), 270), 53));
  EXPECT_TRUE(CheckSolidPrimitive(RotateExtrude(Mixed(0.5), -135), 54));
  EXPECT_TRUE(CheckSolidPrimitive(
      RotateExtrude(
          Mixed(0.5).Transformed(
              -Mat2::Identity() * 1.0 + 2 * Vec2(0, 1).asDiagonal().toDenseMatrix(), Vec2(0, 0)),
          120),
      55));
}

TEST(RotateExtrude, WedgeStartsAtPlusXCounterClockwise) {
  const RotateExtrude quarter(Profile2D::Rectangle(Vec2(1, 0), Vec2(2, 1)), 90);
  EXPECT_TRUE(quarter.Contains(Vec3(1.5, 0.1, 0.5)));
  EXPECT_TRUE(quarter.Contains(Vec3(0.1, 1.5, 0.5)));
  EXPECT_FALSE(quarter.Contains(Vec3(1.5, -0.1, 0.5)));
  EXPECT_FALSE(quarter.Contains(Vec3(-0.1, 1.5, 0.5)));
  // A ray along -y at x = 1.5 enters through the start half-plane y = 0 ... no: it leaves it.
  const SpanList s = Shoot(quarter, Ray{Vec3(1.5, 5, 0.5), Vec3(0, -1, 0)});
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].out.t, 5);
  EXPECT_EQ(s[0].out.face, uint32_t(RotateExtrude::kStart));
  EXPECT_EQ(quarter.Normal(Vec3(1.5, 0, 0.5), RotateExtrude::kStart), Vec3(0, -1, 0));
  // A profile on the -x side starts at -x, as OpenSCAD's does.
  const RotateExtrude mirrored(Profile2D::Rectangle(Vec2(-2, 0), Vec2(-1, 1)), 90);
  EXPECT_TRUE(mirrored.Contains(Vec3(-1.5, -0.1, 0.5)));
  EXPECT_FALSE(mirrored.Contains(Vec3(-1.5, 0.1, 0.5)));
  EXPECT_TRUE(CheckSolidPrimitive(mirrored, 56, 2000));
}

TEST(RotateExtrude, FarFromTheOrigin) {
  // A ring of radius 1e6 with a unit square cross-section, hit near its rim.
  const RotateExtrude ring(Profile2D::Rectangle(Vec2(1e6, 0), Vec2(1e6 + 1, 1)));
  const Ray r{Vec3(1e6 + 0.5, -10, 0.5), Vec3(0, 1, 0)};
  const SpanList s = Shoot(ring, r);
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  // x = 1e6 + 0.5: y^2 = (1e6 + 1)^2 - x^2.
  const double x = 1e6 + 0.5;
  const double h = std::sqrt((1e6 + 1 - x) * (1e6 + 1 + x));
  EXPECT_NEAR(s[0].in.t, 10 - h, 1e-6);
  EXPECT_NEAR(s[0].out.t, 10 + h, 1e-6);
}

TEST(RotateExtrude, EdgeCases) {
  const RotateExtrude tube(Profile2D::Rectangle(Vec2(1, 0), Vec2(2, 3)));
  // Through the vertex circle r = 2, z = 3 from outside, along the direction that only touches
  // it: nothing; through the vertex circle r = 1, z = 0 into the solid: the span starts there.
  EXPECT_TRUE(Shoot(tube, Ray{Vec3(1, 0, 4), Vec3(1, 0, -1)}).empty());
  SpanList s = Shoot(tube, Ray{Vec3(-4, 0, 5), Vec3(1, 0, -1)});  // the corner, then the inside
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 2);
  EXPECT_NEAR(s[0].out.t, 3, 1e-15);
  s = Shoot(tube, Ray{Vec3(1, 0, 0), Vec3(1, 0, 1)});
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 0);
  EXPECT_NEAR(s[0].out.t, 1, 1e-15);
  // In the plane of a cap (z = 0 and z = 3): a measure-zero set, never a partial piece.
  for (double z : {0.0, 3.0}) {
    s = Shoot(tube, Ray{Vec3(-5, 0.3, z), Vec3(1, 0, 0)});
    EXPECT_TRUE(s.empty() || s.size() == 2) << s.ToString();
  }
  // Along the outer wall (vertical, at r = 2): the same.
  s = Shoot(tube, Ray{Vec3(2, 0, -1), Vec3(0, 0, 1)});
  EXPECT_TRUE(s.empty() || (s.size() == 1 && s[0].in.t == 1 && s[0].out.t == 4)) << s.ToString();
  // A wall 1e-6 thick keeps its sliver; a grazing ray just inside the outer radius its chord.
  const RotateExtrude shell(Profile2D::Rectangle(Vec2(1, 0), Vec2(1 + 1e-6, 1)));
  s = Shoot(shell, Ray{Vec3(-5, 0, 0.5), Vec3(1, 0, 0)});
  ASSERT_EQ(s.size(), 2u) << s.ToString();
  EXPECT_NEAR(s[0].out.t - s[0].in.t, 1e-6, 1e-14);
  EXPECT_TRUE(CheckSolidPrimitive(shell, 91, 2000));
  s = Shoot(tube, Ray{Vec3(-5, 2 * (1 - 1e-9), 1), Vec3(1, 0, 0)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].out.t - s[0].in.t, 2 * std::sqrt(4 - 4 * (1 - 1e-9) * (1 - 1e-9)), 1e-12);
  EXPECT_TRUE(Shoot(tube, Ray{Vec3(-5, 2, 1), Vec3(1, 0, 0)}).empty());  // tangent
  // A circle touching the axis (a horn torus) and one centred on it (a ball).
  EXPECT_TRUE(CheckSolidPrimitive(RotateExtrude(Profile2D::Circle(Vec2(1, 0), 1)), 92, 2000));
  const RotateExtrude ball(Profile2D::Intersection(
      {Profile2D::Circle(Vec2(0, 0), 1), Profile2D::Rectangle(Vec2(0, -1), Vec2(1, 1))}));
  s = Shoot(ball, Ray{Vec3(-3, 0.6, 0), Vec3(1, 0, 0)});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].in.t, 2.2, 1e-15);
  EXPECT_NEAR(s[0].out.t, 3.8, 1e-15);
  // A wedge half-plane along the ray: measure zero, no partial piece.
  const RotateExtrude half(Profile2D::Rectangle(Vec2(1, 0), Vec2(2, 1)), 180);
  s = Shoot(half, Ray{Vec3(-5, 0, 0.5), Vec3(1, 0, 0)});
  EXPECT_TRUE(s.empty() || s.size() == 2) << s.ToString();
  EXPECT_TRUE(CheckSolidPrimitive(half, 93, 2000));
}

// Rays perpendicular to a wedge's end plane whose direction carries a rounding (a component of
// 1e-17 where the true one is 0, as a transform leaves it): nearly horizontal rays lost their
// crossings to a cancelled discriminant, nearly vertical ones their digits to a closest approach
// to the axis 1e17 (or, at 1e-10 off the vertical, 1e10) away. Each is checked against Contains
// along the ray, and each span end against the change of Contains found by bisection.
TEST(RotateExtrude, NearlyAxisAlignedRaysThroughAWedge) {
  for (const double angle : {60.0, 90.0, 270.0}) {
    for (const Profile2D& profile :
         {Profile2D::Rectangle(Vec2(1, 0), Vec2(2, 1)), Profile2D::Circle(Vec2(1.5, 0.5), 0.4)}) {
      const RotateExtrude wedge(profile, angle);
      const double s = std::sin(angle * kPi / 180), c = std::cos(angle * kPi / 180);
      const Vec3 endNormal(-s, c, 0);
      const Vec3 inside =
          1.5 * Vec3(std::cos((angle - 10) * kPi / 180), std::sin((angle - 10) * kPi / 180), 0) +
          Vec3(0, 0, 0.5);
      ASSERT_TRUE(wedge.Contains(inside));
      for (const Vec3& d :
           {Vec3(endNormal + Vec3(0, 0, 1e-17)), Vec3(-endNormal - Vec3(0, 0, 3e-17)),
            Vec3(1e-17, 0, 1), Vec3(0, -3e-17, -1), Vec3(1e-10, 0, 1), Vec3(0, 1e-12, -1)}) {
        const Ray r{inside - 6 * d, d};
        const SpanList spans = Shoot(wedge, r);
        ASSERT_FALSE(spans.empty()) << angle << " " << ToString(d);
        for (int k = 0; k < 240; ++k) {
          const double t = 12 * (k + 0.5) / 240;
          bool in = false;
          for (const Span& sp : spans) in = in || (sp.in.t < t && t < sp.out.t);
          EXPECT_EQ(in, wedge.Contains(r.At(t)))
              << angle << " " << ToString(d) << " t " << t << " " << spans.ToString();
        }
        for (const Span& sp : spans)
          for (const double t : {sp.in.t, sp.out.t}) {
            double lo = t - 1e-3, hi = t + 1e-3;
            const bool before = wedge.Contains(r.At(lo));
            ASSERT_NE(before, wedge.Contains(r.At(hi))) << angle << " " << ToString(d) << " " << t;
            for (int k = 0; k < 60; ++k) {
              const double mid = 0.5 * (lo + hi);
              (wedge.Contains(r.At(mid)) == before ? lo : hi) = mid;
            }
            EXPECT_NEAR(t, lo, 1e-12) << angle << " " << ToString(d);
          }
      }
    }
  }
}

TEST(RotateExtrude, ConstructorValidates) {
  EXPECT_THROW(RotateExtrude(Profile2D::Rectangle(Vec2(-1, 0), Vec2(1, 1))), std::invalid_argument);
  EXPECT_THROW(RotateExtrude(Square(1, 2), 0), std::invalid_argument);
  EXPECT_THROW(RotateExtrude(Square(1, 2), 361), std::invalid_argument);
  EXPECT_THROW(RotateExtrude(Square(1, 2), kInf), std::invalid_argument);
  // A circle touching the axis is accepted although its padded box reaches a hair past it.
  EXPECT_NO_THROW(RotateExtrude(Profile2D::Circle(Vec2(1, 0), 1)));
}

}  // namespace
}  // namespace csgrt
