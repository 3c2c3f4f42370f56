// The image's bytes in SIMD against their definition, on every Highway target this machine can
// run: the sRGB byte is the count of the steps (the inverse curve at (k + 0.5) / 255, in
// doubles) at or below the value, the linear byte lround(255 v); 0 for NaN and v <= 0, 255 for
// v >= 1.
#include "render/image/byte_encoding.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "hwy/highway.h"
#include "hwy/tests/hwy_gtest.h"

namespace csgrt {
namespace {

double SrgbDecode(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

uint8_t ExpectedByte(float v, bool srgb) {
  if (!(v > 0)) return 0;
  if (v >= 1) return 255;
  if (!srgb) return static_cast<uint8_t>(std::lround(static_cast<double>(v) * 255));
  static const std::vector<double> steps = [] {
    std::vector<double> s;
    for (int k = 0; k < 255; ++k) s.push_back(SrgbDecode((k + 0.5) / 255));
    return s;
  }();
  return static_cast<uint8_t>(std::upper_bound(steps.begin(), steps.end(), double{v}) -
                              steps.begin());
}

float FromBits(uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

// Every 1021st float of [0, 1], the floats on both sides of each step, and the odd ones.
std::vector<float> Values() {
  std::vector<float> v;
  const uint32_t one = 0x3f800000u;
  for (uint32_t b = 0; b <= one + 16; b += 1021) v.push_back(FromBits(b));
  for (int k = 0; k < 255; ++k)
    for (const double step : {SrgbDecode((k + 0.5) / 255), (k + 0.5) / 255}) {
      float f = static_cast<float>(step);
      for (int i = 0; i < 3; ++i) f = std::nextafter(f, 0.0f);
      for (int i = 0; i < 7; ++i, f = std::nextafter(f, 1.0f)) v.push_back(f);
    }
  const float inf = std::numeric_limits<float>::infinity();
  for (const float f :
       {0.0f, -0.0f, -1.0f, 1.0f, std::nextafter(1.0f, 0.0f), 2.0f, inf, -inf,
        std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::denorm_min(), 0.5f})
    v.push_back(f);
  std::mt19937 rng(3);
  std::shuffle(v.begin(), v.end(), rng);  // the special values land at every lane
  return v;
}

class ByteEncodingTest : public hwy::TestWithParamTarget {};

TEST_P(ByteEncodingTest, DispatchesToTheTargetUnderTest) {
  EXPECT_STREQ(ByteEncodingTargetName(), hwy::TargetName(GetParam()));
}

TEST_P(ByteEncodingTest, EveryByteIsItsDefinition) {
  const std::vector<float> values = Values();
  for (const PixelEncoding enc : {PixelEncoding::kSrgb, PixelEncoding::kLinear}) {
    const bool srgb = enc == PixelEncoding::kSrgb;
    const ByteEncoder encoder(enc);
    // An odd count and an offset start: the vector loop's tail and unaligned loads.
    std::vector<uint8_t> got(values.size() - 1);
    encoder.Encode(values.data() + 1, got.size(), got.data());
    size_t wrong = 0;
    for (size_t i = 0; i < got.size(); ++i) {
      const uint8_t want = ExpectedByte(values[i + 1], srgb);
      wrong += got[i] != want || encoder(values[i + 1]) != want;
      if (got[i] != want && wrong < 5)
        ADD_FAILURE() << (srgb ? "sRGB" : "linear") << " value " << values[i + 1] << " byte "
                      << int(got[i]) << ", want " << int(want);
    }
    EXPECT_EQ(wrong, 0u);
  }
}

HWY_TARGET_INSTANTIATE_TEST_SUITE_P(ByteEncodingTest);

}  // namespace
}  // namespace csgrt
