// OpenSCAD's own warnings for a .scad model reach the user at the .scad file and line (never the
// temporary .csg), once each, with the exit status unchanged; ECHO lines are relayed as openscad
// prints them; an ERROR fails the load; and --werror turns every warning into an error (status 2,
// nothing written). The expected texts are what Debian's openscad 2021.01 prints for each model.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/read_back.h"
#include "render/readers/openscad_scad.h"
#include "render/readers/scene_load.h"
#include "render/run_csgrt.h"
#include "render/scratch_files.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using testing::Slurp;

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

struct Result {
  int status = -1;
  std::string out, err;
};

class OpenScadWarnings : public testing::ScratchFiles {
 protected:
  OpenScadWarnings() : ScratchFiles("csgrt_openscad_warnings") {}
  void SetUp() override {
    ScratchFiles::SetUp();
    // csgrt's temporary files go here, so a test can tell that no message names one.
    tmp_ = dir_ / "tmpdir";
    fs::create_directories(tmp_);
    const char* old = std::getenv("TMPDIR");
    oldTmp_ = old ? old : "";
    hadTmp_ = old != nullptr;
    ::setenv("TMPDIR", tmp_.c_str(), 1);
  }
  void TearDown() override {
    if (hadTmp_)
      ::setenv("TMPDIR", oldTmp_.c_str(), 1);
    else
      ::unsetenv("TMPDIR");
    ScratchFiles::TearDown();
  }
  bool HaveOpenScad() const { return !FindOpenScad().empty(); }

  // Runs the csgrt binary in dir_ (with this process's environment, so TMPDIR above), stdin
  // from `input`.
  Result Csgrt(const std::vector<std::string>& args, const std::string& input = "") {
    const std::string binary = std::string(CSGRT_BINARY_DIR) + "/csgrt";
    EXPECT_TRUE(fs::exists(binary)) << binary << " is missing: build the csgrt target first";
    const fs::path in = dir_ / "stdin.txt", out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::ofstream(in, std::ios::binary) << input;
    Result r;
    r.status = testing::WaitForExit(testing::SpawnCsgrt(
        args, {.in = in.string(), .out = out.string(), .err = err.string(), .workingDir = dir_}));
    r.out = Slurp(out);
    r.err = Slurp(err);
    // Never a temporary file named, and none left behind.
    EXPECT_EQ(r.err.find(tmp_.string()), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("csgrt-"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(tmp_));
    return r;
  }

  std::vector<std::string> Warnings(const Scene& s) {
    std::vector<std::string> out;
    for (const Warning& w : s.warnings) out.push_back(w.ToString());
    return out;
  }

  fs::path tmp_;

 private:
  std::string oldTmp_;
  bool hadTmp_ = false;
};

using Lines = std::vector<std::string>;

// What openscad prints, sorted without running it: the forms are those of openscad 2021.01.
TEST(OpenScadMessages, KindsLocationsAndContinuations) {
  const OpenScadMessages m = ParseOpenScadMessages(
      "ECHO: \"two\nlines\"\n"
      "WARNING: Ignoring unknown variable 'x' in file main.scad, line 3\n"
      "WARNING: Ignoring unknown variable 'x' in file main.scad, line 3\n"
      "DEPRECATED: The assign() module will be removed in future releases. Use a regular "
      "assignment instead. in file lib.scad, line 12\n"
      "FONT-WARNING: Can't get font Nope\n"
      "EXPORT-WARNING: Exported object may not be a valid 2-manifold\n"
      "WARNING: a message\nover two lines in file main.scad, line 4\n"
      "Fontconfig warning: something outside openscad\n"
      "ECHO: 1\n",
      "parts/main.scad");
  std::vector<std::string> got;
  for (const Warning& w : m.warnings) got.push_back(w.ToString());
  EXPECT_EQ(got,
            (std::vector<std::string>{
                "parts/main.scad:3: warning: Ignoring unknown variable 'x'",
                "parts/lib.scad:12: warning: deprecated: The assign() module will be removed in "
                "future releases. Use a regular assignment instead.",
                "parts/main.scad: warning: font: Can't get font Nope",
                "parts/main.scad: warning: export: Exported object may not be a valid 2-manifold",
                "parts/main.scad:4: warning: a message\nover two lines"}));
  EXPECT_EQ(m.echo,
            "ECHO: \"two\nlines\"\nFontconfig warning: something outside openscad\nECHO: 1\n");
  EXPECT_FALSE(m.error);
}

TEST(OpenScadMessages, TheFirstErrorWithItsCalls) {
  const OpenScadMessages m = ParseOpenScadMessages(
      "WARNING: Ignoring unknown variable 'q' in file m.scad, line 1\n"
      "ERROR: Recursion detected calling function 'f' in file m.scad, line 2\n"
      "TRACE: called by 'f' in file m.scad, line 3\n"
      "TRACE: called by 'g' in file inc/x.scad, line 9\n"
      "ERROR: a second one in file m.scad, line 5\n",
      "m.scad");
  ASSERT_TRUE(m.error);
  EXPECT_EQ(m.error->where(), (SourceLoc{"m.scad", 2, 0}));
  EXPECT_EQ(m.error->message(),
            "openscad could not convert the model: Recursion detected calling function 'f'; "
            "called by 'f' at m.scad:3; called by 'g' at inc/x.scad:9");
  EXPECT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.echo, "");
}

TEST(OpenScadMessages, AnExportOpenScadCouldNotWriteIsAnErrorWithoutItsPath) {
  const OpenScadMessages m =
      ParseOpenScadMessages("ECHO: 1\nCan't open file \"/t/csgrt-Ab12Cd.csg\" for export\n",
                            "m.scad", "/t/csgrt-Ab12Cd.csg");
  ASSERT_TRUE(m.error);
  EXPECT_EQ(std::string(m.error->what()).find("csgrt-"), std::string::npos) << m.error->what();
  EXPECT_NE(m.error->message().find("could not write its .csg export to the temporary folder /t"),
            std::string::npos)
      << m.error->what();
  EXPECT_EQ(m.echo, "ECHO: 1\n");
}

#define NEED_OPENSCAD() \
  if (!HaveOpenScad()) GTEST_SKIP() << "openscad is not on the PATH (CI installs it)"

TEST_F(OpenScadWarnings, ForgottenSemicolonAtTheScadLine) {
  NEED_OPENSCAD();
  const std::string scad = Write("semi.scad", "cube(1) sphere(1);\n");
  const Scene s = LoadOpenScadScadFile(scad);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].where, (SourceLoc{scad, 1, 0}));
  EXPECT_EQ(s.warnings[0].message, "module cube() does not support child modules");
  EXPECT_EQ(s.warnings[0].ToString(),
            scad + ":1: warning: module cube() does not support child modules");
  EXPECT_TRUE(fs::is_empty(tmp_));
}

TEST_F(OpenScadWarnings, EachKindAtItsLineOnceEach) {
  NEED_OPENSCAD();
  const std::string scad = Write("kinds.scad",
                                 "cube(1);\n"
                                 "cube(x);\n"
                                 "foo();\n"
                                 "assign(a = 1) cube(a);\n"
                                 "module m() { cube(1) sphere(1); }\n"
                                 "for (i = [0:7]) m();\n"
                                 "sphere(r = 1, bar = 2);\n");
  const Scene s = LoadOpenScadScadFile(scad);
  const std::string p = scad + ":";
  // The repeated warning from the loop (openscad prints it five times) is given once.
  EXPECT_EQ(Warnings(s),
            (Lines{p + "2: warning: Ignoring unknown variable 'x'",
                   p + "3: warning: Ignoring unknown module 'foo'",
                   p + "4: warning: deprecated: The assign() module will be removed in future "
                       "releases. Use a regular assignment instead.",
                   p + "5: warning: module cube() does not support child modules",
                   p + "7: warning: variable bar not specified as parameter"}));
}

TEST_F(OpenScadWarnings, IncludedFileByTheModelsFolderAsGiven) {
  NEED_OPENSCAD();
  fs::create_directories(dir_ / "parts");
  Write("parts/lib.scad", "module lib() {\n  cube(1) sphere(1);\n}\n");
  const std::string scad = Write("parts/main.scad", "include <lib.scad>\n\nlib();\nz = w;\n");
  Write("top.scad", "use <parts/lib.scad>\nlib();\n");
  const Scene s = LoadOpenScadScadFile(scad);
  const std::string lib = (dir_ / "parts" / "lib.scad").string();
  // In openscad's order: a file's assignments run before its module calls.
  EXPECT_EQ(Warnings(s),
            (Lines{scad + ":4: warning: Ignoring unknown variable 'w'",
                   lib + ":2: warning: module cube() does not support child modules"}));
  // Relative to where csgrt runs, as the user named the model.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  const Scene rel = LoadOpenScadScadFile("top.scad");
  fs::current_path(cwd);
  EXPECT_EQ(Warnings(rel),
            (Lines{"parts/lib.scad:2: warning: module cube() does not support child modules"}));
}

TEST_F(OpenScadWarnings, WithoutALocationTheModelsPath) {
  NEED_OPENSCAD();
  const std::string scad = Write("kids.scad", "module m() { children(3); }\nm() cube(1);\n");
  const Scene s = LoadOpenScadScadFile(scad);
  EXPECT_EQ(Warnings(s),
            (Lines{scad + ": warning: Children index (3) out of bounds (1 children)"}));
  EXPECT_EQ(s.warnings.at(0).where.line, 0);
}

TEST_F(OpenScadWarnings, EchoIsRelayedNotAWarning) {
  NEED_OPENSCAD();
  const std::string scad =
      Write("echo.scad", "echo(\"a\\nb\");\nfor (i = [1:2]) echo(i);\ncube(1);\n");
  std::FILE* sink = std::tmpfile();
  ASSERT_NE(sink, nullptr);
  const Scene s = LoadOpenScadScadFile(scad, OpenScadFacets::kExact, {}, sink);
  std::rewind(sink);
  std::string echoed;
  for (int c; (c = std::fgetc(sink)) != EOF;) echoed += static_cast<char>(c);
  std::fclose(sink);
  EXPECT_TRUE(s.warnings.empty());
  // The multi-line string stays one message, as openscad printed it.
  EXPECT_EQ(echoed, "ECHO: \"a\nb\"\nECHO: 1\nECHO: 2\n");
  ASSERT_TRUE(s.root);  // and the model is still read
  // A clean model: nothing at all.
  const Scene clean = LoadOpenScadScadFile(Write("ok.scad", "cube(1);\nsphere(2);\n"));
  EXPECT_TRUE(clean.warnings.empty());
}

TEST_F(OpenScadWarnings, AnErrorFailsTheLoadAtItsLine) {
  NEED_OPENSCAD();
  // openscad exits 0 here but exports an empty tree (its STL export fails).
  const std::string scad = Write("assert.scad",
                                 "y = q;\n"
                                 "module n() {\n"
                                 "  assert(false, \"boom\");\n"
                                 "}\n"
                                 "n();\n");
  std::FILE* sink = std::tmpfile();
  ASSERT_NE(sink, nullptr);
  try {
    LoadOpenScadScadFile(scad, OpenScadFacets::kExact, {}, sink);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), (SourceLoc{scad, 3, 0}));
    EXPECT_EQ(e.message(),
              "openscad could not convert the model: Assertion 'false' failed: \"boom\"; called "
              "by 'assert' at " +
                  scad + ":3; called by 'n' at " + scad + ":5");
  }
  std::rewind(sink);
  std::string said;
  for (int c; (c = std::fgetc(sink)) != EOF;) said += static_cast<char>(c);
  std::fclose(sink);
  // The warning that explains the failure is not lost.
  EXPECT_EQ(said, scad + ":1: warning: Ignoring unknown variable 'q'\n");
  // A syntax error (openscad fails) is located too.
  try {
    LoadOpenScadScadFile(Write("syntax.scad", "cube(1);\nsphere(1)\n"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir_ / "syntax.scad").string());
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(e.message().find("Parser error"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(tmp_));
}

// ---- Through the csgrt command ----------------------------------------------------------------

TEST_F(OpenScadWarnings, RenderPrintsTheWarningOnceAndWrites) {
  NEED_OPENSCAD();
  Write("semi.scad", "cube(1) sphere(1);\n");
  const Result r = Csgrt({"render", "semi.scad", "-o", "out.png", "--imgsize", "16,16"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "semi.scad:1: warning: module cube() does not support child modules\n");
  EXPECT_TRUE(fs::file_size(dir_ / "out.png") > 0);
}

TEST_F(OpenScadWarnings, WerrorFailsBeforeWritingAndKeepsTheEarlierFile) {
  NEED_OPENSCAD();
  Write("semi.scad", "cube(1) sphere(1);\n");
  Write("keep.png", "an earlier image");
  Result r = Csgrt({"render", "semi.scad", "-o", "keep.png", "--imgsize", "16,16", "--werror"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "semi.scad:1: warning: module cube() does not support child modules\n"
            "csgrt: semi.scad: 1 warning, and --werror makes warnings errors\n");
  EXPECT_EQ(Slurp(dir_ / "keep.png"), "an earlier image");
  r = Csgrt({"render", "semi.scad", "-o", "new.png", "--werror"});
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "new.png"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_NE(e.path().filename().string().rfind(".csgrt-", 0), 0u) << e.path();
  // spans prints no spans.
  r = Csgrt({"spans", "semi.scad", "--werror"}, "0.5 0.5 10 0 0 -1\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  r = Csgrt({"spans", "semi.scad"}, "0.5 0.5 10 0 0 -1\n");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, "1 9 10\n");  // the cube's, without the sphere openscad dropped
  EXPECT_EQ(Count(r.err, "warning:"), 1u) << r.err;
}

// openscad resolves a relative output path against the model's folder: the temporary .csg is
// named absolutely, so a relative TMPDIR works too.
TEST_F(OpenScadWarnings, ARelativeTmpdirStillConverts) {
  NEED_OPENSCAD();
  fs::create_directories(dir_ / "models");
  Write("models/semi.scad", "cube(1) sphere(1);\n");
  ::setenv("TMPDIR", "tmpdir", 1);  // dir_/tmpdir, where csgrt runs
  const Result r = Csgrt({"spans", "models/semi.scad"}, "0.5 0.5 10 0 0 -1\n");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "1 9 10\n");
  EXPECT_EQ(r.err, "models/semi.scad:1: warning: module cube() does not support child modules\n");
}

TEST_F(OpenScadWarnings, EchoReachesStderrNotStdout) {
  NEED_OPENSCAD();
  Write("echo.scad", "echo(\"hello\", 3);\ncube(1);\n");
  const Result r = Csgrt({"spans", "echo.scad", "--werror"}, "0.5 0.5 10 0 0 -1\n");
  EXPECT_EQ(r.status, 0) << r.err;  // an echo is not a warning
  EXPECT_EQ(r.err, "ECHO: \"hello\", 3\n");
  EXPECT_EQ(r.out, "1 9 10\n");
}

TEST_F(OpenScadWarnings, CsgClassCFieldUnderWerror) {
  Write("bg.csg", "%cube(1);\nsphere(r = 1);\n");
  Write("keep.png", "an earlier image");
  Result r = Csgrt({"render", "bg.csg", "-o", "keep.png", "--imgsize", "16,16", "--werror"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Count(r.err, "bg.csg:1:2: warning: '%' (background)"), 1u) << r.err;
  EXPECT_NE(r.err.find("csgrt: bg.csg: 1 warning, and --werror makes warnings errors\n"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(Slurp(dir_ / "keep.png"), "an earlier image");
  // Without --werror the same warning, and the image.
  r = Csgrt({"render", "bg.csg", "-o", "keep.png", "--imgsize", "16,16"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(Slurp(dir_ / "keep.png"), "an earlier image");
  // A clean scene passes --werror.
  Write("clean.csg", "sphere(r = 1);\n");
  r = Csgrt({"render", "clean.csg", "-o", "clean.png", "--imgsize", "16,16", "--werror"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(dir_ / "clean.png"));
}

TEST_F(OpenScadWarnings, CommandLineWarningsCountUnderWerror) {
  Write("s.json", "{\"scene\": {\"sphere\": {\"radius\": 1}}}");
  Result r = Csgrt({"spans", "s.json", "--facets=openscad", "--werror"}, "0 0 5 0 0 -1\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("<command line>: warning: --facets=openscad"), std::string::npos) << r.err;
  r = Csgrt({"spans", "s.json", "--werror"}, "0 0 5 0 0 -1\n");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "1 4 6\n");
}

// The MIT 6.837 command line renders through `csgrt render`: -werror (csgrt's, in the course's
// style) makes its scene's warnings and its own flags' warnings errors.
TEST_F(OpenScadWarnings, MitCommandLineWerror) {
  Write("cubemap.txt",
        "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n"
        "Background { color 0 0 0 cubeMap sky }\n"
        "Group { numObjects 1 Sphere { center 0 0 0 radius 1 } }\n");
  Result r = Csgrt({"-input", "cubemap.txt", "-size", "8", "8", "-output", "a.tga", "-werror"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("warning: cubeMap is not rendered yet"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("and --werror makes warnings errors"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "a.tga"));
  Write("plain.txt",
        "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n"
        "Materials { numMaterials 1 Material { diffuseColor 1 0 0 } }\n"
        "Group { numObjects 1 MaterialIndex 0 Sphere { center 0 0 0 radius 1 } }\n");
  r = Csgrt({"-input", "plain.txt", "-size", "8", "8", "-output", "b.tga", "-werror"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(dir_ / "b.tga"));
  r = Csgrt({"-input", "plain.txt", "-size", "8", "8", "-output", "c.tga", "-gui", "-werror"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("csgrt: <command line>: warning: -gui is not supported"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("csgrt: <command line>: 1 warning, and -werror makes warnings errors\n"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.tga"));
}

}  // namespace
}  // namespace csgrt
