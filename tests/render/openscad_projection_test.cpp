// projection()'s outline of a mesh in the faceted mode (render/readers/shapes2d/projection.h):
// united from the triangles that face up on OpenSCAD's grid, which must be the region openscad
// gets from all of them, and openscad's own result for a model like its GEB example.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "csg/node.h"
#include "csg/tree.h"
#include "primitives/mesh.h"
#include "primitives/test_meshes.h"
#include "render/openscad_test_helpers.h"
#include "render/readers/mesh_io.h"
#include "render/readers/openscad_facets.h"
#include "render/readers/openscad_scad.h"
#include "render/readers/scene_load.h"
#include "render/readers/shapes2d/polygons.h"
#include "render/readers/shapes2d/projection.h"
#include "render/with_openscad.h"

namespace csgrt {
namespace {

// A ten-pointed star with a square hole, extruded with a twist (its walls are not planar) and
// tilted: closed, outward, not convex; its top, bottom and walls overlap in the shadow.
PolyMesh TiltedTwistedStar() {
  std::vector<Vec2> star;
  for (int i = 0; i < 20; ++i) {
    const double r = i % 2 ? 1.5 : 4, a = M_PI * i / 10;
    star.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  const std::vector<Vec2> hole = {{-0.5, -0.5}, {-0.5, 0.5}, {0.5, 0.5}, {0.5, -0.5}};
  const Polygons2 profile = SanitizePaths({star, hole}, FillRule::kEvenOdd);
  OpenScadResolution res;
  res.fn = 8;
  PolyMesh m = OpenScadLinearExtrudeMesh(profile, 3, true, 0, 40, Vec2(1, 1), res);
  const Mat3 tilt = Eigen::AngleAxisd(0.7, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
  for (Vec3& v : m.vertices) v = tilt * v;
  return m;
}

// What openscad computes (and this file's code did before): every triangle turned
// counter-clockwise, all united at once.
Polygons2 ShadowOfAllTriangles(const PolyMesh& m) {
  Paths2 triangles;
  for (const auto& t : m.triangles) {
    std::vector<Vec2> p;
    for (uint32_t i : t) p.push_back(m.vertices[i].head<2>());
    const double area =
        (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (area == 0) continue;
    if (area < 0) std::swap(p[1], p[2]);
    triangles.push_back(std::move(p));
  }
  return SanitizePaths(triangles, FillRule::kNonZero);
}

double Area(const Polygons2& p) {
  double a = 0;  // outlines counter-clockwise, holes clockwise
  for (const auto& path : p.paths)
    for (size_t i = 0, n = path.size(); i < n; ++i)
      a += 0.5 * (path[i].x() * path[(i + 1) % n].y() - path[(i + 1) % n].x() * path[i].y());
  return a;
}

TEST(OpenScadProjection, ShadowFromTheUpFacingTrianglesIsThatOfAllTriangles) {
  const PolyMesh m = TiltedTwistedStar();
  ASSERT_TRUE(testing::ClosedAndOriented(m));
  const Shape2Ptr ours = ProjectionOutline(*MakePrimitive(std::make_shared<Mesh>(m)), true);
  ASSERT_TRUE(ours);
  ASSERT_EQ(ours->kind, Shape2::kPolygon);
  const Polygons2 front{ours->paths}, all = ShadowOfAllTriangles(m);
  // The same region: nothing of either outside the other, and the same area.
  EXPECT_TRUE(CombinePolygons(PolygonOp::kDifference, {front, all}).paths.empty());
  EXPECT_TRUE(CombinePolygons(PolygonOp::kDifference, {all, front}).paths.empty());
  EXPECT_GT(Area(all), 20);  // the star's shadow, not a sliver
  EXPECT_NEAR(Area(front), Area(all), 1e-9 * Area(all));
}

// openscad's STL of a projection of an intersection of text extrusions (its GEB example, two
// letters), tilted: the faceted outline evaluates the intersection with CGAL and unites its
// triangles' shadows. Both sides clean their outlines (vertices within 0.001 of their
// neighbours' chord dropped), and which vertices go depends on each side's triangles, so the
// outlines may differ by up to that much: membership of the extruded outline is compared on a
// grid at mid-height, except within twice the cleaning distance of the STL's boundary.
class OpenScadProjectionFaceted : public WithOpenScad {};

TEST_F(OpenScadProjectionFaceted, OutlineOfAnIntersectionOfTextExtrusions) {
  const std::string letter = "size = 6, halign = \"center\", valign = \"center\")";
  std::ofstream(Path("m.scad"))
      << "linear_extrude(1) projection() rotate([20, 0, 0]) intersection() {\n"
      << "  linear_extrude(height = 8, center = true) offset(0.3) text(\"B\", " << letter << ";\n"
      << "  rotate([90, 0, 0]) linear_extrude(height = 8, center = true) text(\"E\", " << letter
      << ";\n}\n";
  ASSERT_TRUE(RunOpenScad("-o " + Path("m.stl") + " " + Path("m.scad")));
  const Mesh stl(LoadMesh(Path("m.stl")));
  const CsgTree ours =
      CompileSceneTree(LoadOpenScadScadFile(Path("m.scad"), OpenScadFacets::kOpenScad));
  const Bounds3 b = stl.Bounds();
  constexpr int kGrid = 200;
  constexpr double kBand = 0.002;
  int compared = 0, inside = 0;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const Vec3 p(b.lo.x() + (b.hi.x() - b.lo.x()) * (i + 0.5) / kGrid,
                   b.lo.y() + (b.hi.y() - b.lo.y()) * (j + 0.5) / kGrid, 0.5);
      const bool want = stl.Contains(p);
      bool nearBoundary = false;
      for (const Vec3& d :
           {Vec3(kBand, 0, 0), Vec3(-kBand, 0, 0), Vec3(0, kBand, 0), Vec3(0, -kBand, 0)})
        nearBoundary |= stl.Contains(p + d) != want;
      if (nearBoundary) continue;
      ++compared;
      inside += want;
      EXPECT_EQ(ours.Contains(p), want) << ToString(p);
    }
  EXPECT_GT(compared, kGrid * kGrid * 9 / 10);
  EXPECT_GT(inside, compared / 5);  // the letters' shadow covers much of its box
}

}  // namespace
}  // namespace csgrt
