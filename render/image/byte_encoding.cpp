// The SIMD loop is compiled once per Highway target (foreach_target re-includes this file).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/image/byte_encoding.cpp"
#include "render/image/byte_encoding.h"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#include <algorithm>
#include <cmath>

HWY_BEFORE_NAMESPACE();
namespace csgrt {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void EncodeBytes(const ByteEncoder& enc, const float* in, size_t n, uint8_t* out) {
  const hn::ScalableTag<float> d;
  const hn::RebindToSigned<decltype(d)> di;
  const hn::Rebind<uint8_t, decltype(d)> du8;
  const size_t lanes = hn::Lanes(d);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const auto buckets = hn::Set(d, static_cast<float>(ByteEncoder::kBuckets));
  const auto oneI = hn::Set(di, 1), top = hn::Set(di, 255), zeroI = hn::Zero(di);
  const float* steps = enc.steps();
  const int32_t* starts = enc.bucketStarts();
  const int scan = enc.scanSteps();
  size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    const auto v = hn::LoadU(d, in + i);
    const auto positive = hn::RebindMask(di, hn::Gt(v, zero));  // false for NaN
    const auto saturated = hn::RebindMask(di, hn::Ge(v, one));
    // Within [0, 1) the bucket and the scan; other lanes are replaced below.
    const auto inRange = hn::IfThenElse(hn::And(hn::Gt(v, zero), hn::Lt(v, one)), v, zero);
    auto k = hn::GatherIndex(di, starts, hn::ConvertTo(di, hn::Mul(inRange, buckets)));
    for (int s = 0; s < scan; ++s) {
      const auto step = hn::GatherIndex(d, steps, k);
      k = hn::Add(k, hn::IfThenElseZero(hn::RebindMask(di, hn::Le(step, inRange)), oneI));
    }
    k = hn::IfThenElse(saturated, top, hn::IfThenElse(positive, k, zeroI));
    hn::StoreU(hn::DemoteTo(du8, k), du8, out + i);
  }
  for (; i < n; ++i) out[i] = enc(in[i]);
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace csgrt
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace csgrt {

HWY_EXPORT(EncodeBytes);
HWY_EXPORT(TargetName);

namespace {

// The inverse of the sRGB transfer curve (encode: 12.92 v below 0.0031308, else
// 1.055 v^(1/2.4) - 0.055).
double SrgbDecode(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

// The smallest float at or above x.
float FloatAtOrAbove(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, 2.0f);
  return f;
}

}  // namespace

ByteEncoder::ByteEncoder(PixelEncoding enc) {
  const bool srgb = enc == PixelEncoding::kSrgb;
  // Linear: the byte is lround(255 v), the count of k with (k + 0.5) / 255 <= v (the float
  // nearest above each step is the same whether the step is rounded to a double first or not:
  // no float lies that close to a fraction of denominator 510).
  for (int k = 0; k < 255; ++k)
    steps_[k] = FloatAtOrAbove(srgb ? SrgbDecode((k + 0.5) / 255) : (k + 0.5) / 255);
  steps_[255] = 2;
  int k = 0;
  for (int b = 0; b < kBuckets; ++b) {
    const float start = static_cast<float>(b) / kBuckets;
    while (steps_[k] <= start) ++k;
    bucketStart_[b] = k;
  }
  for (int b = 0; b < kBuckets; ++b) {
    const int end = b + 1 < kBuckets ? bucketStart_[b + 1] : 255;
    scanSteps_ = std::max(scanSteps_, end - bucketStart_[b]);
  }
}

void ByteEncoder::Encode(const float* in, size_t n, uint8_t* out) const {
  HWY_DYNAMIC_DISPATCH(EncodeBytes)(*this, in, n, out);
}

const char* ByteEncodingTargetName() { return HWY_DYNAMIC_DISPATCH(TargetName)(); }

}  // namespace csgrt
#endif  // HWY_ONCE
