// Comparing span lists in the csg tests (span laws, seams, random trees).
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

}  // namespace csgrt::testing
