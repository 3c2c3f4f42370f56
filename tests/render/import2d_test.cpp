// import() of DXF and SVG files, compared with the STL Debian's openscad 2021 exports from
// linear_extrude(1) of the same import: equal bounds and equal area of the bottom cap.
#include "render/readers/shapes2d/import2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "csg/base/input_error.h"
#include "tests/render/scratch_files.h"

namespace csgrt {
namespace {

const std::string kData = std::string(CSGRT_SOURCE_DIR) + "/tests/data/openscad/import2d/";

bool HaveOpenScad() { return std::system("openscad --version > /dev/null 2>&1") == 0; }

struct Measure {
  Bounds2 bounds;
  double area = 0;
  double perimeter = 0;
};

// The bottom cap (z = 0) of openscad's ASCII STL: its bounds and area.
Measure MeasureStl(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  std::vector<Eigen::Vector3d> tri;
  Measure m;
  while (in >> word) {
    if (word != "vertex") continue;
    Eigen::Vector3d v;
    in >> v.x() >> v.y() >> v.z();
    tri.push_back(v);
    if (tri.size() < 3) continue;
    bool bottom = true;
    for (const auto& p : tri) bottom = bottom && std::fabs(p.z()) < 1e-9;
    if (bottom) {
      for (const auto& p : tri) m.bounds.Extend(Vec2(p.x(), p.y()));
      const Vec2 a = tri[1].head<2>() - tri[0].head<2>(), b = tri[2].head<2>() - tri[0].head<2>();
      m.area += std::fabs(a.x() * b.y() - a.y() * b.x()) / 2;
    }
    tri.clear();
  }
  return m;
}

// The area the paths fill under the even-odd rule, exactly: between consecutive event heights
// (vertices and edge crossings) the inside length along a horizontal line is linear in y, so its
// value at the slab's middle times the slab's height is the slab's area. (A united set, as the
// SVG reader returns, fills the same under even-odd as under nonzero.)
double EvenOddArea(const Paths2& paths) {
  struct Edge {
    Vec2 a, b;
  };
  std::vector<Edge> edges;
  for (const auto& p : paths)
    for (size_t i = 0; i < p.size(); ++i) edges.push_back({p[i], p[(i + 1) % p.size()]});
  std::vector<double> ys;
  for (const Edge& e : edges) ys.push_back(e.a.y());
  for (size_t i = 0; i < edges.size(); ++i)
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const Vec2 r = edges[i].b - edges[i].a, q = edges[j].b - edges[j].a;
      const double den = r.x() * q.y() - r.y() * q.x();
      if (den == 0) continue;
      const Vec2 w = edges[j].a - edges[i].a;
      const double t = (w.x() * q.y() - w.y() * q.x()) / den;
      const double u = (w.x() * r.y() - w.y() * r.x()) / den;
      if (t > 0 && t < 1 && u > 0 && u < 1) ys.push_back(edges[i].a.y() + t * r.y());
    }
  std::sort(ys.begin(), ys.end());
  double area = 0;
  std::vector<double> xs;
  for (size_t k = 0; k + 1 < ys.size(); ++k) {
    const double h = ys[k + 1] - ys[k];
    if (h <= 0) continue;
    const double y = 0.5 * (ys[k] + ys[k + 1]);
    xs.clear();
    for (const Edge& e : edges)
      if ((e.a.y() > y) != (e.b.y() > y))
        xs.push_back(e.a.x() + (y - e.a.y()) * (e.b.x() - e.a.x()) / (e.b.y() - e.a.y()));
    std::sort(xs.begin(), xs.end());
    for (size_t i = 0; i + 1 < xs.size(); i += 2) area += h * (xs[i + 1] - xs[i]);
  }
  return area;
}

Measure MeasurePaths(const Paths2& paths) {
  Measure m;
  for (const auto& p : paths)
    for (size_t k = 0; k < p.size(); ++k) {
      m.bounds.Extend(p[k]);
      m.perimeter += (p[(k + 1) % p.size()] - p[k]).norm();
    }
  m.area = EvenOddArea(paths);
  return m;
}

class Import2DTest : public testing::ScratchFiles {
 protected:
  Import2DTest() : ScratchFiles("import2d") {}

  // openscad's bottom cap of linear_extrude(1) import(args).
  Measure OpenScad(const std::string& args) {
    const std::string scad = Write("m.scad", "linear_extrude(1) import(" + args + ");\n");
    const std::string stl = (dir_ / "m.stl").string();
    const std::string cmd = "openscad -o '" + stl + "' '" + scad + "' > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return MeasureStl(stl);
  }

  // openscad writes 6 significant digits, so each of its vertices may be off by half a unit of
  // the sixth digit: the bounds by that, the area by at most perimeter times that.
  static void ExpectSame(const Measure& ours, const Measure& theirs) {
    const double big =
        std::max(theirs.bounds.lo.cwiseAbs().maxCoeff(), theirs.bounds.hi.cwiseAbs().maxCoeff());
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(ours.bounds.lo[k], theirs.bounds.lo[k],
                  std::max(1e-6, 5e-6 * std::fabs(theirs.bounds.lo[k])));
      EXPECT_NEAR(ours.bounds.hi[k], theirs.bounds.hi[k],
                  std::max(1e-6, 5e-6 * std::fabs(theirs.bounds.hi[k])));
    }
    EXPECT_NEAR(ours.area, theirs.area, ours.perimeter * 5e-6 * big + 1e-9);
    EXPECT_GT(ours.area, 0);
  }
};

std::string Q(const std::string& s) { return "\"" + s + "\""; }

TEST_F(Import2DTest, DxfAllLayersMatchesOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  Import2DSpec spec;
  spec.path = kData + "shapes.dxf";
  const Import2DResult r = ImportDxf(spec);
  EXPECT_EQ(r.fill, FillRule::kEvenOdd);
  ExpectSame(MeasurePaths(r.paths), OpenScad(Q(spec.path)));
  // The SPLINE is dropped with a warning at its line, as openscad warns; the open polyline
  // is closed, with a warning.
  bool spline = false, open = false;
  for (const auto& [loc, msg] : r.warnings) {
    if (msg.find("SPLINE") != std::string::npos) spline = loc.line > 0;
    if (msg.find("open outline") != std::string::npos) open = loc.line > 0;
  }
  EXPECT_TRUE(spline);
  EXPECT_TRUE(open);
}

TEST_F(Import2DTest, DxfLayerOriginScaleMatchOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  const std::string file = kData + "shapes.dxf";
  for (const char* layer : {"A", "B", "C", "D"}) {
    Import2DSpec spec;
    spec.path = file;
    spec.layer = layer;
    ExpectSame(MeasurePaths(ImportDxf(spec).paths), OpenScad(Q(file) + ", layer = " + Q(layer)));
    spec.origin = Vec2(3, 4);
    spec.scale = 2;
    ExpectSame(MeasurePaths(ImportDxf(spec).paths),
               OpenScad(Q(file) + ", layer = " + Q(layer) + ", origin = [3, 4], scale = 2"));
  }
}

TEST_F(Import2DTest, DxfBulgesAndPolylinesAsOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  // A bulged LWPOLYLINE (OpenSCAD 2021 draws it straight) and an old-style POLYLINE with its
  // VERTEX and SEQEND entities (unsupported by OpenSCAD 2021: dropped with warnings).
  const std::string file =
      Write("b.dxf",
            "0\nSECTION\n2\nENTITIES\n"
            "0\nLWPOLYLINE\n8\n0\n90\n3\n70\n1\n10\n0\n20\n0\n42\n0.5\n10\n10\n20\n0\n"
            "10\n5\n20\n8\n"
            "0\nPOLYLINE\n8\n0\n66\n1\n70\n1\n10\n0\n20\n0\n"
            "0\nVERTEX\n8\n0\n10\n20\n20\n0\n0\nVERTEX\n8\n0\n10\n30\n20\n0\n"
            "0\nVERTEX\n8\n0\n10\n25\n20\n9\n0\nSEQEND\n8\n0\n"
            "0\nENDSEC\n0\nEOF\n");
  Import2DSpec spec;
  spec.path = file;
  const Import2DResult r = ImportDxf(spec);
  ExpectSame(MeasurePaths(r.paths), OpenScad(Q(file)));
  EXPECT_NEAR(MeasurePaths(r.paths).area, 40, 1e-9);
  std::string all;
  for (const auto& [loc, msg] : r.warnings) all += loc.ToString() + ": " + msg + "\n";
  EXPECT_NE(all.find(":5: LWPOLYLINE bulge ignored"), std::string::npos) << all;
  EXPECT_NE(all.find(":27: unsupported DXF entity 'POLYLINE'"), std::string::npos) << all;
  EXPECT_NE(all.find("'VERTEX' (3 times)"), std::string::npos) << all;
  EXPECT_NE(all.find("'SEQEND'"), std::string::npos) << all;
}

TEST_F(Import2DTest, DxfResolutionMatchesOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  Import2DSpec spec;
  spec.path = kData + "shapes.dxf";
  spec.layer = "A";
  spec.res.fn = 7;
  ExpectSame(MeasurePaths(ImportDxf(spec).paths),
             OpenScad(Q(spec.path) + ", layer = \"A\", $fn = 7"));
  spec.res = OpenScadResolution{0, 5, 0.5};
  ExpectSame(MeasurePaths(ImportDxf(spec).paths),
             OpenScad(Q(spec.path) + ", layer = \"A\", $fa = 5, $fs = 0.5"));
}

TEST_F(Import2DTest, DxfExampleFromOpenScad) {
  const std::string file = "/usr/share/openscad/examples/Old/example008.dxf";
  if (!HaveOpenScad() || !std::filesystem::exists(file)) GTEST_SKIP() << "no openscad examples";
  for (const char* layer : {"G", "E", "B", "X"}) {
    Import2DSpec spec;
    spec.path = file;
    spec.layer = layer;
    ExpectSame(MeasurePaths(ImportDxf(spec).paths), OpenScad(Q(file) + ", layer = " + Q(layer)));
  }
  // All layers of the others at once: overlapping outlines, open ones, arcs.
  for (const char* other : {"example007.dxf", "example009.dxf", "example013.dxf"}) {
    Import2DSpec spec;
    spec.path = std::string("/usr/share/openscad/examples/Old/") + other;
    ExpectSame(MeasurePaths(ImportDxf(spec).paths), OpenScad(Q(spec.path)));
  }
}

TEST_F(Import2DTest, DxfMaxDeviationBoundsTheChordError) {
  Import2DSpec spec;
  spec.path = kData + "shapes.dxf";
  spec.layer = "A";
  for (double dev : {0.05, 0.01}) {
    spec.maxDeviation = dev;
    const Paths2 paths = ImportDxf(spec).paths;
    // The hole: the circle of radius 5 about (10, 10). Its vertices are on the circle and its
    // chords within dev of it, up to OpenSCAD's grid snap (half a 1/1024 cell each way).
    const double snap = std::sqrt(2.0) / 2048;
    int found = 0;
    for (const auto& p : paths) {
      if ((p[0] - Vec2(10, 10)).norm() > 6) continue;
      ++found;
      for (size_t i = 0; i < p.size(); ++i) {
        const Vec2 mid = 0.5 * (p[i] + p[(i + 1) % p.size()]);
        EXPECT_NEAR((p[i] - Vec2(10, 10)).norm(), 5, snap);
        EXPECT_GT((mid - Vec2(10, 10)).norm(), 5 - dev - snap);
      }
      // Not more chords than needed: the next coarser division would exceed dev.
      const double n = static_cast<double>(p.size()) - 1;
      EXPECT_GT(5 * (1 - std::cos(M_PI / n)), dev - snap);
    }
    EXPECT_EQ(found, 1);
  }
}

TEST_F(Import2DTest, SvgMatchesOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  Import2DSpec spec;
  spec.path = kData + "shapes.svg";
  const Import2DResult r = ImportSvg(spec);
  ExpectSame(MeasurePaths(r.paths), OpenScad(Q(spec.path)));
  spec.center = true;
  ExpectSame(MeasurePaths(ImportSvg(spec).paths), OpenScad(Q(spec.path) + ", center = true"));
}

TEST_F(Import2DTest, SvgDpiAndUnitsMatchOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  Import2DSpec spec;
  spec.path = kData + "plain.svg";
  // width="72" without a unit is 72 / dpi inches: 25.4 mm at the default 72 dpi.
  const Measure at72 = MeasurePaths(ImportSvg(spec).paths);
  ExpectSame(at72, OpenScad(Q(spec.path)));
  spec.dpi = 96;
  ExpectSame(MeasurePaths(ImportSvg(spec).paths), OpenScad(Q(spec.path) + ", dpi = 96"));
  spec.dpi = 25.4;
  ExpectSame(MeasurePaths(ImportSvg(spec).paths), OpenScad(Q(spec.path) + ", dpi = 25.4"));
}

TEST_F(Import2DTest, SvgPagesMatchOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  // The same drawing (an even-odd hole, nested transforms, an open subpath stroked, two
  // overlapping circles united) on pages with in/pt/cm/px/unit-less sizes, a viewBox offset and
  // preserveAspectRatio slice, none and the default meet.
  for (const char* page : {"page_slice.svg", "page_none.svg", "page_meet.svg"}) {
    Import2DSpec spec;
    spec.path = kData + page;
    const Import2DResult r = ImportSvg(spec);
    ExpectSame(MeasurePaths(r.paths), OpenScad(Q(spec.path)));
    spec.dpi = 50;
    spec.center = true;
    ExpectSame(MeasurePaths(ImportSvg(spec).paths),
               OpenScad(Q(spec.path) + ", dpi = 50, center = true"));
    // The <text> is reported at its line.
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0].first.line, 5);
    EXPECT_NE(r.warnings[0].second.find("text"), std::string::npos);
  }
}

TEST_F(Import2DTest, SvgContainersAsOpenScad) {
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH";
  // defs are not drawn, use is not followed, <a>'s transform is ignored, switch and symbol
  // contents are drawn in place: all as openscad 2021 does.
  Import2DSpec spec;
  spec.path = kData + "containers.svg";
  const Import2DResult r = ImportSvg(spec);
  const Measure m = MeasurePaths(r.paths);
  ExpectSame(m, OpenScad(Q(spec.path)));
  EXPECT_NEAR(m.area, 75, 1e-9);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0].first.line, 3);  // use
  EXPECT_EQ(r.warnings[1].first.line, 6);  // symbol
}

TEST_F(Import2DTest, SvgMaxDeviationBoundsTheChordError) {
  const std::string file = Write("c.svg",
                                 "<svg xmlns=\"http://www.w3.org/2000/svg\"><circle cx=\"0\" "
                                 "cy=\"0\" r=\"20\"/></svg>");
  Import2DSpec spec;
  spec.path = file;
  for (double dev : {0.1, 0.003}) {
    spec.maxDeviation = dev;
    const Paths2 paths = ImportSvg(spec).paths;
    ASSERT_EQ(paths.size(), 1u);
    const auto& p = paths[0];
    const double q = 2.0 / 65536;  // OpenSCAD's Clipper grid
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_NEAR(p[i].norm(), 20, q);
      EXPECT_GT((0.5 * (p[i] + p[(i + 1) % p.size()])).norm(), 20 - dev - q);
    }
    EXPECT_GT(20 * (1 - std::cos(M_PI / (static_cast<double>(p.size()) - 1))), dev - q);
  }
}

TEST_F(Import2DTest, SvgPageMapIndependently) {
  // 36 x 18 user units at (8, 8) on a 72-unit page with no viewBox: scale 1 (OpenSCAD maps
  // user units to mm only through a viewBox), y flipped about the page height 25.4 mm.
  const std::string file = Write("r.svg",
                                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"72\" "
                                 "height=\"72\"><rect x=\"8\" y=\"8\" width=\"36\" "
                                 "height=\"18\"/></svg>");
  Import2DSpec spec;
  spec.path = file;
  const Measure m = MeasurePaths(ImportSvg(spec).paths);
  // (OpenSCAD's Clipper truncates to 2^-16.)
  EXPECT_NEAR(m.area, 36 * 18, m.perimeter / 65536);
  EXPECT_NEAR(m.bounds.lo.x(), 8, 1e-4);
  EXPECT_NEAR(m.bounds.hi.y(), 25.4 - 8, 1e-4);
  // With a viewBox, 72 user units span 72 / dpi inches.
  const std::string vb = Write("v.svg",
                               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"72\" "
                               "height=\"72\" viewBox=\"0 0 72 72\"><rect x=\"0\" y=\"0\" "
                               "width=\"72\" height=\"36\"/></svg>");
  spec.path = vb;
  spec.dpi = 144;
  const Measure v = MeasurePaths(ImportSvg(spec).paths);
  EXPECT_NEAR(v.area, 12.7 * 6.35, 1e-3);
  spec.center = true;
  const Measure c = MeasurePaths(ImportSvg(spec).paths);
  EXPECT_NEAR(c.bounds.lo.x(), -6.35, 1e-4);
  EXPECT_NEAR(c.bounds.hi.y(), 3.175, 1e-4);
}

TEST_F(Import2DTest, MissingFilesAreInputErrors) {
  Import2DSpec spec;
  spec.path = (dir_ / "none.dxf").string();
  EXPECT_THROW(ImportDxf(spec), InputError);
  spec.path = (dir_ / "none.svg").string();
  EXPECT_THROW(ImportSvg(spec), InputError);
}

TEST_F(Import2DTest, MalformedSvgIsAnInputErrorAtItsLine) {
  Import2DSpec spec;
  spec.path = Write("bad.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\">\n<rect x=\"1\"\n<g>\n");
  try {
    ImportSvg(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), spec.path);
    EXPECT_GE(e.line(), 2);
  }
  spec.path =
      Write("badpath.svg",
            "<svg xmlns=\"http://www.w3.org/2000/svg\">\n\n<path d=\"M 0 0 L 1 x\"/></svg>");
  try {
    ImportSvg(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
  }
  spec.path = Write("notsvg.svg", "<html/>");
  EXPECT_THROW(ImportSvg(spec), InputError);
}

TEST_F(Import2DTest, MalformedDxfIsAnInputErrorAtItsLine) {
  Import2DSpec spec;
  spec.path = Write("bad.dxf",
                    "0\nSECTION\n2\nENTITIES\n0\nLINE\n8\n0\n10\n1.5\n20\nabc\n11\n2\n21\n2\n"
                    "0\nENDSEC\n0\nEOF\n");
  try {
    ImportDxf(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 12);  // the value line of group 20
  }
  spec.path = Write("cut.dxf", "0\nSECTION\n2\nENTITIES\n0\nLINE\n8\n0\n10\n1\n");
  EXPECT_THROW(ImportDxf(spec), InputError);
}

TEST_F(Import2DTest, FileSizeLimitIsCheckedBeforeReading) {
  Import2DSpec spec;
  spec.path = kData + "shapes.dxf";
  spec.maxFileBytes = 100;
  EXPECT_THROW(ImportDxf(spec), InputError);
  spec.path = kData + "shapes.svg";
  EXPECT_THROW(ImportSvg(spec), InputError);
  spec.maxFileBytes = 1 << 20;
  EXPECT_NO_THROW(ImportSvg(spec));
}

}  // namespace
}  // namespace csgrt
