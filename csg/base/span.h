// Spans: the inside-intervals of a solid along a ray, and their boolean algebra.
//
// A SpanList is sorted and strictly disjoint: in_0 < out_0 < in_1 < out_1 < ... (touching spans
// are fused, zero-length spans never exist). Each end carries the surface it lies on, so the
// normal and material are found later, for the visible hit only.
//
// The merges treat a list as the open set it bounds (regularized booleans): a point-sized overlap
// vanishes, [a,b] U [b,c] = [a,c]. The tie policy is written once, in span.cpp.
//
// Each end also carries a bound on the rounding error of its t (Boundary::err), so that two
// surfaces that coincide in exact arithmetic but were reached through different arithmetic
// (a cylinder stacked on a translated one) meet: a union fuses a gap, and an intersection or a
// difference drops a sliver, whose two ends lie on different leaves within the sum of their
// bounds. With every err 0 the merges are exactly those on the floats given.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "csg/base/math.h"

namespace csgrt {

// Sentinel leaf id for an end that is not a surface: a span clipped by the ray's t-window, or
// the open end of an unbounded solid.
inline constexpr uint32_t kNoLeaf = 0xffffffffu;

// One crossing of a solid's surface.
struct Boundary {
  double t = 0;
  uint32_t leaf = kNoLeaf;  // which leaf of the CSG tree (index into the tree's leaf table)
  uint32_t face = 0;        // which face of that leaf's primitive (primitive-defined)
  bool flipped = false;     // toggled by Difference for the subtracted solid's surfaces
  // A merge found another leaf's end at the same t (it took one, by its tie policy): for the
  // rounding rule below the end stands for both, so the merges stay commutative.
  bool coincident = false;
  // How far t may move when the ray moves: |t' - t| <= S (|do|_inf + |t| |dd|_inf) to first
  // order, S stored as the upper half of a float rounded up (SensitivityBits; 0: unknown).
  // The tree reads it to grow err by the rounding of the ray's transform.
  uint16_t sensitivity = 0;
  // Bound on |t - t*|, t* the exact crossing of the leaf's exact surface along the exact ray
  // (first order, pbrt-style gamma bounds; 0: no claim, the merges treat t as exact): set by
  // the primitive for the ray it is given, then grown by the tree by S times the error of that
  // ray (tree_evaluate.cpp). Both sit in padding: a Boundary costs no more memory.
  float err = 0;

  bool IsSurface() const { return leaf != kNoLeaf; }
};
static_assert(sizeof(Boundary) == 24, "err and sensitivity must stay in Boundary's padding");

// An error bound as a float, never below e: raised by 2^-22 before the conversion, whose
// rounding is at most 2^-24 relative (err is a bound: it must not shrink).
inline float ErrBound(double e) { return static_cast<float>(e * (1 + 0x1p-22)); }

// Folds end o, found at the same t as b, into b: the exact crossing is either one's, so b's
// bounds become the larger of the two.
inline void FoldTied(Boundary& b, const Boundary& o) {
  if (o.err > b.err) b.err = o.err;
  if (o.sensitivity > b.sensitivity) b.sensitivity = o.sensitivity;
  if (o.leaf != b.leaf || o.coincident) b.coincident = true;
}

// A sensitivity S >= 0 as the upper 16 bits of a float (bfloat16), never below S: raised by
// 2^-6 first, which covers the truncation to 7 mantissa bits (2^-7) and the float conversion
// (2^-24); and back.
inline uint16_t SensitivityBits(double s) {
  const float f = static_cast<float>(s * (1 + 0x1p-6));
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return static_cast<uint16_t>(bits >> 16);
}
inline double SensitivityValue(uint16_t b) {
  const uint32_t bits = static_cast<uint32_t>(b) << 16;
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

// Whether the gap or sliver between two ends a <= b is within their rounding: the ends lie on
// different leaves (one surface's own spans are its own answer) and b - a <= a.err + b.err.
// An end that stands for ends of several leaves at one t (coincident) counts as different.
inline bool WithinRounding(const Boundary& a, const Boundary& b) {
  return (a.leaf != b.leaf || a.coincident || b.coincident) && a.leaf != kNoLeaf &&
         b.leaf != kNoLeaf && b.t - a.t <= static_cast<double>(a.err) + static_cast<double>(b.err);
}

struct Span {
  Boundary in, out;  // in.t < out.t
};

// A list of spans with a small inline buffer: most rays cross a solid 0-4 times. A list that
// outgrows the buffer moves to the heap once and keeps that capacity, so scratch lists reused
// across rays stop allocating after warm-up.
class SpanList {
 public:
  static constexpr size_t kInline = 4;

  SpanList() = default;
  SpanList(const SpanList& o) { *this = o; }
  SpanList& operator=(const SpanList& o);
  SpanList(SpanList&& o) noexcept { *this = std::move(o); }
  SpanList& operator=(SpanList&& o) noexcept;

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return capacity_; }
  void clear() { size_ = 0; }
  void reserve(size_t n) {
    if (n > capacity_) Grow(n);
  }

  Span& operator[](size_t i) { return data()[i]; }
  const Span& operator[](size_t i) const { return data()[i]; }
  Span* begin() { return data(); }
  Span* end() { return data() + size_; }
  const Span* begin() const { return data(); }
  const Span* end() const { return data() + size_; }
  Span& front() { return data()[0]; }
  Span& back() { return data()[size_ - 1]; }
  const Span& front() const { return data()[0]; }
  const Span& back() const { return data()[size_ - 1]; }

  void push_back(const Span& s) {
    if (size_ == capacity_) Grow(capacity_ * 2);
    data()[size_++] = s;
  }
  // Appends [in, out], keeping the invariant: an empty or inverted span is dropped, and a span
  // that touches or overlaps the last one is fused with it. Spans must arrive in order of in.t.
  void Append(const Boundary& in, const Boundary& out);
  void Append(const Span& s) { Append(s.in, s.out); }

  // Boundary k of the list: span k/2's in (k even) or out (k odd).
  const Boundary& BoundaryAt(size_t k) const {
    const Span& s = data()[k >> 1];
    return (k & 1) ? s.out : s.in;
  }

  // True when p = o + t d is inside, with spans read as open intervals.
  bool ContainsT(double t) const;
  // Sorted, strictly disjoint, no NaN, in.t < out.t. For tests and debug checks.
  bool IsValid() const;
  // Keeps only the part inside range; clipped ends get leaf kNoLeaf.
  void Clip(TRange range);
  // Total length of the spans (may be inf).
  double Length() const;
  std::string ToString() const;

 private:
  Span* data() { return heap_ ? heap_.get() : inline_; }
  const Span* data() const { return heap_ ? heap_.get() : inline_; }
  void Grow(size_t n);

  Span inline_[kInline];
  std::unique_ptr<Span[]> heap_;
  size_t size_ = 0;
  size_t capacity_ = kInline;
};

// The three merges: one linear pass each, out must not alias a or b.
void Union(const SpanList& a, const SpanList& b, SpanList& out);
void Intersection(const SpanList& a, const SpanList& b, SpanList& out);
// a - b: b's boundaries that bound the result come back with `flipped` toggled.
void Difference(const SpanList& a, const SpanList& b, SpanList& out);

// n-ary union by one counting sweep over all boundaries (O(N log N) in the total boundary
// count, so a ray through 10^4 children is not quadratic). `scratch` holds the sorted events
// and is reused across calls.
struct UnionEvent {
  double t;
  uint32_t child;  // the list it came from; ties are resolved by the lowest child index
  bool entering;
  Boundary b;
};
void UnionAll(const SpanList* const* lists, size_t count, SpanList& out,
              std::vector<UnionEvent>& scratch);

// The complement of a within range; ends take the boundaries of a, flipped. Used by the laws
// tests (A - B = A n not B) and by callers who want the outside of a solid.
void Complement(const SpanList& a, TRange range, SpanList& out);

}  // namespace csgrt
