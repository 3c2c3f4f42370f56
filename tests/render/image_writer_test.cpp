// The image writer process: it encodes what it is sent (the file is written here), reports a
// missing module and its own death as errors, stops at once when cancelled, and is always reaped.
#include "render/image/image_writer_process.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "csg/output_failures.h"
#include "render/image/image_io.h"
#include "render/image/image_module.h"
#include "render/test_images.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;

fs::path TestDir(const std::string& name) { return FreshTestDir("image_writer", name); }

// The message of the error writing a small image through writer into d, or "" if none.
std::string WriteError(const fs::path& d, ImageWriterProcess& writer) {
  OutputFile out((d / "a.png").string());
  try {
    out.Write(Gradient(4, 4, 3), PixelEncoding::kLinear, &writer, nullptr);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

bool Reaped(pid_t pid) { return ::waitpid(pid, nullptr, WNOHANG) < 0 && errno == ECHILD; }

TEST(ImageWriterProcess, WritesWhatItIsSent) {
  const fs::path d = TestDir("writes");
  const Image img = Gradient(40, 30, 3);
  ImageWriterProcess writer;
  ASSERT_TRUE(writer.Start());
  const pid_t pid = writer.Pid();
  while (writer.StillLoading(10)) {
  }
  std::atomic<bool> cancel{false};
  {
    OutputFile out((d / "a.png").string());
    ASSERT_TRUE(out.Write(img, PixelEncoding::kLinear, &writer, &cancel));
    out.Commit();
  }
  EXPECT_FALSE(writer.Running());
  EXPECT_TRUE(Reaped(pid));
  EXPECT_GT(writer.WriterPeakKb(), 0);
  EXPECT_EQ(writer.SecondsWaitedForModule() >= 0, true);
  const Image back = ReadImageOnAThread((d / "a.png").string());  // in this process
  ASSERT_EQ(back.width, 40);
  ASSERT_EQ(back.height, 30);
  ASSERT_EQ(back.channels, 3);
  for (size_t i = 0; i < img.pixels.size(); ++i)
    ASSERT_NEAR(back.pixels[i], img.pixels[i], 0.5 / 255 + 1e-6) << "channel value " << i;
}

TEST(ImageWriterProcess, FloatImagesGoThroughToo) {
  const fs::path d = TestDir("float");
  Image z(7, 5, 1);
  for (size_t i = 0; i < z.pixels.size(); ++i) z.pixels[i] = 0.125f * static_cast<float>(i);
  z.pixels[3] = INFINITY;  // a miss in a raw distance image
  ImageWriterProcess writer;
  ASSERT_TRUE(writer.Start());
  OutputFile out((d / "z.exr").string());
  ASSERT_TRUE(out.Write(z, PixelEncoding::kLinear, &writer, nullptr));
  out.Commit();
  const Image back = ReadImageOnAThread((d / "z.exr").string());
  ASSERT_EQ(back.pixels.size(), z.pixels.size());
  for (size_t i = 0; i < z.pixels.size(); ++i) EXPECT_EQ(back.pixels[i], z.pixels[i]) << i;
}

// Whether this process has loaded the image module already (a writer forked from it inherits it).
bool ModuleLoadedHere() {
  for (const std::string& path : ImageModuleCandidates())
    if (void* h = ::dlopen(path.c_str(), RTLD_LAZY | RTLD_NOLOAD)) {
      ::dlclose(h);
      return true;
    }
  return false;
}

TEST(ImageWriterProcess, AMissingModuleIsTheWritersError) {
  // CTest runs each test in a process of its own; run alone, the module is not loaded yet.
  if (ModuleLoadedHere()) GTEST_SKIP() << "an earlier test in this process loaded the module";
  const fs::path d = TestDir("missing");
  const std::string missing = (d / "no-such-module.so").string();
  ASSERT_EQ(::setenv("CSGRT_IMAGE_MODULE", missing.c_str(), 1), 0);
  ImageWriterProcess writer;
  const bool started = writer.Start();  // the writer reads the variable when it loads
  ::unsetenv("CSGRT_IMAGE_MODULE");
  ASSERT_TRUE(started);
  const std::string m = WriteError(d, writer);
  EXPECT_NE(m.find("cannot load csgrt's image module"), std::string::npos) << m;
  EXPECT_NE(m.find(missing + " (no such file)"), std::string::npos) << m;
  EXPECT_FALSE(writer.Running());
}

TEST(ImageWriterProcess, CancelStopsTheWriter) {
  const fs::path d = TestDir("cancel");
  ImageWriterProcess writer;
  ASSERT_TRUE(writer.Start());
  const pid_t pid = writer.Pid();
  std::atomic<bool> cancel{true};
  OutputFile out((d / "a.png").string());
  EXPECT_FALSE(out.Write(Gradient(4, 4, 3), PixelEncoding::kLinear, &writer, &cancel));
  EXPECT_FALSE(writer.Running());
  EXPECT_TRUE(Reaped(pid));  // killed and reaped before Write returned: it writes no more
}

TEST(ImageWriterProcess, AWriterThatDiesIsAnError) {
  const fs::path d = TestDir("dies");
  ImageWriterProcess writer;
  ASSERT_TRUE(writer.Start());
  ASSERT_EQ(::kill(writer.Pid(), SIGKILL), 0);
  const std::string m = WriteError(d, writer);
  EXPECT_NE(m.find("the image writer process ended before writing it (killed by signal 9)"),
            std::string::npos)
      << m;
  EXPECT_FALSE(writer.Running());
}

// The writer only encodes: its bytes are written here, through the checked path, so a write
// that fails (a file-size limit here) is an error naming the cause and the earlier file stays.
// The limit is the size of the 8-bit pixels: the shared memory they go through fits, the PNG and
// TGA files of noise do not. Below the pixels' size (JPEG and EXR here: 4096 bytes) the pixels
// cannot be shared, and this process encodes the image itself: the same error.
TEST(ImageWriterProcess, ItsBytesGoThroughTheCheckedWriter) {
  const fs::path d = TestDir("fsize");
  const Image img = Noise(160, 120, 3);
  const rlim_t pixelBytes = 160 * 120 * 3;
  for (const char* name : {"a.png", "a.tga", "a.jpg", "a.exr"}) {
    const bool byWriter =
        fs::path(name).extension() == ".png" || fs::path(name).extension() == ".tga";
    const fs::path out = d / name;
    { std::ofstream(out, std::ios::binary) << "earlier"; }
    ImageWriterProcess writer;
    ASSERT_TRUE(writer.Start());
    std::string error = "no error";
    {
      OutputFile f(out.string());
      testing::FileSizeLimit limit(byWriter ? pixelBytes : 4096);
      try {
        f.Write(img, PixelEncoding::kSrgb, &writer, nullptr);
        f.Commit();
      } catch (const std::runtime_error& e) {
        error = e.what();
      }
    }
    EXPECT_NE(error.find(out.string() + ": cannot write: file too large (file-size limit)"),
              std::string::npos)
        << error;
    EXPECT_FALSE(writer.Running());
    if (byWriter) {
      EXPECT_GT(writer.WriterPeakKb(), 0) << name << ": the writer did not encode it";
    }
    std::ifstream in(out, std::ios::binary);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "earlier") << name;
    EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1) << name;
    fs::remove(out);
  }
}

TEST(ImageWriterProcess, AnUnusedWriterIsReaped) {
  pid_t pid;
  {
    ImageWriterProcess writer;
    ASSERT_TRUE(writer.Start());
    pid = writer.Pid();
    EXPECT_TRUE(writer.Running());
  }
  EXPECT_TRUE(Reaped(pid));
}

}  // namespace
}  // namespace csgrt
