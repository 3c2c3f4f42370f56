// "Nothing lost": csgrt render writes a temporary file beside the output and renames it
// when complete; SIGINT or SIGTERM during a render leaves no partial file and keeps an earlier
// output; csgrt writes nothing outside the paths it is given; a missing or read-only output
// folder is an error before the render starts. All through the csgrt binary.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "csg/output_failures.h"
#include "csg/read_back.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using csgrt::testing::Listing;
using csgrt::testing::Slurp;

// A scene with shading and a shadow, so every pixel costs primary and shadow rays.
const char* kScene = R"({
  "lights": [ { "point": { "position": [4, 6, 8] } } ],
  "scene": { "union": [
    { "difference": [
      { "box": { "min": [-1, -1, -1], "max": [1, 1, 1] } },
      { "sphere": { "center": [0, 0, 0], "radius": 1.3 } } ] },
    { "torus": { "center": [0, 0, 0], "axis": [0, 0, 1], "major": 2, "minor": 0.3 } },
    { "box": { "min": [-4, -4, -2], "max": [4, 4, -1.5] } } ] }
})";

// The render's temporary file (hidden, beside the output) while it runs.
bool HasTempFile(const fs::path& dir) {
  for (const std::string& n : Listing(dir))
    if (n.rfind(".csgrt-", 0) == 0) return true;
  return false;
}

class NothingLost : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = std::string(CSGRT_BINARY_DIR) + "/csgrt";
    ASSERT_TRUE(fs::exists(binary_)) << binary_ << " is missing: build the csgrt target first";
    dir_ = fs::temp_directory_path() /
           ("csgrt_nothing_lost_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "scenes");
    fs::create_directories(dir_ / "out");
    scene_ = (dir_ / "scenes" / "scene.json").string();
    std::ofstream(scene_) << kScene;
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_ / "out", fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }

  // Starts csgrt with args (no shell), in working folder cwd, stderr into dir_/stderr.txt;
  // under a file-size limit of fsizeLimit bytes (SIGXFSZ ignored) when it is not 0.
  pid_t Start(const std::vector<std::string>& args, const fs::path& cwd, rlim_t fsizeLimit = 0) {
    const std::string err = (dir_ / "stderr.txt").string();
    const pid_t pid = fork();
    if (pid == 0) {
      if (chdir(cwd.c_str()) != 0) _exit(126);
      if (fsizeLimit) csgrt::testing::FileSizeLimit::ApplyInChild(fsizeLimit);
      const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) dup2(fd, 2);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(binary_.c_str()));
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(binary_.c_str(), argv.data());
      _exit(127);
    }
    return pid;
  }
  // Exit status, or -signal when killed by one.
  static int Wait(pid_t pid) {
    int st = 0;
    if (waitpid(pid, &st, 0) != pid) return -1000;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
  }
  int Run(const std::vector<std::string>& args, const fs::path& cwd, rlim_t fsizeLimit = 0) {
    return Wait(Start(args, cwd, fsizeLimit));
  }

  // Renders into dir/image.EXT for every format over an earlier file, with prepare() run just
  // before each render and under fsizeLimit: each must exit 2 naming cause and keep the earlier
  // file byte for byte, with no temporary file left.
  void ExpectEveryFormatFails(const fs::path& dir, const std::string& cause, rlim_t fsizeLimit,
                              const std::function<void()>& prepare) {
    for (const char* ext : {"png", "exr", "tga", "jpg"}) {
      const fs::path out = dir / (std::string("image.") + ext);
      const std::string earlier = std::string("an earlier render, not to be lost: ") + ext;
      std::ofstream(out, std::ios::binary) << earlier;
      prepare();
      const int status =
          Run({"render", scene_, "-o", out.string(), "--imgsize", "256,192"}, dir_, fsizeLimit);
      EXPECT_EQ(status, 2) << ext << ": " << Stderr();
      EXPECT_NE(Stderr().find(out.string() + ": cannot write: " + cause), std::string::npos)
          << Stderr();
      EXPECT_TRUE(Slurp(out) == earlier) << ext << ": the earlier image was changed";
      EXPECT_FALSE(HasTempFile(dir)) << ext;
      fs::remove(out);
    }
  }
  std::string Stderr() const { return Slurp(dir_ / "stderr.txt"); }

  std::string binary_, scene_;
  fs::path dir_;
};

void InterruptLongRender(pid_t pid, int sig, const fs::path& outDir, bool* sawTemp) {
  // Wait until the render is under way (its temporary file exists), then a little longer so the
  // signal lands among the tiles rather than during loading.
  const auto t0 = Clock::now();
  *sawTemp = false;
  while (Clock::now() - t0 < std::chrono::seconds(60)) {
    if (HasTempFile(outDir)) {
      *sawTemp = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, sig);
}

TEST_F(NothingLost, InterruptKeepsTheEarlierOutputAndLeavesNoTempFile) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path out = dir_ / "out" / "image.png";
    const std::string earlier = "an earlier render, not to be lost " + std::to_string(sig);
    std::ofstream(out, std::ios::binary) << earlier;
    // 4096 x 4096 at 64 samples is about 10^9 primary rays: minutes, far longer than the wait.
    const std::vector<std::string> args = {"render",    scene_,      "-o",        out.string(),
                                           "--imgsize", "4096,4096", "--samples", "64"};
    const auto t0 = Clock::now();
    const pid_t pid = Start(args, dir_);
    bool sawTemp = false;
    InterruptLongRender(pid, sig, dir_ / "out", &sawTemp);
    const int status = Wait(pid);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_TRUE(sawTemp) << "the render never created its temporary file";
    EXPECT_EQ(status, 128 + sig) << Stderr();
    EXPECT_NE(Stderr().find("interrupted; " + out.string() + " left as it was"), std::string::npos)
        << Stderr();
    EXPECT_EQ(Slurp(out), earlier);
    EXPECT_EQ(Listing(dir_ / "out"), std::vector<std::string>{"image.png"});
    // Stopping is prompt: tiles check the flag, nothing waits for the whole image.
    EXPECT_LT(seconds, 60) << "the render did not stop soon after the signal";
  }
}

TEST_F(NothingLost, InterruptWithoutEarlierOutputLeavesNothing) {
  const fs::path out = dir_ / "out" / "image.exr";
  const pid_t pid = Start({"render", scene_, "-o", out.string(), "--imgsize", "4096,4096",
                           "--samples", "64", "--mode", "distance"},
                          dir_);
  bool sawTemp = false;
  InterruptLongRender(pid, SIGINT, dir_ / "out", &sawTemp);
  EXPECT_EQ(Wait(pid), 128 + SIGINT) << Stderr();
  EXPECT_TRUE(Listing(dir_ / "out").empty());
}

TEST_F(NothingLost, FinishedRenderReplacesTheOutputByRenameAndWritesNothingElse) {
  fs::create_directories(dir_ / "cwd");
  const fs::path out = dir_ / "out" / "image.png";
  std::ofstream(out, std::ios::binary) << "old";
  // A second name for the old file: a rename leaves it holding the old bytes, an in-place
  // rewrite would change them.
  fs::create_hard_link(out, dir_ / "out" / "old-link");
  ASSERT_EQ(Run({"render", scene_, "-o", out.string(), "--imgsize", "32,24"}, dir_ / "cwd"), 0)
      << Stderr();
  EXPECT_EQ(Slurp(dir_ / "out" / "old-link"), "old");
  EXPECT_EQ(Slurp(out).substr(1, 3), "PNG");
  EXPECT_EQ(Listing(dir_ / "out"), (std::vector<std::string>{"image.png", "old-link"}));
  // Nothing in the working folder or beside the scene.
  EXPECT_TRUE(Listing(dir_ / "cwd").empty());
  EXPECT_EQ(Listing(dir_ / "scenes"), std::vector<std::string>{"scene.json"});
  // A relative output is relative to the working folder, and only it is written.
  ASSERT_EQ(Run({"render", scene_, "-o", "rel.tga", "--imgsize", "8,8"}, dir_ / "cwd"), 0)
      << Stderr();
  EXPECT_EQ(Listing(dir_ / "cwd"), std::vector<std::string>{"rel.tga"});
}

// The output is checked before the scene is even read: a scene path that does not exist would
// give another message, so seeing the output's message proves the order.
TEST_F(NothingLost, BadOutputFolderFailsBeforeTheRender) {
  const std::string noScene = (dir_ / "no-such-scene.json").string();
  std::ofstream(dir_ / "a-file.txt") << "x";
  struct Case {
    std::string output, message;
  };
  const Case cases[] = {
      {(dir_ / "missing" / "image.png").string(), "does not exist"},
      {(dir_ / "a-file.txt" / "image.png").string(), "does not exist"},
      {(dir_ / "out").string() + "/", "unknown image type"},
      {(dir_ / "out" / "image.bmp").string(), "unknown image type"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(Run({"render", noScene, "-o", c.output}, dir_), 2) << c.output;
    EXPECT_NE(Stderr().find(c.output + ": "), std::string::npos) << Stderr();
    EXPECT_NE(Stderr().find(c.message), std::string::npos) << Stderr();
  }
  fs::create_directories(dir_ / "out" / "folder.png");
  EXPECT_EQ(Run({"render", noScene, "-o", (dir_ / "out" / "folder.png").string()}, dir_), 2);
  EXPECT_NE(Stderr().find("is a folder"), std::string::npos) << Stderr();
  EXPECT_EQ(Listing(dir_ / "out"), std::vector<std::string>{"folder.png"});
  EXPECT_TRUE(fs::is_empty(dir_ / "out" / "folder.png"));
}

TEST_F(NothingLost, ReadOnlyOutputFolderFailsBeforeTheRender) {
  const std::string noScene = (dir_ / "no-such-scene.json").string();
  if (geteuid() == 0) {
    // Root writes into a chmod 0555 folder anyway, so use folders no one can create files in:
    // /proc (a kernel file system) and, when present, /sys.
    GTEST_LOG_(INFO) << "running as root: chmod cannot make a folder read-only here; testing "
                        "/proc and /sys instead";
    for (const std::string dir : {"/proc", "/sys"}) {
      if (!fs::is_directory(dir)) continue;
      const std::string out = dir + "/csgrt-test-image.png";
      EXPECT_EQ(Run({"render", noScene, "-o", out}, dir_), 2) << out;
      EXPECT_NE(Stderr().find(out + ": "), std::string::npos) << Stderr();
      EXPECT_EQ(Stderr().find("no-such-scene"), std::string::npos) << Stderr();
      EXPECT_FALSE(fs::exists(out));
    }
    return;
  }
  fs::permissions(dir_ / "out", fs::perms::owner_read | fs::perms::owner_exec);
  const std::string out = (dir_ / "out" / "image.png").string();
  EXPECT_EQ(Run({"render", noScene, "-o", out}, dir_), 2);
  EXPECT_NE(Stderr().find(out + ": the output folder"), std::string::npos) << Stderr();
  EXPECT_NE(Stderr().find("is not writable"), std::string::npos) << Stderr();
}

// OpenImageIO lives in a module loaded at run time (render/image/image_module.h); when it cannot be
// loaded the render fails with a message naming it, and the earlier output stays as it was.
TEST_F(NothingLost, MissingImageModuleKeepsTheEarlierOutput) {
  const fs::path out = dir_ / "out" / "image.png";
  std::ofstream(out, std::ios::binary) << "an earlier render";
  const std::string missing = (dir_ / "no-such-module.so").string();
  ASSERT_EQ(setenv("CSGRT_IMAGE_MODULE", missing.c_str(), 1), 0);
  const int status = Run({"render", scene_, "-o", out.string(), "--imgsize", "16,16"}, dir_);
  unsetenv("CSGRT_IMAGE_MODULE");
  EXPECT_EQ(status, 2) << Stderr();
  EXPECT_NE(Stderr().find("cannot load csgrt's image module"), std::string::npos) << Stderr();
  EXPECT_NE(Stderr().find(missing + " (no such file)"), std::string::npos) << Stderr();
  EXPECT_EQ(Slurp(out), "an earlier render");
  EXPECT_EQ(Listing(dir_ / "out"), std::vector<std::string>{"image.png"});
}

// A write that fails mid-file (a file-size limit, any user) is status 2 for every format, the
// cause named and the earlier image kept (OpenImageIO's own PNG writer reported no error here).
TEST_F(NothingLost, AFileSizeLimitFailsEveryFormatAndKeepsTheEarlierImage) {
  ExpectEveryFormatFails(dir_ / "out", "file too large (file-size limit)", 2048, [] {});
  EXPECT_TRUE(Listing(dir_ / "out").empty());
}

// A full disk (a small tmpfs, filled; root only, as CI runs).
TEST_F(NothingLost, AFullDiskFailsEveryFormatAndKeepsTheEarlierImage) {
  const fs::path disk = dir_ / "disk";
  csgrt::testing::SmallTmpfs tmpfs(disk, "256k");
  if (!tmpfs.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  ExpectEveryFormatFails(disk, "disk full", 0, [&] {
    fs::remove(disk / "filler");
    csgrt::testing::FillUntilFree(disk, "filler", 0);  // a new file, but no byte of it, fits
  });
  fs::remove(disk / "filler");
  EXPECT_TRUE(Listing(disk).empty());
}

// The other files csgrt writes go through the same path: stability's CSV and Markdown under a
// file-size limit fail with status 2, the cause named, and keep the earlier files.
TEST_F(NothingLost, AFileSizeLimitKeepsTheEarlierStabilityTables) {
  fs::create_directories(dir_ / "tables");
  for (const char* option : {"--csv", "--markdown"}) {
    const fs::path out = dir_ / "tables" / (std::string("table") + option + ".txt");
    const std::string earlier = std::string("an earlier table, not to be lost: ") + option;
    std::ofstream(out, std::ios::binary) << earlier;
    const int status = Run({"stability", "--filter", "^sphere", option, out.string()}, dir_, 512);
    EXPECT_EQ(status, 2) << option << ": " << Stderr();
    EXPECT_NE(Stderr().find(out.string() + ": cannot write: file too large"), std::string::npos)
        << Stderr();
    EXPECT_TRUE(Slurp(out) == earlier) << option << ": the earlier table was changed";
    EXPECT_FALSE(HasTempFile(dir_ / "tables")) << option;
  }
}

// Commands that write no image never load OpenImageIO, so a broken module does not stop them.
TEST_F(NothingLost, CommandsWithoutImagesDoNotNeedTheImageModule) {
  ASSERT_EQ(setenv("CSGRT_IMAGE_MODULE", (dir_ / "no-such-module.so").c_str(), 1), 0);
  const int status = Run({"--version"}, dir_);
  unsetenv("CSGRT_IMAGE_MODULE");
  EXPECT_EQ(status, 0) << Stderr();
}

}  // namespace
