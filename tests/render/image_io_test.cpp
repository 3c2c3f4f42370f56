// Image files: formats by extension, round trips, and the temporary-then-rename protocol.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <vector>

#include "csg/output_failures.h"
#include "csg/read_back.h"
#include "render/image/image_io.h"
#include "render/image/image_module.h"
#include "render/test_images.h"

namespace csgrt {
namespace {

namespace fs = std::filesystem;
using testing::Listing;
using testing::Slurp;

fs::path TestDir(const std::string& name) { return FreshTestDir("image_io", name); }

TEST(ImageIo, FormatsByExtension) {
  ImageFormat f;
  EXPECT_TRUE(ImageFormatFromPath("a/b.png", &f));
  EXPECT_EQ(f, ImageFormat::kPng);
  EXPECT_TRUE(ImageFormatFromPath("x.EXR", &f));
  EXPECT_EQ(f, ImageFormat::kExr);
  EXPECT_TRUE(ImageFormatFromPath("x.tga", &f));
  EXPECT_EQ(f, ImageFormat::kTga);
  EXPECT_TRUE(ImageFormatFromPath("x.jpg", &f));
  EXPECT_EQ(f, ImageFormat::kJpeg);
  EXPECT_TRUE(ImageFormatFromPath("x.jpeg", &f));
  EXPECT_FALSE(ImageFormatFromPath("x.bmpx", &f));
  EXPECT_FALSE(ImageFormatFromPath("noextension", &f));
  EXPECT_FALSE(ImageFormatFromPath("x.png.txt", &f));
}

TEST(ImageIo, LosslessRoundTrips) {
  const fs::path d = TestDir("roundtrip");
  for (const char* name : {"a.png", "a.tga"}) {
    for (int channels : {1, 3}) {
      const Image img = Gradient(37, 21, channels);
      const std::string p = (d / (std::to_string(channels) + name)).string();
      WriteImage(p, img, PixelEncoding::kLinear);
      const Image back = ReadImage(p);
      ASSERT_EQ(back.width, 37);
      ASSERT_EQ(back.height, 21);
      ASSERT_EQ(back.channels, channels) << p;
      for (size_t i = 0; i < img.pixels.size(); ++i)
        ASSERT_NEAR(back.pixels[i], img.pixels[i], 0.5 / 255) << p << " " << i;
    }
  }
  // EXR keeps float32 exactly, +inf included (a raw distance view's misses).
  Image z(5, 4, 1);
  for (size_t i = 0; i < z.pixels.size(); ++i)
    z.pixels[i] = 1.0f / 3 + static_cast<float>(i) * 1e3f;
  z.pixels[7] = INFINITY;
  const std::string p = (d / "z.exr").string();
  WriteImage(p, z, PixelEncoding::kLinear);
  const Image back = ReadImage(p);
  ASSERT_EQ(back.channels, 1);
  EXPECT_EQ(back.pixels, z.pixels);
}

TEST(ImageIo, SrgbEncodingOfColour) {
  const fs::path d = TestDir("srgb");
  Image img(2, 1, 3);
  for (int k = 0; k < 3; ++k) {
    img.At(0, 0)[k] = 0.5f;
    img.At(1, 0)[k] = 0.002f;
  }
  WriteImage((d / "c.png").string(), img, PixelEncoding::kSrgb);
  const Image back = ReadImage((d / "c.png").string());
  // sRGB(0.5) = 0.7354, sRGB(0.002) = 12.92 * 0.002 (the linear toe).
  EXPECT_NEAR(back.At(0, 0)[0], 0.7354, 0.5 / 255);
  EXPECT_NEAR(back.At(1, 0)[0], 12.92 * 0.002, 0.5 / 255);
}

// Every byte the encoder writes is the rounded sRGB curve: 2^16 evenly spaced values and the
// float values on both sides of each step between two bytes, where a table lookup could slip.
TEST(ImageIo, SrgbBytesAreTheRoundedCurveAtEveryStep) {
  const auto encode = [](double v) {
    return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
  };
  const auto decode = [](double e) {
    return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
  };
  std::vector<float> values;
  for (int i = 0; i <= 65536; ++i) values.push_back(static_cast<float>(i / 65536.0));
  for (int k = 0; k < 255; ++k) {
    const float step = static_cast<float>(decode((k + 0.5) / 255));
    values.push_back(std::nextafter(step, 0.0f));
    values.push_back(step);
    values.push_back(std::nextafter(step, 1.0f));
  }
  Image img(static_cast<int>(values.size()), 1, 1);
  img.pixels.assign(values.begin(), values.end());
  const fs::path d = TestDir("srgb_steps");
  WriteImage((d / "s.png").string(), img, PixelEncoding::kSrgb);
  const Image back = ReadImage((d / "s.png").string());
  ASSERT_EQ(back.pixels.size(), values.size());
  int wrong = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const long expected = std::lround(std::clamp(encode(values[i]), 0.0, 1.0) * 255);
    const long got = std::lround(back.pixels[i] * 255);
    // A value within rounding of a step may go either way; everywhere else the byte is exact.
    const double e = encode(values[i]) * 255;
    if (got != expected && std::abs(e - std::floor(e) - 0.5) > 1e-9) ++wrong;
  }
  EXPECT_EQ(wrong, 0);
}

TEST(ImageIo, JpegIsClose) {
  const fs::path d = TestDir("jpeg");
  Image img(16, 16, 3);
  for (float& v : img.pixels) v = 0.4f;
  WriteImage((d / "a.jpg").string(), img, PixelEncoding::kLinear);
  const Image back = ReadImage((d / "a.jpg").string());
  for (float v : back.pixels) EXPECT_NEAR(v, 0.4, 3.0 / 255);
}

TEST(ImageIo, OutputFileWritesThroughATemporaryAndRenames) {
  const fs::path d = TestDir("commit");
  const fs::path out = d / "img.png";
  { std::ofstream(out) << "earlier output"; }
  const Image img = Gradient(8, 8, 3);
  {
    OutputFile f(out.string());
    EXPECT_TRUE(fs::exists(f.tempPath()));
    EXPECT_EQ(fs::path(f.tempPath()).parent_path(), d);
    f.Write(img, PixelEncoding::kLinear);
    EXPECT_EQ(Slurp(out), "earlier output");  // untouched until the rename
    f.Commit();
    EXPECT_FALSE(fs::exists(f.tempPath()));
  }
  EXPECT_EQ(Listing(d), std::vector<std::string>{"img.png"});
  EXPECT_EQ(ReadImage(out.string()).width, 8);
}

TEST(ImageIo, AbandonedOutputKeepsTheEarlierFile) {
  const fs::path d = TestDir("abandon");
  const fs::path out = d / "img.exr";
  { std::ofstream(out) << "earlier output"; }
  {
    OutputFile f(out.string());
    f.Write(Gradient(4, 4, 3), PixelEncoding::kLinear);
    // No Commit: an error or an interrupt came first.
  }
  EXPECT_EQ(Slurp(out), "earlier output");
  EXPECT_EQ(Listing(d), std::vector<std::string>{"img.exr"});
  {
    OutputFile f(out.string());
    EXPECT_STREQ(LiveTempPath(), f.tempPath().c_str());  // what a signal handler removes
    f.Discard();
    EXPECT_EQ(LiveTempPath(), nullptr);
  }
  EXPECT_EQ(Listing(d), std::vector<std::string>{"img.exr"});
}

TEST(ImageIo, BadOutputsAreRejectedBeforeRendering) {
  const fs::path d = TestDir("bad");
  EXPECT_THROW(OutputFile((d / "x.bmpx").string()), std::invalid_argument);
  EXPECT_THROW(OutputFile((d / "missing" / "x.png").string()), std::invalid_argument);
  fs::create_directories(d / "dir.png");
  EXPECT_THROW(OutputFile((d / "dir.png").string()), std::invalid_argument);
  // A read-only folder (root may write anywhere, so only as another user).
  if (::geteuid() != 0) {
    fs::create_directories(d / "ro");
    fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(OutputFile((d / "ro" / "x.png").string()), std::invalid_argument);
    fs::permissions(d / "ro", fs::perms::owner_all);
  }
  fs::remove_all(d / "dir.png");
  EXPECT_EQ(Listing(d).size(), fs::exists(d / "ro") ? 1u : 0u);
}

// Writes each format under failure (a file-size limit, or a full disk) through both entry points,
// WriteImage and OutputFile; each must throw naming the cause and keep the earlier file.
void ExpectEveryFormatKeepsTheEarlierFile(
    const fs::path& d, const std::string& cause,
    const std::function<void(const std::function<void()>&)>& underFailure) {
  const Image img = Noise(160, 120, 3);
  for (const char* ext : {"png", "exr", "tga", "jpg"}) {
    for (const bool viaOutputFile : {false, true}) {
      const fs::path out = d / (std::string("img.") + ext);
      const std::string earlier = "an earlier image, not to be lost: " + std::string(ext);
      { std::ofstream(out, std::ios::binary) << earlier; }
      std::string error = "no error";
      underFailure([&] {
        try {
          if (viaOutputFile) {
            OutputFile f(out.string());
            f.Write(img, PixelEncoding::kSrgb);
            f.Commit();
          } else {
            WriteImage(out.string(), img, PixelEncoding::kSrgb);
          }
        } catch (const std::runtime_error& e) {
          error = e.what();
        }
      });
      EXPECT_NE(error.find(out.string() + ": cannot write: " + cause), std::string::npos)
          << ext << (viaOutputFile ? " (OutputFile)" : " (WriteImage)") << ": " << error;
      EXPECT_EQ(Slurp(out), earlier) << ext;
      const std::vector<std::string> left = Listing(d);
      EXPECT_EQ(std::count_if(left.begin(), left.end(),
                              [](const std::string& n) { return n.rfind(".csgrt-", 0) == 0; }),
                0)
          << ext << ": a temporary file was left";
      fs::remove(out);
    }
  }
}

TEST(ImageIo, EveryFormatUnderAFileSizeLimitKeepsTheEarlierFile) {
  const fs::path d = TestDir("fsize");
  GetImageModule();  // loaded before the limit: loading writes nothing, but keep it out of it
  ExpectEveryFormatKeepsTheEarlierFile(d, "file too large (file-size limit)",
                                       [](const std::function<void()>& write) {
                                         testing::FileSizeLimit limit(4096);
                                         ASSERT_TRUE(limit.ok());
                                         write();
                                       });
}

TEST(ImageIo, EveryFormatOnAFullDiskKeepsTheEarlierFile) {
  const fs::path d = TestDir("full");
  testing::SmallTmpfs disk(d / "disk", "256k");
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const fs::path disk_dir = d / "disk";
  ExpectEveryFormatKeepsTheEarlierFile(disk_dir, "disk full",
                                       [&](const std::function<void()>& write) {
                                         // Room for the earlier file (one page) and a little more,
                                         // not for any of the images.
                                         testing::FillUntilFree(disk_dir, "filler", 8192);
                                         write();
                                         fs::remove(disk_dir / "filler");
                                       });
}

}  // namespace
}  // namespace csgrt
