// `mpirun -np N csgrt render ...`: the images equal the single-process render byte for byte
// (color, raw distances in EXR, normals, a wide filter), animations shared by frames and by tiles
// equal frame-by-frame renders, --resume after an interrupted job, an OpenSCAD $t animation, and
// the refusals (no MPI module, an output folder rank 0 cannot write).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "csg/read_back.h"

namespace {

namespace fs = std::filesystem;
using csgrt::testing::Slurp;

const std::string kCsgrt = std::string(CSGRT_BINARY_DIR) + "/csgrt";

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::path(CSGRT_BINARY_DIR) / "test-out" / "mpi" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Runs a shell command, stderr into *err; its exit status.
int Shell(const std::string& cmd, std::string* err = nullptr) {
  const std::string errPath =
      (fs::temp_directory_path() / ("mpi_err_" + std::to_string(getpid()))).string();
  const int raw = std::system((cmd + " > /dev/null 2> " + errPath).c_str());
  if (err) *err = Slurp(errPath);
  fs::remove(errPath);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 1000;
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// csgrt alone, and csgrt as N ranks of mpirun (as root, on this machine's two cores).
int Alone(const std::string& args, std::string* err = nullptr) {
  return Shell(Quote(kCsgrt) + " render " + args, err);
}
// Under AddressSanitizer the ranks check memory errors and undefined behaviour but not leaks:
// Open MPI unloads its components in MPI_Finalize, and what they keep for the life of the
// process is then reported from an "<unknown module>" that no suppression can name.
#if defined(__SANITIZE_ADDRESS__)
const std::string kRankEnv = "ASAN_OPTIONS=detect_leaks=0 ";
#else
const std::string kRankEnv;
#endif

int Ranks(int n, const std::string& args, std::string* err = nullptr, const std::string& env = "") {
  return Shell(kRankEnv + env + " mpirun --allow-run-as-root --oversubscribe -np " +
                   std::to_string(n) + " " + Quote(kCsgrt) + " render " + args,
               err);
}

bool HaveMpirun() { return std::system("command -v mpirun > /dev/null 2>&1") == 0; }

class Mpi : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveMpirun()) GTEST_SKIP() << "no mpirun";
  }
};

const std::string kScenes = std::string(CSGRT_SOURCE_DIR) + "/examples/";

TEST_F(Mpi, StillsEqualTheSingleProcessRenderByteForByte) {
  const fs::path d = FreshDir("stills");
  struct Case {
    std::string name, args;
  };
  // 170 x 100 at 32-pixel tiles: 6 x 4 tiles, the last row and column partial.
  const std::string scene = Quote(kScenes + "classic.json") + " --imgsize=170,100 --threads 1";
  const std::vector<Case> cases = {
      {"color.png", scene + " --samples 4"},
      {"filtered.png", scene + " --samples 4 --filter gaussian:1.2"},
      {"distance.exr", scene + " --mode distance"},
      {"normal.png", scene + " --mode normal"},
  };
  for (const Case& c : cases) {
    std::string err;
    ASSERT_EQ(Alone(c.args + " -o " + Quote((d / ("one_" + c.name)).string()), &err), 0) << err;
    for (int n : {2, 3}) {
      const fs::path out = d / ("np" + std::to_string(n) + "_" + c.name);
      ASSERT_EQ(Ranks(n, c.args + " -o " + Quote(out.string()), &err), 0) << c.name << "\n" << err;
      EXPECT_TRUE(Slurp(out) == Slurp(d / ("one_" + c.name)))
          << c.name << " with " << n << " ranks";
    }
  }
}

TEST_F(Mpi, StatsCoverEveryRank) {
  const fs::path d = FreshDir("stats");
  std::string err;
  ASSERT_EQ(Ranks(2,
                  Quote(kScenes + "classic.json") +
                      " --imgsize=64,64 --samples 1 --threads 1 --stats -o " +
                      Quote((d / "a.png").string()),
                  &err),
            0)
      << err;
  EXPECT_NE(err.find("2 thread(s) on 2 process(es)"), std::string::npos) << err;
  // 64 x 64 pixels, one sample each: every primary ray counted once, whoever cast it.
  EXPECT_NE(err.find("4096 primary"), std::string::npos) << err;
}

// Two frames of a moving sphere (keyframed camera and transform).
constexpr const char* kAnimated = R"({
  "camera": { "eye": [0, 0, 10], "look_at": [0, 0, 0],
              "keyframes": [ { "time": 0, "eye": [0, 0, 10] }, { "time": 1, "eye": [0, 3, 12] } ] },
  "image": { "width": 70, "height": 40 },
  "lights": [ { "point": { "position": [3, 3, 8], "intensity": 60 } } ],
  "scene": { "sphere": { "radius": 1 },
             "transform": [ { "keyframes": [ { "time": 0, "translate": [-2, 0, 0] },
                                             { "time": 1, "translate": [2, 1, 0] } ] } ] }
})";

void ExpectSameFrames(const fs::path& a, const fs::path& b, int frames) {
  for (int i = 0; i < frames; ++i) {
    const std::string name = "f_" + std::to_string(i) + ".png";
    ASSERT_TRUE(fs::exists(a / name)) << name;
    ASSERT_TRUE(fs::exists(b / name)) << name;
    EXPECT_TRUE(Slurp(a / name) == Slurp(b / name)) << name;
  }
}

TEST_F(Mpi, AnimationsByFramesAndByTilesEqualOneProcess) {
  const fs::path d = FreshDir("anim");
  std::ofstream(d / "anim.json") << kAnimated;
  const std::string scene = Quote((d / "anim.json").string()) + " --threads 1 ";
  for (const char* sub : {"one", "frames", "tiles"}) fs::create_directories(d / sub);
  std::string err;
  ASSERT_EQ(Alone(scene + "--frames 5 -o " + Quote((d / "one/f_#.png").string()), &err), 0) << err;
  // 5 frames on 2 ranks: whole frames, in rounds (the last round has one frame).
  ASSERT_EQ(Ranks(2, scene + "--frames 5 -o " + Quote((d / "frames/f_#.png").string()), &err), 0)
      << err;
  EXPECT_NE(err.find("rank 1"), std::string::npos) << "rank 1 rendered no frame:\n" << err;
  ExpectSameFrames(d / "one", d / "frames", 5);
  // 2 frames on 3 ranks: fewer frames than ranks, so each frame is shared out by tiles.
  ASSERT_EQ(
      Ranks(3, scene + "--frames 5 --frame-range 3:4 -o " + Quote((d / "tiles/f_#.png").string()),
            &err),
      0)
      << err;
  EXPECT_FALSE(fs::exists(d / "tiles/f_2.png"));
  for (const char* f : {"f_3.png", "f_4.png"})
    EXPECT_TRUE(Slurp(d / "tiles" / f) == Slurp(d / "one" / f)) << f;
}

TEST_F(Mpi, ResumeCompletesAnInterruptedJob) {
  const fs::path d = FreshDir("resume");
  std::ofstream(d / "anim.json") << kAnimated;
  const std::string scene = Quote((d / "anim.json").string()) + " --threads 1 --imgsize=400,300 ";
  fs::create_directories(d / "one");
  fs::create_directories(d / "job");
  std::string err;
  ASSERT_EQ(Alone(scene + "--frames 6 -o " + Quote((d / "one/f_#.png").string()), &err), 0) << err;
  // The job is stopped (SIGTERM to mpirun, which passes it to every rank) once a frame is out.
  const std::string cmd = kRankEnv + "mpirun --allow-run-as-root --oversubscribe -np 2 " +
                          Quote(kCsgrt) + " render " + scene + "--frames 6 -o " +
                          Quote((d / "job/f_#.png").string());
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", ("exec " + cmd + " 2>/dev/null").c_str(), nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(d / "job/f_0.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  // mpirun may return before its ranks are gone: wait for them (a user's next run would too).
  // ("[a]nim": the pattern must not match the shell that runs pgrep.)
  const std::string ranksAlive =
      "pgrep -f " + Quote((d / "[a]nim.json").string()) + " > /dev/null 2>&1";
  while (std::system(ranksAlive.c_str()) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // Every file there is a whole frame (the one of the single run), none is partial.
  for (const auto& e : fs::directory_iterator(d / "job")) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.') continue;  // a temporary a killed rank left: --resume removes it
    EXPECT_TRUE(Slurp(e.path()) == Slurp(d / "one" / name)) << name;
  }
  ASSERT_EQ(Ranks(2, scene + "--frames 6 --resume -o " + Quote((d / "job/f_#.png").string()), &err),
            0)
      << err;
  ExpectSameFrames(d / "one", d / "job", 6);
  for (const auto& e : fs::directory_iterator(d / "job"))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST_F(Mpi, OpenScadAnimationMatchesItsTimeSteps) {
  if (std::system("command -v openscad > /dev/null 2>&1") != 0) GTEST_SKIP() << "no openscad";
  const fs::path d = FreshDir("scad");
  std::ofstream(d / "turn.scad") << "rotate([0, 0, $t * 90]) translate([$t * 4, 0, 0]) "
                                    "cube([3, 2, 1], center = true);\n";
  fs::create_directories(d / "one");
  fs::create_directories(d / "job");
  const std::string scene = Quote((d / "turn.scad").string()) + " --imgsize=64,48 --threads 1 ";
  std::string err;
  ASSERT_EQ(Alone(scene + "--frames 3 -o " + Quote((d / "one/t_#.png").string()), &err), 0) << err;
  ASSERT_EQ(Ranks(2, scene + "--frames 3 -o " + Quote((d / "job/t_#.png").string()), &err), 0)
      << err;
  for (int i = 0; i < 3; ++i) {
    const std::string name = "t_" + std::to_string(i) + ".png";
    EXPECT_TRUE(Slurp(d / "job" / name) == Slurp(d / "one" / name)) << name;
  }
  // The frames differ: $t reached every rank.
  EXPECT_FALSE(Slurp(d / "job/t_0.png") == Slurp(d / "job/t_1.png"));
}

TEST_F(Mpi, RefusalsAreClearAndWriteNothing) {
  const fs::path d = FreshDir("refusals");
  std::string err;
  // Rank 0 cannot write there: the job stops before any rank renders, with one message.
  const int status = Ranks(2,
                           Quote(kScenes + "classic.json") + " --imgsize=32,32 -o " +
                               Quote((d / "missing/x.png").string()),
                           &err);
  EXPECT_EQ(status, 2) << err;
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "missing"));
  // Without its MPI module, csgrt under mpirun refuses instead of rendering N copies.
  EXPECT_EQ(Ranks(2,
                  Quote(kScenes + "classic.json") + " --imgsize=32,32 -o " +
                      Quote((d / "x.png").string()),
                  &err, "CSGRT_MPI_MODULE=/nonexistent"),
            2)
      << err;
  EXPECT_NE(err.find("cannot load csgrt's MPI module"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(d / "x.png"));
}

}  // namespace
