// OpenSCAD's 2-D geometry through Clipper and its extrusion meshes: each against numbers derived
// here independently (areas, volumes, vertex counts) and against what Debian's openscad itself
// exports from the same model (skipped when openscad is not on the PATH). openscad's STL and SVG
// carry 6 significant digits, so its output is compared as text at that precision: the same
// vertex set, and for the extrusions' walls the same triangles (the diagonal of every quad).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "primitives/mesh.h"
#include "render/random_regions.h"
#include "render/readers/shapes2d/polygons.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using testing::RandomTouchingRegion;
using testing::SquareRegion;

// ---- Helpers ----------------------------------------------------------------------------------

double Area(const Polygons2& p) {
  double a = 0;
  for (const auto& path : p.paths)
    for (size_t i = 0, n = path.size(); i < n; ++i)
      a += 0.5 * (path[i].x() * path[(i + 1) % n].y() - path[(i + 1) % n].x() * path[i].y());
  return a;
}

double SignedAreaOf(const std::vector<Vec2>& path) {
  double a = 0;
  for (size_t i = 0, n = path.size(); i < n; ++i)
    a += 0.5 * (path[i].x() * path[(i + 1) % n].y() - path[(i + 1) % n].x() * path[i].y());
  return a;
}

size_t VertexCount(const Polygons2& p) {
  size_t n = 0;
  for (const auto& path : p.paths) n += path.size();
  return n;
}

double Volume(const PolyMesh& m) {
  double v6 = 0;
  for (const auto& t : m.triangles)
    v6 += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v6 / 6;
}

std::vector<Vec2> Square(double x0, double y0, double s) {
  return {{x0, y0}, {x0 + s, y0}, {x0 + s, y0 + s}, {x0, y0 + s}};
}

// A number as openscad 2021 prints it in STL/SVG (a C++ stream's default: 6 significant digits),
// with -0 written as 0 (the sign of a zero is not geometry).
std::string Fmt(double v) {
  std::ostringstream s;
  s << v;
  std::string r = s.str();
  return r == "-0" ? "0" : r;
}
// openscad's STL export rounds to float before printing (a value of -4.5085952 prints as
// -4.50859).
std::string FmtF(double v) { return Fmt(static_cast<float>(v)); }
std::string Key(const Vec3& v) { return FmtF(v.x()) + " " + FmtF(v.y()) + " " + FmtF(v.z()); }
std::string Key2(const Vec2& v) { return Fmt(v.x()) + " " + Fmt(v.y()); }

bool HaveOpenScad() { return std::system("command -v openscad > /dev/null 2>&1") == 0; }

class OpenScadRun {
 public:
  OpenScadRun() {
    dir_ = fs::temp_directory_path() / ("csgrt_polygons_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  ~OpenScadRun() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // Runs openscad on `scad` and returns the exported file's text ("" when it fails).
  std::string Export(const std::string& scad, const std::string& ext) {
    const fs::path in = dir_ / "m.scad", out = dir_ / ("m." + ext);
    std::ofstream(in) << scad;
    fs::remove(out);
    const std::string cmd =
        "openscad -o '" + out.string() + "' '" + in.string() + "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) return "";
    std::ifstream f(out);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }

 private:
  fs::path dir_;
};

using Tri = std::array<std::string, 3>;

// A triangle up to the rotation of its vertices (orientation kept).
Tri Canonical(Tri t) {
  while (!(t[0] <= t[1] && t[0] <= t[2])) std::rotate(t.begin(), t.begin() + 1, t.end());
  return t;
}

std::vector<Tri> StlTriangles(const std::string& stl) {
  std::vector<Tri> tris;
  std::istringstream in(stl);
  std::string word;
  std::vector<std::string> cur;
  while (in >> word) {
    if (word != "vertex") continue;
    double x, y, z;
    in >> x >> y >> z;
    cur.push_back(Key(Vec3(x, y, z)));
    if (cur.size() == 3) {
      tris.push_back({cur[0], cur[1], cur[2]});
      cur.clear();
    }
  }
  return tris;
}

// What openscad writes of a mesh: the triangles whose three vertices print differently.
std::vector<Tri> MeshTriangles(const PolyMesh& m) {
  std::vector<Tri> tris;
  for (const auto& t : m.triangles) {
    Tri s{Key(m.vertices[t[0]]), Key(m.vertices[t[1]]), Key(m.vertices[t[2]])};
    if (s[0] != s[1] && s[1] != s[2] && s[0] != s[2]) tris.push_back(s);
  }
  return tris;
}

double StlVolume(const std::string& stl) {
  std::istringstream in(stl);
  std::string word;
  std::vector<Vec3> cur;
  double v6 = 0;
  while (in >> word) {
    if (word != "vertex") continue;
    double x, y, z;
    in >> x >> y >> z;
    cur.emplace_back(x, y, z);
    if (cur.size() == 3) {
      v6 += cur[0].dot(cur[1].cross(cur[2]));
      cur.clear();
    }
  }
  return v6 / 6;
}

// The mesh is closed, outward and not degenerate as a solid.
void ExpectSolid(const PolyMesh& m) {
  ASSERT_FALSE(m.triangles.empty());
  EXPECT_GT(Volume(m), 0);
  try {
    Mesh mesh(m);
    EXPECT_FALSE(mesh.Reoriented());
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a closed mesh: " << e.what();
  }
}

// Compares a mesh with openscad's STL of `scad`: the same vertex set, the same triangles
// except those lying in a cap (`isCap` on a triangle's three vertices; openscad's caps come
// from libtess2, csgrt's from its own ear clipping: both are triangulations of the same planar
// face), and the same volume at the STL's precision.
void CompareWithOpenScad(const PolyMesh& m, const std::string& scad,
                         bool (*isCap)(const Vec3&, const Vec3&, const Vec3&)) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  OpenScadRun run;
  const std::string stl = run.Export(scad, "stl");
  ASSERT_FALSE(stl.empty()) << scad;
  const auto theirs = StlTriangles(stl);
  std::set<std::string> theirVerts, ourVerts;
  for (const auto& t : theirs)
    for (const auto& v : t) theirVerts.insert(v);
  for (const auto& v : m.vertices) ourVerts.insert(Key(v));
  EXPECT_EQ(ourVerts, theirVerts) << scad;

  auto parse = [](const std::string& k) {
    std::istringstream s(k);
    double x, y, z;
    s >> x >> y >> z;
    return Vec3(x, y, z);
  };
  std::multiset<Tri> ourWalls, theirWalls;
  for (const auto& t : MeshTriangles(m))
    if (!isCap(parse(t[0]), parse(t[1]), parse(t[2]))) ourWalls.insert(Canonical(t));
  for (const auto& t : theirs)
    if (!isCap(parse(t[0]), parse(t[1]), parse(t[2]))) theirWalls.insert(Canonical(t));
  EXPECT_EQ(ourWalls.size(), theirWalls.size()) << scad;
  size_t missing = 0;
  for (const auto& t : theirWalls)
    if (!ourWalls.count(t)) ++missing;
  EXPECT_EQ(missing, 0u) << scad;
  const double vt = StlVolume(stl), vo = Volume(m);
  EXPECT_NEAR(vo, vt, 1e-4 * std::abs(vt)) << scad;
}

bool FlatInZ(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.z() == b.z() && b.z() == c.z();
}

// A triangle in a plane through the z axis (a rotate_extrude end cap).
bool InAxialPlane(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  return std::abs(n.z()) < 1e-6 * n.norm() && std::abs(n.dot(a)) < 1e-4 * n.norm();
}

// The outlines of openscad's SVG export of a 2-D model (y flipped back).
std::vector<std::vector<Vec2>> SvgPaths(const std::string& svg) {
  std::vector<std::vector<Vec2>> paths;
  const size_t d = svg.find("d=\"");
  if (d == std::string::npos) return paths;
  std::istringstream in(svg.substr(d + 3, svg.find('"', d + 3) - d - 3));
  std::string tok;
  while (in >> tok) {
    if (tok == "M") {
      paths.emplace_back();
      continue;
    }
    if (tok == "L" || tok == "z") continue;
    const size_t comma = tok.find(',');
    paths.back().emplace_back(std::stod(tok.substr(0, comma)), -std::stod(tok.substr(comma + 1)));
  }
  return paths;
}

// A 2-D result against openscad's SVG of `scad`: the same points and the same area.
void Compare2D(const Polygons2& p, const std::string& scad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  OpenScadRun run;
  const std::string svg = run.Export(scad, "svg");
  ASSERT_FALSE(svg.empty()) << scad;
  const auto theirs = SvgPaths(svg);
  std::multiset<std::string> a, b;
  double theirArea = 0;
  for (const auto& path : theirs) {
    theirArea += SignedAreaOf(path);
    for (const Vec2& v : path) b.insert(Key2(v));
  }
  for (const auto& path : p.paths)
    for (const Vec2& v : path) a.insert(Key2(v));
  EXPECT_EQ(a, b) << scad;
  // openscad's SVG writes every outline in one orientation; compare magnitudes per path.
  double ours = 0, theirsAbs = 0;
  for (const auto& path : p.paths) ours += SignedAreaOf(path);
  for (const auto& path : theirs) theirsAbs += std::abs(SignedAreaOf(path));
  (void)theirArea;
  (void)theirsAbs;
  EXPECT_NEAR(std::abs(ours), std::abs(Area(Polygons2{theirs})), 1e-4 * std::abs(ours) + 1e-9)
      << scad;
}

const OpenScadResolution kDefault{};

// ---- Polygon sets -----------------------------------------------------------------------------

TEST(Polygons, SanitizeQuantizesToOpenScadsGrid) {
  // 2^16 per unit, truncated toward zero (measured against openscad's output).
  const Polygons2 p = SanitizePaths({{{0, 0}, {1 + 1.4 / 65536, 0}, {0, 1}}}, FillRule::kEvenOdd);
  ASSERT_EQ(p.paths.size(), 1u);
  std::set<double> xs;
  for (const Vec2& v : p.paths[0]) xs.insert(v.x());
  EXPECT_TRUE(xs.count(1 + 1.0 / 65536)) << ::testing::PrintToString(p.paths[0]);
  const Polygons2 n = SanitizePaths({{{0, 0}, {-1 - 1.4 / 65536, 0}, {0, 1}}}, FillRule::kEvenOdd);
  ASSERT_EQ(n.paths.size(), 1u);
  xs.clear();
  for (const Vec2& v : n.paths[0]) xs.insert(v.x());
  EXPECT_TRUE(xs.count(-1 - 1.0 / 65536));
  EXPECT_THROW(SanitizePaths({{{0, 0}, {1e300, 0}, {0, 1}}}, FillRule::kEvenOdd),
               std::invalid_argument);
  EXPECT_THROW(SanitizePaths({{{0, 0}, {NAN, 0}, {0, 1}}}, FillRule::kEvenOdd),
               std::invalid_argument);
}

TEST(Polygons, OutlinesCounterClockwiseHolesClockwise) {
  // Given clockwise, with a counter-clockwise hole: the set turns both round.
  std::vector<Vec2> outer = Square(0, 0, 10), hole = Square(2, 2, 3);
  std::reverse(outer.begin(), outer.end());
  const Polygons2 p = SanitizePaths({outer, hole}, FillRule::kEvenOdd);
  ASSERT_EQ(p.paths.size(), 2u);
  int pos = 0, neg = 0;
  for (const auto& path : p.paths) (SignedAreaOf(path) > 0 ? pos : neg)++;
  EXPECT_EQ(pos, 1);
  EXPECT_EQ(neg, 1);
  EXPECT_DOUBLE_EQ(Area(p), 91);
  const Bounds2 b = p.Bounds();
  EXPECT_EQ(b.lo, Vec2(0, 0));
  EXPECT_EQ(b.hi, Vec2(10, 10));
}

TEST(Polygons, FillRulesOnOverlappingAndSelfIntersectingPaths) {
  // Two overlapping unit... squares of side 2 sharing a 1x1 corner, same orientation.
  const Paths2 two = {Square(0, 0, 2), Square(1, 1, 2)};
  EXPECT_DOUBLE_EQ(Area(SanitizePaths(two, FillRule::kEvenOdd)), 8 - 2);
  EXPECT_DOUBLE_EQ(Area(SanitizePaths(two, FillRule::kNonZero)), 8 - 1);
  EXPECT_DOUBLE_EQ(Area(SanitizePaths(two, FillRule::kPositive)), 8 - 1);
  std::vector<Vec2> cw = Square(1, 1, 2);
  std::reverse(cw.begin(), cw.end());
  EXPECT_DOUBLE_EQ(Area(SanitizePaths({Square(0, 0, 2), cw}, FillRule::kPositive)), 3);
  // A bow tie: two triangles of area 1 meeting at (1, 1).
  const Polygons2 bow = SanitizePaths({{{0, 0}, {2, 2}, {2, 0}, {0, 2}}}, FillRule::kEvenOdd);
  EXPECT_EQ(bow.paths.size(), 2u);
  EXPECT_DOUBLE_EQ(Area(bow), 2);
  Compare2D(bow, "polygon([[0,0],[2,2],[2,0],[0,2]]);");
}

TEST(Polygons, BooleansAsOpenScad) {
  const Polygons2 a = SquareRegion(0, 0, 10), b = SquareRegion(2, 2, 3), c = SquareRegion(8, 8, 4);
  const Polygons2 d = CombinePolygons(PolygonOp::kDifference, {a, b});
  EXPECT_DOUBLE_EQ(Area(d), 91);
  EXPECT_EQ(VertexCount(d), 8u);
  Compare2D(d, "difference() { square(10); translate([2,2]) square(3); }");
  const Polygons2 u = CombinePolygons(PolygonOp::kUnion, {a, c});
  EXPECT_DOUBLE_EQ(Area(u), 100 + 16 - 4);
  Compare2D(u, "union() { square(10); translate([8,8]) square(4); }");
  const Polygons2 i = CombinePolygons(PolygonOp::kIntersection, {a, c, SquareRegion(9, 0, 10)});
  EXPECT_DOUBLE_EQ(Area(i), 1 * 2);
  // Empty operands: the set algebra (intersection with nothing is nothing).
  EXPECT_TRUE(CombinePolygons(PolygonOp::kIntersection, {a, Polygons2{}}).paths.empty());
  EXPECT_TRUE(CombinePolygons(PolygonOp::kDifference, {Polygons2{}, a}).paths.empty());
  EXPECT_DOUBLE_EQ(Area(CombinePolygons(PolygonOp::kUnion, {a, Polygons2{}})), 100);
  EXPECT_TRUE(CombinePolygons(PolygonOp::kUnion, {}).paths.empty());
  EXPECT_TRUE(CombinePolygons(PolygonOp::kDifference, {a, a}).paths.empty());
}

TEST(Polygons, OffsetRoundMiterChamfer) {
  const Polygons2 s = SquareRegion(0, 0, 4);
  OpenScadResolution fn8;
  fn8.fn = 8;
  // 8 steps per turn: two 45-degree steps per corner, so each corner adds two triangles of
  // area sin(45)/2.
  const Polygons2 r = OffsetPolygons(s, OffsetJoin::kRound, 1, fn8);
  EXPECT_EQ(VertexCount(r), 12u);
  EXPECT_NEAR(Area(r), 16 + 16 + 4 * std::sin(M_PI / 4), 1e-3);
  Compare2D(r, "offset(r=1, $fn=8) square(4);");
  const Polygons2 m = OffsetPolygons(s, OffsetJoin::kMiter, 1, kDefault);
  EXPECT_EQ(VertexCount(m), 4u);
  EXPECT_DOUBLE_EQ(Area(m), 36);
  Compare2D(m, "offset(delta=1) square(4);");
  // Squared corners cut at distance 1 from the corner along its bisector.
  const Polygons2 c = OffsetPolygons(s, OffsetJoin::kChamfer, 1, kDefault);
  EXPECT_EQ(VertexCount(c), 8u);
  EXPECT_NEAR(Area(c), 36 - 4 * (std::sqrt(2.0) - 1) * (std::sqrt(2.0) - 1), 1e-3);
  Compare2D(c, "offset(delta=1, chamfer=true) square(4);");
  // Shrinking: a 4x4 square by 1 is 2x2.
  EXPECT_NEAR(Area(OffsetPolygons(s, OffsetJoin::kRound, -1, kDefault)), 4, 1e-9);
  EXPECT_TRUE(OffsetPolygons(s, OffsetJoin::kMiter, -2.5, kDefault).paths.empty());
  // A sharp corner keeps its miter (OpenSCAD's miter limit is huge).
  const Polygons2 sharp = SanitizePaths({{{0, 0}, {10, 0}, {0, 1}}}, FillRule::kEvenOdd);
  const Polygons2 sm = OffsetPolygons(sharp, OffsetJoin::kMiter, 0.5, kDefault);
  EXPECT_EQ(VertexCount(sm), 3u);
  Compare2D(sm, "offset(delta=0.5) polygon([[0,0],[10,0],[0,1]]);");
  // Default resolution on r = 3: 10 fragments; an override by deviation gives a finer arc.
  const Polygons2 d = OffsetPolygons(s, OffsetJoin::kRound, 3, kDefault);
  Compare2D(d, "offset(r=3) square(4);");
  const Polygons2 fine = OffsetPolygons(s, OffsetJoin::kRound, 3, kDefault, 1e-4);
  EXPECT_GT(VertexCount(fine), 4 * VertexCount(d));
  // Inscribed arcs: the area falls short by at most the deviation times the arc length.
  const double exact = 16 + 4 * 4 * 3 + M_PI * 9;
  EXPECT_LT(Area(fine), exact);
  EXPECT_GT(Area(fine), exact - 1.5e-4 * 2 * M_PI * 3);
}

TEST(Polygons, TransformMirrorsKeepOrientation) {
  const Polygons2 d =
      CombinePolygons(PolygonOp::kDifference, {SquareRegion(0, 0, 10), SquareRegion(2, 2, 3)});
  Mat2 mirror;
  mirror << -1, 0, 0, 2;
  const Polygons2 t = TransformPolygons(d, mirror, Vec2(1, 1));
  EXPECT_DOUBLE_EQ(Area(t), 2 * 91);
  const Bounds2 b = t.Bounds();
  EXPECT_EQ(b.lo, Vec2(-9, 1));
  EXPECT_EQ(b.hi, Vec2(1, 21));
  const Profile2D prof = ProfileOf(t);
  EXPECT_TRUE(prof.Contains(Vec2(-8, 2)));
  EXPECT_FALSE(prof.Contains(Vec2(-2, 7)));  // in the hole: x in (-4, -1), y in (5, 11)
  EXPECT_THROW(ProfileOf(Polygons2{}), std::invalid_argument);
}

TEST(Polygons, GridMatchesOpenScadToTenDigits) {
  // openscad's STL has 6 digits; scaling the residual x - 1 by 1e6 after the extrusion shows
  // the quantized x to about 1e-11.
  const Polygons2 p = SanitizePaths({{{0, 0}, {1 + 1.4 / 65536, 0}, {0, 1}}}, FillRule::kEvenOdd);
  PolyMesh m = OpenScadLinearExtrudeMesh(p, 1, false, 0, 0, Vec2(1, 1), kDefault);
  for (Vec3& v : m.vertices) v = Vec3((v.x() - 1) * 1e6, (v.y() - 1) * 1e6, v.z());
  CompareWithOpenScad(m,
                      "scale([1e6,1e6,1]) translate([-1,-1,0]) linear_extrude(1)"
                      " polygon([[0,0],[1+1.4/65536,0],[0,1]]);",
                      FlatInZ);
}

TEST(Polygons, PolygonPathsStarsAndMirrorsAsOpenScad) {
  // polygon() with a hole given as a second path, and a self-intersecting pentagram (even-odd
  // leaves its centre out).
  const Paths2 holed = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{2, 2}, {2, 5}, {5, 5}, {5, 2}}};
  const Polygons2 h = SanitizePaths(holed, FillRule::kEvenOdd);
  EXPECT_DOUBLE_EQ(Area(h), 91);
  Compare2D(h,
            "polygon(points=[[0,0],[10,0],[10,10],[0,10],[2,2],[2,5],[5,5],[5,2]],"
            " paths=[[0,1,2,3],[4,5,6,7]]);");
  std::vector<Vec2> star;
  for (int i = 0; i < 5; ++i)
    star.emplace_back(10 * std::cos(M_PI / 2 + i * 4 * M_PI / 5),
                      10 * std::sin(M_PI / 2 + i * 4 * M_PI / 5));
  // Even-odd leaves the five points (the star less its inner pentagon), non-zero the star.
  const double ri = 10 * std::cos(2 * M_PI / 5) / std::cos(M_PI / 5);
  const double starArea = 5 * 10 * ri * std::sin(M_PI / 5);
  const double pentagon = 2.5 * ri * ri * std::sin(2 * M_PI / 5);
  const Polygons2 st = SanitizePaths({star}, FillRule::kEvenOdd);
  EXPECT_NEAR(Area(st), starArea - pentagon, 1e-3);
  const Polygons2 nz = SanitizePaths({star}, FillRule::kNonZero);
  EXPECT_EQ(nz.paths.size(), 1u);
  EXPECT_NEAR(Area(nz), starArea, 1e-3);
  std::string pts;
  for (const Vec2& v : star)
    pts += (pts.empty() ? "[" : ",[") + Fmt(v.x()) + "," + Fmt(v.y()) + "]";
  // The points as printed are what openscad reads: rebuild from them so both see the same.
  std::vector<Vec2> printed;
  for (const Vec2& v : star) printed.emplace_back(std::stod(Fmt(v.x())), std::stod(Fmt(v.y())));
  Compare2D(SanitizePaths({printed}, FillRule::kEvenOdd), "polygon([" + pts + "]);");
  // A mirror is sanitized again.
  const Polygons2 d =
      CombinePolygons(PolygonOp::kDifference, {SquareRegion(0, 0, 4), SquareRegion(1, 1, 1)});
  Mat2 mx;
  mx << -1, 0, 0, 1;
  const Polygons2 mir =
      TransformPolygons(TransformPolygons(d, Mat2::Identity(), Vec2(0.3, 0.2)), mx, Vec2::Zero());
  int pos = 0;
  for (const auto& path : mir.paths) pos += SignedAreaOf(path) > 0;
  EXPECT_EQ(pos, 1);
  EXPECT_DOUBLE_EQ(std::abs(Area(mir) - 15), 0);
  Compare2D(mir,
            "mirror([1,0]) translate([0.3,0.2]) difference() { square(4);"
            " translate([1,1]) square(1); }");
  Mat2 flat;
  flat << 1, 0, 0, 0;
  EXPECT_TRUE(TransformPolygons(d, flat, Vec2::Zero()).paths.empty());
}

TEST(Polygons, OffsetOfACircleAtDefaultResolution) {
  // circle(5, $fn=20) as OpenSCAD builds it (no Clipper), grown by r = 2 with the default
  // $fa/$fs: fragments(2) = 7.
  std::vector<Vec2> c;
  for (int i = 0; i < 20; ++i)
    c.emplace_back(5 * OpenScadCosDegrees(360.0 * i / 20), 5 * OpenScadSinDegrees(360.0 * i / 20));
  const Polygons2 circle{{c}};
  const Polygons2 r = OffsetPolygons(circle, OffsetJoin::kRound, 2, kDefault);
  Compare2D(r, "offset(r=2) circle(5, $fn=20);");
  Compare2D(OffsetPolygons(circle, OffsetJoin::kMiter, -1.5, kDefault),
            "offset(delta=-1.5) circle(5, $fn=20);");
}

// ---- linear_extrude ---------------------------------------------------------------------------

TEST(LinearExtrude, PrismFrustumAndApexVolumes) {
  const Polygons2 ring =
      CombinePolygons(PolygonOp::kDifference, {SquareRegion(-5, -5, 10), SquareRegion(-1, -2, 3)});
  const double a = Area(ring);
  const PolyMesh prism = OpenScadLinearExtrudeMesh(ring, 4, false, 0, 0, Vec2(1, 1), kDefault);
  ExpectSolid(prism);
  EXPECT_NEAR(Volume(prism), a * 4, 1e-9);
  const PolyMesh frustum = OpenScadLinearExtrudeMesh(ring, 4, true, 0, 0, Vec2(0.5, 0.5), kDefault);
  ExpectSolid(frustum);
  EXPECT_NEAR(Volume(frustum), a * 4 * (1 + 0.5 + 0.25) / 3, 1e-9);
  EXPECT_DOUBLE_EQ(frustum.Bounds().lo.z(), -2);
  const PolyMesh cone = OpenScadLinearExtrudeMesh(ring, 4, false, 0, 0, Vec2(0, 0), kDefault);
  ExpectSolid(cone);
  EXPECT_NEAR(Volume(cone), a * 4 / 3, 1e-9);
  CompareWithOpenScad(cone,
                      "linear_extrude(height=4, scale=0) difference() {"
                      " translate([-5,-5]) square(10); translate([-1,-2]) square(3); }",
                      FlatInZ);
}

TEST(LinearExtrude, TwistedSlicesMatchOpenScad) {
  const Polygons2 s = SquareRegion(0, 0, 5);
  const PolyMesh m = OpenScadLinearExtrudeMesh(s, 10, false, 3, 90, Vec2(1, 1), kDefault);
  ExpectSolid(m);
  EXPECT_EQ(m.triangles.size(), 3u * 8 + 4);
  // Positive twist turns clockwise seen from above: the top's (5, 0) lands at (0, -5).
  bool found = false;
  for (const Vec3& v : m.vertices) found |= (v - Vec3(0, -5, 10)).norm() < 1e-12;
  EXPECT_TRUE(found);
  CompareWithOpenScad(m, "linear_extrude(height=10, twist=90, slices=3) square(5);", FlatInZ);
  CompareWithOpenScad(OpenScadLinearExtrudeMesh(s, 10, false, 3, -90, Vec2(1, 1), kDefault),
                      "linear_extrude(height=10, twist=-90, slices=3) square(5);", FlatInZ);
  for (const double t : {270.0, -270.0, 181.0, -200.0, 0.0})
    CompareWithOpenScad(
        OpenScadLinearExtrudeMesh(s, 10, true, 1, t, Vec2(1, 1), kDefault),
        "linear_extrude(height=10, twist=" + Fmt(t) + ", slices=1, center=true) square(5);",
        FlatInZ);
  // A hole's quads are split the other way round.
  const Polygons2 h =
      CombinePolygons(PolygonOp::kDifference, {SquareRegion(-3, -3, 6), SquareRegion(-1, -1, 2)});
  CompareWithOpenScad(
      OpenScadLinearExtrudeMesh(h, 10, false, 2, 60, Vec2(1.5, 0.5), kDefault),
      "linear_extrude(height=10, twist=60, slices=2, scale=[1.5,0.5]) difference() {"
      " square(6, center=true); square(2, center=true); }",
      FlatInZ);
}

TEST(LinearExtrude, SlicesChosenAsOpenScad) {
  // Without `slices`: OpenSCAD 2021's helix, conical helix and diagonal rules. The counts
  // (walls = 8 per slice for a square) were read from openscad: 8, 7, 2, 6 and 7 (apex).
  const Polygons2 s = SquareRegion(0, 0, 5);
  auto slicesOf = [](const PolyMesh& m, size_t edges, bool apex) {
    return apex ? (m.triangles.size() - 2 + edges) / (2 * edges)
                : (m.triangles.size() - 4) / (2 * edges);
  };
  EXPECT_EQ(
      slicesOf(OpenScadLinearExtrudeMesh(s, 10, false, 0, 90, Vec2(1, 1), kDefault), 4, false), 8u);
  EXPECT_EQ(
      slicesOf(OpenScadLinearExtrudeMesh(s, 40, false, 0, 90, Vec2(1, 1), kDefault), 4, false), 8u);
  EXPECT_EQ(
      slicesOf(OpenScadLinearExtrudeMesh(s, 10, false, 0, 90, Vec2(0.5, 0.5), kDefault), 4, false),
      7u);
  OpenScadResolution fn8;
  fn8.fn = 8;
  EXPECT_EQ(slicesOf(OpenScadLinearExtrudeMesh(s, 10, false, 0, 90, Vec2(1, 1), fn8), 4, false),
            2u);
  EXPECT_EQ(
      slicesOf(OpenScadLinearExtrudeMesh(s, 10, false, 0, 0, Vec2(0.5, 1), kDefault), 4, false),
      6u);
  const PolyMesh apex = OpenScadLinearExtrudeMesh(s, 10, false, 0, 90, Vec2(0, 0), kDefault);
  ExpectSolid(apex);
  EXPECT_EQ(slicesOf(apex, 4, true), 7u);
  CompareWithOpenScad(apex, "linear_extrude(height=10, twist=90, scale=0) square(5);", FlatInZ);
  CompareWithOpenScad(OpenScadLinearExtrudeMesh(s, 10, false, 0, 90, Vec2(1, 1), kDefault),
                      "linear_extrude(height=10, twist=90) square(5);", FlatInZ);
  CompareWithOpenScad(OpenScadLinearExtrudeMesh(s, 10, false, 0, 0, Vec2(0.5, 1), kDefault),
                      "linear_extrude(height=10, scale=[0.5,1]) square(5);", FlatInZ);
  const PolyMesh wedge = OpenScadLinearExtrudeMesh(s, 10, false, 2, 30, Vec2(0, 1), kDefault);
  ExpectSolid(wedge);
  CompareWithOpenScad(
      wedge, "linear_extrude(height=10, slices=2, twist=30, scale=[0,1]) square(5);", FlatInZ);
  // Tops flattened to segments by one zero scale, with a hole, both twist directions.
  const Polygons2 holed =
      CombinePolygons(PolygonOp::kDifference, {SquareRegion(-3, -3, 6), SquareRegion(-1, -1.5, 2)});
  const std::vector<std::pair<std::string, Vec2>> scales = {
      {"[0,1]", Vec2(0, 1)}, {"[1,0]", Vec2(1, 0)}, {"[0,0.5]", Vec2(0, 0.5)}};
  for (const auto& [text, scale] : scales)
    for (const double twist : {30.0, -30.0, 0.0})
      for (const int n : {1, 2}) {
        const PolyMesh f = OpenScadLinearExtrudeMesh(holed, 10, false, n, twist, scale, kDefault);
        ExpectSolid(f);
        CompareWithOpenScad(f,
                            "linear_extrude(height=10, slices=" + std::to_string(n) +
                                ", twist=" + Fmt(twist) + ", scale=" + text +
                                ") difference() { translate([-3,-3]) square(6);"
                                " translate([-1,-1.5]) square(2); }",
                            FlatInZ);
      }
}

// ---- rotate_extrude ---------------------------------------------------------------------------

TEST(RotateExtrude, FullTurnOfAPentagon) {
  OpenScadResolution fn5, fn7;
  fn5.fn = 5;
  fn7.fn = 7;
  // circle(1, $fn=5) translated by 3: OpenSCAD's vertices at 72-degree steps.
  std::vector<Vec2> penta;
  for (int i = 0; i < 5; ++i)
    penta.emplace_back(3 + OpenScadCosDegrees(72.0 * i), OpenScadSinDegrees(72.0 * i));
  const Polygons2 p{{penta}};
  const PolyMesh m = OpenScadRotateExtrudeMesh(p, 360, fn7);
  ExpectSolid(m);
  EXPECT_EQ(m.vertices.size(), 35u);
  EXPECT_EQ(m.triangles.size(), 70u);
  // Pappus for the faceted solid: each ring is a regular 7-gon, so V = 7 sin(2 pi / 7) *
  // integral of x over the profile = 7 sin(2 pi / 7) * 3 * area.
  const double area = 2.5 * std::sin(2 * M_PI / 5);
  EXPECT_NEAR(Volume(m), 7 * std::sin(2 * M_PI / 7) * 3 * area, 1e-9);
  // The first ring lies on the -X axis.
  EXPECT_NEAR(m.vertices[0].x(), -4, 1e-12);
  EXPECT_NEAR(m.vertices[0].y(), 0, 1e-12);
  CompareWithOpenScad(m, "rotate_extrude($fn=7) translate([3,0]) circle(1, $fn=5);",
                      [](const Vec3&, const Vec3&, const Vec3&) { return false; });
}

TEST(RotateExtrude, PartialTurnsAndTheNegativeSide) {
  const Polygons2 sq = SanitizePaths({{{3, 0}, {4, 0}, {4, 2}, {3, 2}}}, FillRule::kEvenOdd);
  // Default resolution: fragments(4) = 13, times 90/360 = 3 slices.
  const PolyMesh q = OpenScadRotateExtrudeMesh(sq, 90, kDefault);
  ExpectSolid(q);
  EXPECT_EQ(q.triangles.size(), 3u * 8 + 4);
  EXPECT_NEAR(Volume(q), 3 * std::sin(M_PI / 6) * 3.5 * 2, 1e-9);
  CompareWithOpenScad(q, "rotate_extrude(angle=90) translate([3,0]) square([1,2]);", InAxialPlane);
  OpenScadResolution fn7;
  fn7.fn = 7;
  const PolyMesh w = OpenScadRotateExtrudeMesh(sq, 200, fn7);
  ExpectSolid(w);
  CompareWithOpenScad(w, "rotate_extrude(angle=200, $fn=7) translate([3,0]) square([1,2]);",
                      InAxialPlane);
  // A profile on the x <= 0 side, full and partial turns.
  const Polygons2 neg = SanitizePaths({{{-4, 0}, {-3, 0}, {-3, 2}, {-4, 2}}}, FillRule::kEvenOdd);
  OpenScadResolution fn4;
  fn4.fn = 4;
  const PolyMesh n = OpenScadRotateExtrudeMesh(neg, 360, fn4);
  ExpectSolid(n);
  EXPECT_NEAR(Volume(n), 4 * std::sin(M_PI / 2) * 3.5 * 2, 1e-9);
  CompareWithOpenScad(n, "rotate_extrude($fn=4) translate([-4,0]) square([1,2]);",
                      [](const Vec3&, const Vec3&, const Vec3&) { return false; });
  const PolyMesh np = OpenScadRotateExtrudeMesh(neg, 120, fn7);
  ExpectSolid(np);
  CompareWithOpenScad(np, "rotate_extrude(angle=120, $fn=7) translate([-4,0]) square([1,2]);",
                      InAxialPlane);
  // A ring with a hole: the caps bridge it.
  const Polygons2 holed =
      CombinePolygons(PolygonOp::kDifference, {SquareRegion(2, -2, 4), SquareRegion(3, -1, 2)});
  const PolyMesh full = OpenScadRotateExtrudeMesh(holed, 360, fn7);
  ExpectSolid(full);
  EXPECT_NEAR(Volume(full), 7 * std::sin(2 * M_PI / 7) * (16 * 4 - 4 * 4), 1e-9);
  CompareWithOpenScad(full,
                      "rotate_extrude($fn=7) difference() {"
                      " translate([2,-2]) square(4); translate([3,-1]) square(2); }",
                      [](const Vec3&, const Vec3&, const Vec3&) { return false; });
  const PolyMesh hm = OpenScadRotateExtrudeMesh(holed, 270, fn7);
  ExpectSolid(hm);
  CompareWithOpenScad(hm,
                      "rotate_extrude(angle=270, $fn=7) difference() {"
                      " translate([2,-2]) square(4); translate([3,-1]) square(2); }",
                      InAxialPlane);
}

TEST(RotateExtrude, DefaultResolutionTorus) {
  // translate([5, 0]) circle(2): 7 fragments; the turn: fragments(7) = 22.
  std::vector<Vec2> c;
  for (int i = 0; i < 7; ++i)
    c.emplace_back(2 * OpenScadCosDegrees(360.0 * i / 7), 2 * OpenScadSinDegrees(360.0 * i / 7));
  const Polygons2 p = TransformPolygons(Polygons2{{c}}, Mat2::Identity(), Vec2(5, 0));
  const PolyMesh m = OpenScadRotateExtrudeMesh(p, 360, kDefault);
  ExpectSolid(m);
  EXPECT_EQ(m.vertices.size(), 7u * 22);
  EXPECT_NEAR(Volume(m), 22 * std::sin(2 * M_PI / 22) * 5 * 3.5 * 4 * std::sin(2 * M_PI / 7), 1e-9);
  CompareWithOpenScad(m, "rotate_extrude() translate([5,0]) circle(2);",
                      [](const Vec3&, const Vec3&, const Vec3&) { return false; });
}

TEST(RotateExtrude, AProfileTouchingTheAxis) {
  // A right triangle on the axis sweeps a cone: its axis vertices repeat on every ring, and
  // the zero-area triangles there keep the mesh closed (openscad drops them from its STL).
  OpenScadResolution fn8;
  fn8.fn = 8;
  const Polygons2 tri = SanitizePaths({{{0, 0}, {2, 0}, {0, 3}}}, FillRule::kEvenOdd);
  const PolyMesh m = OpenScadRotateExtrudeMesh(tri, 360, fn8);
  ExpectSolid(m);
  // An octagon-based cone: base area 2 r^2 sqrt(2), height 3.
  EXPECT_NEAR(Volume(m), 2 * 4 * std::sqrt(2.0) * 3 / 3, 1e-9);
  CompareWithOpenScad(m, "rotate_extrude($fn=8) polygon([[0,0],[2,0],[0,3]]);",
                      [](const Vec3&, const Vec3&, const Vec3&) { return false; });
  const PolyMesh half = OpenScadRotateExtrudeMesh(tri, 180, fn8);
  ExpectSolid(half);
  CompareWithOpenScad(half, "rotate_extrude(angle=180, $fn=8) polygon([[0,0],[2,0],[0,3]]);",
                      InAxialPlane);
}

TEST(Caps, ManyHolesAndNestedIslands) {
  // A 10x10 plate with nine holes, one of them holding an island: the cap triangulation must
  // cover exactly the region (volume = area * height) and keep the mesh closed.
  std::vector<Polygons2> ops = {SquareRegion(0, 0, 10)};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) ops.push_back(SquareRegion(1 + 3 * i, 1 + 3 * j, 2));
  Polygons2 plate = CombinePolygons(PolygonOp::kDifference, ops);
  plate = CombinePolygons(PolygonOp::kUnion, {plate, SquareRegion(4.5, 4.5, 1)});
  EXPECT_DOUBLE_EQ(Area(plate), 100 - 36 + 1);
  const PolyMesh m = OpenScadLinearExtrudeMesh(plate, 2, false, 0, 0, Vec2(1, 1), kDefault);
  ExpectSolid(m);
  EXPECT_NEAR(Volume(m), 65 * 2, 1e-9);
  // An offset ring (round, many vertices) twisted.
  OpenScadResolution fn30;
  fn30.fn = 30;
  const Polygons2 r =
      CombinePolygons(PolygonOp::kDifference,
                      {OffsetPolygons(SquareRegion(-2, -2, 4), OffsetJoin::kRound, 2, fn30),
                       OffsetPolygons(SquareRegion(-1, -1, 2), OffsetJoin::kRound, 0.5, fn30)});
  const PolyMesh t = OpenScadLinearExtrudeMesh(r, 5, false, 0, 45, Vec2(1, 1), fn30);
  ExpectSolid(t);
  // A large ring with many holes (a text-sized cap): closed, exact volume, and quick.
  std::vector<Vec2> big;
  for (int i = 0; i < 2000; ++i)
    big.emplace_back(50 * std::cos(2 * M_PI * i / 2000), 50 * std::sin(2 * M_PI * i / 2000));
  std::vector<Polygons2> parts = {SanitizePaths({big}, FillRule::kEvenOdd)};
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) parts.push_back(SquareRegion(i * 10 - 2, j * 10 - 2, 4));
  const Polygons2 sieve = CombinePolygons(PolygonOp::kDifference, parts);
  // Slices without twist or scale are still slices (openscad: 8 walls per slice here).
  const PolyMesh four =
      OpenScadLinearExtrudeMesh(SquareRegion(0, 0, 5), 10, true, 4, 0, Vec2(1, 1), kDefault);
  ExpectSolid(four);
  EXPECT_EQ(four.triangles.size(), 4u * 8 + 4);
  CompareWithOpenScad(four, "linear_extrude(height=10, slices=4, center=true) square(5);", FlatInZ);
  // A lone clockwise path (not sanitized) still gives a closed, outward solid.
  std::vector<Vec2> cw = Square(0, 0, 3);
  std::reverse(cw.begin(), cw.end());
  const PolyMesh lone =
      OpenScadLinearExtrudeMesh(Polygons2{{cw}}, 2, false, 0, 0, Vec2(1, 1), kDefault);
  ExpectSolid(lone);
  EXPECT_NEAR(Volume(lone), 18, 1e-12);
  const PolyMesh sm = OpenScadLinearExtrudeMesh(sieve, 1, false, 0, 0, Vec2(1, 1), kDefault);
  ExpectSolid(sm);
  EXPECT_NEAR(Volume(sm), Area(sieve), 1e-9 * Area(sieve));
}

TEST(Caps, RandomRegionsCloseWithTheirArea) {
  // Unions and differences of random squares and polygonal discs on a coarse grid, so that
  // outlines and holes touch at vertices and along edges: every cap must cover the region
  // exactly (volume = area * height) and the mesh stay closed.
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> cell(0, 12), size(1, 5), sides(3, 9);
  // Fixed touching cases first: squares meeting at a corner, a hole touching the outline at
  // a vertex, two holes meeting at a corner.
  const Polygons2 touchingHole = SanitizePaths({{{0, 2}, {2, 1}, {2, 3}}}, FillRule::kEvenOdd);
  const std::vector<Polygons2> fixed = {
      CombinePolygons(PolygonOp::kUnion, {SquareRegion(0, 0, 2), SquareRegion(2, 2, 2)}),
      CombinePolygons(PolygonOp::kDifference, {SquareRegion(0, 0, 4), touchingHole}),
      CombinePolygons(PolygonOp::kDifference,
                      {SquareRegion(0, 0, 6), SquareRegion(1, 1, 2), SquareRegion(3, 3, 2)})};
  for (const Polygons2& region : fixed) {
    const PolyMesh m = OpenScadLinearExtrudeMesh(region, 2, false, 0, 0, Vec2(1, 1), kDefault);
    ExpectSolid(m);
    EXPECT_NEAR(Volume(m), 2 * Area(region), 1e-9 * Area(region));
  }
  int withHoles = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Polygons2 region = RandomTouchingRegion(rng, cell, size, sides);
    if (region.paths.empty()) continue;
    for (const auto& path : region.paths)
      if (SignedAreaOf(path) < 0) {
        ++withHoles;
        break;
      }
    const PolyMesh m = OpenScadLinearExtrudeMesh(region, 2, false, 0, 0, Vec2(1, 1), kDefault);
    ExpectSolid(m);
    EXPECT_NEAR(Volume(m), 2 * Area(region), 1e-9 * Area(region)) << "trial " << trial;
    const PolyMesh t = OpenScadLinearExtrudeMesh(region, 2, false, 3, 40, Vec2(0.7, 0.7), kDefault);
    ExpectSolid(t);
  }
  EXPECT_GT(withHoles, 20);  // 50 of the 300 with this seed
}

}  // namespace
}  // namespace csgrt
