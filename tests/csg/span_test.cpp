// Span algebra: seeded property tests against a point-membership oracle, and the laws.
#include <gtest/gtest.h>

#include <random>

#include "csg/base/span.h"

namespace csgrt {
namespace {

// A random valid list: sorted, strictly disjoint, with endpoints on a coarse grid so that equal
// endpoints (the ties) are common.
SpanList RandomList(std::mt19937_64& rng, uint32_t leaf) {
  std::uniform_int_distribution<int> count(0, 5), step(1, 4);
  SpanList l;
  int t = std::uniform_int_distribution<int>(-6, 2)(rng);
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    const int a = t, b = t + step(rng);
    l.Append(Boundary{double(a), leaf, uint32_t(i)}, Boundary{double(b), leaf, uint32_t(i)});
    t = b + step(rng) - 1;  // a gap of zero makes touching spans, which Append fuses
  }
  return l;
}

// Membership of the open set at t (grid points are measure-zero: test between them).
bool In(const SpanList& l, double t) { return l.ContainsT(t); }

struct Seeded : ::testing::Test {
  uint64_t seed = 0x5eed0001;
  std::mt19937_64 rng{seed};
};

TEST_F(Seeded, MergesMatchPointMembership) {
  for (int iter = 0; iter < 20000; ++iter) {
    const SpanList a = RandomList(rng, 1), b = RandomList(rng, 2);
    SpanList u, i, d;
    Union(a, b, u);
    Intersection(a, b, i);
    Difference(a, b, d);
    ASSERT_TRUE(u.IsValid() && i.IsValid() && d.IsValid())
        << "seed " << seed << " iter " << iter << " a=" << a.ToString() << " b=" << b.ToString();
    for (double t = -8.25; t < 40; t += 0.5) {
      ASSERT_EQ(In(u, t), In(a, t) || In(b, t))
          << "seed " << seed << " iter " << iter << " t=" << t;
      ASSERT_EQ(In(i, t), In(a, t) && In(b, t))
          << "seed " << seed << " iter " << iter << " t=" << t;
      ASSERT_EQ(In(d, t), In(a, t) && !In(b, t))
          << "seed " << seed << " iter " << iter << " t=" << t;
    }
  }
}

TEST(SpanList, TouchingSpansFuseAndZeroLengthVanishes) {
  SpanList a, b, u, i;
  a.Append(Boundary{0, 1, 0}, Boundary{1, 1, 0});
  b.Append(Boundary{1, 2, 0}, Boundary{2, 2, 0});
  Union(a, b, u);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].in.t, 0);
  EXPECT_EQ(u[0].out.t, 2);
  Intersection(a, b, i);
  EXPECT_TRUE(i.empty());
}

TEST(SpanList, DifferenceFlipsSubtrahendSurfaces) {
  SpanList a, b, d;
  a.Append(Boundary{0, 1, 0}, Boundary{4, 1, 0});
  b.Append(Boundary{1, 2, 0}, Boundary{2, 2, 0});
  Difference(a, b, d);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].out.leaf, 2u);
  EXPECT_TRUE(d[0].out.flipped);
  EXPECT_EQ(d[1].in.leaf, 2u);
  EXPECT_TRUE(d[1].in.flipped);
  EXPECT_FALSE(d[1].out.flipped);
}

TEST(SpanList, ADifferenceOfItselfIsEmpty) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 1000; ++k) {
    const SpanList a = RandomList(rng, 1);
    SpanList d;
    Difference(a, a, d);
    EXPECT_TRUE(d.empty());
  }
}

TEST(SpanList, StaysInlineForFewSpans) {
  SpanList l;
  for (int i = 0; i < 4; ++i) l.Append(Boundary{2.0 * i}, Boundary{2.0 * i + 1});
  EXPECT_EQ(l.capacity(), SpanList::kInline);
  l.Append(Boundary{10}, Boundary{11});
  EXPECT_GT(l.capacity(), SpanList::kInline);
  EXPECT_EQ(l.size(), 5u);
}

}  // namespace
}  // namespace csgrt
