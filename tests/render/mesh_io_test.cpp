// Mesh files: each format round-trips a cube, the format features load, and every error path is
// an InputError on the right line (binary STL: the right byte offset).
#include "render/readers/mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "primitives/test_meshes.h"

namespace csgrt {
namespace {

PolyMesh UnitCube() { return testing::BoxMesh(Vec3::Zero(), Vec3::Ones()); }

// Triangles as coordinate triples, each rotated to start at its smallest vertex, sorted: equal
// for meshes with the same oriented triangles whatever the vertex numbering.
std::vector<std::array<std::array<double, 3>, 3>> Canonical(const PolyMesh& m) {
  std::vector<std::array<std::array<double, 3>, 3>> out;
  for (const auto& t : m.triangles) {
    std::array<std::array<double, 3>, 3> c;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) c[k][i] = m.vertices[t[k]][i];
    const int lo = int(std::min_element(c.begin(), c.end()) - c.begin());
    std::rotate(c.begin(), c.begin() + lo, c.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("csgrt_mesh_io_" + name)).string();
}

// The error's line (and message) for bad input.
InputError ErrorOf(std::string_view text, MeshFormat f, const MeshLimits& limits = {}) {
  try {
    ParseMesh(text, f, "bad", limits);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, 0, "");
}

TEST(MeshIo, EachFormatRoundTripsACube) {
  const PolyMesh cube = UnitCube();
  for (const char* ext : {".obj", ".off", ".stl"}) {
    const std::string path = TempPath(std::string("cube") + ext);
    SaveMesh(cube, path);
    const PolyMesh back = LoadMesh(path);
    EXPECT_EQ(back.vertices.size(), 8u) << ext;  // STL: identical vertices merged
    EXPECT_EQ(Canonical(back), Canonical(cube)) << ext;
    const auto solid = LoadSolidMesh(path);
    EXPECT_EQ(solid->TriangleCount(), 12u);
    EXPECT_TRUE(solid->Contains(Vec3(0.5, 0.5, 0.5)));
    std::remove(path.c_str());
  }
  std::ostringstream ascii;
  WriteStlAscii(cube, ascii);
  const PolyMesh back = ParseMesh(ascii.str(), MeshFormat::kStl, "ascii.stl");
  EXPECT_EQ(back.vertices.size(), 8u);
  EXPECT_EQ(Canonical(back), Canonical(cube));
}

TEST(MeshIo, DoublePrecisionSurvivesTextFormats) {
  PolyMesh m = UnitCube();
  for (Vec3& v : m.vertices) v = v * 0.1 + Vec3(1.0 / 3, 2.0 / 7, 1e-17);
  for (MeshFormat f : {MeshFormat::kObj, MeshFormat::kOff}) {
    std::ostringstream s;
    f == MeshFormat::kObj ? WriteObj(m, s) : WriteOff(m, s);
    EXPECT_EQ(Canonical(ParseMesh(s.str(), f, "m")), Canonical(m));
  }
}

TEST(MeshIo, ObjFeatures) {
  // Comments, other statements, v/vt/vn forms, a quad, negative (relative) indices.
  const std::string obj =
      "# a tetrahedron-topped square\nmtllib x.mtl\no thing\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0   # trailing comment\nv 0 1 0\nv 0.5 0.5 1 1.0\n"
      "vt 0 0\nvn 0 0 1\ng g1\ns off\nusemtl red\n"
      "f 1/1/1 4/1/1 3/1/1 2/1/1\n"
      "f -5//1 -4//1 -1//1\nf 2/1 3/1 5/1\nf -3 -2 -1\nf 4 1 5\n";
  const PolyMesh m = ParseMesh(obj, MeshFormat::kObj, "t.obj");
  ASSERT_EQ(m.vertices.size(), 5u);
  ASSERT_EQ(m.triangles.size(), 6u);
  EXPECT_EQ(m.triangles[0], (std::array<uint32_t, 3>{0, 3, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<uint32_t, 3>{0, 2, 1}));
  EXPECT_EQ(m.triangles[2], (std::array<uint32_t, 3>{0, 1, 4}));
  EXPECT_EQ(m.triangles[4], (std::array<uint32_t, 3>{2, 3, 4}));
  const Mesh solid(m);  // closed and outward
  EXPECT_FALSE(solid.Reoriented());
}

TEST(MeshIo, OffFeatures) {
  const std::string off =
      "# comment first\nCOFF\n# counts next\n5 5 0\n"
      "0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n1 1 0 255 0 0 255\n0 1 0 255 0 0 255\n"
      "\n0.5 0.5 1 255 0 0 255 # apex\n"
      "4 0 3 2 1 0.5 0.5 0.5\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n";
  const PolyMesh m = ParseMesh(off, MeshFormat::kOff, "t.off");
  EXPECT_EQ(m.vertices.size(), 5u);
  EXPECT_EQ(m.triangles.size(), 6u);
  EXPECT_NO_THROW(Mesh{m});
  // Header and counts on one line.
  EXPECT_EQ(ParseMesh("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::kOff, "x")
                .triangles.size(),
            1u);
}

TEST(MeshIo, ObjErrorsNameTheLine) {
  struct Case {
    const char* text;
    int line, column;
    const char* words;
  } cases[] = {
      {"v 0 0 0\nv 1 x 0\n", 2, 5, "number"},
      {"v 0 0\n", 1, 6, "three coordinates"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, 7, "out of range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", 4, 7, "out of range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", 4, 7, "non-zero"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 4, 6, "at least three"},
      {"v 0 0 0\nv 1 0 nan\n", 2, 7, "finite"},
      {"v 0 0 0\nv 1 0 inf\n", 2, 7, "finite"},
      {"v 0 0 0\nv 1e999 0 0\n", 2, 3, "number"},
      {"# nothing\n", 0, 0, "no triangles"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf(c.text, MeshFormat::kObj);
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_EQ(e.column(), c.column) << c.text << e.what();
    EXPECT_NE(e.message().find(c.words), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), "bad");
  }
}

TEST(MeshIo, OffErrorsNameTheLine) {
  struct Case {
    const char* text;
    int line;
    const char* words;
  } cases[] = {
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n", 5, "end of file"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n", 6, "end of file"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", 6, "out of range"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", 6, "expected 4 vertex indices"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", 6, "at least 3"},
      {"OFF\n3 1 0\n0 0 0\n1 -inf 0\n0 1 0\n3 0 1 2\n", 4, "finite"},
      {"OFF\nthree 1 0\n", 2, "vertex count"},
      {"4OFF\n3 1 0\n", 1, "unsupported"},
      {"# only a comment\n", 2, "end of file"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf(c.text, MeshFormat::kOff);
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_NE(e.message().find(c.words), std::string::npos) << e.what();
  }
}

TEST(MeshIo, AsciiStlErrorsNameTheLine) {
  const std::string good =
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
      "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
  EXPECT_EQ(ParseMesh(good, MeshFormat::kStl, "t").triangles.size(), 1u);
  struct Case {
    std::string text;
    int line;
    const char* words;
  } cases[] = {
      {good.substr(0, good.find("  endloop")), 7, "end of file"},
      {std::string(good).replace(good.find("vertex 1"), 6, "vertx "), 5, "'vertex'"},
      {std::string(good).replace(good.find("1 0 0"), 1, "q"), 5, "number"},
      {std::string(good).replace(good.find("0 1 0"), 1, "nan"), 6, "finite"},
      {std::string(good).replace(good.find("endfacet"), 8, "endfacex"), 8, "'endfacet'"},
      {"solid t\n bogus\n", 2, "'facet' or 'endsolid'"},
  };
  for (const Case& c : cases) {
    const InputError e = ErrorOf(c.text, MeshFormat::kStl);
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_NE(e.message().find(c.words), std::string::npos) << e.what();
  }
}

TEST(MeshIo, BinaryStlErrorsNameTheByte) {
  std::ostringstream s;
  WriteStlBinary(UnitCube(), s);
  const std::string good = s.str();
  ASSERT_EQ(good.size(), 84u + 50 * 12);
  // Truncated in the middle of triangle 5: the size no longer matches, so it is read as
  // binary (it does not start with "solid") and reported as truncated.
  InputError e = ErrorOf(good.substr(0, 84 + 50 * 5 + 20), MeshFormat::kStl);
  EXPECT_NE(e.message().find("byte 354"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("truncated"), std::string::npos) << e.what();
  e = ErrorOf(good.substr(0, 50), MeshFormat::kStl);
  EXPECT_NE(e.message().find("truncated"), std::string::npos) << e.what();
  e = ErrorOf(good + "xx", MeshFormat::kStl);
  EXPECT_NE(e.message().find("byte 684"), std::string::npos) << e.what();
  // A NaN in triangle 3, vertex 1, y.
  std::string nan = good;
  const float qnan = std::numeric_limits<float>::quiet_NaN();
  const size_t off = 84 + 50 * 3 + 12 + 12 * 1 + 4;
  std::memcpy(&nan[off], &qnan, 4);
  e = ErrorOf(nan, MeshFormat::kStl);
  EXPECT_NE(e.message().find("byte " + std::to_string(off)), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("finite"), std::string::npos) << e.what();
  // A hostile count: refused before anything is allocated.
  std::string huge = good;
  const uint32_t n = 0xffffffffu;
  std::memcpy(&huge[80], &n, 4);
  e = ErrorOf(huge, MeshFormat::kStl);
  EXPECT_NE(e.message().find("too many triangles"), std::string::npos) << e.what();
}

TEST(MeshIo, LimitsAreEnforced) {
  const MeshLimits small{4, 2};
  std::ostringstream obj, off, stl;
  WriteObj(UnitCube(), obj);
  WriteOff(UnitCube(), off);
  WriteStlBinary(UnitCube(), stl);
  InputError e = ErrorOf(obj.str(), MeshFormat::kObj, small);
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(e.message().find("too many vertices"), std::string::npos);
  e = ErrorOf(off.str(), MeshFormat::kOff, small);
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.message().find("too many vertices"), std::string::npos);
  e = ErrorOf(stl.str(), MeshFormat::kStl, MeshLimits{100, 2});
  EXPECT_NE(e.message().find("too many triangles"), std::string::npos);
  e = ErrorOf(obj.str(), MeshFormat::kObj, MeshLimits{100, 2});
  EXPECT_NE(e.message().find("too many triangles"), std::string::npos);
}

TEST(MeshIo, FilesAndSolidsReportAsInputErrors) {
  EXPECT_THROW(LoadMesh(TempPath("missing.obj")), InputError);
  EXPECT_THROW(LoadMesh(TempPath("mesh.ply")), InputError);
  // An open mesh (a cube missing a face) loads, but is not a solid.
  PolyMesh open = UnitCube();
  open.triangles.resize(10);
  const std::string path = TempPath("open.off");
  SaveMesh(open, path);
  EXPECT_EQ(LoadMesh(path).triangles.size(), 10u);
  try {
    LoadSolidMesh(path);
    FAIL() << "open mesh accepted as a solid";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.message().find("not closed"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(MeshIo, ExampleMeshesAreSolids) {
  for (const char* name : {"icosphere.off", "cube.stl", "lowpoly_blob.obj"}) {
    const std::string path = std::string(CSGRT_SOURCE_DIR) + "/examples/meshes/" + name;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const auto m = LoadSolidMesh(path);
    EXPECT_GT(m->TriangleCount(), 0u) << name;
    EXPECT_FALSE(m->Reoriented()) << name;
    EXPECT_TRUE(m->Contains(m->Bounds().Center())) << name;
  }
}

}  // namespace
}  // namespace csgrt
