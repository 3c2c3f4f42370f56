// Linear pixel values to 8-bit codes, sRGB or linear: exactly the bytes of rounding the encoded
// value times 255, for a whole image at once in SIMD (Google Highway, dispatched at run time).
#pragma once

#include <cstddef>
#include <cstdint>

#include "render/image/image_io.h"

namespace csgrt {

// The byte of a value v is the number of steps at or below it: the values where the rounded
// byte goes up (the inverse curve at (k + 0.5) / 255), held as the smallest float at or above
// each (for a float v, step <= v holds exactly when that float <= v). A table over [0, 1) in
// kBuckets equal buckets gives the count at each bucket's start; at most scanSteps() steps lie
// inside a bucket, so that many compares finish it.
class ByteEncoder {
 public:
  static constexpr int kBuckets = 4096;

  explicit ByteEncoder(PixelEncoding enc);
  uint8_t operator()(float v) const {
    if (!(v > 0)) return 0;  // also NaN
    if (v >= 1) return 255;
    int k = bucketStart_[static_cast<int>(v * kBuckets)];
    while (steps_[k] <= v) ++k;
    return static_cast<uint8_t>(k);
  }
  // out[i] = (*this)(in[i]) for i < n.
  void Encode(const float* in, size_t n, uint8_t* out) const;

  const float* steps() const { return steps_; }
  const int32_t* bucketStarts() const { return bucketStart_; }
  int scanSteps() const { return scanSteps_; }

 private:
  float steps_[256] = {};  // steps_[255]: a sentinel above every v < 1
  int32_t bucketStart_[kBuckets] = {};
  int scanSteps_ = 0;
};

// The Highway target the encoder dispatches to (for the tests).
const char* ByteEncodingTargetName();

}  // namespace csgrt
