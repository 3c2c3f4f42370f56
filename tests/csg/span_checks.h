// Comparing span lists in the csg tests (span laws, seams, random trees), and the laws of the
// span algebra that the list tests check on their own kinds of random lists.
#pragma once

#include <gtest/gtest.h>

#include "csg/base/span.h"

namespace csgrt::testing {

// The same set: the same t at every boundary (the representation is canonical, so equal sets give
// equal lists). Leaves and faces may differ: A u B and B u A number their leaves differently.
inline ::testing::AssertionResult SameSet(const SpanList& a, const SpanList& b) {
  bool same = a.size() == b.size();
  for (size_t k = 0; same && k < 2 * a.size(); ++k) same = a.BoundaryAt(k).t == b.BoundaryAt(k).t;
  if (same) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a.ToString() << " vs " << b.ToString();
}

// Each law computes one set two ways; on failure the message names the law and both lists.
inline ::testing::AssertionResult Law(const char* name, const SpanList& x, const SpanList& y) {
  ::testing::AssertionResult same = SameSet(x, y);
  if (same) return same;
  return ::testing::AssertionFailure() << name << ": " << same.message();
}

using SpanMerge = void (*)(const SpanList&, const SpanList&, SpanList&);

// op(A, B) = op(B, A).
inline ::testing::AssertionResult Commutes(const char* law, SpanMerge op, const SpanList& a,
                                           const SpanList& b) {
  SpanList x, y;
  op(a, b, x);
  op(b, a, y);
  return Law(law, x, y);
}

// op(op(A, B), C) = op(A, op(B, C)).
inline ::testing::AssertionResult Associates(const char* law, SpanMerge op, const SpanList& a,
                                             const SpanList& b, const SpanList& c) {
  SpanList t1, t2, x, y;
  op(a, b, t1);
  op(t1, c, x);
  op(b, c, t2);
  op(a, t2, y);
  return Law(law, x, y);
}

inline ::testing::AssertionResult UnionCommutes(const SpanList& a, const SpanList& b) {
  return Commutes("A u B = B u A", Union, a, b);
}
inline ::testing::AssertionResult IntersectionCommutes(const SpanList& a, const SpanList& b) {
  return Commutes("A n B = B n A", Intersection, a, b);
}
inline ::testing::AssertionResult UnionAssociates(const SpanList& a, const SpanList& b,
                                                  const SpanList& c) {
  return Associates("(A u B) u C = A u (B u C)", Union, a, b, c);
}
inline ::testing::AssertionResult IntersectionAssociates(const SpanList& a, const SpanList& b,
                                                         const SpanList& c) {
  return Associates("(A n B) n C = A n (B n C)", Intersection, a, b, c);
}

// not(A u B) = not A n not B, on the whole line.
inline ::testing::AssertionResult DeMorganForUnion(const SpanList& a, const SpanList& b) {
  const TRange whole{-kInf, kInf};
  SpanList t, ca, cb, x, y;
  Union(a, b, t);
  Complement(t, whole, x);
  Complement(a, whole, ca);
  Complement(b, whole, cb);
  Intersection(ca, cb, y);
  return Law("not(A u B) = not A n not B", x, y);
}

// A - B = A n not B within range (A clipped to it; the whole line leaves A as it is).
inline ::testing::AssertionResult DifferenceIsIntersectionWithComplement(const SpanList& a,
                                                                         const SpanList& b,
                                                                         TRange range) {
  SpanList ac = a, cb, x, y;
  ac.Clip(range);
  Difference(ac, b, x);
  Complement(b, range, cb);
  Intersection(ac, cb, y);
  return Law("A - B = A n not B", x, y);
}

}  // namespace csgrt::testing
