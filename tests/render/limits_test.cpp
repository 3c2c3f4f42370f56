// Every input limit (render/readers/limits.h: SceneLimits, MeshLimits) stops a file that exceeds
// it with the limit's one message naming it, for every reader that has it;
// and every reader's error comes out of the csgrt command as FILE:LINE:COL: message, status 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "csg/base/input_error.h"
#include "render/cli/scene_options.h"
#include "render/readers/mesh_io.h"
#include "render/readers/scene_load.h"
#include "render/scratch_files.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;

class Limits : public csgrt::testing::ScratchFiles {
 protected:
  Limits() : ScratchFiles("csgrt_limits") {}

  // LoadScene's InputError message (what() is FILE:LINE:COL: message); "" when it loads.
  static std::string LoadError(const std::string& path, const LoadOptions& options) {
    try {
      LoadScene(path, options);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  struct Result {
    int status;
    std::string err;
  };
  Result Csgrt(const std::string& args, const std::string& input = "") {
    const std::string binary = std::string(CSGRT_BINARY_DIR) + "/csgrt";
    EXPECT_TRUE(fs::exists(binary)) << binary << " is missing: build the csgrt target first";
    const fs::path in = dir_ / "stdin.txt", err = dir_ / "stderr.txt";
    std::ofstream(in) << input;
    const std::string cmd = "'" + binary + "' " + args + " < '" + in.string() +
                            "' > /dev/null 2> '" + err.string() + "'";
    const int raw = std::system(cmd.c_str());
    std::ifstream f(err);
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1,
            std::string(std::istreambuf_iterator<char>(f), {})};
  }
};

std::string Repeat(const std::string& s, size_t n) {
  std::string r;
  r.reserve(s.size() * n);
  for (size_t i = 0; i < n; ++i) r += s;
  return r;
}

#define EXPECT_HAS(haystack, needle)                    \
  EXPECT_NE((haystack).find(needle), std::string::npos) \
      << "missing \"" << (needle) << "\" in: " << (haystack)

// ---- nesting depth ------------------------------------------------------------------------------

TEST_F(Limits, JsonNestingDepth) {
  // 30 unions: about 60 JSON levels (each union is an object and an array).
  const std::string deep = "{\"scene\": " + Repeat("{\"union\": [", 30) +
                           "{\"sphere\": {\"radius\": 1}}" + Repeat("]}", 30) + "}";
  const std::string path = Write("deep.json", deep);
  LoadOptions o;
  EXPECT_EQ(LoadError(path, o), "");
  o.limits.maxDepth = 40;
  const std::string e = LoadError(path, o);
  EXPECT_HAS(e, path + ":1:");
  EXPECT_HAS(e, "maxDepth");
  // A hostile depth with the default limit: an error, not a stack overflow.
  const std::string hostile = Write("hostile.json", "{\"scene\": " + Repeat("[", 1'000'000));
  EXPECT_HAS(LoadError(hostile, {}), "maxDepth");
}

TEST_F(Limits, OpenScadNestingDepth) {
  const std::string path =
      Write("deep.csg", Repeat("union() {\n", 30) + "sphere(r = 1);\n" + Repeat("}\n", 30));
  LoadOptions o;
  EXPECT_EQ(LoadError(path, o), "");
  o.limits.maxDepth = 20;
  const std::string e = LoadError(path, o);
  EXPECT_HAS(e, path + ":21:");  // the union that goes one level too deep
  EXPECT_HAS(e, "maxDepth");
  const std::string hostile = Write("hostile.csg", Repeat("union(){", 1'000'000));
  EXPECT_HAS(LoadError(hostile, {}), "maxDepth");
}

TEST_F(Limits, Mit6837NestingDepth) {
  const std::string group = "Group {\nnumObjects 1\n";
  const std::string path = Write(
      "deep.txt", Repeat(group, 30) + "Sphere { center 0 0 0 radius 1 }\n" + Repeat("}\n", 30));
  LoadOptions o;
  EXPECT_EQ(LoadError(path, o), "");
  o.limits.maxDepth = 20;
  const std::string e = LoadError(path, o);
  EXPECT_HAS(e, path + ":");
  EXPECT_HAS(e, "maxDepth");
  const std::string hostile = Write("hostile.txt", Repeat("Group { numObjects 1 ", 300'000));
  EXPECT_HAS(LoadError(hostile, {}), "maxDepth");
}

// ---- node count ---------------------------------------------------------------------------------

TEST_F(Limits, NodeCountInEveryReader) {
  std::string json = "{\"scene\": {\"union\": [";
  std::string csg = "union() {\n";
  std::string mit = "Group {\nnumObjects 50\n";
  for (int i = 0; i < 50; ++i) {
    json += std::string(i ? "," : "") + "{\"sphere\": {\"center\": [" + std::to_string(i) +
            ", 0, 0], \"radius\": 0.4}}";
    csg += "translate([" + std::to_string(i) + ", 0, 0]) sphere(r = 0.4);\n";
    mit += "Sphere { center " + std::to_string(i) + " 0 0 radius 0.4 }\n";
  }
  json += "]}}";
  csg += "}\n";
  mit += "}\n";
  for (const std::string& path :
       {Write("n.json", json), Write("n.csg", csg), Write("n.txt", mit)}) {
    LoadOptions o;
    EXPECT_EQ(LoadError(path, o), "") << path;
    o.limits.maxNodes = 20;
    const std::string e = LoadError(path, o);
    EXPECT_HAS(e, path + ":");
    EXPECT_HAS(e, "maxNodes");
  }
}

// ---- image size and samples ---------------------------------------------------------------------

TEST_F(Limits, ImageSizeAndSamplesInTheScene) {
  auto scene = [&](const std::string& image) {
    return Write("img.json",
                 "{\"image\": " + image + ",\n \"scene\": {\"sphere\": {\"radius\": 1}}}");
  };
  LoadOptions o;
  EXPECT_EQ(LoadError(scene("{\"width\": 640, \"height\": 480, \"samples\": 4}"), o), "");
  EXPECT_HAS(
      LoadError(scene("{\"width\": 20000}"), o),
      "img.json:1:21: \"width\" is 20000: limit maxWidth = 16384 exceeded (raise with --limit "
      "maxWidth=...)");
  EXPECT_HAS(LoadError(scene("{\"height\": 20000}"), o), "maxHeight");
  EXPECT_HAS(LoadError(scene("{\"width\": 16000, \"height\": 16000}"), o), "maxPixels");
  EXPECT_HAS(LoadError(scene("{\"samples\": 5000}"), o), "maxSamples");
  o.limits.maxSamples = 2;
  EXPECT_HAS(LoadError(scene("{\"samples\": 4}"), o), "limit maxSamples = 2 exceeded");
}

TEST_F(Limits, ImageSizeAndSamplesOnTheCommandLine) {
  const std::string scene = Write("s.json", "{\"scene\": {\"sphere\": {\"radius\": 1}}}");
  const std::string out = (dir_ / "o.png").string();
  Result r = Csgrt("render " + scene + " -o " + out + " --imgsize 20000,10");
  EXPECT_EQ(r.status, 2);
  EXPECT_HAS(r.err, "--imgsize 20000x10 is outside");
  r = Csgrt("render " + scene + " -o " + out + " --samples 5000");
  EXPECT_EQ(r.status, 2);
  EXPECT_HAS(r.err, "--samples must be 1 .. 4096");
  // --limit raises a limit for one run, and lowers one.
  r = Csgrt("render " + scene + " -o " + out + " --imgsize 8,8 --limit maxWidth=4");
  EXPECT_EQ(r.status, 2);
  EXPECT_HAS(r.err, "outside 1x1 .. 4x16384");
  r = Csgrt("render " + scene + " -o " + out +
            " --imgsize 8,8 --samples 5000 --limit maxSamples=5000");
  EXPECT_EQ(r.status, 0) << r.err;
  r = Csgrt("render " + scene + " -o " + out + " --limit maxNodez=3");
  EXPECT_EQ(r.status, 2);
  EXPECT_HAS(r.err, "<command line>: --limit maxNodez=3: unknown limit");
}

TEST(LimitOption, ParsesEveryNameAndRejectsBadValues) {
  SceneLimits l;
  SetSceneLimit("maxNodes=1e7", &l);
  EXPECT_EQ(l.maxNodes, 10'000'000u);
  SetSceneLimit("maxDepth=12", &l);
  EXPECT_EQ(l.maxDepth, 12u);
  SetSceneLimit("maxWidth=2147483647", &l);
  EXPECT_EQ(l.maxWidth, 2147483647);
  for (const char* bad : {"maxWidth=2147483648", "maxNodes=0", "maxNodes=-3", "maxNodes=1.5",
                          "maxNodes=", "maxNodes", "maxNodes=nan", "maxNodes=inf", "nothing=3"})
    EXPECT_THROW(SetSceneLimit(bad, &l), InputError) << bad;
  // Every name listed in the help text is accepted.
  const std::string names = SceneLimitNames() + ", ";
  for (size_t p = 0, q; (q = names.find(", ", p)) != std::string::npos; p = q + 2)
    EXPECT_NO_THROW(SetSceneLimit(names.substr(p, q - p) + "=100", &l)) << names.substr(p, q - p);
}

// ---- file and mesh sizes ------------------------------------------------------------------------

TEST_F(Limits, SceneFileSize) {
  const std::string path =
      Write("big.json", "{\"scene\": {\"sphere\": {\"radius\": 1}}}" + std::string(100'000, ' '));
  LoadOptions o;
  EXPECT_EQ(LoadError(path, o), "");
  o.limits.maxFileBytes = 1000;
  EXPECT_HAS(LoadError(path, o), "maxFileBytes");
  const std::string csg = Write("big.csg", "sphere(r = 1);\n" + std::string(100'000, ' '));
  EXPECT_HAS(LoadError(csg, o),
             "big.csg: the file is too large: limit maxFileBytes = 1000 exceeded");
}

std::string CubeObj() {
  return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
}

TEST_F(Limits, MeshSizeThroughJsonAndMit) {
  Write("cube.obj", CubeObj());
  const std::string json = Write("m.json", "{\"scene\": {\"mesh\": {\"file\": \"cube.obj\"}}}");
  const std::string mit =
      Write("m.txt", "Group {\nnumObjects 1\nTriangleMesh { obj_file cube.obj }\n}\n");
  for (const std::string& path : {json, mit}) {
    LoadOptions o;
    EXPECT_EQ(LoadError(path, o), "") << path;
    o.limits.maxMeshTriangles = 11;
    EXPECT_HAS(LoadError(path, o), "too many triangles: limit maxMeshTriangles = 11 exceeded");
    o = {};
    o.limits.maxMeshVertices = 7;
    EXPECT_HAS(LoadError(path, o), "too many vertices: limit maxMeshVertices = 7 exceeded");
  }
}

TEST_F(Limits, MeshFileSize) {
  const std::string path = Write("pad.obj", CubeObj() + std::string(10'000, '\n'));
  MeshLimits l;
  EXPECT_NO_THROW(LoadMesh(path, l));
  l.maxFileBytes = 1000;
  try {
    LoadMesh(path, l);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_HAS(std::string(e.what()), "limit maxFileBytes = 1000 exceeded");
  }
  // An endless "file" named by a scene stops at the limit instead of eating memory.
  const std::string mit =
      Write("zero.txt", "Group {\nnumObjects 1\nTriangleMesh { obj_file /dev/zero.obj }\n}\n");
  if (fs::exists("/dev/zero")) {
    fs::create_symlink("/dev/zero", dir_ / "zero.obj");
    const std::string m2 =
        Write("zero2.txt", "Group {\nnumObjects 1\nTriangleMesh { obj_file zero.obj }\n}\n");
    LoadOptions o;
    o.limits.maxFileBytes = 1 << 20;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string e = LoadError(m2, o);
    // The error is the mesh file's, and says where the scene uses it.
    EXPECT_HAS(e, "zero.obj: the file is too large: limit maxFileBytes = 1048576 exceeded");
    EXPECT_HAS(e, "(mesh used at " + m2 + ":3:25)");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30);
  }
  EXPECT_HAS(LoadError(mit, {}), "zero.txt:3:25: mesh file \"/dev/zero.obj\" not found");
}

TEST_F(Limits, OpenScadFacetCount) {
  // A few bytes that would tessellate into 5e17 vertices under --facets openscad.
  LoadOptions o;
  o.facets = "openscad";
  for (const std::string fn : {"1e9", "1e300"}) {
    const std::string path = Write("fn.csg", "union() {\n  sphere($fn = " + fn + ", r = 1);\n}\n");
    EXPECT_HAS(LoadError(path, o), path + ":2:3: sphere(): $fn/$fa/$fs give ");
    EXPECT_HAS(LoadError(path, o), "limit maxMeshVertices = 10000000 exceeded");
    EXPECT_EQ(LoadError(path, {}), "");  // exact quadrics: no facets at all
  }
  // Fragments are clamped to 2^24 before the count (so the int conversion stays defined).
  const std::string cyl = Write("cyl.csg", "cylinder($fn = 1e300, h = 1, r = 1);\n");
  EXPECT_HAS(LoadError(cyl, o), "cylinder(): $fn/$fa/$fs give 33554432 vertices");
  // $fa and $fs at OpenSCAD's smallest (0.01) on a big sphere: 36000 x 18000 vertices.
  const std::string fine = Write("fine.csg", "sphere($fa = 0, $fs = 0, r = 100);\n");
  EXPECT_HAS(LoadError(fine, o), "sphere(): $fn/$fa/$fs give 648000000 vertices");
  const std::string ok = Write("ok.csg", "sphere($fn = 64, r = 1);\n");
  EXPECT_EQ(LoadError(ok, o), "");
}

// ---- FILE:LINE:COL and exit status 2 from the command, one case per reader --------------------

TEST_F(Limits, EveryReaderErrorHasItsPlaceAndExitsTwo) {
  struct Case {
    std::string file, text, where;
  };
  const Case cases[] = {
      {"e.json", "{\"scene\": {\"sphere\": {\"radius\": 1}},\n  \"lights\": [ , ]}", ":2:15: "},
      {"e.csg", "union() {\n  sphere(r = 1);\n  cube(size = [1, 2 3]);\n}\n", ":3:"},
      {"e.txt", "Group {\n  numObjects 1\n  Sphere { center 0 0 zero radius 1 }\n}\n", ":3:"},
      {"e_obj.json", "{\"scene\": {\"mesh\": {\"file\": \"bad.obj\"}}}", ""},
      {"e_off.json", "{\"scene\": {\"mesh\": {\"file\": \"bad.off\"}}}", ""},
      {"e_stl.json", "{\"scene\": {\"mesh\": {\"file\": \"bad.stl\"}}}", ""},
  };
  Write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  Write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  Write("bad.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 oops\n");
  const std::string where[] = {"", "", "", "bad.obj:4:", "bad.off:6:", "bad.stl:5:"};
  for (size_t i = 0; i < std::size(cases); ++i) {
    const std::string path = Write(cases[i].file, cases[i].text);
    const Result r = Csgrt("spans '" + path + "'", "0 0 -5 0 0 1\n");
    EXPECT_EQ(r.status, 2) << cases[i].file << ": " << r.err;
    // The file the error is in: the scene, or the mesh it names.
    const std::string errFile =
        where[i].empty() ? path : (dir_ / where[i].substr(0, where[i].find(':'))).string();
    EXPECT_HAS(r.err,
               "csgrt: " + (where[i].empty() ? path + cases[i].where : (dir_ / where[i]).string()));
    // FILE:LINE:COL: the line and the column are both there.
    const size_t at = r.err.find(errFile);
    ASSERT_NE(at, std::string::npos) << r.err;
    int line = 0, col = 0;
    EXPECT_EQ(std::sscanf(r.err.c_str() + at + errFile.size(), ":%d:%d:", &line, &col), 2) << r.err;
    EXPECT_GT(line, 0);
    EXPECT_GT(col, 0);
  }
  // The ray protocol: the bad line and column on <stdin>.
  const std::string scene = Write("ok.json", "{\"scene\": {\"sphere\": {\"radius\": 1}}}");
  const Result r = Csgrt("spans '" + scene + "'", "0 0 -5 0 0 1\n0 0 -5 0 0 one\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_HAS(r.err, "csgrt: <stdin>:2:12: expected a number for dz");
  // And `csgrt render` reports the same way.
  const Result rr = Csgrt("render '" + dir_.string() + "/e.csg' -o '" + dir_.string() + "/e.png'");
  EXPECT_EQ(rr.status, 2);
  EXPECT_HAS(rr.err, "csgrt: " + (dir_ / "e.csg").string() + ":3:");
}

}  // namespace
}  // namespace csgrt
