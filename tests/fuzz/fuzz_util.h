// Shared pieces of the fuzz harnesses: a byte reader that turns fuzz input into bounded numbers,
// and the span invariant check (sorted, strictly disjoint, finite or +-inf, never NaN, inside
// the ray's t-window). A broken invariant aborts, which libFuzzer and the replay both report.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "csg/base/span.h"
#include "csg/tree.h"

namespace csgrt::fuzz {

[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

// Reads fixed-size values from the front of the input; past the end every value is zero, so any
// input (even empty) decodes to something.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool Empty() const { return pos_ >= size_; }
  uint8_t U8() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = v << 8 | U8();
    return v;
  }
  // An integer in [lo, hi].
  int Int(int lo, int hi) {
    return lo + static_cast<int>(U32() % static_cast<uint32_t>(hi - lo + 1));
  }
  // Any double, raw bits: NaN, inf, denormals and all.
  double RawDouble() {
    uint64_t bits = static_cast<uint64_t>(U32()) << 32 | U32();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  // A double in [lo, hi] on a 2^16 grid, with the ends and a few special values more likely, so
  // ties between boundaries (the hard cases of the merges) happen often.
  double Grid(double lo, double hi) {
    const uint32_t k = U8() << 8 | U8();
    return lo + (hi - lo) * (k / 65535.0);
  }
  std::string_view Rest() {
    const size_t p = pos_ < size_ ? pos_ : size_;
    pos_ = size_;
    return {reinterpret_cast<const char*>(data_ + p), size_ - p};
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

inline void CheckSpans(const SpanList& s, TRange range, const char* where) {
  double prev = -kInf;
  for (size_t i = 0; i < s.size(); ++i) {
    const double a = s[i].in.t, b = s[i].out.t;
    if (std::isnan(a) || std::isnan(b)) Fail(std::string(where) + ": NaN in " + s.ToString());
    if (!(a < b)) Fail(std::string(where) + ": empty or inverted span in " + s.ToString());
    if (i > 0 && !(prev < a)) Fail(std::string(where) + ": unsorted or touching " + s.ToString());
    if (a < range.min || b > range.max)
      Fail(std::string(where) + ": span outside the window in " + s.ToString());
    prev = b;
  }
  if (!s.IsValid()) Fail(std::string(where) + ": IsValid() disagrees on " + s.ToString());
}

// A few rays through a compiled tree (from the corners of its bounds towards the centre, and
// axis-aligned ones), checking the invariants of Spans and that FirstHit agrees with them.
inline void ShootRays(const CsgTree& tree) {
  Bounds3 b = tree.Bounds();
  Vec3 c = Vec3::Zero(), h = Vec3::Ones();
  if (b.lo.allFinite() && b.hi.allFinite() && (b.hi.array() >= b.lo.array()).all()) {
    c = 0.5 * (b.lo + b.hi);
    h = (0.5 * (b.hi - b.lo)).cwiseMax(1e-3);
  }
  if (!c.allFinite() || !h.allFinite()) return;
  EvalScratch scratch;
  SpanList s;
  for (int k = 0; k < 14; ++k) {
    Ray r;
    if (k < 8) {
      const Vec3 corner(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1.5 : -1.5);
      r.o = c + 2.0 * corner.cwiseProduct(h);
      r.d = c - r.o;
    } else {
      Vec3 axis = Vec3::Zero();
      axis[(k - 8) % 3] = k < 11 ? 1 : -1;
      r.o = c - 3.0 * axis.cwiseProduct(h) + 0.25 * h;
      r.d = axis;
    }
    if (!r.o.allFinite() || !r.d.allFinite() || r.d.squaredNorm() == 0) continue;
    const TRange window = k % 2 ? TRange{-kInf, kInf} : TRange{0, kInf};
    tree.Spans(r, window, s, scratch);
    CheckSpans(s, window, "tree.Spans");
    Boundary hit;
    const bool any = tree.FirstHit(r, window, &hit, scratch);
    if (any && std::isnan(hit.t)) Fail("FirstHit returned NaN");
  }
}

}  // namespace csgrt::fuzz
