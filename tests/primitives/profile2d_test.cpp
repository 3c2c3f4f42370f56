// The exact 2-D profile: spans along lines against hand-computed answers, OpenSCAD's even-odd
// fill, vertex and edge cases, 2-D booleans with the 3-D merges' tie rules, normals, and a
// seeded check of random lines against point membership.
#include "primitives/profile/profile2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace csgrt {
namespace {

SpanList Line(const Profile2D& p, Vec2 o, Vec2 d) {
  SpanList s;
  p.Spans(o, d, 3, s);
  return s;
}

const Profile2D kSquare = Profile2D::Rectangle(Vec2(0, 0), Vec2(2, 2));

TEST(Profile2D, SquareChord) {
  const SpanList s = Line(kSquare, Vec2(-1, 1), Vec2(1, 0));
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 3);
  EXPECT_EQ(s[0].in.leaf, 3u);
  // Outward normals: -x where the line enters, +x where it leaves.
  EXPECT_LT(kSquare.Normal(Vec2(0, 1), s[0].in.face).x(), 0);
  EXPECT_GT(kSquare.Normal(Vec2(2, 1), s[0].out.face).x(), 0);
}

TEST(Profile2D, ThroughAVertexAndAlongAnEdge) {
  // Diagonal through two corners: the whole diagonal, once.
  SpanList s = Line(kSquare, Vec2(-1, -1), Vec2(1, 1));
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 3);
  // Touching a corner from outside: nothing (a point).
  EXPECT_TRUE(Line(kSquare, Vec2(-1, 1), Vec2(1, -1)).empty());
  EXPECT_TRUE(Line(kSquare, Vec2(1, 3), Vec2(1, -1)).empty());
  // The other diagonal, through the corners (0, 2) and (2, 0).
  s = Line(kSquare, Vec2(-1, 3), Vec2(1, -1));
  ASSERT_EQ(s.size(), 1u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 3);
  // Along an edge: a measure-zero set; either nothing or the edge, never a partial piece.
  s = Line(kSquare, Vec2(-1, 0), Vec2(1, 0));
  EXPECT_TRUE(s.empty() || (s.size() == 1 && s[0].in.t == 1 && s[0].out.t == 3)) << s.ToString();
}

TEST(Profile2D, PathsAreFilledEvenOdd) {
  // An outline with a hole, the hole given in the same orientation (OpenSCAD's even-odd union
  // of the paths still makes it a hole).
  const Profile2D ring =
      Profile2D::Polygon({{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{1, 1}, {3, 1}, {3, 3}, {1, 3}}});
  EXPECT_TRUE(ring.Contains(Vec2(0.5, 2)));
  EXPECT_FALSE(ring.Contains(Vec2(2, 2)));
  const SpanList s = Line(ring, Vec2(-1, 2), Vec2(1, 0));
  ASSERT_EQ(s.size(), 2u) << s.ToString();
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 2);
  EXPECT_EQ(s[1].in.t, 4);
  EXPECT_EQ(s[1].out.t, 5);
  // The hole's edge faces into the hole.
  EXPECT_GT(ring.Normal(Vec2(1, 2), s[0].out.face).x(), 0);
  // A self-intersecting pentagram: its centre pentagon is a hole by the even-odd rule.
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) {
    const double a = kPi / 2 + 4 * kPi * k / 5;
    star.emplace_back(std::cos(a), std::sin(a));
  }
  const Profile2D pentagram = Profile2D::Polygon({star});
  EXPECT_FALSE(pentagram.Contains(Vec2(0, 0)));
  EXPECT_TRUE(pentagram.Contains(Vec2(0, 0.6)));
  EXPECT_EQ(Line(pentagram, Vec2(-2, 0.1), Vec2(1, 0)).size(), 2u);
}

TEST(Profile2D, CircleAndEllipse) {
  const Profile2D c = Profile2D::Circle(Vec2(1, 0), 2);
  SpanList s = Line(c, Vec2(-5, 0), Vec2(2, 0));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(s[0].in.t, 2);
  EXPECT_DOUBLE_EQ(s[0].out.t, 4);
  // Grazing: tangent lines give nothing, just inside gives a short chord.
  EXPECT_TRUE(Line(c, Vec2(-5, 2), Vec2(1, 0)).empty());
  EXPECT_EQ(Line(c, Vec2(-5, 2 * (1 - 1e-12)), Vec2(1, 0)).size(), 1u);
  // A circle scaled by (3, 1) and rotated 90 degrees: semi-axes 1 along x, 3 along y.
  Mat2 rot;
  rot << 0, -1, 1, 0;
  const Profile2D e =
      Profile2D::Circle(Vec2(0, 0), 1).Transformed(rot * Vec2(3, 1).asDiagonal(), Vec2(5, 0));
  s = Line(e, Vec2(5, -10), Vec2(0, 1));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].in.t, 7, 1e-14);
  EXPECT_NEAR(s[0].out.t, 13, 1e-14);
  EXPECT_LT(e.Normal(Vec2(5, -3), s[0].in.face).y(), 0);
  EXPECT_TRUE(e.Contains(Vec2(5, 2.9)));
  EXPECT_FALSE(e.Contains(Vec2(6.1, 0)));
}

TEST(Profile2D, BooleansUseTheMergeTieRules) {
  const Profile2D a = Profile2D::Rectangle(Vec2(0, 0), Vec2(2, 1));
  const Profile2D b = Profile2D::Rectangle(Vec2(2, 0), Vec2(4, 1));  // touching a at x = 2
  const Vec2 o(-1, 0.5), d(1, 0);
  SpanList s = Line(Profile2D::Union({a, b}), o, d);
  ASSERT_EQ(s.size(), 1u) << s.ToString();  // touching spans fuse
  EXPECT_EQ(s[0].out.t, 5);
  EXPECT_TRUE(Line(Profile2D::Intersection({a, b}), o, d).empty());
  s = Line(Profile2D::Difference({Profile2D::Union({a, b}), b}), o, d);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].out.t, 3);
  // The cut face's outward normal points out of the difference (+x), though it is b's edge.
  EXPECT_GT(
      Profile2D::Difference({Profile2D::Union({a, b}), b}).Normal(Vec2(2, 0.5), s[0].out.face).x(),
      0);
  // A circle minus a concentric smaller one.
  const Profile2D annulus =
      Profile2D::Difference({Profile2D::Circle(Vec2(0, 0), 2), Profile2D::Circle(Vec2(0, 0), 1)});
  s = Line(annulus, Vec2(-3, 0), Vec2(1, 0));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].out.t, 2);
  EXPECT_DOUBLE_EQ(s[1].in.t, 4);
}

TEST(Profile2D, MirroredProfilesKeepOutwardNormals) {
  // A mirror reverses every edge's direction (its own normal turns inward) and flips an
  // ellipse's map; the normals at span ends must still point out.
  Mat2 mirror;
  mirror << -1, 0.3, 0, 1;
  const Profile2D p = Profile2D::Union({kSquare, Profile2D::Circle(Vec2(3, 1), 0.8)})
                          .Transformed(mirror, Vec2(1, 0));
  const Vec2 o(-10, 1.1), d(1, 0);
  const SpanList s = Line(p, o, d);
  ASSERT_EQ(s.size(), 2u) << s.ToString();
  for (const Span& sp : s) {
    EXPECT_LT(p.Normal(o + sp.in.t * d, sp.in.face).dot(d), 0);
    EXPECT_GT(p.Normal(o + sp.out.t * d, sp.out.face).dot(d), 0);
    EXPECT_TRUE(p.Contains(o + 0.5 * (sp.in.t + sp.out.t) * d));
  }
}

TEST(Profile2D, FarLinesKeepRelativeAccuracy) {
  const Profile2D c = Profile2D::Circle(Vec2(1e6, 1e6), 1);
  const SpanList s = Line(c, Vec2(0, 1e6), Vec2(1, 0));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].in.t, 1e6 - 1, 1e6 * 4 * kMachineEpsilon);
  EXPECT_NEAR(s[0].out.t, 1e6 + 1, 1e6 * 4 * kMachineEpsilon);
  const Profile2D thin = Profile2D::Rectangle(Vec2(0, 0), Vec2(1e-6, 1));
  const SpanList t = Line(thin, Vec2(-1, 0.5), Vec2(1, 0));
  ASSERT_EQ(t.size(), 1u);
  // The ends are t ~ 1, so each is within an ulp or two of 1: the width keeps that absolute
  // accuracy, not a relative one.
  EXPECT_NEAR(t.Length(), 1e-6, 4 * kMachineEpsilon);
}

TEST(Profile2D, ConstructorsValidate) {
  EXPECT_THROW(Profile2D::Polygon({}), std::invalid_argument);
  EXPECT_THROW(Profile2D::Polygon({{{0, 0}, {1, 0}}}), std::invalid_argument);
  EXPECT_THROW(Profile2D::Polygon({{{0, 0}, {1, 0}, {0, kInf}}}), std::invalid_argument);
  EXPECT_THROW(Profile2D::Circle(Vec2(0, 0), 0), std::invalid_argument);
  EXPECT_THROW(Profile2D::Ellipse(Vec2(0, 0), Mat2::Zero()), std::invalid_argument);
  EXPECT_THROW(Profile2D::Rectangle(Vec2(0, 0), Vec2(0, 1)), std::invalid_argument);
  EXPECT_THROW(Profile2D::Union({}), std::invalid_argument);
  EXPECT_THROW(kSquare.Transformed(Mat2::Zero(), Vec2(0, 0)), std::invalid_argument);
}

// A random region: a union of a polygon with a hole and an ellipse, minus a star, intersected
// with a big disc; random lines checked against Contains at span and gap midpoints and at
// random points, and the normals' orientation at every end.
TEST(Profile2D, RandomLinesAgreeWithContains) {
  Mat2 shear;
  shear << 1.5, 0.7, -0.2, 0.6;
  std::vector<Vec2> star;
  for (int k = 0; k < 7; ++k) {
    const double a = 2 * kPi * 3 * k / 7;
    star.emplace_back(0.3 + 0.8 * std::cos(a), 0.2 + 0.8 * std::sin(a));
  }
  const Profile2D p = Profile2D::Intersection(
      {Profile2D::Difference(
           {Profile2D::Union({Profile2D::Polygon({{{-2, -1}, {2, -1.5}, {1.5, 2}, {-1.8, 1.4}},
                                                  {{-1, -0.5}, {0, 0.8}, {0.5, -0.6}}}),
                              Profile2D::Ellipse(Vec2(1.5, 1), shear)}),
            Profile2D::Polygon({star})}),
       Profile2D::Circle(Vec2(0, 0), 2.4)});
  const uint64_t seed = 20261215;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  SpanList s;
  for (int i = 0; i < 20000; ++i) {
    const Vec2 o(4 * u(rng), 4 * u(rng));
    Vec2 d = Vec2(2 * u(rng), 2 * u(rng)) - o;
    if (i % 10 == 0) d = Vec2(u(rng) < 0 ? -1 : 1, 0);  // axis-aligned, through vertices' rows
    p.Spans(o, d, 0, s);
    ASSERT_TRUE(s.IsValid()) << "seed " << seed << " line " << i;
    double prev = -1e3;
    for (size_t k = 0; k <= s.size(); ++k) {
      const double end = k < s.size() ? s[k].in.t : 1e3;
      ASSERT_FALSE(p.Contains(o + 0.5 * (prev + end) * d))
          << "seed " << seed << " line " << i << " gap " << k << " " << s.ToString();
      if (k == s.size()) break;
      ASSERT_TRUE(p.Contains(o + 0.5 * (s[k].in.t + s[k].out.t) * d))
          << "seed " << seed << " line " << i << " span " << k << " " << s.ToString();
      EXPECT_LE(p.Normal(o + s[k].in.t * d, s[k].in.face).dot(d), 0) << i;
      EXPECT_GE(p.Normal(o + s[k].out.t * d, s[k].out.face).dot(d), 0) << i;
      prev = s[k].out.t;
    }
    for (int k = 0; k < 8; ++k) {
      const double t = 3 * u(rng);
      ASSERT_EQ(s.ContainsT(t), p.Contains(o + t * d)) << "seed " << seed << " line " << i;
    }
  }
}

// A polygon of many edges goes through its edge index: the crossings must be those of every
// edge, computed here edge by edge (parity of sides, crossing by interpolation), and so must
// Contains's parity.
TEST(Profile2D, ManyEdgesGiveEveryCrossing) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::vector<Vec2>> paths(2);
  for (int i = 0; i < 700; ++i) {  // a ragged star and a ragged hole
    const double a = 2 * kPi * i / 700, r = 3 + u(rng);
    paths[0].emplace_back(r * std::cos(a), r * std::sin(a));
    if (i % 2 == 0) paths[1].emplace_back(1.2 * std::cos(-a), 1.2 * std::sin(-a));
  }
  const Profile2D p = Profile2D::Polygon(paths);
  auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  SpanList s;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 o(6 * u(rng), 6 * u(rng));
    const Vec2 d = Vec2(u(rng), u(rng)).normalized();
    std::vector<double> want;
    for (const auto& path : paths)
      for (size_t k = 0; k < path.size(); ++k) {
        const Vec2 a = path[k] - o, b = path[(k + 1) % path.size()] - o;
        const double sa = cross(d, a), sb = cross(d, b);
        if ((sa >= 0) == (sb >= 0)) continue;
        want.push_back((a + (b - a) * (sa / (sa - sb))).dot(d));
      }
    std::sort(want.begin(), want.end());
    p.Spans(o, d, 0, s);
    ASSERT_EQ(2 * s.size(), want.size()) << "line " << i << " " << s.ToString();
    for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(s.BoundaryAt(k).t, want[k], 1e-12);
    // Contains goes through the same index: the parity of every edge crossed towards +x,
    // at a random point and at one on a vertex's row (where a pruned node's edge ends).
    const Vec2& v = paths[0][static_cast<size_t>(i) % paths[0].size()];
    for (const Vec2& q : {o, Vec2(o.x(), v.y()), Vec2(v.x() - 1e-9, v.y())}) {
      bool in = false;
      for (const auto& path : paths)
        for (size_t k = 0; k < path.size(); ++k) {
          const Vec2 &a = path[k], &b = path[(k + 1) % path.size()];
          if ((a.y() > q.y()) == (b.y() > q.y())) continue;
          if (a.x() + (q.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x()) > q.x()) in = !in;
        }
      ASSERT_EQ(p.Contains(q), in) << "line " << i << " point " << q.transpose();
    }
  }
}

}  // namespace
}  // namespace csgrt
