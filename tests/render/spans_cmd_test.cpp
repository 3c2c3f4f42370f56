// `csgrt spans`: the ray/span protocol on scenes with known answers, its error messages, its
// buffering through pipes, and the command end to end (the built binary).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "csg/base/input_error.h"
#include "render/readers/scene_json.h"
#include "render/readers/scene_load.h"
#include "render/readers/spans_protocol.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;

struct Loaded {
  Scene scene;
  CsgTree tree;
};

Loaded FromJson(const std::string& json) {
  Loaded l;
  l.scene = ReadJsonScene(json, "t.json");
  l.tree = CompileSceneTree(l.scene);
  return l;
}

std::string Answers(const Loaded& l, const std::string& rays, TRange range = {}) {
  SpansProtocol p(l.tree, range, "<stdin>");
  return p.Answer(rays);
}

const char* const kBoxMinusBall = R"({"scene": {"difference": [
    {"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}},
    {"sphere": {"radius": 0.5}}]}})";

TEST(SpansProtocol, KnownAnswers) {
  const Loaded l = FromJson(kBoxMinusBall);
  // Along z through the centre: the box's wall on each side of the hole.
  EXPECT_EQ(Answers(l, "0 0 -5 0 0 1\n"), "2 4 4.5 5.5 6\n");
  // t is in units of the direction given: twice as long, half the t.
  EXPECT_EQ(Answers(l, "0 0 -5 0 0 2\n"), "2 2 2.25 2.75 3\n");
  // A miss, and a ray past the hole; blank and comment lines give no output.
  EXPECT_EQ(Answers(l, "\n# comment\n   # indented comment\n5 5 5 1 0 0\n0.75 0 -5 0 0 1\n"),
            "0\n1 4 6\n");
  // Starting inside the wall: the first span starts at tmin.
  EXPECT_EQ(Answers(l, "0 0 0.75 0 0 1\n"), "1 0 0.25\n");
  EXPECT_EQ(Answers(l, "0 0 0.75 0 0 1\n", TRange{-kInf, kInf}), "2 -1.75 -1.25 -0.25 0.25\n");
  EXPECT_EQ(Answers(l, "0 0 -5 0 0 1\n", TRange{4.25, 5.75}), "2 4.25 4.5 5.5 5.75\n");
  // Leading '+', tabs, CR line ends.
  EXPECT_EQ(Answers(l, "+0\t0 -5  0 0 +1\r\n"), "2 4 4.5 5.5 6\n");
}

TEST(SpansProtocol, UnboundedEndsPrintAsInfinity) {
  const Loaded l = FromJson(R"({"scene": {"halfspace": {"normal": [0, 1, 0], "offset": 0}}})");
  EXPECT_EQ(Answers(l, "0 1 0 0 -1 0\n"), "1 1 inf\n");
  EXPECT_EQ(Answers(l, "0 1 0 0 1 0\n", TRange{-kInf, kInf}), "1 -inf -1\n");
}

TEST(SpansProtocol, SeventeenDigitsReadBackExactly) {
  const Loaded l = FromJson(R"({"scene": {"sphere": {"center": [0.1, 0.2, 0.3], "radius": 0.7}}})");
  const Ray ray{Vec3(-3.3, 0.05, 0.31), Vec3(1, 0.01, -0.003)};
  SpanList expected;
  EvalScratch scratch;
  l.tree.Spans(ray, TRange{}, expected, scratch);
  ASSERT_EQ(expected.size(), 1u);
  std::ostringstream in;
  in.precision(17);
  in << ray.o.x() << ' ' << ray.o.y() << ' ' << ray.o.z() << ' ' << ray.d.x() << ' ' << ray.d.y()
     << ' ' << ray.d.z() << '\n';
  std::istringstream out(Answers(l, in.str()));
  int n;
  std::string t0, t1;
  out >> n >> t0 >> t1;
  ASSERT_EQ(n, 1);
  double a, b;
  std::from_chars(t0.data(), t0.data() + t0.size(), a);
  std::from_chars(t1.data(), t1.data() + t1.size(), b);
  EXPECT_EQ(a, expected[0].in.t);
  EXPECT_EQ(b, expected[0].out.t);
  std::string s;
  AppendNumber(0.1, s);
  EXPECT_EQ(s, "0.10000000000000001");
}

TEST(SpansProtocol, EmptySceneAnswersZero) {
  const Loaded l = FromJson(R"({"scene": {"union": []}})");
  EXPECT_EQ(Answers(l, "0 0 0 1 0 0\n"), "0\n");
}

void ExpectRayError(const std::string& rays, int line, int column, const std::string& part) {
  const Loaded l = FromJson(kBoxMinusBall);
  try {
    Answers(l, rays);
    FAIL() << "no error for " << rays;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "<stdin>");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(e.message().find(part), std::string::npos) << e.what();
  }
}

TEST(SpansProtocol, MalformedLinesNameLineAndColumn) {
  ExpectRayError("0 0 -5 0 0 1\n# c\n\n1 2 3 4 x 6\n", 4, 9,
                 "expected a number for dy, found \"x\"");
  ExpectRayError("1 2 3\n", 1, 6, "expected 6 numbers");
  ExpectRayError("1 2 3 4 5 6 7\n", 1, 13, "expected the end of the line");
  ExpectRayError("1 2 3 nan 0 0\n", 1, 7, "finite");
  ExpectRayError("1 2 inf 1 0 0\n", 1, 5, "finite");
  ExpectRayError("1 2 3 1e999 0 0\n", 1, 7, "out of range");
  ExpectRayError("1 2 3 0 0 0\n", 1, 7, "non-zero direction");
  ExpectRayError("1,2,3,4,5,6\n", 1, 1, "expected a number for ox");
  ExpectRayError("1 2 3 0x10 0 1\n", 1, 7, "expected a number");
}

// Run() through real pipes: each answer must arrive before the next ray is sent (a script
// driving csgrt line by line must not deadlock on buffering).
TEST(SpansProtocol, AnswersArriveLineByLineThroughPipes) {
  const Loaded l = FromJson(kBoxMinusBall);
  int in[2], out[2];
  ASSERT_EQ(pipe(in), 0);
  ASSERT_EQ(pipe(out), 0);
  SpansProtocol p(l.tree, TRange{}, "<stdin>");
  size_t answered = 0;
  std::thread worker([&] {
    answered = p.Run(in[0], out[1]);
    close(out[1]);
  });
  auto readLine = [&] {
    std::string s;
    char c;
    while (read(out[0], &c, 1) == 1 && c != '\n') s += c;
    return s;
  };
  auto send = [&](const std::string& s) {
    ASSERT_EQ(write(in[1], s.data(), s.size()), static_cast<ssize_t>(s.size()));
  };
  send("0 0 -5 0 0 1\n");
  EXPECT_EQ(readLine(), "2 4 4.5 5.5 6");
  send("0.75 0 -5 ");  // half a line, then the rest
  send("0 0 1\n");
  EXPECT_EQ(readLine(), "1 4 6");
  send("5 5 5 1 0 0");  // no final newline
  close(in[1]);
  EXPECT_EQ(readLine(), "0");
  worker.join();
  EXPECT_EQ(answered, 3u);
  close(in[0]);
  close(out[0]);
}

// ---- the command, end to end
// ---------------------------------------------------------------------

struct RunResult {
  int status;
  std::string out, err;
};

class SpansCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = std::string(CSGRT_BINARY_DIR) + "/csgrt";
    ASSERT_TRUE(fs::exists(binary_)) << binary_ << " is missing: build the csgrt target first";
    dir_ = fs::temp_directory_path() /
           ("csgrt_spans_cmd_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunResult Run(const std::string& args, const std::string& input) {
    const fs::path in = dir_ / "in.txt", out = dir_ / "out.txt", err = dir_ / "err.txt";
    std::ofstream(in) << input;
    const std::string cmd = "'" + binary_ + "' spans " + args + " < '" + in.string() + "' > '" +
                            out.string() + "' 2> '" + err.string() + "'";
    const int raw = std::system(cmd.c_str());
    RunResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    auto slurp = [](const fs::path& p) {
      std::ifstream f(p);
      return std::string(std::istreambuf_iterator<char>(f), {});
    };
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  static std::string Data(const std::string& name) {
    return "'" + std::string(CSGRT_SOURCE_DIR) + "/tests/data/scenes/" + name + "'";
  }

  std::string binary_;
  fs::path dir_;
};

TEST_F(SpansCommand, KnownAnswers) {
  const RunResult r = Run(Data("box_minus_sphere.json"), "0 0 -5 0 0 1\n# c\n5 5 5 1 0 0\n");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "2 4 4.5 5.5 6\n0\n");
  EXPECT_EQ(r.err, "");
  const RunResult clipped =
      Run(Data("box_minus_sphere.json") + " --tmin=-inf --tmax 4.25", "0 0 0.75 0 0 1\n");
  EXPECT_EQ(clipped.status, 0) << clipped.err;
  EXPECT_EQ(clipped.out, "2 -1.75 -1.25 -0.25 0.25\n");
}

TEST_F(SpansCommand, MeshOperandFromARelativePath) {
  // The mesh path in the scene is relative to the scene file, not to the working directory.
  const RunResult r = Run(Data("tetra_mesh.json"), "0.1 0.1 -1 0 0 1\n");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "1 1.25 1.8\n");
}

TEST_F(SpansCommand, BadRayLineExitsTwoWithTheLineNumber) {
  const RunResult r = Run(Data("box_minus_sphere.json"),
                          "0 0 -5 0 0 1\n\n# comment\n0 0 -5 0 zero 1\n1 1 1 1 1 1\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "2 4 4.5 5.5 6\n");  // answers before the bad line, none after
  EXPECT_NE(r.err.find("<stdin>:4:10: expected a number for dy"), std::string::npos) << r.err;
}

TEST_F(SpansCommand, BadSceneExitsTwoWithItsLine) {
  const RunResult r = Run(Data("bad_radius.json"), "0 0 -5 0 0 1\n");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("bad_radius.json:5:17: sphere: radius must be positive"), std::string::npos)
      << r.err;
  const RunResult m = Run(Data("missing_mesh.json"), "");
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.err.find("missing_mesh.json:4:25: mesh file"), std::string::npos) << m.err;
  const RunResult absent = Run("'" + (dir_ / "absent.json").string() + "'", "");
  EXPECT_EQ(absent.status, 2);
  EXPECT_NE(absent.err.find("absent.json: cannot open"), std::string::npos) << absent.err;
  const RunResult window = Run(Data("box_minus_sphere.json") + " --tmin 3 --tmax 2", "");
  EXPECT_EQ(window.status, 2);
  EXPECT_NE(window.err.find("--tmin"), std::string::npos) << window.err;
}

TEST_F(SpansCommand, SharedSceneOptions) {
  // --limit: a scene over a limit is refused, naming it.
  const RunResult limited = Run(Data("box_minus_sphere.json") + " --limit maxNodes=2", "");
  EXPECT_EQ(limited.status, 2);
  EXPECT_NE(limited.err.find("maxNodes"), std::string::npos) << limited.err;
  // Every limit of the readers can be given, the JSON value count too.
  const RunResult values = Run(Data("box_minus_sphere.json") + " --limit maxJsonValues=3", "");
  EXPECT_EQ(values.status, 2);
  EXPECT_NE(values.err.find("maxJsonValues"), std::string::npos) << values.err;
  EXPECT_EQ(values.err.find("unknown limit"), std::string::npos) << values.err;
  // --format: the JSON scene is not an MIT 6.837 one.
  EXPECT_EQ(Run(Data("box_minus_sphere.json") + " --format mit6837", "").status, 2);
  const RunResult named = Run(Data("box_minus_sphere.json") + " --format json", "0 0 -5 0 0 1\n");
  EXPECT_EQ(named.out, "2 4 4.5 5.5 6\n");
  // --facets: OpenSCAD's hexagonal ball ($fn = 6) is thinner along x than the round one...
  std::ofstream(dir_ / "ball.csg") << "sphere($fn = 6, $fa = 12, $fs = 2, r = 1);\n";
  const std::string ball = "'" + (dir_ / "ball.csg").string() + "'";
  // (round: --polygon-fn below its $fn; by default a $fn = 6 ball keeps OpenSCAD's polygon)
  const RunResult round = Run(ball + " --polygon-fn=0", "0 0.5 -5 0 0 1\n");
  const RunResult faceted = Run(ball + " --facets=openscad", "0 0.5 -5 0 0 1\n");
  const RunResult deliberate = Run(ball, "0 0.5 -5 0 0 1\n");
  EXPECT_EQ(round.status, 0) << round.err;
  EXPECT_EQ(faceted.status, 0) << faceted.err;
  EXPECT_EQ(round.err + faceted.err, "");
  EXPECT_NE(faceted.out, round.out);
  EXPECT_EQ(deliberate.out, faceted.out);
  // ...while a JSON scene has no facets to choose: the same answers, and a warning saying so.
  const RunResult json =
      Run(Data("box_minus_sphere.json") + " --facets=openscad", "0 0 -5 0 0 1\n");
  EXPECT_EQ(json.status, 0);
  EXPECT_EQ(json.out, "2 4 4.5 5.5 6\n");
  EXPECT_NE(json.err.find("<command line>: warning: --facets=openscad applies to OpenSCAD scenes"),
            std::string::npos)
      << json.err;
}

TEST_F(SpansCommand, ManyRays) {
  // Throughput sanity and ordering: 20000 rays, one answer line each, in order.
  std::string in;
  for (int i = 0; i < 20000; ++i) in += (i % 2 ? "0 0 -5 0 0 1\n" : "5 5 5 1 0 0\n");
  const RunResult r = Run(Data("box_minus_sphere.json"), in);
  EXPECT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    ASSERT_EQ(line, n % 2 ? "2 4 4.5 5.5 6" : "0") << "line " << n + 1;
    ++n;
  }
  EXPECT_EQ(n, 20000);
}

}  // namespace
}  // namespace csgrt
