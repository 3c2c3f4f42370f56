// The readers' shared toolkit: the lexer, the number parser, the limit wording, the polygon
// triangulator; and what it changed for the mesh files (concave faces, maxFileBytes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <clocale>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/tree.h"
#include "render/readers/lexer.h"
#include "render/readers/limits.h"
#include "render/readers/mesh_io.h"
#include "render/readers/numbers.h"
#include "render/readers/scene_load.h"
#include "render/readers/triangulate.h"
#include "render/scratch_files.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(auto&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---- lexer --------------------------------------------------------------------------------------

TEST(Lexer, WordsWithBracesSplitOffAndTheirPlaces) {
  Lexer lex("Group {numObjects 1\n  Sphere{ center 0 0 0 }}", "s.txt",
            LexerOptions{.punctuation = "{}"});
  std::vector<std::string> texts;
  std::vector<std::pair<int, int>> places;
  for (Token t = lex.Next(); t.kind != TokenKind::kEnd; t = lex.Next()) {
    texts.emplace_back(t.text);
    places.emplace_back(t.line, t.column);
  }
  const std::vector<std::string> want = {"Group",  "{", "numObjects", "1", "Sphere", "{",
                                         "center", "0", "0",          "0", "}",      "}"};
  EXPECT_EQ(texts, want);
  EXPECT_EQ(places[1], std::make_pair(1, 7));
  EXPECT_EQ(places[2], std::make_pair(1, 8));
  EXPECT_EQ(places[4], std::make_pair(2, 3));
  EXPECT_EQ(places[5], std::make_pair(2, 9));
}

TEST(Lexer, CTokensCommentsAndStrings) {
  Lexer lex("cube(size = 1.5e2); // gone\n/* also\n gone */ color(\"re\\\"d\") x", "m.csg",
            LexerOptions{.punctuation = "();=", .cComments = true, .cTokens = true});
  Token t = lex.Next();
  EXPECT_EQ(t.kind, TokenKind::kIdent);
  EXPECT_EQ(t.text, "cube");
  lex.Next();  // (
  lex.Next();  // size
  EXPECT_TRUE(lex.Next().Is("="));
  t = lex.Next();
  EXPECT_EQ(t.kind, TokenKind::kNumber);
  EXPECT_EQ(lex.Number(t, "size"), 150);
  lex.Next();  // )
  lex.Next();  // ;
  t = lex.Next();
  EXPECT_EQ(t.text, "color");
  EXPECT_EQ(t.line, 3);
  EXPECT_EQ(t.column, 10);
  lex.Next();
  t = lex.Next();
  EXPECT_EQ(t.kind, TokenKind::kString);
  EXPECT_EQ(Lexer::StringValue(t), "re\"d");
  EXPECT_EQ(ErrorOf([] {
              Lexer l("a /* never", "m.csg", LexerOptions{.cComments = true, .cTokens = true});
              l.Next();
              l.Next();
            }),
            "m.csg:1:3: unterminated comment");
}

TEST(Lexer, LineByLineWithComments) {
  Lexer lex("v 1 2 3 # a comment\n\nf 1#2\n", "m.obj", LexerOptions{.lineComment = '#'});
  std::vector<Token> tok;
  ASSERT_TRUE(lex.NextLine(tok));
  EXPECT_EQ(tok.size(), 4u);
  EXPECT_EQ(lex.lastLine(), 1);
  ASSERT_TRUE(lex.NextLine(tok));
  EXPECT_TRUE(tok.empty());
  ASSERT_TRUE(lex.NextLine(tok));
  ASSERT_EQ(tok.size(), 2u);  // the comment cuts "1#2"
  EXPECT_EQ(tok[1].text, "1");
  EXPECT_EQ(lex.lastLine(), 3);
  EXPECT_FALSE(lex.NextLine(tok));
}

// ---- numbers ------------------------------------------------------------------------------------

TEST(Numbers, FiniteOnlyAndLocated) {
  double d = 0;
  EXPECT_EQ(ScanNumber("+1.5", &d), NumberStatus::kOk);
  EXPECT_EQ(d, 1.5);
  EXPECT_EQ(ScanNumber("-2e3", &d), NumberStatus::kOk);
  EXPECT_EQ(d, -2000);
  EXPECT_EQ(ScanNumber("1e-400", &d), NumberStatus::kOk);  // underflow reads as zero
  EXPECT_EQ(d, 0);
  EXPECT_EQ(ScanNumber("1e999", &d), NumberStatus::kOutOfRange);
  EXPECT_EQ(ScanNumber("-1e999", &d), NumberStatus::kOutOfRange);
  EXPECT_EQ(ScanNumber("inf", &d), NumberStatus::kNotFinite);
  EXPECT_EQ(ScanNumber("nan", &d), NumberStatus::kNotFinite);
  EXPECT_EQ(ScanNumber("1,5", &d), NumberStatus::kMalformed);
  EXPECT_EQ(ScanNumber("+-1", &d), NumberStatus::kMalformed);
  EXPECT_EQ(ScanNumber("", &d), NumberStatus::kMalformed);
  EXPECT_EQ(ErrorOf([] {
              ParseNumber("x1", SourceLoc{"f", 2, 3}, "radius");
            }),
            "f:2:3: expected a number for radius, found \"x1\"");
  EXPECT_EQ(ErrorOf([] {
              ParseNumber("1e999", SourceLoc{"f", 2, 3}, "radius");
            }),
            "f:2:3: expected a finite number for radius, found \"1e999\" (out of range)");
  EXPECT_EQ(ErrorOf([] {
              ParseCount("-3", SourceLoc{"f", 1, 1}, "the count");
            }),
            "f:1:1: expected the count (a non-negative whole number), found \"-3\"");
  EXPECT_EQ(ErrorOf([] {
              ParseInteger("12", SourceLoc{"f", 1, 1}, "n", 0, 10);
            }),
            "f:1:1: expected n (a whole number from 0 to 10), found \"12\"");
}

TEST(Numbers, TheLocaleDoesNotChangeThem) {
  // A locale whose decimal separator is ',' (strtod would stop at the '.').
  const char* old = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = old ? old : "C";
  bool switched = false;
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"})
    if (std::setlocale(LC_NUMERIC, name)) {
      switched = true;
      break;
    }
  double d = 0;
  EXPECT_EQ(ScanNumber("2.25", &d), NumberStatus::kOk);
  EXPECT_EQ(d, 2.25);
  std::setlocale(LC_NUMERIC, saved.c_str());
  if (!switched) GTEST_SKIP() << "no locale with a decimal comma is installed";
}

TEST(Numbers, FormatIsShortAndExact) {
  EXPECT_EQ(FormatNumber(100000), "100000");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(-1e300), "-1e+300");
  EXPECT_EQ(FormatNumber(kInf), "inf");
  EXPECT_EQ(Quote(std::string("a\nb")), "\"a?b\"");
}

// ---- limits -------------------------------------------------------------------------------------

TEST(LimitWording, OneWordingForEveryLimit) {
  EXPECT_EQ(LimitMessage("the scene has too many shapes", "maxNodes", 20),
            "the scene has too many shapes: limit maxNodes = 20 exceeded (raise with --limit "
            "maxNodes=...)");
  EXPECT_NO_THROW(CheckLimit(20, 20, "maxNodes", SourceLoc{"f"}, "x"));
  EXPECT_EQ(ErrorOf([] {
              CheckLimit(21, 20, "maxNodes", SourceLoc{"f", 3, 4}, "x");
            }),
            "f:3:4: x: limit maxNodes = 20 exceeded (raise with --limit maxNodes=...)");
  SceneLimits s;
  s.maxMeshVertices = 5;
  s.maxMeshTriangles = 6;
  s.maxFileBytes = 7;
  const MeshLimits m = MeshLimitsOf(s);
  EXPECT_EQ(m.maxVertices, 5u);
  EXPECT_EQ(m.maxTriangles, 6u);
  EXPECT_EQ(m.maxFileBytes, 7u);
}

// ---- triangulator -------------------------------------------------------------------------------

// An L in the z = 0 plane, counter-clockwise, listed from the corner (2, 1) next to the notch:
// a fan from there covers the notch (1..2) x (1..2).
std::vector<Vec3> LPoints() {
  return {Vec3(2, 1, 0), Vec3(1, 1, 0), Vec3(1, 2, 0), Vec3(0, 2, 0), Vec3(0, 0, 0), Vec3(2, 0, 0)};
}

bool InTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  auto side = [](const Vec3& u, const Vec3& v, const Vec3& q) {
    return (v.x() - u.x()) * (q.y() - u.y()) - (v.y() - u.y()) * (q.x() - u.x());
  };
  return side(a, b, p) > 0 && side(b, c, p) > 0 && side(c, a, p) > 0;
}

TEST(Triangulator, ConcavePolygonKeepsItsNotchOpen) {
  const std::vector<Vec3> pts = LPoints();
  const std::vector<uint32_t> face = {0, 1, 2, 3, 4, 5};
  std::vector<std::array<uint32_t, 3>> tris;
  PolygonTriangulator().Triangulate(pts, face, tris);
  ASSERT_EQ(tris.size(), 4u);
  double area = 0;
  for (const auto& t : tris) {
    const Vec3 &a = pts[t[0]], &b = pts[t[1]], &c = pts[t[2]];
    const double twice = (b - a).cross(c - a).z();
    EXPECT_GT(twice, 0) << "orientation kept";
    area += twice / 2;
    EXPECT_FALSE(InTriangle(Vec3(1.1, 1.8, 0), a, b, c)) << "a triangle covers the notch";
    EXPECT_FALSE(InTriangle(Vec3(1.5, 1.5, 0), a, b, c)) << "a triangle covers the notch";
  }
  EXPECT_DOUBLE_EQ(area, 3.0);  // the L's area
}

TEST(Triangulator, ConvexPolygonIsTheFanFromItsFirstVertex) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  const std::vector<uint32_t> face = {0, 1, 2, 3};
  std::vector<std::array<uint32_t, 3>> tris;
  PolygonTriangulator().Triangulate(pts, face, tris);
  ASSERT_EQ(tris.size(), 2u);
  EXPECT_EQ(tris[0], (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(tris[1], (std::array<uint32_t, 3>{0, 2, 3}));
}

// ---- mesh files ---------------------------------------------------------------------------------

class ReaderFiles : public csgrt::testing::ScratchFiles {
 protected:
  ReaderFiles() : ScratchFiles("csgrt_toolkit") {}
};

// The L extruded from z = 0 to z = 1, its caps one concave polygon each, as OBJ or OFF.
std::string LPrism(bool obj) {
  const std::vector<Vec3> l = LPoints();
  std::string s = obj ? "" : "OFF\n12 8 0\n";
  for (int z = 0; z < 2; ++z)
    for (const Vec3& p : l)
      s += (obj ? "v " : "") + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
           std::to_string(z) + "\n";
  const int base = obj ? 1 : 0;
  auto face = [&](std::vector<int> idx) {
    s += obj ? "f" : std::to_string(idx.size());
    for (int i : idx) s += " " + std::to_string(i + base);
    s += "\n";
  };
  face({6, 7, 8, 9, 10, 11});  // top, counter-clockwise from +z
  face({5, 4, 3, 2, 1, 0});    // bottom, counter-clockwise from -z
  for (int i = 0; i < 6; ++i) face({i, (i + 1) % 6, (i + 1) % 6 + 6, i + 6});
  return s;
}

TEST_F(ReaderFiles, ConcaveObjAndOffFacesTriangulateCorrectly) {
  for (const char* ext : {"obj", "off"}) {
    Write(std::string("l.") + ext, LPrism(std::string(ext) == "obj"));
    const std::string scene =
        Write("l.json", "{\"scene\": {\"mesh\": {\"file\": \"l." + std::string(ext) + "\"}}}");
    LoadOptions o;
    o.printWarnings = false;
    const CsgTree tree = CompileSceneTree(LoadScene(scene, o));
    SpanList spans;
    EvalScratch scratch;
    // Down through the notch: nothing there.
    for (const Vec3& xy : {Vec3(1.1, 1.8, 0), Vec3(1.5, 1.5, 0), Vec3(1.9, 1.1, 0)}) {
      tree.Spans(Ray{Vec3(xy.x(), xy.y(), 5), Vec3(0, 0, -1)}, TRange{}, spans, scratch);
      EXPECT_EQ(spans.size(), 0u) << ext << ": a ray through the notch at " << ToString(xy);
    }
    // Down through the L's arms: the whole height.
    for (const Vec3& xy : {Vec3(0.5, 1.5, 0), Vec3(1.5, 0.5, 0), Vec3(0.5, 0.5, 0)}) {
      tree.Spans(Ray{Vec3(xy.x(), xy.y(), 5), Vec3(0, 0, -1)}, TRange{}, spans, scratch);
      ASSERT_EQ(spans.size(), 1u) << ext << " at " << ToString(xy);
      EXPECT_NEAR(spans[0].in.t, 4, 1e-12);
      EXPECT_NEAR(spans[0].out.t, 5, 1e-12);
    }
  }
}

TEST_F(ReaderFiles, JsonMeshesHonourMaxFileBytes) {
  const std::string mesh = Write("big.obj", LPrism(true) + std::string(5000, '\n'));
  const std::string scene = Write("m.json", "{\"scene\":\n {\"mesh\": {\"file\": \"big.obj\"}}}");
  LoadOptions o;
  o.printWarnings = false;
  EXPECT_NO_THROW(LoadScene(scene, o));
  o.limits.maxFileBytes = 4000;  // the scene fits, the mesh does not
  const std::string e = ErrorOf([&] { LoadScene(scene, o); });
  EXPECT_NE(e.find(mesh + ": the file is too large: limit maxFileBytes = 4000 exceeded"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("(mesh used at " + scene + ":2:20)"), std::string::npos) << e;
}

}  // namespace
}  // namespace csgrt
