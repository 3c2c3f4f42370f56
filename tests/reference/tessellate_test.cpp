// Polyhedral leaves: closed meshes, deviations that bound the measured distance, brackets that
// really bracket, and deviations falling ~4x per level.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/mesh.h"
#include "primitives/sphere.h"
#include "primitives/tessellate.h"
#include "primitives/torus.h"
#include "primitives/triangle.h"

namespace csgrt {
namespace {

// Random points strictly inside the mesh's facets (barycentric, away from edges).
std::vector<Vec3> FacetSamples(const PolyMesh& m, size_t count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::vector<Vec3> out;
  for (size_t i = 0; i < count; ++i) {
    const auto& t = m.triangles[rng() % m.triangles.size()];
    double a = u(rng), b = u(rng);
    if (a + b > 0.95) a = 0.95 - a * 0.5, b = 0.95 - b * 0.5;
    if (a + b > 0.95) a = b = 0.3;
    out.push_back(m.vertices[t[0]] + a * (m.vertices[t[1]] - m.vertices[t[0]]) +
                  b * (m.vertices[t[2]] - m.vertices[t[0]]));
  }
  return out;
}

struct Curved {
  std::shared_ptr<Primitive> p;
  std::function<double(const Vec3&)> distance;  // unsigned distance to the true surface
};

std::vector<Curved> CurvedPrimitives() {
  const Vec3 c(0.3, -0.2, 0.1);
  const Vec3 axis = Vec3(1, 2, 3).normalized();
  auto torus = std::make_shared<Torus>(c, axis, 1.0, 0.3);
  auto cyl = std::make_shared<Cylinder>(c, c + 2 * axis, 0.7);
  auto cone = std::make_shared<Cone>(c, c + 1.5 * axis, 0.9, 0.2);
  auto coneDistance = [c, axis](double r0, double r1, double h) {
    // Exact: in the half-plane (rho, z) the surface is the polyline (0,0)-(r0,0)-(r1,h)-(0,h).
    return [=](const Vec3& p) {
      const Vec3 q = p - c;
      const double z = q.dot(axis);
      const Eigen::Vector2d x((q - z * axis).norm(), z);
      const Eigen::Vector2d pts[4] = {{0, 0}, {r0, 0}, {r1, h}, {0, h}};
      double best = kInf;
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d a = pts[i], ab = pts[i + 1] - pts[i];
        const double s = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (x - (a + s * ab)).norm());
      }
      return best;
    };
  };
  return {
      {std::make_shared<Sphere>(c, 1.3),
       [c](const Vec3& p) { return std::abs((p - c).norm() - 1.3); }},
      {torus,
       [c, axis](const Vec3& p) {
         const Vec3 q = p - c;
         const double z = q.dot(axis);
         return std::abs(std::hypot((q - z * axis).norm() - 1.0, z) - 0.3);
       }},
      {cyl, coneDistance(0.7, 0.7, 2)},
      {cone, coneDistance(0.9, 0.2, 1.5)},
  };
}

TEST(Tessellate, ExactLeavesAreClosedAndExact) {
  const Bounds3 clip(Vec3(-2, -2, -2), Vec3(2, 2, 2));
  const Box box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  const Tessellation b = Tessellate(box, 0, TessellationSide::kOnSurface, clip);
  EXPECT_TRUE(b.exact);
  EXPECT_EQ(b.deviation, 0);
  EXPECT_EQ(b.mesh.triangles.size(), 12u);
  EXPECT_NO_THROW(Mesh m(b.mesh));

  // A slanted half-space cut from the clip box: a closed convex polytope whose cut vertices lie
  // on the plane up to the measured (tiny) deviation.
  const HalfSpace h(Vec3(1, 2, -0.5), 0.7);
  const Tessellation t = Tessellate(h, 3, TessellationSide::kOuter, clip);
  EXPECT_TRUE(t.exact);
  const Mesh m(t.mesh);
  EXPECT_FALSE(m.Reoriented());
  EXPECT_LT(t.deviation, 1e-14);
  for (const Vec3& p : FacetSamples(t.mesh, 200, 3))
    EXPECT_LE(Vec3(1, 2, -0.5).dot(p), 0.7 + 1e-12);

  // A half-space missing the clip box is an error.
  EXPECT_THROW(Tessellate(HalfSpace(Vec3(1, 0, 0), -5), 0, TessellationSide::kOnSurface, clip),
               std::invalid_argument);
}

TEST(Tessellate, PlaneThroughCornersStaysClosed) {
  // The plane x + y = 1 passes exactly through corners of the unit box: cuts at corners must
  // reuse the corner vertex.
  const PolyMesh m = ClippedBox(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(1, 1, 0), 1);
  const Mesh mesh(m);
  EXPECT_FALSE(mesh.Reoriented());
  EXPECT_EQ(m.vertices.size(), 6u);  // a triangular prism
}

TEST(Tessellate, DeviationBoundsTheMeasuredDistanceAndFallsPerLevel) {
  for (const Curved& c : CurvedPrimitives()) {
    SCOPED_TRACE(c.p->ToString());
    double previous = 0;
    for (int level = 0; level <= 4; ++level) {
      for (TessellationSide side :
           {TessellationSide::kOnSurface, TessellationSide::kInner, TessellationSide::kOuter}) {
        Tessellation t;
        try {
          t = Tessellate(*c.p, level, side, Bounds3());
        } catch (const std::invalid_argument&) {
          ASSERT_EQ(side, TessellationSide::kInner);  // only a too-coarse inner torus may throw
          continue;
        }
        const Mesh mesh(t.mesh);  // closed and consistently oriented, or it throws
        EXPECT_FALSE(mesh.Reoriented());
        double measured = 0;
        for (const Vec3& p : FacetSamples(t.mesh, 2000, level)) {
          const double d = c.distance(p);
          measured = std::max(measured, d);
          // The brackets: inner facets inside the solid, outer facets outside it, except on
          // flat caps, which are exact up to rounding (the primitives span ~4 units).
          if (d <= 64 * kMachineEpsilon * 4) continue;
          if (side == TessellationSide::kInner) {
            EXPECT_TRUE(c.p->Contains(p)) << ToString(p);
          }
          if (side == TessellationSide::kOuter) {
            EXPECT_FALSE(c.p->Contains(p)) << ToString(p);
          }
        }
        EXPECT_LE(measured, t.deviation * (1 + 1e-9)) << "level " << level;
        // The bound is not wildly pessimistic either.
        EXPECT_GE(measured, 0.2 * t.deviation) << "level " << level;
        if (side == TessellationSide::kOnSurface) {
          if (level > 0) {
            const double ratio = previous / t.deviation;  // edge halves: O(edge^2) falls 4x
            EXPECT_GT(ratio, 3.0) << "level " << level;
            EXPECT_LT(ratio, 5.0) << "level " << level;
          }
          previous = t.deviation;
        }
      }
    }
  }
}

// A solid that answers spans but has no tessellation of its own: the base class's refusal.
class UntessellatedBall final : public Primitive {
 public:
  const char* Name() const override { return "untessellated-ball"; }
  Bounds3 Bounds() const override { return inner_.Bounds(); }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override {
    inner_.Spans(r, range, leaf, out);
  }
  bool Contains(const Vec3& p) const override { return inner_.Contains(p); }
  Vec3 Normal(const Vec3& p, uint32_t face) const override { return inner_.Normal(p, face); }
  std::string ToString() const override { return "untessellated-ball"; }

 private:
  Sphere inner_{Vec3(0, 0, 0), 1};
};

std::string Refusal(const Primitive& p, int level) {
  try {
    Tessellate(p, level, TessellationSide::kOnSurface, Bounds3(Vec3(-2, -2, -2), Vec3(2, 2, 2)));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Tessellate, TheEntryPointChecksThenAsksThePrimitive) {
  const Sphere ball(Vec3(0, 0, 0), 1);
  EXPECT_EQ(Refusal(ball, -1), "tessellate: level -1 is outside [0, 8]");
  EXPECT_EQ(Refusal(ball, kMaxTessellationLevel + 1), "tessellate: level 9 is outside [0, 8]");
  EXPECT_EQ(Refusal(Triangle(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), 0),
            "tessellate: triangle is not a solid");
  EXPECT_EQ(Refusal(UntessellatedBall(), 0), "tessellate: no tessellation for untessellated-ball");
  // Each primitive's own override answers, with the sizes tessellate.h promises per level.
  const Bounds3 clip(Vec3(-2, -2, -2), Vec3(2, 2, 2));
  const auto on = TessellationSide::kOnSurface;
  EXPECT_EQ(Tessellate(ball, 2, on, clip).mesh.triangles.size(), 20u * 16);
  // A cylinder is a cone: n = 8 * 2^L sides, each a side quad and two cap triangles.
  const Cylinder cyl(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.5);
  EXPECT_EQ(Tessellate(cyl, 1, on, clip).mesh.triangles.size(), 4u * 16);
  // A cone with an apex has no cap there, and one side triangle per side.
  EXPECT_EQ(
      Tessellate(Cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.5, 0), 0, on, clip).mesh.triangles.size(),
      2u * 8);
  const Torus torus(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 0.25);
  EXPECT_EQ(Tessellate(torus, 1, on, clip).mesh.triangles.size(), 2u * 16 * 8);
  // Exact leaves do not depend on the level or the side.
  const Box box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Tessellation b0 = Tessellate(box, 0, on, clip);
  const Tessellation b5 = Tessellate(box, 5, TessellationSide::kOuter, clip);
  EXPECT_TRUE(b5.exact);
  EXPECT_EQ(b0.mesh.vertices, b5.mesh.vertices);
  EXPECT_EQ(b0.mesh.triangles, b5.mesh.triangles);
  const Mesh mesh(b0.mesh);
  const Tessellation m = Tessellate(mesh, 3, TessellationSide::kInner, clip);
  EXPECT_TRUE(m.exact);
  EXPECT_EQ(m.deviation, 0);
  EXPECT_EQ(m.mesh.triangles, mesh.polymesh().triangles);
  // A half-space needs a finite clip box.
  EXPECT_THROW(Tessellate(HalfSpace(Vec3(0, 0, 1), 0), 0, on, Bounds3()), std::invalid_argument);
}

}  // namespace
}  // namespace csgrt
