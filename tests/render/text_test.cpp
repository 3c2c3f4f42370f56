// text(): the outlines against the ones Debian's openscad 2021.01 exports from the same text
// (vertex for vertex after the union OpenSCAD performs, bounds and area), its warnings and
// refusals, fontconfig's fallback, the bound of the adaptive curve division against the true
// curves sampled from FreeType's own outline, and the time shaping takes.
#include <gtest/gtest.h>
#include <unistd.h>
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H

#include "render/readers/shapes2d/text.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;

bool HaveOpenscad() { return std::system("command -v openscad > /dev/null 2>&1") == 0; }

// A scratch folder of this test process.
fs::path Scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("csgrt_text_test_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

struct Float2 {
  float x, y;
  bool operator<(const Float2& o) const { return x < o.x || (x == o.x && y < o.y); }
  bool operator==(const Float2& o) const { return x == o.x && y == o.y; }
};

// What openscad exports for linear_extrude(1) of the 2-D model: the vertices of the bottom cap
// (z = 0), exactly as the binary STL holds them (float), and the cap's area.
struct Reference {
  std::set<Float2> vertices;
  double area = 0;
  std::string stderrText;
};

Reference RunOpenscad(const std::string& model2d) {
  static int counter = 0;
  const fs::path base = Scratch() / ("m" + std::to_string(counter++));
  const std::string scad = base.string() + ".scad", stl = base.string() + ".stl",
                    err = base.string() + ".err";
  std::ofstream(scad) << "linear_extrude(1) " << model2d << "\n";
  const std::string cmd =
      "openscad --export-format binstl -o '" + stl + "' '" + scad + "' 2> '" + err + "'";
  Reference ref;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream e(err);
  ref.stderrText.assign(std::istreambuf_iterator<char>(e), {});
  std::ifstream in(stl, std::ios::binary);
  char header[80];
  uint32_t n = 0;
  in.read(header, 80);
  in.read(reinterpret_cast<char*>(&n), 4);
  for (uint32_t i = 0; i < n && in; ++i) {
    float rec[12];
    uint16_t attr;
    in.read(reinterpret_cast<char*>(rec), sizeof rec);
    in.read(reinterpret_cast<char*>(&attr), 2);
    const float* v = rec + 3;
    if (v[2] != 0 || v[5] != 0 || v[8] != 0) continue;
    for (int k = 0; k < 3; ++k) ref.vertices.insert(Float2{v[3 * k], v[3 * k + 1]});
    // The bottom cap faces down: its triangles run clockwise seen from above.
    ref.area -= 0.5 * ((double(v[3]) - v[0]) * (double(v[7]) - v[1]) -
                       (double(v[4]) - v[1]) * (double(v[6]) - v[0]));
  }
  return ref;
}

// The region the contours fill, computed as OpenSCAD 2021.01 computes a text's polygon (and as
// csgrt's caller computes it): Clipper union by the non-zero rule at OpenSCAD's fixed-point scale
// 2^16 (coordinates truncated toward zero), each outline then cleaned as Clipper cleans by
// default.
ClipperLib::Paths Union(const Paths2& contours) {
  constexpr double kScale = 1 << 16;
  ClipperLib::Paths in;
  for (const auto& c : contours) {
    ClipperLib::Path p;
    for (const Vec2& v : c) {
      p.emplace_back(static_cast<ClipperLib::cInt>(v.x() * kScale),
                     static_cast<ClipperLib::cInt>(v.y() * kScale));
    }
    in.push_back(p);
  }
  ClipperLib::Clipper clipper;
  clipper.AddPaths(in, ClipperLib::ptSubject, true);
  ClipperLib::PolyTree tree;
  clipper.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  ClipperLib::Paths out;
  for (ClipperLib::PolyNode* node = tree.GetFirst(); node != nullptr; node = node->GetNext()) {
    ClipperLib::Path cleaned;
    ClipperLib::CleanPolygon(node->Contour, cleaned);  // Clipper's default distance, 1.415 units
    if (cleaned.size() >= 3) out.push_back(cleaned);
  }
  return out;
}

struct Region {
  std::set<Float2> vertices;
  double area = 0;  // of the float vertices, as the STL's
  Bounds2 bounds;   // of the double vertices
};

Region RegionOf(const Paths2& contours) {
  Region r;
  for (const ClipperLib::Path& p : Union(contours)) {
    for (size_t i = 0; i < p.size(); ++i) {
      const double x = p[i].X / 65536.0, y = p[i].Y / 65536.0;
      r.vertices.insert(Float2{float(x), float(y)});
      r.bounds.Extend(Vec2(x, y));
      const auto& q = p[(i + 1) % p.size()];
      const double ax = float(x), ay = float(y), bx = float(q.X / 65536.0),
                   by = float(q.Y / 65536.0);
      r.area += 0.5 * (ax * by - ay * bx);
    }
  }
  return r;
}

void ExpectSameAsOpenscad(const TextSpec& spec, const std::string& model2d) {
  SCOPED_TRACE(model2d);
  const TextOutlines got = ShapeText(spec);
  const Reference want = RunOpenscad(model2d);
  const Region r = RegionOf(got.contours);
  ASSERT_FALSE(want.vertices.empty()) << want.stderrText;
  // Bounds to 1e-6 (the reference is float: half an ulp is below 1e-6 under 16 and the
  // comparison allows that much more where the coordinates are larger).
  Bounds2 wb;
  for (const Float2& v : want.vertices) wb.Extend(Vec2(v.x, v.y));
  for (int k = 0; k < 2; ++k) {
    const double tolLo = std::max(1e-6, std::abs(wb.lo[k]) * 6e-8),
                 tolHi = std::max(1e-6, std::abs(wb.hi[k]) * 6e-8);
    EXPECT_NEAR(r.bounds.lo[k], wb.lo[k], tolLo) << k;
    EXPECT_NEAR(r.bounds.hi[k], wb.hi[k], tolHi) << k;
  }
  EXPECT_NEAR(r.area, want.area, 1e-9 * std::abs(want.area));
  EXPECT_GT(r.area, 0);
  // The same vertices, bit for bit once rounded to the STL's float.
  EXPECT_EQ(r.vertices.size(), want.vertices.size());
  std::vector<Float2> onlyOurs, onlyTheirs;
  std::set_difference(r.vertices.begin(), r.vertices.end(), want.vertices.begin(),
                      want.vertices.end(), std::back_inserter(onlyOurs));
  std::set_difference(want.vertices.begin(), want.vertices.end(), r.vertices.begin(),
                      r.vertices.end(), std::back_inserter(onlyTheirs));
  EXPECT_TRUE(onlyOurs.empty() && onlyTheirs.empty())
      << onlyOurs.size() << " vertices only in csgrt's, " << onlyTheirs.size()
      << " only in openscad's" << (onlyOurs.empty() ? "" : "; first of csgrt's: ")
      << (onlyOurs.empty() ? 0.0 : onlyOurs[0].x) << " "
      << (onlyOurs.empty() ? 0.0 : onlyOurs[0].y);
}

struct Case {
  std::string scad;  // text(...) as written in the model
  TextSpec spec;
};

TextSpec Spec(const std::string& text) {
  TextSpec s;
  s.text = text;
  return s;
}

TEST(Text, MatchesOpenscadVertexForVertex) {
  if (!HaveOpenscad()) GTEST_SKIP() << "openscad is not on the PATH";
  std::vector<Case> cases;
  cases.push_back({"text(\"csgrt\", size = 10);", Spec("csgrt")});
  {
    TextSpec s = Spec("csgrt");
    s.halign = "center";
    cases.push_back({"text(\"csgrt\", halign = \"center\");", s});
    s.halign = "right";
    s.valign = "top";
    cases.push_back({"text(\"csgrt\", halign = \"right\", valign = \"top\");", s});
    s.halign = "left";
    s.valign = "center";
    cases.push_back({"text(\"csgrt\", valign = \"center\");", s});
    s.valign = "bottom";
    cases.push_back({"text(\"csgrt\", valign = \"bottom\");", s});
  }
  {
    TextSpec s = Spec("AV To.");
    s.spacing = 1.5;
    cases.push_back({"text(\"AV To.\", spacing = 1.5);", s});
    s.spacing = 0.7;
    s.size = 4.5;
    cases.push_back({"text(\"AV To.\", size = 4.5, spacing = 0.7);", s});
  }
  {
    TextSpec s = Spec("Hog");
    s.direction = "ttb";
    cases.push_back({"text(\"Hog\", direction = \"ttb\");", s});
    s.direction = "btt";
    s.valign = "center";
    s.halign = "center";
    cases.push_back(
        {"text(\"Hog\", direction = \"btt\", valign = \"center\", halign = \"center\");", s});
    s = Spec("Hog");
    s.direction = "rtl";
    s.halign = "right";
    cases.push_back({"text(\"Hog\", direction = \"rtl\", halign = \"right\");", s});
  }
  {
    TextSpec s = Spec("Quasi 8@&");
    s.res.fn = 4;
    cases.push_back({"text(\"Quasi 8@&\", $fn = 4);", s});
    s.res.fn = 64;
    cases.push_back({"text(\"Quasi 8@&\", $fn = 64);", s});
    s.res.fn = 0;
    s.res.fa = 5;
    s.res.fs = 0.3;
    s.size = 3;
    cases.push_back({"text(\"Quasi 8@&\", size = 3, $fa = 5, $fs = 0.3);", s});
  }
  {
    TextSpec s = Spec("Bold gray");
    s.font = "Liberation Sans:style=Bold";
    cases.push_back({"text(\"Bold gray\", font = \"Liberation Sans:style=Bold\");", s});
    s.font = "Liberation Serif:style=Italic";
    cases.push_back({"text(\"Bold gray\", font = \"Liberation Serif:style=Italic\");", s});
    s.font = "Liberation Sans";
    s.script = "latin";  // as OpenSCAD's documentation writes it
    s.size = 0.5;
    cases.push_back({"text(\"Bold gray\", 0.5, \"Liberation Sans\", script = \"latin\");", s});
    s.size = 10;
    s.font = "DejaVu Sans Mono";
    s.language = "de";
    s.script = "Latn";
    cases.push_back(
        {"text(\"Bold gray\", font = \"DejaVu Sans Mono\", language = \"de\", script = \"Latn\");",
         s});
  }
  {
    // Hebrew, whose direction (right to left) OpenSCAD detects from the letters.
    TextSpec s = Spec("\xd7\xa9\xd7\x9c\xd7\x95\xd7\x9d 12");
    s.font = "DejaVu Sans";
    cases.push_back({"text(\"\xd7\xa9\xd7\x9c\xd7\x95\xd7\x9d 12\", font = \"DejaVu Sans\");", s});
  }
  for (const Case& c : cases) ExpectSameAsOpenscad(c.spec, c.scad);
}

// openscad's .csg dump carries the direction and script it detected ("ltr"/"Latn", "rtl"/"Hebr";
// no script for digits): given explicitly they shape as the detection does.
TEST(Text, DetectedDirectionAndScriptEqualTheOnesOpenscadDumps) {
  struct Dumped {
    std::string text, font, direction, script;
  };
  for (const Dumped& d :
       {Dumped{"Hg", "", "ltr", "Latn"}, Dumped{"\xd7\xa9\xd7\x9c", "DejaVu Sans", "rtl", "Hebr"},
        Dumped{"12", "", "ltr", ""}}) {
    TextSpec detected = Spec(d.text);
    detected.font = d.font;
    TextSpec given = detected;
    given.direction = d.direction;
    given.script = d.script;
    const TextOutlines a = ShapeText(detected), b = ShapeText(given);
    EXPECT_FALSE(a.contours.empty());
    EXPECT_EQ(a.contours, b.contours) << d.text;
    EXPECT_TRUE(a.warnings.empty() && b.warnings.empty());
  }
  // Right to left really is another placement: the glyphs run the other way.
  TextSpec ltr = Spec("\xd7\xa9\xd7\x9c");
  ltr.font = "DejaVu Sans";
  ltr.direction = "ltr";
  TextSpec rtl = ltr;
  rtl.direction = "rtl";
  EXPECT_NE(ShapeText(ltr).contours, ShapeText(rtl).contours);
}

TEST(Text, DefaultFontAndExactMatchHaveNoFallback) {
  const TextOutlines t = ShapeText(Spec("x"));
  EXPECT_EQ(t.fallback, "");
  EXPECT_EQ(t.fontName, "Liberation Sans Regular");
  EXPECT_EQ(fs::path(t.fontFile).filename(), "LiberationSans-Regular.ttf");
  TextSpec bold = Spec("x");
  bold.font = "  liberation sans:style=bold ";
  const TextOutlines b = ShapeText(bold);
  EXPECT_EQ(b.fallback, "");
  EXPECT_EQ(b.fontName, "Liberation Sans Bold");
  EXPECT_TRUE(t.warnings.empty() && b.warnings.empty());
}

TEST(Text, UnknownFontFallsBackAsOpenscadDoesAndSaysSo) {
  TextSpec s = Spec("csgrt");
  s.font = "No Such Font Family";
  const TextOutlines t = ShapeText(s);
  EXPECT_NE(t.fallback.find("No Such Font Family"), std::string::npos) << t.fallback;
  EXPECT_NE(t.fallback.find(t.fontName), std::string::npos) << t.fallback;
  EXPECT_FALSE(t.contours.empty());
  // A family that exists in a style it does not have.
  s.font = "Liberation Sans:style=Condensed Black";
  const TextOutlines u = ShapeText(s);
  EXPECT_NE(u.fallback.find("Condensed Black"), std::string::npos) << u.fallback;
  if (!HaveOpenscad()) GTEST_SKIP() << "openscad is not on the PATH";
  s.font = "No Such Font Family";
  ExpectSameAsOpenscad(s, "text(\"csgrt\", font = \"No Such Font Family\");");
}

TEST(Text, UnknownAlignmentWarnsAndActsAsOpenscadDefault) {
  TextSpec s = Spec("Hg");
  const Paths2 plain = ShapeText(s).contours;
  s.halign = "middle";
  s.valign = "middle";
  s.direction = "up";
  const TextOutlines t = ShapeText(s);
  EXPECT_EQ(t.contours, plain);
  ASSERT_EQ(t.warnings.size(), 3u);
  EXPECT_NE(t.warnings[0].find("halign"), std::string::npos);
  EXPECT_NE(t.warnings[0].find("\"left\", \"right\" or \"center\""), std::string::npos);
  EXPECT_NE(t.warnings[0].find("'middle'"), std::string::npos);
  EXPECT_NE(t.warnings[1].find("valign"), std::string::npos);
  EXPECT_NE(t.warnings[1].find("\"baseline\", \"bottom\", \"top\" or \"center\""),
            std::string::npos);
  EXPECT_NE(t.warnings[2].find("direction"), std::string::npos);
  EXPECT_NE(t.warnings[2].find("'up'"), std::string::npos);
  if (!HaveOpenscad()) GTEST_SKIP() << "openscad is not on the PATH";
  const Reference r = RunOpenscad("text(\"Hg\", halign = \"middle\");");
  EXPECT_NE(r.stderrText.find("Unknown value for the halign parameter"), std::string::npos);
  ExpectSameAsOpenscad(s,
                       "text(\"Hg\", halign = \"middle\", valign = \"middle\", direction = "
                       "\"up\");");
}

TEST(Text, RefusesSizeSpacingAndDeviationItCannotUse) {
  // 1e308: the fourth letter's outline lies beyond the largest double.
  for (double size : {0.0, -1.0, std::nan(""), HUGE_VAL, 1e308}) {
    TextSpec s = Spec("aaaa");
    s.size = size;
    try {
      ShapeText(s);
      ADD_FAILURE() << "no error for size " << size;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("size"), std::string::npos) << e.what();
    }
  }
  TextSpec s = Spec("a");
  s.spacing = std::nan("");
  EXPECT_THROW(ShapeText(s), std::invalid_argument);
  s = Spec("a");
  s.maxDeviation = -1e-3;
  EXPECT_THROW(ShapeText(s), std::invalid_argument);
}

TEST(Text, EmptyAndSpaceOnlyTextHaveNoContours) {
  EXPECT_TRUE(ShapeText(Spec("")).contours.empty());
  EXPECT_TRUE(ShapeText(Spec("   ")).contours.empty());
}

// The true outline of one glyph placed at the origin (text of one letter, left, baseline), read
// from FreeType as OpenSCAD reads it, as dense samples of its lines and curves.
std::vector<Vec2> TrueOutlineSamples(const std::string& fontFile, char letter, double size,
                                     int perCurve, int* curves) {
  FT_Library lib;
  EXPECT_EQ(FT_Init_FreeType(&lib), 0);
  FT_Face face;
  EXPECT_EQ(FT_New_Face(lib, fontFile.c_str(), 0, &face), 0);
  FT_Set_Char_Size(face, 0, 100000, 100, 100);
  EXPECT_EQ(FT_Load_Char(face, static_cast<unsigned char>(letter), FT_LOAD_DEFAULT), 0);
  struct State {
    std::vector<Vec2> samples;
    Vec2 pen;
    double size;
    int per;
    int curves = 0;
    Vec2 P(const FT_Vector* v) const { return size * Vec2(v->x / 1e5, v->y / 1e5); }
  } st;
  st.size = size;
  st.per = perCurve;
  FT_Outline_Funcs f{};
  f.move_to = [](const FT_Vector* to, void* u) {
    auto* s = static_cast<State*>(u);
    s->pen = s->P(to);
    return 0;
  };
  f.line_to = [](const FT_Vector* to, void* u) {
    auto* s = static_cast<State*>(u);
    const Vec2 b = s->P(to);
    for (int i = 0; i <= s->per; ++i) s->samples.push_back(s->pen + (b - s->pen) * i / s->per);
    s->pen = b;
    return 0;
  };
  f.conic_to = [](const FT_Vector* c, const FT_Vector* to, void* u) {
    auto* s = static_cast<State*>(u);
    const Vec2 p0 = s->pen, p1 = s->P(c), p2 = s->P(to);
    for (int i = 0; i <= s->per; ++i) {
      const double t = double(i) / s->per;
      s->samples.push_back((1 - t) * (1 - t) * p0 + 2 * t * (1 - t) * p1 + t * t * p2);
    }
    s->pen = p2;
    ++s->curves;
    return 0;
  };
  f.cubic_to = [](const FT_Vector* c1, const FT_Vector* c2, const FT_Vector* to, void* u) {
    auto* s = static_cast<State*>(u);
    const Vec2 p0 = s->pen, p1 = s->P(c1), p2 = s->P(c2), p3 = s->P(to);
    for (int i = 0; i <= s->per; ++i) {
      const double t = double(i) / s->per, m = 1 - t;
      s->samples.push_back(m * m * m * p0 + 3 * m * m * t * p1 + 3 * m * t * t * p2 +
                           t * t * t * p3);
    }
    s->pen = p3;
    ++s->curves;
    return 0;
  };
  FT_Outline_Decompose(&face->glyph->outline, &f, &st);
  FT_Done_Face(face);
  FT_Done_FreeType(lib);
  *curves = st.curves;
  return st.samples;
}

double DistanceToPolylines(const Vec2& p, const Paths2& paths) {
  double best = HUGE_VAL;
  for (const auto& c : paths) {
    for (size_t i = 0; i < c.size(); ++i) {
      const Vec2 a = c[i], b = c[(i + 1) % c.size()];
      const Vec2 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * ab - p).norm());
    }
  }
  return best;
}

TEST(Text, MaxDeviationBoundsTheDistanceToTheTrueCurves) {
  for (const std::string font : {"Liberation Sans", "Liberation Serif:style=Italic"}) {
    for (double tol : {1e-2, 1e-3, 1e-4}) {
      for (char letter : {'O', 'S', 'g', '@', 'e'}) {
        TextSpec s = Spec(std::string(1, letter));
        s.font = font;
        s.size = 10;
        s.maxDeviation = tol;
        const TextOutlines t = ShapeText(s);
        int curves = 0;
        const std::vector<Vec2> samples =
            TrueOutlineSamples(t.fontFile, letter, s.size, 64, &curves);
        ASSERT_GT(curves, 0);
        double worst = 0;
        for (const Vec2& p : samples) worst = std::max(worst, DistanceToPolylines(p, t.contours));
        EXPECT_LE(worst, tol * (1 + 1e-9)) << font << " " << letter << " " << tol;
        // Not divided absurdly finely either: the bound is nearly reached somewhere.
        EXPECT_GE(worst, tol / 10) << font << " " << letter << " " << tol;
        // The division made more than one step per curve on the whole.
        size_t vertices = 0;
        for (const auto& c : t.contours) vertices += c.size();
        EXPECT_GT(vertices, static_cast<size_t>(curves));
      }
    }
  }
  // OpenSCAD's division is coarser: 4 steps per curve at size 10 deviate by far more than 1e-3.
  TextSpec s = Spec("O");
  const TextOutlines t = ShapeText(s);
  int curves = 0;
  double worst = 0;
  for (const Vec2& p : TrueOutlineSamples(t.fontFile, 'O', 10, 64, &curves)) {
    worst = std::max(worst, DistanceToPolylines(p, t.contours));
  }
  EXPECT_GT(worst, 1e-2);
}

// The division of single curves, cubics included (the installed fonts are all TrueType, whose
// curves are conics): random control polygons, the true curve sampled densely.
TEST(Text, DivideTextCurveKeepsConicsAndCubicsWithinTheBound) {
  std::mt19937 rng(20210131);
  std::uniform_real_distribution<double> coord(-5, 5);
  for (int degree : {2, 3}) {
    for (double tol : {1e-1, 1e-3, 1e-5}) {
      double worstRatio = 0;
      for (int trial = 0; trial < 50; ++trial) {
        std::vector<Vec2> p;
        for (int i = 0; i <= degree; ++i) p.emplace_back(coord(rng), coord(rng));
        std::vector<Vec2> poly{p[0]};
        for (const Vec2& v : DivideTextCurve(p, 4, tol)) poly.push_back(v);
        EXPECT_EQ(poly.back(), p.back());
        Paths2 open{poly};
        double worst = 0;
        for (int i = 0; i <= 2000; ++i) {
          const double t = i / 2000.0, m = 1 - t;
          const Vec2 b = degree == 2 ? Vec2(m * m * p[0] + 2 * m * t * p[1] + t * t * p[2])
                                     : Vec2(m * m * m * p[0] + 3 * m * m * t * p[1] +
                                            3 * m * t * t * p[2] + t * t * t * p[3]);
          // The polyline is open: its closing segment (last to first) is not part of it.
          double d = HUGE_VAL;
          for (size_t k = 0; k + 1 < poly.size(); ++k) {
            const Vec2 ab = poly[k + 1] - poly[k];
            const double u = std::clamp((b - poly[k]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
            d = std::min(d, (poly[k] + u * ab - b).norm());
          }
          worst = std::max(worst, d);
        }
        EXPECT_LE(worst, tol * (1 + 1e-9)) << degree << " " << tol << " " << trial;
        worstRatio = std::max(worstRatio, worst / tol);
      }
      // The bound is not wasteful: some curve comes within a factor 4 of it.
      EXPECT_GE(worstRatio, 0.25) << degree << " " << tol;
    }
  }
  // OpenSCAD's division: `steps` equal parameter steps whatever the curve.
  const std::vector<Vec2> c{Vec2(0, 0), Vec2(1, 2), Vec2(3, 2), Vec2(4, 0)};
  const std::vector<Vec2> q = DivideTextCurve(c, 4, 0);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_NEAR((q[1] - Vec2(2, 1.5)).norm(), 0, 1e-15);  // the cubic's midpoint
  EXPECT_NEAR((q[3] - c[3]).norm(), 0, 1e-15);
  EXPECT_THROW(DivideTextCurve({Vec2(0, 0), Vec2(1, 1)}, 4, 0), std::invalid_argument);
}

TEST(Text, ThreadsShapeConcurrentlyWithTheSameResult) {
  TextSpec s = Spec("Concurrent text 123");
  s.font = "Liberation Serif";
  const Paths2 want = ShapeText(s).contours;
  std::vector<Paths2> got(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      for (int k = 0; k < 5; ++k) got[i] = ShapeText(s).contours;
    });
  }
  for (auto& th : threads) th.join();
  for (const Paths2& g : got) EXPECT_EQ(g, want);
}

TEST(Text, ShapingAHundredCharactersTakes) {
  TextSpec s;
  for (int i = 0; i < 10; ++i) s.text += "csgrt text";
  ASSERT_EQ(s.text.size(), 100u);
  ShapeText(s);  // fontconfig's one-time initialisation is not part of the figure
  const int runs = 20;
  const auto t0 = std::chrono::steady_clock::now();
  size_t contours = 0;
  for (int i = 0; i < runs; ++i) contours += ShapeText(s).contours.size();
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
      runs;
  // The part every call pays whatever its text: font lookup, FreeType's face, HarfBuzz's font.
  TextSpec one;
  one.text = "c";
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < runs; ++i) ShapeText(one);
  const double msOne =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count() /
      runs;
  std::cout << "shaping 100 characters (font lookup, shaping, outlines): " << ms << " ms, "
            << contours / runs << " contours; one character: " << msOne << " ms\n";
  RecordProperty("ms_per_100_characters", std::to_string(ms));
  EXPECT_LT(ms, 1000);
}

}  // namespace
}  // namespace csgrt
