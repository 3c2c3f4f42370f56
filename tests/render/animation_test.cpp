// Animations: frame names, keyframe tracks, JSON keyframes, OpenSCAD's $t and $vp variables, and
// `csgrt render --frames` as a process (frame by frame equality, --frame-range, --resume after a
// killed run, errors).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "render/cli/frames.h"
#include "render/readers/keyframes.h"
#include "render/readers/openscad_camera.h"
#include "render/readers/openscad_scad.h"
#include "render/readers/scene_load.h"
#include "tests/csg/read_back.h"
#include "tests/render/run_csgrt.h"
#include "tests/render/scratch_files.h"
#include "tests/render/test_images.h"
#include "tests/render/with_openscad.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using cli::FrameExists;
using cli::FramePath;
using cli::HasFramePlaceholder;
using cli::ParseFrameRange;
using cli::RemoveStaleTemporaries;

TEST(FrameNames, ReplaceTheLastRunOfHashesInTheFileName) {
  EXPECT_EQ(FramePath("out/f_####.png", 7), "out/f_0007.png");
  EXPECT_EQ(FramePath("f_##.png", 123), "f_123.png");       // longer numbers in full
  EXPECT_EQ(FramePath("a#b/t_#.exr", 4), "a#b/t_4.exr");    // not in the folder
  EXPECT_EQ(FramePath("x##_y###.png", 5), "x##_y005.png");  // the last run only
  EXPECT_TRUE(HasFramePlaceholder("f_#.png"));
  EXPECT_FALSE(HasFramePlaceholder("a#/f.png"));
}

TEST(FrameNames, RangeIsInclusiveAndChecked) {
  int a = -1, b = -1;
  ParseFrameRange("2:5", 10, &a, &b);
  EXPECT_EQ(a, 2);
  EXPECT_EQ(b, 5);
  ParseFrameRange("9:9", 10, &a, &b);
  EXPECT_EQ(a, 9);
  for (const char* bad : {"5:2", "0:10", "-1:3", "3", "a:b", "1:2x", ":3"})
    EXPECT_THROW(ParseFrameRange(bad, 10, &a, &b), std::invalid_argument) << bad;
}

TEST(Keyframes, LinearAndSmoothSegments) {
  const std::vector<double> times = {0, 0.5, 1};
  const std::vector<double> values = {0, 10, 30};
  EXPECT_DOUBLE_EQ(Interpolate(times, values, 0.25, Easing::kLinear), 5);
  EXPECT_DOUBLE_EQ(Interpolate(times, values, 0.75, Easing::kLinear), 20);
  // Smoothstep: u = 0.25 -> 0.15625 of the segment.
  EXPECT_DOUBLE_EQ(Interpolate(times, values, 0.125, Easing::kSmooth), 10 * 0.15625);
  // Outside the keys: the end values; at a key: its value.
  EXPECT_DOUBLE_EQ(Interpolate({0.2, 0.8}, std::vector<double>{1.0, 2.0}, 0.1, Easing::kLinear), 1);
  EXPECT_DOUBLE_EQ(Interpolate({0.2, 0.8}, std::vector<double>{1.0, 2.0}, 0.9, Easing::kLinear), 2);
  EXPECT_DOUBLE_EQ(Interpolate(times, values, 0.5, Easing::kSmooth), 10);
  EXPECT_DOUBLE_EQ(
      Interpolate(std::vector<double>{0.3}, std::vector<double>{7.0}, 0.9, Easing::kLinear), 7);
}

TEST(Keyframes, RotationsBySlerp) {
  const Mat3 a = Mat3::Identity();
  const Mat3 b = Transform::Rotate(Vec3(0, 0, 1), 90).Matrix().topLeftCorner<3, 3>();
  const Mat3 half = InterpolateRotation({0, 1}, {a, b}, 0.5, Easing::kLinear);
  const Mat3 expected = Transform::Rotate(Vec3(0, 0, 1), 45).Matrix().topLeftCorner<3, 3>();
  EXPECT_LT((half - expected).norm(), 1e-12);
  // A third of the way: 30 degrees, at constant angular speed.
  const Mat3 third = InterpolateRotation({0, 1}, {a, b}, 1.0 / 3, Easing::kLinear);
  EXPECT_NEAR(std::atan2(third(1, 0), third(0, 0)) * 180 / kPi, 30, 1e-9);
}

class JsonKeyframes : public testing::ScratchFiles {
 protected:
  JsonKeyframes() : ScratchFiles("json_keyframes") {}
  Scene At(const std::string& path, double t) {
    LoadOptions o;
    o.printWarnings = false;
    o.time = t;
    return LoadScene(path, o);
  }
  std::string Error(const std::string& text) {
    const std::string p = Write("bad.json", text);
    try {
      At(p, 0.5);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
};

constexpr const char* kAnimatedScene = R"({
  "camera": { "eye": [0, 0, 10], "look_at": [0, 0, 0],
              "keyframes": [ { "time": 0, "eye": [0, 0, 10], "fov": 30 },
                             { "time": 1, "eye": [0, 0, 20], "fov": 50 } ] },
  "image": { "width": 48, "height": 32 },
  "lights": [ { "point": { "position": [3, 3, 8], "intensity": 60 } } ],
  "scene": { "sphere": { "radius": 1 },
             "transform": [ { "scale": 2 },
                            { "keyframes": [ { "time": 0, "translate": [0, 0, 0],
                                               "rotate": { "axis": [0, 0, 1], "degrees": 0 } },
                                             { "time": 0.5, "translate": [4, 0, 0] },
                                             { "time": 1, "translate": [4, 2, 0],
                                               "rotate": { "axis": [0, 0, 1], "degrees": 90 } } ],
                              "interpolation": "linear" } ] }
})";

TEST_F(JsonKeyframes, CameraAndTransformAtTheFramesTime) {
  const std::string p = Write("anim.json", kAnimatedScene);
  const Scene s0 = At(p, 0), s1 = At(p, 0.25), s2 = At(p, 0.75);
  EXPECT_LT((s0.camera.eye - Vec3(0, 0, 10)).norm(), 1e-12);
  EXPECT_LT((s1.camera.eye - Vec3(0, 0, 12.5)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(s1.camera.fovDegrees, 35);
  // The sphere's centre: scale 2 first (it stays at the origin), then rotate by 45 degrees at
  // t = 0.5 of its own [0, 1] keys (t = 0.25: 22.5 degrees), then the translation's keys.
  auto centre = [](const Scene& s) { return s.root->transform.Point(Vec3::Zero()); };
  EXPECT_LT((centre(s0) - Vec3(0, 0, 0)).norm(), 1e-12);
  EXPECT_LT((centre(s1) - Vec3(2, 0, 0)).norm(), 1e-12);
  EXPECT_LT((centre(s2) - Vec3(4, 1, 0)).norm(), 1e-12);
  // Scale 2 then a rotation: the x axis turns by the slerped angle and keeps length 2.
  const Vec3 x = s1.root->transform.Vector(Vec3(1, 0, 0));
  EXPECT_NEAR(x.norm(), 2, 1e-12);
  EXPECT_NEAR(std::atan2(x.y(), x.x()) * 180 / kPi, 22.5, 1e-9);
}

TEST_F(JsonKeyframes, SmoothEasesAtTheKeys) {
  const std::string p = Write("s.json", R"({ "scene": { "sphere": { "radius": 1 },
    "transform": { "keyframes": [ { "time": 0, "translate": [0, 0, 0] },
                                  { "time": 1, "translate": [8, 0, 0] } ],
                   "interpolation": "smooth" } } })");
  EXPECT_NEAR(At(p, 0.25).root->transform.Point(Vec3::Zero()).x(), 8 * 0.15625, 1e-12);
  EXPECT_NEAR(At(p, 0.5).root->transform.Point(Vec3::Zero()).x(), 4, 1e-12);
}

TEST_F(JsonKeyframes, BadKeyframesAreLocated) {
  auto scene = [](const std::string& transform) {
    return R"({ "scene": { "sphere": { "radius": 1 },
      "transform": )" +
           transform + " } }";
  };
  {
    const std::string e = Error(scene(R"({ "keyframes": [ { "time": 0.5, "translate": [1, 0, 0] },
                                   { "time": 0.2, "translate": [2, 0, 0] } ] })"));
    EXPECT_NE(e.find("bad.json:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("keyframe times must increase"), std::string::npos) << e;
  }
  EXPECT_NE(Error(scene(R"({ "keyframes": [ { "time": 1.5, "translate": [1, 0, 0] } ] })"))
                .find("must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(Error(scene(R"({ "keyframes": [ { "translate": [1, 0, 0] } ] })"))
                .find("missing the required key \"time\""),
            std::string::npos);
  EXPECT_NE(Error(scene(R"({ "keyframes": [ { "time": 0, "translat": [1, 0, 0] } ] })"))
                .find("did you mean \"translate\""),
            std::string::npos);
  EXPECT_NE(Error(scene(R"({ "keyframes": [ { "time": 0, "translate": [1, 0, 0] } ],
                             "interpolation": "cubic" })"))
                .find("\"linear\" or \"smooth\""),
            std::string::npos);
  EXPECT_NE(
      Error(scene(R"({ "keyframes": [ { "time": 0, "scale": 1 }, { "time": 1, "scale": -1 } ] })"))
          .find("singular"),
      std::string::npos);
  EXPECT_NE(Error(R"({ "camera": { "eye": [0, 0, 5], "look_at": [0, 0, 0],
                       "keyframes": [ { "time": 0, "size": 3 } ] }, "scene": [] })")
                .find("unknown key \"size\" in camera keyframe"),
            std::string::npos);
}

class ScadAnimation : public WithOpenScad {};

TEST_F(ScadAnimation, FramesSeeTheirTimeAndViewport) {
  const std::string model = Path("turn.scad");
  std::ofstream(model) << "$vpr = [60, 0, 360 * $t];\n$vpd = 80;\n"
                          "offset = 10 * $t;\ntranslate([offset, 0, 0]) cube(2);\n";
  LoadOptions o;
  o.printWarnings = false;
  const SceneAnimation anim(model, o, 4);
  for (int i = 0; i < 4; ++i) {
    const Scene s = anim.Frame(i);
    ASSERT_TRUE(s.root);
    // A top-level assignment that uses $t sees the frame's time (openscad --animate sets it
    // before evaluating, where -D '$t=...' would come too late).
    EXPECT_NEAR(NodeTreeBounds(*s.root).lo.x(), 10.0 * i / 4, 1e-9) << i;
    ASSERT_EQ(s.modelCamera.size(), 7u) << i;
    // Unset $vpt: openscad's default [0, 0, 0]; $vpr and $vpd as the model sets them.
    EXPECT_EQ(s.modelCamera[0], 0);
    EXPECT_EQ(s.modelCamera[3], 60);
    EXPECT_NEAR(s.modelCamera[5], 90.0 * i, 1e-9);
    EXPECT_EQ(s.modelCamera[6], 80);
    // The camera is the one --camera would give for those gimbal numbers.
    Scene expected;
    OpenScadView v;
    v.camera = s.modelCamera;
    ApplyOpenScadView(v, NodeTreeBounds(*s.root), expected, true);
    EXPECT_LT((s.camera.eye - expected.camera.eye).norm(), 1e-9);
    EXPECT_TRUE(s.cameraGiven);
    // openscad's note that the $vp variables replace its automatic view is not relayed.
    for (const Warning& w : s.warnings) EXPECT_EQ(w.message.find("Viewall"), std::string::npos);
  }
}

TEST_F(ScadAnimation, ModelsWithoutViewportKeepTheAutomaticView) {
  const std::string model = Path("plain.scad");
  std::ofstream(model) << "cube(1);\n";
  EXPECT_TRUE(LoadOpenScadScadFile(model).modelCamera.empty());
  // A model that sets only $vpf: the default gimbal of openscad's Camera, that field of view.
  const std::string fov = Path("fov.scad");
  std::ofstream(fov) << "$vpf = 40;\ncube(1);\n";
  const Scene s = LoadOpenScadScadFile(fov);
  ASSERT_EQ(s.modelCamera.size(), 7u);
  EXPECT_EQ(s.modelCamera, (std::vector<double>{0, 0, 0, 55, 0, 25, 140}));
  EXPECT_EQ(s.modelFovDegrees, 40);
  EXPECT_EQ(s.camera.fovDegrees, 40);
}

TEST_F(ScadAnimation, OtherFormatsRefuseToAnimate) {
  const std::string csg = Path("m.csg");
  std::ofstream(csg) << "cube(size = [1, 1, 1], center = false);\n";
  try {
    SceneAnimation(csg, LoadOptions{}, 3);
    FAIL() << "a .csg animated";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no time to animate"), std::string::npos) << e.what();
  }
}

// ---- the command ---------------------------------------------------------------------------

const std::string kCsgrt = std::string(CSGRT_BINARY_DIR) + "/csgrt";

// Runs csgrt with args, stderr into *err; the exit status (1000 + signal when killed).
int Csgrt(const std::vector<std::string>& args, std::string* err = nullptr,
          pid_t* started = nullptr) {
  const std::string errPath =
      (fs::temp_directory_path() / ("anim_err_" + std::to_string(getpid()))).string();
  const pid_t pid = testing::SpawnCsgrt(args, {.err = errPath});
  if (started) {
    *started = pid;
    return 0;
  }
  const int status = testing::WaitForExit(pid);
  if (err) *err = testing::Slurp(errPath);
  fs::remove(errPath);
  return status;
}

std::vector<std::string> Hidden(const fs::path& d) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().filename().string()[0] == '.') n.push_back(e.path().filename().string());
  return n;
}

TEST(AnimationCommand, FramesEqualStillsOfTheSameTime) {
  const fs::path d = FreshTestDir("animation", "stills");
  std::ofstream(d / "anim.json") << kAnimatedScene;
  std::string err;
  ASSERT_EQ(Csgrt({"render", (d / "anim.json").string(), "-o", (d / "f_##.png").string(),
                   "--frames", "4", "--threads", "2"},
                  &err),
            0)
      << err;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(fs::exists(d / FramePath("f_##.png", i))) << i;
  EXPECT_FALSE(fs::exists(d / "f_04.png"));
  EXPECT_TRUE(Hidden(d).empty());
  // Frame 2 ($t = 0.5) is the still of the same scene with the values of that time written in.
  std::ofstream(d / "still.json") << R"({
    "camera": { "eye": [0, 0, 15], "look_at": [0, 0, 0], "fov": 40 },
    "image": { "width": 48, "height": 32 },
    "lights": [ { "point": { "position": [3, 3, 8], "intensity": 60 } } ],
    "scene": { "sphere": { "radius": 1 },
               "transform": [ { "scale": 2 }, { "rotate": { "axis": [0, 0, 1], "degrees": 45 } },
                              { "translate": [4, 0, 0] } ] } })";
  ASSERT_EQ(Csgrt({"render", (d / "still.json").string(), "-o", (d / "still.png").string()}), 0);
  const Image a = ReadImageOnAThread((d / "f_02.png").string());
  const Image b = ReadImageOnAThread((d / "still.png").string());
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  double worst = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    worst = std::max(worst, double(std::abs(a.pixels[i] - b.pixels[i])));
  // The slerped rotation and the lerped eye equal the written ones to rounding.
  EXPECT_LE(worst, 1.0 / 255 + 1e-6);
  // A frame rendered alone (--frame-range) is the same file as in the full run.
  const fs::path one = FreshTestDir("animation", "one");
  ASSERT_EQ(Csgrt({"render", (d / "anim.json").string(), "-o", (one / "f_##.png").string(),
                   "--frames", "4", "--frame-range", "2:2", "--threads", "1"}),
            0);
  EXPECT_FALSE(fs::exists(one / "f_01.png"));
  EXPECT_EQ(testing::Slurp(one / "f_02.png"), testing::Slurp(d / "f_02.png"));
}

TEST(AnimationCommand, ResumeFinishesAKilledRun) {
  const fs::path d = FreshTestDir("animation", "resume");
  std::ofstream(d / "anim.json") << kAnimatedScene;
  const std::string scene = (d / "anim.json").string();
  const std::string out = (d / "f_###.png").string();
  const fs::path ref = FreshTestDir("animation", "resume_ref");
  ASSERT_EQ(Csgrt({"render", scene, "-o", (ref / "f_###.png").string(), "--frames", "12",
                   "--imgsize", "96,64", "--samples", "16"}),
            0);
  // Kill a run once it has written a few frames, mid-way through another.
  pid_t pid = -1;
  Csgrt({"render", scene, "-o", out, "--frames", "12", "--imgsize", "96,64", "--samples", "16"},
        nullptr, &pid);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(d / "f_003.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // What a killed run leaves: whole frames, and perhaps the temporary file of the one it was
  // writing; never a partial frame under its own name. Add a temporary as a kill during a write
  // would leave it, named for the dead process.
  pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, &status, 0);
  std::ofstream(d / (".csgrt-" + std::to_string(dead) + "-f_011.png")) << "partial";
  std::string err;
  ASSERT_EQ(Csgrt({"render", scene, "-o", out, "--frames", "12", "--imgsize", "96,64", "--samples",
                   "16", "--resume"},
                  &err),
            0)
      << err;
  EXPECT_NE(err.find("already written"), std::string::npos) << err;
  EXPECT_NE(err.find("removed"), std::string::npos) << err;
  for (int i = 0; i < 12; ++i) {
    const std::string name = FramePath("f_###.png", i);
    EXPECT_EQ(testing::Slurp(d / name), testing::Slurp(ref / name)) << name;
  }
  EXPECT_TRUE(Hidden(d).empty());
  // Nothing left to do: a second --resume renders nothing.
  ASSERT_EQ(Csgrt({"render", scene, "-o", out, "--frames", "12", "--resume"}, &err), 0);
  EXPECT_NE(err.find("12 of 12 frame(s) already written, 0 to go"), std::string::npos) << err;
}

TEST(AnimationCommand, ClearErrors) {
  const fs::path d = FreshTestDir("animation", "errors");
  std::ofstream(d / "anim.json") << kAnimatedScene;
  const std::string scene = (d / "anim.json").string();
  std::string err;
  EXPECT_EQ(Csgrt({"render", scene, "-o", (d / "f.png").string(), "--frames", "3"}, &err), 2);
  EXPECT_NE(err.find("needs '#'"), std::string::npos) << err;
  EXPECT_EQ(Csgrt({"render", scene, "-o", (d / "f.png").string(), "--resume"}, &err), 2);
  EXPECT_NE(err.find("give --frames"), std::string::npos) << err;
  EXPECT_EQ(Csgrt({"render", scene, "-o", (d / "f#.png").string(), "--frames", "3", "--frame-range",
                   "2:3"},
                  &err),
            2);
  EXPECT_NE(err.find("outside the animation's frames 0:2"), std::string::npos) << err;
  EXPECT_EQ(Csgrt({"render", scene, "-o", (d / "f#.png").string(), "--frames", "0"}, &err), 2);
  // A folder that cannot be written fails before anything renders.
  EXPECT_EQ(
      Csgrt({"render", scene, "-o", (d / "missing" / "f#.png").string(), "--frames", "3"}, &err),
      2);
  EXPECT_NE(err.find("does not exist"), std::string::npos) << err;
  std::ofstream(d / "scene.txt")
      << "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 "
         "size 5 }\nBackground { color 0 0 0 }\nGroup { numObjects 0 }\n";
  EXPECT_EQ(
      Csgrt({"render", (d / "scene.txt").string(), "-o", (d / "m#.png").string(), "--frames", "2"},
            &err),
      2);
  EXPECT_NE(err.find("no time to animate"), std::string::npos) << err;
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().extension(), e.path().filename() == "scene.txt" ? ".txt" : ".json")
        << e.path();
}

}  // namespace
}  // namespace csgrt
