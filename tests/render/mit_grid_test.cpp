// The MIT 6.837 course's grid (render/mit_grid/): insertion per object kind against cells
// worked out by hand, the 3-D DDA against a brute-force walk over every cell, the grid view at
// known pixels, and the command lines: -grid leaves the image as it is, bad values are located.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "csg/read_back.h"
#include "primitives/box.h"
#include "primitives/halfspace.h"
#include "primitives/sphere.h"
#include "primitives/triangle.h"
#include "render/cli/mit6837_args.h"
#include "render/mit_grid/grid.h"
#include "render/mit_grid/grid_view.h"
#include "render/readers/mit6837.h"
#include "render/run_csgrt.h"
#include "render/test_images.h"

namespace csgrt::mitgrid {
namespace {

namespace fs = std::filesystem;
using csgrt::testing::Slurp;
using Cells = std::set<std::tuple<int, int, int>>;

Cells Occupied(const Grid& g) {
  Cells c;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        if (g.Count({i, j, k}) > 0) c.insert({i, j, k});
  return c;
}

Cells Block(int i0, int i1, int j0, int j1, int k0, int k1) {
  Cells c;
  for (int i = i0; i <= i1; ++i)
    for (int j = j0; j <= j1; ++j)
      for (int k = k0; k <= k1; ++k) c.insert({i, j, k});
  return c;
}

// A 4 x 4 x 4 grid of unit cells over [0, 4]^3: cell (i, j, k) is [i, i+1] x [j, j+1] x [k, k+1]
// and its centre (i + 0.5, ...); half its diagonal is sqrt(3) / 2 = 0.866.
Grid UnitGrid() { return Grid(Bounds3(Vec3(0, 0, 0), Vec3(4, 4, 4)), 4, 4, 4); }

TEST(MitGrid, SphereMarksCellsWhoseCentreIsWithinRadiusPlusHalfTheDiagonal) {
  // r = 0.5 at (2, 2, 2): reach 1.366. The centres (1.5 | 2.5)^3 are 0.866 away: in; the next
  // ones out, e.g. (0.5, 1.5, 1.5), are sqrt(2.75) = 1.658 away: out.
  Grid g = UnitGrid();
  EXPECT_EQ(g.InsertSphere(Vec3(2, 2, 2), 0.5), 8u);
  EXPECT_EQ(Occupied(g), Block(1, 2, 1, 2, 1, 2));
  // r = 1 at (0.5, 0.5, 0.5): reach 1.866; (1.5, 1.5, 1.5) is sqrt(3) = 1.732 away: in;
  // (2.5, 0.5, 0.5) is 2 away: out. The cell (0, 0, 0) now holds two spheres.
  EXPECT_EQ(g.InsertSphere(Vec3(0.5, 0.5, 0.5), 1), 8u);
  EXPECT_EQ(g.Count({0, 0, 0}), 1);
  EXPECT_EQ(g.Count({1, 1, 1}), 2);
  EXPECT_EQ(g.OccupiedCells(), 15u);
  EXPECT_EQ(g.Entries(), 16u);
  EXPECT_EQ(g.MaxCount(), 2);
}

TEST(MitGrid, TriangleMarksTheCellsOfItsBoundingBox) {
  Grid g = UnitGrid();
  // Box x [0.5, 2.5], y [0.2, 1.2], z = 0.5: cells i 0..2, j 0..1, k 0.
  EXPECT_EQ(g.InsertTriangle(Vec3(0.5, 0.5, 0.5), Vec3(2.5, 0.2, 0.5), Vec3(0.7, 1.2, 0.5)), 6u);
  EXPECT_EQ(Occupied(g), Block(0, 2, 0, 1, 0, 0));
  // Half-open cells: a box ending exactly on x = 3 reaches cell 3 as well; the box's far faces
  // (x = 4) stay in the last cell; a triangle outside the grid marks nothing.
  Grid h = UnitGrid();
  EXPECT_EQ(h.InsertTriangle(Vec3(2.5, 0.5, 0.5), Vec3(3, 0.5, 0.5), Vec3(3, 0.6, 0.5)), 2u);
  EXPECT_EQ(Occupied(h), Block(2, 3, 0, 0, 0, 0));
  EXPECT_EQ(h.InsertTriangle(Vec3(4, 4, 4), Vec3(4, 3.5, 4), Vec3(3.5, 4, 4)), 1u);
  EXPECT_EQ(h.Count({3, 3, 3}), 1);
  EXPECT_EQ(h.InsertTriangle(Vec3(5, 5, 5), Vec3(6, 5, 5), Vec3(5, 6, 5)), 0u);
}

TEST(MitGrid, SceneWalkUsesEachKindsRule) {
  // A rotated, translated unit box: 45 degrees about z gives half-widths 0.707 in x and y, so
  // x, y in [1.293, 2.707] and z in [1.5, 2.5]: cells 1..2 on every axis.
  auto box = MakePrimitive(std::make_shared<Box>(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)));
  box = Transformed(std::move(box),
                    Transform::Translate(Vec3(2, 2, 2)) * Transform::Rotate(Vec3(0, 0, 1), 45));
  // A scaled sphere is a transformed object: its box rule, not the sphere's. r = 1 scaled by
  // (1, 0.5, 1) at (2, 2, 2): x, z in [1, 3] (cells 1..3: x = 3 starts cell 3), y [1.5, 2.5].
  auto squashed = MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 0), 1));
  squashed = Transformed(std::move(squashed),
                         Transform::Translate(Vec3(2, 2, 2)) * Transform::Scale(Vec3(1, 0.5, 1)));
  // A triangle under a translation: its moved vertices' box. x [0.1, 0.9] + 1, y [0.1, 0.2],
  // z 3.5: cells i 1, j 0, k 3.
  auto tri = MakePrimitive(
      std::make_shared<Triangle>(Vec3(0.1, 0.1, 0.5), Vec3(0.9, 0.1, 0.5), Vec3(0.5, 0.2, 0.5)));
  tri = Transformed(std::move(tri), Transform::Translate(Vec3(1, 0, 3)));
  // A plane is infinite: left out.
  auto plane = MakePrimitive(std::make_shared<HalfSpace>(Vec3(0, 1, 0), 0));
  // Any operator is walked the same way (a difference here).
  const NodePtr root = MakeDifference(Nodes(MakeUnion(Nodes(std::move(box), std::move(plane))),
                                            std::move(squashed), std::move(tri)));

  Grid g = UnitGrid();
  const InsertStats st = InsertScene(*root, g);
  EXPECT_EQ(st.spheres, 0u);
  EXPECT_EQ(st.transformedBoxes, 2u);
  EXPECT_EQ(st.triangles, 1u);
  EXPECT_EQ(st.planesSkipped, 1u);
  EXPECT_EQ(st.cellsMarked, 8u + 18u + 1u);
  Cells expected = Block(1, 2, 1, 2, 1, 2);
  const Cells squashedCells = Block(1, 3, 1, 2, 1, 3);
  expected.insert(squashedCells.begin(), squashedCells.end());
  expected.insert({1, 0, 3});
  EXPECT_EQ(Occupied(g), expected);
  EXPECT_EQ(g.Count({2, 2, 2}), 2);  // the box and the squashed sphere
  EXPECT_EQ(g.Count({3, 1, 1}), 1);

  // The scene's box: the union of the leaves' boxes, the plane left out.
  const Bounds3 b = SceneBounds(*root);
  EXPECT_NEAR(b.lo.x(), 1, 1e-12);
  EXPECT_NEAR(b.lo.y(), 0.1, 1e-12);
  EXPECT_NEAR(b.lo.z(), 1, 1e-12);
  EXPECT_NEAR(b.hi.x(), 3, 1e-12);
  EXPECT_NEAR(b.hi.y(), 2 + std::sqrt(0.5), 1e-12);  // the rotated box's corner
  EXPECT_NEAR(b.hi.z(), 3.5, 1e-12);
}

TEST(MitGrid, BadGridsAreRefused) {
  const Bounds3 box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_THROW(Grid(box, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(Grid(box, 1, -2, 1), std::invalid_argument);
  EXPECT_THROW(Grid(box, 4096, 4096, 2), std::invalid_argument);
  EXPECT_THROW(Grid(Bounds3(), 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Grid(Bounds3::Infinite(), 1, 1, 1), std::invalid_argument);
  int n[3];
  std::string error;
  EXPECT_TRUE(ParseCellCounts("10,1,25", n, &error));
  EXPECT_EQ(n[0] * 100 + n[1] * 10 + n[2], 1035);
  EXPECT_FALSE(ParseCellCounts("10,1", n, &error));
  EXPECT_NE(error.find("three cell counts"), std::string::npos) << error;
  EXPECT_FALSE(ParseCellCounts("10,0,1", n, &error));
  EXPECT_NE(error.find("along y"), std::string::npos) << error;
  EXPECT_FALSE(ParseCellCounts("10,1,2,3", n, &error));
  EXPECT_FALSE(ParseCellCounts("1.5,1,2", n, &error));
  EXPECT_FALSE(ParseCellCounts("-1,1,2", n, &error));
  int one = 0;
  EXPECT_FALSE(ParseCellCount("", &one));
  EXPECT_FALSE(ParseCellCount("+3", &one));
  EXPECT_FALSE(ParseCellCount("99999999999", &one));
}

// Every cell the ray crosses for a positive length, in order: each cell's own slab test.
struct Visit {
  CellIndex cell;
  double t;
};
std::vector<Visit> BruteForce(const Grid& g, const Ray& r, double tmin) {
  std::vector<Visit> v;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const Bounds3 c = g.CellBounds({i, j, k});
        double t0 = tmin, t1 = kInf;
        for (int a = 0; a < 3; ++a) {
          double u = (c.lo[a] - r.o[a]) / r.d[a], w = (c.hi[a] - r.o[a]) / r.d[a];
          if (u > w) std::swap(u, w);
          t0 = std::max(t0, u);
          t1 = std::min(t1, w);
        }
        if (t1 > t0 + 1e-9) v.push_back({{i, j, k}, t0});
      }
  std::sort(v.begin(), v.end(), [](const Visit& a, const Visit& b) { return a.t < b.t; });
  return v;
}

TEST(MitGrid, DdaVisitsTheCellsABruteForceWalkFinds) {
  const Grid g(Bounds3(Vec3(-1, 0, -2), Vec3(2, 3, 1)), 5, 7, 3);
  std::mt19937_64 rng(6837);
  std::uniform_real_distribution<double> u(-4, 5), dir(-1, 1);
  int met = 0, inside = 0;
  for (int n = 0; n < 2000; ++n) {
    const Ray r{Vec3(u(rng), u(rng), u(rng)), Vec3(dir(rng), dir(rng), dir(rng))};
    const double tmin = n % 4 == 0 ? -kInf : 0;  // the orthographic camera's window too
    const std::vector<Visit> expected = BruteForce(g, r, tmin);
    std::vector<Visit> got;
    for (Marcher m(g, r, tmin, kInf); m.Valid(); m.Next()) {
      got.push_back({m.cell(), m.tEnter()});
      // The entered face lies on the cell's side the ray comes from.
      if (m.faceAxis() >= 0) {
        const int a = m.faceAxis();
        const Bounds3 c = g.CellBounds(m.cell());
        const double plane = m.step(a) > 0 ? c.lo[a] : c.hi[a];
        EXPECT_NEAR(r.o[a] + m.tEnter() * r.d[a], plane, 1e-9);
        EXPECT_EQ(m.FaceNormal()[a], -m.step(a));
      }
    }
    ASSERT_EQ(got.size(), expected.size()) << "ray " << n;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].cell, expected[i].cell) << "ray " << n << " cell " << i;
      EXPECT_NEAR(got[i].t, expected[i].t, 1e-9) << "ray " << n << " cell " << i;
    }
    met += !got.empty();
    inside += g.box().Contains(r.o);
  }
  EXPECT_GT(met, 250);  // the rays meet the grid often, from outside and inside
  EXPECT_GT(inside, 30);
}

// An orthographic camera 10 above the origin looking down, 4 units across 40 pixels (0.1 per
// pixel), one light straight down: a face seen from above is lit by ambient 0.2 + 0.5.
const char* kSphereScene = R"(
OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }
Lights { numLights 1 DirectionalLight { direction 0 0 -1 color 0.5 0.5 0.5 } }
Background { color 0.1 0.2 0.3 ambientLight 0.2 0.2 0.2 }
Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }
Group { numObjects 3
  MaterialIndex 0
  Sphere { center 0 0 0 radius 1 }
  Sphere { center 0.5 0 0 radius 0.5 }
  Plane { normal 0 1 0 offset -5 }
}
)";

RenderSettings Settings40(RenderMode mode) {
  RenderSettings s;
  s.width = s.height = 40;
  s.mode = mode;
  s.shadows = false;
  return s;
}

TEST(MitGrid, ViewShowsTheEnteredFaceColouredByCount) {
  const Scene scene = ReadMit6837Scene(kSphereScene, "scene.txt");
  // One cell: the scene's box [-1, 1]^3 (the plane left out), holding both spheres: yellow.
  InsertStats st;
  const Grid one = BuildSceneGrid(scene, 1, 1, 1, &st);
  EXPECT_EQ(st.spheres, 2u);
  EXPECT_EQ(st.planesSkipped, 1u);
  EXPECT_EQ(one.box().lo, Vec3(-1, -1, -1));
  EXPECT_EQ(one.box().hi, Vec3(1, 1, 1));
  GridViewStats vs;
  const Image img = RenderGridView(scene, one, Settings40(RenderMode::kColor), &vs);
  const float* centre = img.At(20, 20);  // sees the cell's top face, z = 1, normal +z
  EXPECT_NEAR(centre[0], 0.7, 1e-6);
  EXPECT_NEAR(centre[1], 0.7, 1e-6);  // yellow: two objects, whatever their material
  EXPECT_NEAR(centre[2], 0.0, 1e-6);
  const float* corner = img.At(3, 3);  // x, y = -1.65, 1.65: outside the box: background
  EXPECT_NEAR(corner[0], 0.1, 1e-6);
  EXPECT_NEAR(corner[1], 0.2, 1e-6);
  EXPECT_NEAR(corner[2], 0.3, 1e-6);
  EXPECT_EQ(vs.primaryRays, 1600u);
  EXPECT_EQ(vs.hits, 20u * 20u);  // pixels 10..29 each way see the box
  EXPECT_EQ(vs.cellsTraversed, 400u);

  // 5 x 5 x 5 cells of 0.4: above (0.95, 0.95) the column's top cell, centre (0.8, 0.8, 0.8),
  // is 1.386 from the big sphere's centre, more than 1 + 0.346: empty; the one below, centre
  // (0.8, 0.8, 0.4), is 1.2 away: occupied, entered through z = 0.6 at t = 9.4. The centre
  // column is occupied from its top cell on: t = 9.
  const Grid five = BuildSceneGrid(scene, 5, 5, 5);
  RenderSettings raw = Settings40(RenderMode::kDistance);
  raw.rawDistance = true;
  const Image t = RenderGridView(scene, five, raw);
  ASSERT_EQ(t.channels, 1);
  EXPECT_NEAR(t.At(20, 20)[0], 9.0, 1e-9);
  EXPECT_NEAR(t.At(29, 10)[0], 9.4, 1e-6);
  EXPECT_TRUE(std::isinf(t.At(3, 3)[0]));
  // The top-right-front cell's neighbour at (0.95, 0.95): one sphere (the big one) -> white.
  const Image c5 = RenderGridView(scene, five, Settings40(RenderMode::kColor));
  EXPECT_NEAR(c5.At(29, 10)[0], 0.7, 1e-6);
  EXPECT_NEAR(c5.At(29, 10)[2], 0.7, 1e-6);
  // Normals: the face's, as |n| in MIT scenes.
  const Image nrm = RenderGridView(scene, five, Settings40(RenderMode::kNormal));
  EXPECT_NEAR(nrm.At(29, 10)[2], 1.0, 1e-12);
  EXPECT_NEAR(nrm.At(29, 10)[0], 0.0, 1e-12);
  EXPECT_THROW(RenderGridView(scene, five, Settings40(RenderMode::kId)), std::invalid_argument);
}

TEST(MitGrid, ShadowRaysMarchThroughTheGrid) {
  // The box is x, y in [-1, 1], z in [-1, 3]; 2 x 2 x 4 cells of 1 (k = 3 is z in [2, 3]). The
  // sphere's reach 1 + 0.866 takes the cells whose centres have z = -0.5, 0.5, 1.5 (k 0..2);
  // the little triangle in the corner at z = 3 takes (0, 0, 3). The light travels (1, 0, -1).
  const char* text = R"(
OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 4 }
Lights { numLights 1 DirectionalLight { direction 1 0 -1 color 0.5 0.5 0.5 } }
Background { color 0 0 0 ambientLight 0.2 0.2 0.2 }
Materials { numMaterials 1 Material { diffuseColor 1 1 1 } }
Group { numObjects 2
  MaterialIndex 0
  Sphere { center 0 0 0 radius 1 }
  Triangle { vertex0 -1 -1 3 vertex1 -0.9 -1 3 vertex2 -1 -0.9 3 }
}
)";
  const Scene s = ReadMit6837Scene(text, "scene.txt");
  const Grid g = BuildSceneGrid(s, 2, 2, 4);
  EXPECT_EQ(Occupied(g), [] {
    Cells c = Block(0, 1, 0, 1, 0, 2);
    c.insert({0, 0, 3});
    return c;
  }());
  RenderSettings on = Settings40(RenderMode::kColor);
  on.shadows = true;
  GridViewStats st;
  const Image img = RenderGridView(s, g, on, &st);
  const double lit = 0.2 + 0.5 * std::sqrt(0.5), dark = 0.2;
  // Above (0.55, -0.55), pixel (25, 25): the sphere's cell (1, 0, 2), its top face z = 2; the
  // shadow ray up towards -x reaches x = 0 at z = 2.55, in the triangle's cell: shadowed.
  EXPECT_NEAR(img.At(25, 25)[0], dark, 1e-6);
  // Above (0.55, 0.55), pixel (25, 14): the same towards (0, 1, 3), which is empty: lit.
  EXPECT_NEAR(img.At(25, 14)[0], lit, 1e-6);
  // Above (-0.55, -0.55), pixel (14, 25): the triangle's cell, its top face on the grid's box:
  // nothing above it, lit; it does not shadow itself.
  EXPECT_NEAR(img.At(14, 25)[0], lit, 1e-6);
  // Without shadows every one of them is lit.
  const Image flat = RenderGridView(s, g, Settings40(RenderMode::kColor));
  EXPECT_NEAR(flat.At(25, 25)[0], lit, 1e-6);
  EXPECT_EQ(st.shadowRays, st.hits);  // one light, every face seen turns towards it
}

// ---------------------------------------------------------------------------------------------
// The command lines.
// ---------------------------------------------------------------------------------------------

const std::string kCsgrt = std::string(CSGRT_BINARY_DIR) + "/csgrt";

struct CmdResult {
  int status = -1;
  std::string err;
};

CmdResult Csgrt(const std::vector<std::string>& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const int status =
      testing::WaitForExit(testing::SpawnCsgrt(args, {.in = "/dev/null", .err = err.string()}));
  return {status, Slurp(err)};
}

TEST(MitGridCommand, GridIsAHintTheImageIsTheSame) {
  const fs::path d = FreshTestDir("mit_grid", "hint");
  const std::string scene =
      std::string(CSGRT_SOURCE_DIR) + "/examples/mit6837/axes_and_spheres.txt";
  auto render = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"-input",
                                     scene,
                                     "-size",
                                     "32",
                                     "32",
                                     "-output",
                                     (d / out).string(),
                                     "-normals",
                                     (d / ("n" + out)).string(),
                                     "-shadows"};
    args.insert(args.end(), extra.begin(), extra.end());
    return Csgrt(args, d);
  };
  const CmdResult plain = render("plain.tga", {});
  ASSERT_EQ(plain.status, 0) << plain.err;
  const CmdResult hinted = render("grid.tga", {"-grid", "7", "3", "5", "-stats"});
  ASSERT_EQ(hinted.status, 0) << hinted.err;
  EXPECT_FALSE(Slurp(d / "plain.tga").empty());
  EXPECT_EQ(Slurp(d / "grid.tga"), Slurp(d / "plain.tga"));
  EXPECT_EQ(Slurp(d / "ngrid.tga"), Slurp(d / "nplain.tga"));
  // -stats reports the grid, and that the BVH did the work.
  EXPECT_NE(hinted.err.find("grid         7 x 3 x 5 = 105 cells"), std::string::npos) << hinted.err;
  EXPECT_NE(hinted.err.find("the grid is a hint"), std::string::npos) << hinted.err;

  // -visualize_grid renders the grid's view: a different image, its counters with -stats.
  const CmdResult vis = render("vis.tga", {"-grid", "7", "3", "5", "-visualize_grid", "-stats"});
  ASSERT_EQ(vis.status, 0) << vis.err;
  EXPECT_NE(Slurp(d / "vis.tga"), Slurp(d / "plain.tga"));
  EXPECT_EQ(Slurp(d / "vis.tga").size(), Slurp(d / "plain.tga").size());
  EXPECT_NE(vis.err.find("grid rays    1024 primary"), std::string::npos) << vis.err;
  EXPECT_NE(vis.err.find("cells traversed"), std::string::npos) << vis.err;
}

// csgrt render's own options on a JSON scene: the same rules as the course's flags.
TEST(MitGridCommand, RenderOptionsOnAJsonScene) {
  const fs::path d = FreshTestDir("mit_grid", "json");
  std::ofstream(d / "s.json") << R"({
  "camera": { "type": "perspective", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0],
              "fov": 40 },
  "image": { "width": 40, "height": 30 },
  "lights": [ { "point": { "position": [3, 3, 3], "intensity": [20, 20, 20] } } ],
  "scene": { "union": [ { "sphere": { "center": [0, 0, 0], "radius": 1 } },
                        { "halfspace": { "normal": [0, 1, 0], "offset": -1 } } ] }
})";
  std::ofstream(d / "plane.json") << R"({
  "image": { "width": 8, "height": 8 },
  "scene": { "halfspace": { "normal": [0, 1, 0], "offset": 0 } }
})";
  const std::string scene = (d / "s.json").string();
  auto render = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", scene, "-o", (d / out).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return Csgrt(args, d);
  };
  ASSERT_EQ(render("base.png", {}).status, 0);
  ASSERT_EQ(render("hint.png", {"--grid", "3,4,5"}).status, 0);
  EXPECT_EQ(Slurp(d / "hint.png"), Slurp(d / "base.png"));
  const CmdResult view = render("view.png", {"--visualize-grid", "3,4,5", "--stats"});
  ASSERT_EQ(view.status, 0) << view.err;
  EXPECT_NE(Slurp(d / "view.png"), Slurp(d / "base.png"));
  EXPECT_NE(view.err.find("1 spheres, 0 triangles, 0 boxes of other objects, 1 planes left out"),
            std::string::npos)
      << view.err;
  // Raw distances: the centre pixel's ray meets the cube of cells around the sphere at z = 1.
  ASSERT_EQ(render("t.exr", {"--visualize-grid", "3,4,5", "--mode", "distance"}).status, 0);
  const Image t = ReadImageOnAThread((d / "t.exr").string());
  ASSERT_EQ(t.channels, 1);
  EXPECT_NEAR(t.At(20, 15)[0], 4.0, 0.15);
  // A scene of nothing but a plane has no box to lay cells over.
  const CmdResult plane = Csgrt({"render", (d / "plane.json").string(), "-o",
                                 (d / "p.png").string(), "--visualize-grid", "2,2,2"},
                                d);
  EXPECT_EQ(plane.status, 2);
  EXPECT_NE(plane.err.find("no finite bounding box"), std::string::npos) << plane.err;
  EXPECT_FALSE(fs::exists(d / "p.png"));
}

TEST(MitGridCommand, BadValuesAreLocated) {
  auto error = [](const std::vector<std::string>& args) -> std::string {
    try {
      TranslateMitCommandLine(args);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const std::vector<std::string> base = {"-input", "s.txt",   "-size", "10",
                                         "10",     "-output", "o.tga"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  // The 10th argument after the program's name is the bad one.
  const std::string zero = error(with({"-grid", "5", "0", "5"}));
  EXPECT_NE(zero.find("argument 10 \"0\": NY"), std::string::npos) << zero;
  const std::string word = error(with({"-grid", "5", "5", "five"}));
  EXPECT_NE(word.find("argument 11 \"five\": NZ"), std::string::npos) << word;
  EXPECT_NE(error(with({"-grid", "5", "5"})).find("-grid needs a value"), std::string::npos);
  EXPECT_NE(error(with({"-visualize_grid"})).find("needs -grid"), std::string::npos);
  // What they become: a hint, or the view.
  const auto hint = TranslateMitCommandLine(with({"-grid", "5", "6", "7"}));
  EXPECT_NE(std::find(hint[0].begin(), hint[0].end(), "--grid=5,6,7"), hint[0].end());
  const auto view = TranslateMitCommandLine(with({"-visualize_grid", "-grid", "5", "6", "7"}));
  EXPECT_NE(std::find(view[0].begin(), view[0].end(), "--visualize-grid=5,6,7"), view[0].end());

  // csgrt render's own options, checked before the scene is read (it does not exist here).
  const fs::path d = FreshTestDir("mit_grid", "bad");
  const CmdResult r1 =
      Csgrt({"render", "missing.json", "-o", (d / "o.png").string(), "--grid", "5,5"}, d);
  EXPECT_EQ(r1.status, 2);
  EXPECT_NE(r1.err.find("--grid 5,5: expected three cell counts"), std::string::npos) << r1.err;
  const CmdResult r2 = Csgrt(
      {"render", "missing.json", "-o", (d / "o.png").string(), "--visualize-grid", "1,0,1"}, d);
  EXPECT_EQ(r2.status, 2);
  EXPECT_NE(r2.err.find("along y"), std::string::npos) << r2.err;
  const CmdResult r3 = Csgrt({"render", "missing.json", "-o", (d / "o.png").string(),
                              "--visualize-grid", "1,1,1", "--mode", "id"},
                             d);
  EXPECT_EQ(r3.status, 2);
  EXPECT_NE(r3.err.find("not id"), std::string::npos) << r3.err;
  const CmdResult r4 = Csgrt({"render", "missing.json", "-o", (d / "o.png").string(), "--grid",
                              "2,2,2", "--visualize-grid", "1,1,1"},
                             d);
  EXPECT_EQ(r4.status, 2);
  EXPECT_NE(r4.err.find("different grids"), std::string::npos) << r4.err;
  EXPECT_FALSE(fs::exists(d / "o.png"));
}

}  // namespace
}  // namespace csgrt::mitgrid
