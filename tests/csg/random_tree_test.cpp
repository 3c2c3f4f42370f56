// Random CSG trees (union / intersection / difference, random transforms with non-uniform
// scale, shear and mirror, every solid primitive): the tree's spans against its own Contains
// along random rays, and the laws on trees (A u B = B u A, A - A = empty, De Morgan through
// Complement, the tree's merges equal to the list merges of its operands).
#include <gtest/gtest.h>

#include <random>

#include "csg/span_checks.h"
#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/property_check.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"

namespace csgrt {
namespace {

using testing::SameSet;

// A random solid leaf with parameters in about [-1.5, 1.5]^3.
NodePtr RandomLeaf(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1), size(0.2, 1.2);
  auto point = [&] { return Vec3(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)); };
  std::shared_ptr<const Primitive> p;
  switch (std::uniform_int_distribution<int>(0, 9)(rng)) {
    case 0:
    case 1:
      p = std::make_shared<Sphere>(point(), size(rng));
      break;
    case 2:
    case 3: {
      const Vec3 c = point(), h(size(rng), size(rng), size(rng));
      p = std::make_shared<Box>(c - h, c + h);
      break;
    }
    case 4:
      p = std::make_shared<Cylinder>(point(), point(), 0.5 * size(rng));
      break;
    case 5:
    case 6:
      p = std::make_shared<Cone>(point(), point(), u(rng) < 0 ? 0 : size(rng), size(rng));
      break;
    case 7:
    case 8: {
      const double major = size(rng);
      p = std::make_shared<Torus>(point(), Vec3(u(rng), u(rng), u(rng) + 1e-3), major,
                                  major * (0.1 + 0.8 * (u(rng) + 1) / 2));
      break;
    }
    default:
      p = std::make_shared<HalfSpace>(Vec3(u(rng), u(rng), u(rng) + 1e-3), 0.5 * u(rng));
      break;
  }
  NodePtr n = MakePrimitive(p);
  if (u(rng) < 0) n = Transformed(std::move(n), testing::RandomTransform(rng, u(rng) < 0));
  return n;
}

NodePtr RandomTree(std::mt19937_64& rng, int depth) {
  std::uniform_real_distribution<double> u01(0, 1);
  if (depth == 0 || u01(rng) < 0.25) return RandomLeaf(rng);
  const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
  const int count = std::uniform_int_distribution<int>(2, kind == 0 ? 5 : 3)(rng);
  std::vector<NodePtr> children;
  for (int i = 0; i < count; ++i) children.push_back(RandomTree(rng, depth - 1));
  NodePtr n = kind == 0   ? MakeUnion(std::move(children))
              : kind == 1 ? MakeIntersection(std::move(children))
                          : MakeDifference(std::move(children));
  if (u01(rng) < 0.3) n = Transformed(std::move(n), testing::RandomTransform(rng, u01(rng) < 0.5));
  return n;
}

const Bounds3 kRegion(Vec3(-4, -4, -4), Vec3(4, 4, 4));

TEST(RandomTrees, SpansAgreeWithContains) {
  const uint64_t seed = 0x7ee5;
  std::mt19937_64 rng(seed);
  EvalScratch scratch;
  SpanList s;
  size_t spans = 0;
  for (int t = 0; t < 1000; ++t) {
    const NodePtr root = RandomTree(rng, 3);
    const CsgTree tree(*root);
    for (int i = 0; i < 100; ++i) {
      const Ray r = testing::RandomRay(rng, kRegion);
      const TRange range = testing::RandomRange(rng, r, kRegion);
      tree.Spans(r, range, s, scratch);
      spans += s.size();
      auto res = testing::CheckRaySpans(
          s, r, range, kNoLeaf, kRegion, [&](const Vec3& p) { return tree.Contains(p); },
          [&](const Boundary& b) { return tree.WorldNormal(r, b); }, rng);
      ASSERT_TRUE(res) << "seed " << seed << " tree " << t << " ray " << i << " "
                       << tree.ToString();
    }
  }
  EXPECT_GT(spans, 15000u);  // the trees are not mostly empty (about 0.25 spans per ray)
}

TEST(RandomTrees, Laws) {
  const uint64_t seed = 0x1a55;
  std::mt19937_64 rng(seed);
  EvalScratch scratch;
  SpanList sa, sb, x, y, ca, cb, tmp;
  int nonEmpty = 0;
  for (int t = 0; t < 200; ++t) {
    const NodePtr a = RandomTree(rng, 2), b = RandomTree(rng, 2);
    const CsgTree ta(*a), tb(*b);
    const CsgTree ab(*MakeUnion(Nodes(a->Clone(), b->Clone())));
    const CsgTree ba(*MakeUnion(Nodes(b->Clone(), a->Clone())));
    const CsgTree aMinusA(*MakeDifference(Nodes(a->Clone(), a->Clone())));
    const CsgTree aMinusB(*MakeDifference(Nodes(a->Clone(), b->Clone())));
    const CsgTree aAndB(*MakeIntersection(Nodes(a->Clone(), b->Clone())));
    for (int i = 0; i < 50; ++i) {
      const Ray r = testing::RandomRay(rng, kRegion);
      const TRange range = testing::RandomRange(rng, r, kRegion);
      const auto where = [&] {
        return "seed " + std::to_string(seed) + " tree " + std::to_string(t) + " ray " +
               std::to_string(i) + " " + testing::Describe(r, range);
      };
      ta.Spans(r, range, sa, scratch);
      tb.Spans(r, range, sb, scratch);
      nonEmpty += !sa.empty();
      // Commutativity.
      ab.Spans(r, range, x, scratch);
      ba.Spans(r, range, y, scratch);
      ASSERT_TRUE(SameSet(x, y)) << "A u B != B u A; " << where();
      // The tree's union equals the list union of its operands.
      Union(sa, sb, y);
      ASSERT_TRUE(SameSet(x, y)) << "tree(A u B) != A u B; " << where();
      // A - A is empty.
      aMinusA.Spans(r, range, x, scratch);
      ASSERT_TRUE(x.empty()) << "A - A = " << x.ToString() << "; " << where();
      // De Morgan: A u B = not(not A n not B).
      Complement(sa, range, ca);
      Complement(sb, range, cb);
      Intersection(ca, cb, tmp);
      Complement(tmp, range, x);
      ASSERT_TRUE(SameSet(x, y)) << "De Morgan; " << where();
      // A - B = A n not B, through the tree.
      aMinusB.Spans(r, range, x, scratch);
      Intersection(sa, cb, y);
      ASSERT_TRUE(SameSet(x, y)) << "tree(A - B) != A n not B; " << where();
      aAndB.Spans(r, range, x, scratch);
      Intersection(sa, sb, y);
      ASSERT_TRUE(SameSet(x, y)) << "tree(A n B) != A n B; " << where();
    }
  }
  EXPECT_GT(nonEmpty, 1000);
}

}  // namespace
}  // namespace csgrt
