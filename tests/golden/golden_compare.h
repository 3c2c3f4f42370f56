// The comparison every golden-image test makes: the rendered image, written as PNG to
// BUILD/test-out/golden/NAME.png, against tests/golden/ref/NAME.png with OpenImageIO's
// ImageBufAlgo::compare. A pixel fails when a channel differs by more than 2/255; the case fails
// when more than allowedFailFraction of the pixels fail, and then writes NAME-diff.png (the
// absolute difference, scaled by 8) beside the output. With CSGRT_UPDATE_GOLDEN set it copies the
// output over the reference instead, and skips the test.
#pragma once

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/image/image_io.h"

namespace csgrt::golden {

inline std::filesystem::path OutputDir() {
  return std::filesystem::path(CSGRT_BINARY_DIR) / "test-out" / "golden";
}

// Call it last in a test: its assertions and its skip end only this function.
inline void ExpectMatchesReference(const std::string& name, const Image& img, PixelEncoding enc,
                                   double allowedFailFraction) {
  namespace fs = std::filesystem;
  const fs::path outDir = OutputDir();
  fs::create_directories(outDir);
  const fs::path actual = outDir / (name + ".png");
  const fs::path ref = fs::path(CSGRT_SOURCE_DIR) / "tests" / "golden" / "ref" / (name + ".png");
  WriteImage(actual.string(), img, enc);
  if (std::getenv("CSGRT_UPDATE_GOLDEN")) {
    fs::create_directories(ref.parent_path());
    fs::copy_file(actual, ref, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "wrote " << ref;
  }
  ASSERT_TRUE(fs::exists(ref)) << ref << " is missing; see the command at the top of the test";

  OIIO::ImageBuf a(actual.string()), b(ref.string());
  ASSERT_TRUE(a.read() && b.read()) << a.geterror() << b.geterror();
  ASSERT_EQ(a.spec().width, b.spec().width);
  ASSERT_EQ(a.spec().height, b.spec().height);
  ASSERT_EQ(a.nchannels(), b.nchannels());
  const float failThresh = 2.0f / 255, warnThresh = 1.0f / 255;
  const OIIO::ImageBufAlgo::CompareResults cr =
      OIIO::ImageBufAlgo::compare(a, b, failThresh, warnThresh);
  ASSERT_FALSE(cr.error) << a.geterror() << b.geterror();
  const double pixels = static_cast<double>(a.spec().width) * a.spec().height;
  const bool ok = cr.nfail <= allowedFailFraction * pixels;
  if (!ok) {
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(a, b);
    diff = OIIO::ImageBufAlgo::mul(diff, 8.0f);
    diff.write((outDir / (name + "-diff.png")).string());
  }
  EXPECT_TRUE(ok) << name << ": " << cr.nfail << " pixels differ by more than " << failThresh
                  << " (allowed " << allowedFailFraction * pixels << "), max error " << cr.maxerror
                  << " at " << cr.maxx << "," << cr.maxy << "; diff image in " << outDir;
}

}  // namespace csgrt::golden
