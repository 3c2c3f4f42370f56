// The CGAL Nef reference: polyhedral scenes (boxes, meshes, half-spaces; transforms; faces
// shared between operands) must agree with csgrt on every ray, exact scenes with the analytic
// spans too, and for curved scenes the error falls with the level as the deviation does.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>

#include "csg/node.h"
#include "csg/reference/check.h"
#include "csg/reference/reference.h"
#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/mesh.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"
#include "tests/reference/check_fixtures.h"

namespace csgrt::reference {
namespace {

using fixtures::Ball;
using fixtures::Box;
using fixtures::Describe;

// Every method against its reference, on a small ray set: exact scenes must agree everywhere.
void ExpectExactAgreement(const Node& root, size_t rays = 300) {
  CheckOptions o;
  o.rays = rays;
  o.levels = {0};
  const CheckReport r = RunCheck(root, o, nullptr);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_TRUE(r.PolyhedralAgrees()) << Describe(r);
  for (const CheckRow& row : r.rows) {
    EXPECT_EQ(row.disagreeingRays, 0u) << row.method << "\n" << Describe(r);
    EXPECT_EQ(row.rays, rays);
  }
}

TEST(NefSolid, PocketSharingTheTopFace) {
  // robustness.md C3: [0,1]^3 - [.25,.75]^2 x [.5,1]; a ray down the pocket enters at z = .5.
  NodePtr root =
      MakeDifference(Nodes(Box({0, 0, 0}, {1, 1, 1}), Box({.25, .25, .5}, {.75, .75, 1})));
  const PolyScene scene =
      Polyhedralize(*root, 0, LeafChoice::kOnSurface, Bounds3({-1, -1, -1}, {2, 2, 2}));
  const NefSolid solid(scene);
  RaySpans s;
  solid.Spans(Ray{{0.5, 0.5, 2}, {0, 0, -1}}, TRange{0, kInf}, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tIn, 1.5);
  EXPECT_EQ(s[0].tOut, 2);
  solid.Spans(Ray{{0.1, 0.5, 2}, {0, 0, -1}}, TRange{0, kInf}, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tIn, 1);
  // In the pocket's wall plane x = .25 the wall is measure zero.
  solid.Spans(Ray{{0.25, 0.5, 2}, {0, 0, -1}}, TRange{0, kInf}, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tIn, 1.5);
}

TEST(NefSolid, TouchingBoxesIntersectToNothing) {
  // C5: without regularization Nef keeps the shared face as a flat set.
  NodePtr root = MakeIntersection(Nodes(Box({0, 0, 0}, {1, 1, 1}), Box({1, 0, 0}, {2, 1, 1})));
  const NefSolid solid(
      Polyhedralize(*root, 0, LeafChoice::kOnSurface, Bounds3({-1, -1, -1}, {3, 2, 2})));
  EXPECT_TRUE(solid.Empty());
}

TEST(Reference, BoxMinusBoxSharingOneTwoThreeFaces) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  ExpectExactAgreement(*MakeDifference(Nodes(Box(lo, hi), Box({.25, .25, .5}, {.75, .75, 1}))));
  ExpectExactAgreement(*MakeDifference(Nodes(Box(lo, hi), Box({.25, .5, .5}, {.75, 1, 1}))));
  ExpectExactAgreement(*MakeDifference(Nodes(Box(lo, hi), Box({.5, .5, .5}, {1, 1, 1}))));
}

TEST(Reference, UnionAndIntersectionSharingFaces) {
  ExpectExactAgreement(*MakeUnion(Nodes(Box({0, 0, 0}, {1, 1, 1}), Box({1, 0, 0}, {2, 1, 1}))));
  // Sharing only an edge: the union is not a manifold.
  ExpectExactAgreement(*MakeUnion(Nodes(Box({0, 0, 0}, {1, 1, 1}), Box({1, 1, 0}, {2, 2, 1}))));
  ExpectExactAgreement(
      *MakeIntersection(Nodes(Box({0, 0, 0}, {1, 1, 1}), Box({.5, 0, 0}, {2, 1, 1}))));
}

TEST(Reference, TransformedBoxesAndMirror) {
  NodePtr a = Transformed(Box({-1, -1, -1}, {1, 1, 1}),
                          Transform::Rotate(Vec3(1, 1, 0), 30) * Transform::Scale({1, 2, 0.5}));
  NodePtr b = Transformed(Box({0, 0, 0}, {1, 1, 1}),
                          Transform::Translate({0.2, -0.3, 0}) * Transform::Scale({-1, 1, 1}));
  NodePtr c = Transformed(Box({-0.5, -0.5, -2}, {0.5, 0.5, 2}), Transform::Rotate({0, 0, 1}, 45));
  ExpectExactAgreement(
      *MakeDifference(Nodes(MakeUnion(Nodes(std::move(a), std::move(b))), std::move(c))));
}

TEST(Reference, HalfSpacesAndMeshes) {
  // An octahedron mesh cut by a slanted half-space, minus a box sharing a face plane z = 0.
  PolyMesh octa;
  octa.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  octa.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  NodePtr mesh = MakePrimitive(std::make_shared<Mesh>(octa));
  NodePtr half = MakePrimitive(std::make_shared<HalfSpace>(Vec3(1, 1, 1), 0.5));
  ExpectExactAgreement(*MakeDifference(Nodes(
      MakeIntersection(Nodes(std::move(mesh), std::move(half))), Box({-2, -2, -2}, {0, 2, 0}))));
  // An unbounded union: the window comes from the bounded leaves.
  ExpectExactAgreement(
      *MakeUnion(Nodes(Transformed(MakePrimitive(std::make_shared<HalfSpace>(Vec3(0, 0, 1), 0)),
                                   Transform::Rotate({1, 0, 0}, 20)),
                       Box({-1, -1, -1}, {1, 1, 1}))));
}

TEST(Reference, CurvedErrorFallsWithTheDeviation) {
  // (cube n sphere) - cylinder - torus: every curved kind, as minuend and as subtrahend.
  NodePtr root = MakeDifference(
      Nodes(MakeIntersection(Nodes(Box({-1, -1, -1}, {1, 1, 1}), Ball({0, 0, 0}, 1.35))),
            MakePrimitive(std::make_shared<Cylinder>(Vec3(0, 0, -2), Vec3(0, 0, 2), 0.5)),
            MakePrimitive(std::make_shared<Torus>(Vec3(0, 0, 0), Vec3(1, 0, 0), 0.9, 0.2))));
  CheckOptions o;
  o.rays = 300;
  o.levels = {1, 2, 3};
  const CheckReport r = RunCheck(*root, o, nullptr);
  EXPECT_TRUE(r.PolyhedralAgrees()) << Describe(r);
  std::vector<const CheckRow*> nef;
  for (const CheckRow& row : r.rows) {
    EXPECT_EQ(row.disagreeingRays, 0u) << row.method << " " << row.level << "\n" << Describe(r);
    if (row.method == "nef") nef.push_back(&row);
  }
  ASSERT_EQ(nef.size(), 3u);
  for (size_t i = 0; i + 1 < nef.size(); ++i) {
    // The symmetric difference is the sliver between mesh and surface: proportional to h.
    const double predicted = nef[i]->deviation / nef[i + 1]->deviation;
    const double measured = nef[i]->meanSymdiff / nef[i + 1]->meanSymdiff;
    EXPECT_GT(measured, predicted / 2) << Describe(r);
    EXPECT_LT(measured, predicted * 2) << Describe(r);
    EXPECT_GT(predicted, 3);
  }
  // And it is of the size of h (per crossing, about h over the mean |cos|).
  for (const CheckRow* row : nef) EXPECT_LT(row->meanSymdiff, 20 * row->deviation);
}

}  // namespace
}  // namespace csgrt::reference
