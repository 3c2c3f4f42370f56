// Regressions of `csgrt check`:
//  - solids resting on a face at one vertex or along one edge (all_primitives.json: the level-1
//    icosphere's lowest vertex on the floor) give Nef facets with a degenerate cycle inside,
//    where CGAL's polygon-soup triangulation crashed (segfault from level 1 up);
//  - a box minus hundreds of spheres (cube_minus_spheres.json) took ~10 minutes per level with
//    one-by-one unions, and the default levels now leave out levels too large for Nef.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "csg/node.h"
#include "csg/reference/check.h"
#include "csg/reference/reference.h"
#include "primitives/box.h"
#include "primitives/mesh.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"
#include "primitives/triangle.h"
#include "tests/reference/check_fixtures.h"

namespace csgrt::reference {
namespace {

using fixtures::Ball;
using fixtures::Box;
using fixtures::Describe;

void ExpectPolyhedralAgrees(const Node& root, std::vector<int> levels, size_t rays = 200) {
  CheckOptions o;
  o.rays = rays;
  o.levels = std::move(levels);
  o.levelsGiven = true;
  const CheckReport r = RunCheck(root, o, nullptr);
  EXPECT_TRUE(r.PolyhedralAgrees()) << Describe(r);
  EXPECT_EQ(r.rows.size(), 1 + 2 * o.levels.size());
}

TEST(CheckRegression, SphereRestingOnAFaceAtOneVertex) {
  // all_primitives.json's red sphere on the floor: from level 1 the icosphere has a vertex at
  // exactly (0, -R, 0) from its centre, so it touches the floor's top face at one point.
  NodePtr root = MakeUnion(Nodes(Box({-2, -0.2, -2}, {2, 0, 2}), Ball({0, 0.7, 0}, 0.7)));
  ExpectPolyhedralAgrees(*root, {1, 2});

  // Straight down through the touching point: one span from the sphere's top vertex to the
  // floor's bottom, the touching point being inside on both sides.
  const PolyScene scene =
      Polyhedralize(*root, 1, LeafChoice::kOnSurface, Bounds3({-3, -1, -3}, {3, 2, 3}));
  const NefSolid solid(scene);
  RaySpans s;
  solid.Spans(Ray{{0, 2, 0}, {0, -1, 0}}, TRange{0, kInf}, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tIn, 2 - 1.4);
  EXPECT_EQ(s[0].tOut, 2.2);
}

TEST(CheckRegression, PrismRestingOnAFaceAlongOneEdge) {
  // A triangular prism along x whose bottom edge y = z = 0 lies inside the floor's top face.
  PolyMesh prism;
  prism.vertices = {{-1, 0, 0}, {1, 0, 0}, {-1, 1, 1}, {1, 1, 1}, {-1, 1, -1}, {1, 1, -1}};
  prism.triangles = {{0, 1, 3}, {0, 3, 2}, {0, 5, 1}, {0, 4, 5},
                     {2, 3, 5}, {2, 5, 4}, {1, 5, 3}, {0, 2, 4}};
  NodePtr root = MakeUnion(
      Nodes(Box({-2, -0.5, -2}, {2, 0, 2}), MakePrimitive(std::make_shared<Mesh>(prism))));
  ExpectPolyhedralAgrees(*root, {0});
  // And cut by a box, so the touching edge ends in the middle of a face with a hole.
  NodePtr cut = MakeDifference(Nodes(std::move(root), Box({0.5, -0.25, -0.25}, {3, 0.5, 0.25})));
  ExpectPolyhedralAgrees(*cut, {0});
}

// A box minus n seeded spheres scattered over its faces (like gen_cube_minus_spheres.py).
NodePtr CubeMinusSpheres(int n, bool oneUnion) {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> u(-1, 1), r(0.05, 0.2);
  std::vector<NodePtr> spheres;
  for (int i = 0; i < n; ++i) {
    Vec3 c(u(rng), u(rng), u(rng));
    c[int(rng() % 3)] = (rng() % 2 ? 1.0 : -1.0) * (1 + 0.1 * u(rng));
    spheres.push_back(Ball(c, r(rng)));
  }
  std::vector<NodePtr> children;
  children.push_back(Box({-1, -1, -1}, {1, 1, 1}));
  if (oneUnion)
    children.push_back(MakeUnion(std::move(spheres)));
  else
    for (NodePtr& s : spheres) children.push_back(std::move(s));
  return MakeDifference(std::move(children));
}

TEST(CheckRegression, BoxMinusManySpheres) {
  // The subtrahends are united pairwise first: as one union child and as many direct children.
  ExpectPolyhedralAgrees(*CubeMinusSpheres(40, true), {0, 1});
  ExpectPolyhedralAgrees(*CubeMinusSpheres(40, false), {0});
}

TEST(CheckRegression, DefaultLevelsLeaveOutLevelsTooLargeForNef) {
  NodePtr root = CubeMinusSpheres(10, true);  // 12 + 10 * 20 * 4^level leaf triangles
  CheckOptions o;
  o.rays = 50;
  o.levels = {0, 1, 2};
  o.defaultLevelFacetBudget = 1000;  // level 0: 212, 1: 812, 2: 3212
  o.levelsGiven = false;
  CheckReport r = RunCheck(*root, o, nullptr);
  ASSERT_EQ(r.rows.size(), 5u) << Describe(r);
  EXPECT_EQ(r.rows.back().level, 1);
  EXPECT_EQ(r.rows.front().comparedWith, "bracket-L1");  // the bracket at the finest level run
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("level(s) 2 skipped"), std::string::npos) << r.notes[0];
  EXPECT_NE(Describe(r).find("note: default level(s) 2 skipped"), std::string::npos);
  EXPECT_TRUE(r.PolyhedralAgrees()) << Describe(r);

  // Levels asked for are all run, whatever their size; the first level always is.
  o.levelsGiven = true;
  r = RunCheck(*root, o, nullptr);
  EXPECT_EQ(r.rows.size(), 7u);
  EXPECT_TRUE(r.notes.empty());
  o.levelsGiven = false;
  o.defaultLevelFacetBudget = 10;
  r = RunCheck(*root, o, nullptr);
  EXPECT_EQ(r.rows.size(), 3u);
}

// Found by `csgrt check examples/torus.json` (exit 1; a csgrt bug, not the reference's): the
// ray crosses the level-0 torus mesh within rounding of edge (13, 14), the watertight test gives
// that crossing to triangle (9, 13, 14), nearly parallel to the ray, whose plane puts it at
// t = 6.148 instead of 6.334 (the exact crossing, of triangle (13, 18, 14)); Mesh::Spans then
// merged it with the exit at 6.387 (the 1/cos tolerance of that triangle) into a graze, and the
// span was lost. primitives/mesh.cpp now gives a crossing within rounding of an edge, which the
// exact ray passes on the other side, to the neighbour there (tests/primitives/mesh_edge_test.cpp).
TEST(CheckRegression, MeshCrossingNearAnEdgeOfANearlyParallelTriangle) {
  NodePtr root = MakePrimitive(std::make_shared<Torus>(Vec3(0, 0, 0), Vec3(0, 1, 0), 1.2, 0.35));
  const PolyScene scene =
      Polyhedralize(*root, 0, LeafChoice::kOnSurface, Bounds3({-2, -1, -2}, {2, 1, 2}));
  const Ray r{{1.5729648685012589, 3.74172531062933, -5.2432686922989626},
              {-0.3448696938769984, -0.58844705777219508, 0.73129676222750528}};
  RaySpans nef, mesh;
  NefSolid(scene).Spans(r, TRange{0, kInf}, nef);
  ASSERT_EQ(nef.size(), 1u);
  SpanList spans;
  scene.leaves[0].mesh->Spans(r, TRange{0, kInf}, 0, spans);
  for (const Span& x : spans) mesh.push_back(RaySpan{x.in.t, x.out.t});
  // The rounding bound of RunCheck (check.h) for this window: |centre| = 0, radius <= 3.
  const double delta = 64 * kMachineEpsilon * 9;
  EXPECT_FALSE(Compare(mesh, nef, r, delta).disagree)
      << "mesh: " << mesh.size() << " spans, nef [" << nef[0].tIn << ", " << nef[0].tOut << "]";
}

TEST(CheckRegression, OnlySurfacesAreNotRepresentable) {
  NodePtr root = MakeUnion(Nodes(
      MakePrimitive(std::make_shared<Triangle>(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)))));
  CheckOptions o;
  o.rays = 10;
  EXPECT_THROW(RunCheck(*root, o, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace csgrt::reference
