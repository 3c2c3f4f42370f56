// The laws of the span algebra on random lists (endpoints on a coarse grid, so ties are
// common): associativity, idempotence, A - B = A n not B, De Morgan, complement involution.
// Lists compare by their boundaries' t (the representation is canonical: sorted, fused, no
// zero-length spans, so equal sets give equal lists).
#include <gtest/gtest.h>

#include <random>

#include "csg/base/span.h"
#include "csg/span_checks.h"

namespace csgrt {
namespace {

// SameSet and the span laws (span_checks.h).
using namespace csgrt::testing;

SpanList RandomList(std::mt19937_64& rng, uint32_t leaf) {
  std::uniform_int_distribution<int> count(0, 5), step(1, 4), start(-8, 2);
  SpanList l;
  int t = start(rng);
  const int n = count(rng);
  for (int i = 0; i < n; ++i) {
    const int a = t, b = t + step(rng);
    l.Append(Boundary{double(a), leaf, 0}, Boundary{double(b), leaf, 0});
    t = b + step(rng) - 1;
  }
  return l;
}

TEST(SpanLaws, OnRandomLists) {
  const uint64_t seed = 0x1a3;
  std::mt19937_64 rng(seed);
  const TRange whole{-kInf, kInf};
  SpanList x, y, t1, t2, ca, cb;
  for (int it = 0; it < 20000; ++it) {
    const SpanList a = RandomList(rng, 1), b = RandomList(rng, 2), c = RandomList(rng, 3);
    const std::string where = "seed " + std::to_string(seed) + " iteration " + std::to_string(it);
    // Associativity of union and intersection.
    ASSERT_TRUE(UnionAssociates(a, b, c)) << where;
    ASSERT_TRUE(IntersectionAssociates(a, b, c)) << where;
    // Commutativity.
    ASSERT_TRUE(UnionCommutes(a, b)) << where;
    ASSERT_TRUE(IntersectionCommutes(a, b)) << where;
    // Idempotence.
    Union(a, a, x);
    ASSERT_TRUE(SameSet(x, a)) << "A u A; " << where;
    Intersection(a, a, x);
    ASSERT_TRUE(SameSet(x, a)) << "A n A; " << where;
    // A - B = A n not B, in a finite window and on the whole line.
    for (TRange range : {whole, TRange{-3, 5}})
      ASSERT_TRUE(DifferenceIsIntersectionWithComplement(a, b, range)) << where;
    // De Morgan, both forms, and the complement's involution.
    ASSERT_TRUE(DeMorganForUnion(a, b)) << where;
    Complement(a, whole, ca);
    Complement(b, whole, cb);
    Intersection(a, b, t1);
    Complement(t1, whole, x);
    Union(ca, cb, y);
    ASSERT_TRUE(SameSet(x, y)) << "not(A n B); " << where;
    Complement(ca, whole, x);
    ASSERT_TRUE(SameSet(x, a)) << "not not A; " << where;
    // Distributivity of intersection over union.
    Union(b, c, t1);
    Intersection(a, t1, x);
    Intersection(a, b, t1);
    Intersection(a, c, t2);
    Union(t1, t2, y);
    ASSERT_TRUE(SameSet(x, y)) << "A n (B u C); " << where;
  }
}

TEST(SpanLaws, NAryUnionEqualsPairwise) {
  std::mt19937_64 rng(0x1a4);
  std::vector<UnionEvent> events;
  SpanList all, acc, tmp;
  for (int it = 0; it < 5000; ++it) {
    std::vector<SpanList> lists;
    const int n = std::uniform_int_distribution<int>(1, 6)(rng);
    for (int i = 0; i < n; ++i) lists.push_back(RandomList(rng, i));
    std::vector<const SpanList*> ptrs;
    for (const SpanList& l : lists) ptrs.push_back(&l);
    UnionAll(ptrs.data(), ptrs.size(), all, events);
    acc.clear();
    for (const SpanList& l : lists) {
      Union(acc, l, tmp);
      std::swap(acc, tmp);
    }
    ASSERT_TRUE(all.IsValid());
    ASSERT_TRUE(SameSet(all, acc)) << "seed 0x1a4 iteration " << it;
  }
}

}  // namespace
}  // namespace csgrt
