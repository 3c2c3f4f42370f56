// Seams: solids that share a face in exact arithmetic but reach it through different transforms
// (a cylinder stacked on a translated cylinder, a cone on a translated cone, a sphere minus the
// same sphere built another way), at scales 1e-6, 1 and 1e6 and 1e6 from the origin, on random
// oblique rays. The expected answers come without the span code: every solid here is convex, so
// a ray through a point well inside it has exactly one span; a ray through a point well inside
// a gap between two convex solids, crossing both, has exactly two; a ray through a point well
// inside a solid that the subtrahends cover has none. And each end's error bound holds against
// the crossing computed in long double from the exact model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>

#include "csg/span_checks.h"
#include "csg/tree.h"
#include "primitives/cone.h"
#include "primitives/sphere.h"

namespace csgrt {
namespace {

// SameSet and the span laws (span_checks.h).
using namespace csgrt::testing;

constexpr int kRays = 3000;

struct Config {
  double scale, offset;
  std::string Name() const {
    char b[64];
    std::snprintf(b, sizeof b, "scale %g offset %g", scale, offset);
    return b;
  }
};

// At scale 1e-6 and 1e6 from the origin the doubles are 1.2e-10 apart, so a gap of 1e-12 (1e-6
// of the model) does not exist there: that configuration is kept for the seams, not the gaps.
const Config kConfigs[] = {{1e-6, 0}, {1, 0}, {1e6, 0}, {1e-6, 1e6}, {1, 1e6}, {1e6, 1e6}};

const char* T(bool tilted) { return tilted ? " tilted" : ""; }

bool GapRepresentable(const Config& c) { return c.offset == 0 || c.scale >= 1; }

NodePtr P(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }

Vec3 RandomDirection(std::mt19937_64& rng, double minAbsZ) {
  std::normal_distribution<double> n;
  while (true) {
    Vec3 d(n(rng), n(rng), n(rng));
    d.normalize();
    if (std::abs(d.z()) >= minAbsZ) return d;
  }
}

// A point in the disc of radius `radius` around (x0, y0) at height z.
Vec3 RandomInDisc(std::mt19937_64& rng, double x0, double y0, double radius, double z) {
  std::uniform_real_distribution<double> u(-1, 1);
  while (true) {
    const double x = u(rng), y = u(rng);
    if (x * x + y * y <= 1) return Vec3(x0 + radius * x, y0 + radius * y, z);
  }
}

// The model: cylinder A from z = o to o + h built in place, cylinder B of the same radius built
// at the origin and translated to o + h + gap: A and B share the face z = o + h when gap = 0.
// With tilt, both are then rotated about the base (37 degrees about (1, 2, 3)): A by the
// rotation alone, B by the rotation times its translation, so no two of their floats agree.
struct Stack {
  Vec3 base;
  double r, h;
  Transform tilt;
  NodePtr A() const {
    return Transformed(P(std::make_shared<Cone>(base, base + Vec3(0, 0, h), r, r)), tilt);
  }
  NodePtr B(double gap) const {
    return Transformed(P(std::make_shared<Cone>(Vec3::Zero(), Vec3(0, 0, h), r, r)),
                       tilt * Transform::Translate(base + Vec3(0, 0, h + gap)));
  }
  // A point given in the untilted model, where it is.
  Vec3 At(const Vec3& p) const { return tilt.Point(p); }
};

Stack MakeStack(const Config& c, bool tilted) {
  const Vec3 base(c.offset + 0.3 * c.scale, c.offset - 0.2 * c.scale, c.offset + 0.1 * c.scale);
  const Transform tilt = tilted
                             ? Transform::Translate(base) * Transform::Rotate(Vec3(1, 2, 3), 37) *
                                   Transform::Translate(-base)
                             : Transform();
  return Stack{base, c.scale, c.scale, tilt};
}

// Of kRays rays that makeRay draws from a generator seeded with seed (a ray it leaves out is
// not shot), how many do not have `expected` spans through tree, and the first wrong list.
struct Miscount {
  int wrong = 0;
  std::string first;
};
template <class RayFn>
Miscount CountWrongSpans(const CsgTree& tree, size_t expected, uint64_t seed, RayFn makeRay) {
  std::mt19937_64 rng(seed);
  EvalScratch s;
  SpanList out;
  Miscount m;
  for (int i = 0; i < kRays; ++i) {
    const std::optional<Ray> ray = makeRay(rng);
    if (!ray) continue;
    tree.Spans(*ray, TRange{-kInf, kInf}, out, s);
    if (out.size() != expected) {
      if (!m.wrong) m.first = out.ToString();
      ++m.wrong;
    }
  }
  return m;
}

TEST(Seams, StackedCylindersUnionIsOneSpan) {
  for (const Config& c : kConfigs)
    for (bool tilted : {false, true}) {
      const Stack st = MakeStack(c, tilted);
      const CsgTree tree(*MakeUnion(Nodes(st.A(), st.B(0))));
      const Miscount m = CountWrongSpans(tree, 1, 41, [&](std::mt19937_64& rng) {
        // Through the shared face (well inside the disc), obliquely: the seam's worst case.
        const Vec3 p = RandomInDisc(rng, st.base.x(), st.base.y(), 0.9 * st.r, st.base.z() + st.h);
        return Ray{st.At(p), st.tilt.Vector(RandomDirection(rng, 0.05))};
      });
      EXPECT_EQ(m.wrong, 0) << c.Name() << T(tilted) << ": " << m.first;
    }
}

TEST(Seams, StackedConesUnionIsOneSpan) {
  // A frustum (R to R/2 over h) under a cone (R/2 to 0 over 0.8 h) built at the origin and
  // translated: steeper above, so their union is convex.
  for (const Config& c : kConfigs)
    for (bool tilted : {false, true}) {
      const Stack st = MakeStack(c, tilted);
      const double R = st.r;
      auto a = Transformed(P(std::make_shared<Cone>(st.base, st.base + Vec3(0, 0, st.h), R, R / 2)),
                           st.tilt);
      auto b =
          Transformed(P(std::make_shared<Cone>(Vec3::Zero(), Vec3(0, 0, 0.8 * st.h), R / 2, 0)),
                      st.tilt * Transform::Translate(st.base + Vec3(0, 0, st.h)));
      const CsgTree tree(*MakeUnion(Nodes(std::move(a), std::move(b))));
      const Miscount m = CountWrongSpans(tree, 1, 42, [&](std::mt19937_64& rng) {
        const Vec3 p = RandomInDisc(rng, st.base.x(), st.base.y(), 0.45 * R, st.base.z() + st.h);
        return Ray{st.At(p), st.tilt.Vector(RandomDirection(rng, 0.05))};
      });
      EXPECT_EQ(m.wrong, 0) << c.Name() << T(tilted) << ": " << m.first;
    }
}

TEST(Seams, TallCylinderMinusStackedCylindersIsEmpty) {
  // T (one primitive, z from o to o + 2h) minus A and B, wider, stacked: exactly empty. A gap
  // between A's top and B's bottom would leave a sliver of T: a speckle.
  for (const Config& c : kConfigs)
    for (bool tilted : {false, true}) {
      const Stack st = MakeStack(c, tilted);
      const Stack wide{st.base, 1.5 * st.r, st.h, st.tilt};
      auto t = Transformed(
          P(std::make_shared<Cone>(st.base, st.base + Vec3(0, 0, 2 * st.h), st.r, st.r)), st.tilt);
      const CsgTree tree(*MakeDifference(Nodes(std::move(t), wide.A(), wide.B(0))));
      const Miscount m = CountWrongSpans(tree, 0, 43, [&](std::mt19937_64& rng) {
        const Vec3 p = RandomInDisc(rng, st.base.x(), st.base.y(), 0.9 * st.r, st.base.z() + st.h);
        return Ray{st.At(p), st.tilt.Vector(RandomDirection(rng, 0.05))};
      });
      EXPECT_EQ(m.wrong, 0) << c.Name() << T(tilted) << ": " << m.first;
    }
}

TEST(Seams, RealGapOfOneMillionthStaysAGap) {
  // B lifted by 1e-6 of the model: a ray through a point in the gap (well inside the discs,
  // |d_z| >= 0.1 so it reaches both faces within 1e-5 of the model sideways) crosses A and B
  // and nothing between: the union has two spans, and T minus A and B keeps the gap's sliver.
  for (const Config& c : kConfigs)
    for (bool tilted : {false, true}) {
      if (!GapRepresentable(c)) continue;
      const Stack st = MakeStack(c, tilted);
      const double gap = 1e-6 * c.scale;
      const CsgTree uni(*MakeUnion(Nodes(st.A(), st.B(gap))));
      const Stack wide{st.base, 1.5 * st.r, st.h, st.tilt};
      auto t = Transformed(
          P(std::make_shared<Cone>(st.base, st.base + Vec3(0, 0, 2 * st.h), st.r, st.r)), st.tilt);
      const CsgTree diff(*MakeDifference(Nodes(std::move(t), wide.A(), wide.B(gap))));
      // Both trees on the same rays (the same seed).
      const auto throughTheGap = [&](std::mt19937_64& rng) {
        const Vec3 p =
            RandomInDisc(rng, st.base.x(), st.base.y(), 0.9 * st.r, st.base.z() + st.h + gap / 2);
        return Ray{st.At(p), st.tilt.Vector(RandomDirection(rng, 0.1))};
      };
      const Miscount u = CountWrongSpans(uni, 2, 44, throughTheGap);
      const Miscount d = CountWrongSpans(diff, 1, 44, throughTheGap);
      EXPECT_EQ(u.wrong, 0) << c.Name() << T(tilted) << ": " << u.first;
      EXPECT_EQ(d.wrong, 0) << c.Name() << T(tilted);
    }
}

TEST(Seams, SphereMinusSameSphereBuiltDifferentlyIsEmpty) {
  for (const Config& c : kConfigs) {
    const Vec3 centre = Vec3::Constant(c.offset) + c.scale * Vec3(0.1, 0.2, 0.3);
    const double R = 3 * c.scale;
    auto a = P(std::make_shared<Sphere>(centre, R));
    auto b = Transformed(P(std::make_shared<Sphere>(Vec3::Zero(), 1)),
                         Transform::Translate(centre) * Transform::Scale(Vec3::Constant(R)));
    const CsgTree tree(*MakeDifference(Nodes(std::move(a), std::move(b))));
    std::uniform_real_distribution<double> u(-0.95, 0.95);
    const Miscount m =
        CountWrongSpans(tree, 0, 45, [&](std::mt19937_64& rng) -> std::optional<Ray> {
          Vec3 q(u(rng), u(rng), u(rng));
          if (q.norm() > 0.95) return std::nullopt;
          return Ray{centre + R * q, RandomDirection(rng, 0)};
        });
    EXPECT_EQ(m.wrong, 0) << c.Name() << ": " << m.first;
  }
}

// Each leaf alone, through the transforms above: the seam face's crossing and the sphere's
// crossings are within their error bounds of the exact model's, computed in long double.
TEST(Seams, ErrorBoundsHoldAgainstLongDouble) {
  for (const Config& c : kConfigs)
    for (bool tilted : {false, true}) {
      if (tilted) continue;  // the exact tilted faces are not computed here
      const Stack st = MakeStack(c, tilted);
      const CsgTree a(*st.A()), b(*st.B(0));
      const Vec3 centre = Vec3::Constant(c.offset) + c.scale * Vec3(0.1, 0.2, 0.3);
      const double R = 3 * c.scale;
      const CsgTree sa(*P(std::make_shared<Sphere>(centre, R)));
      const CsgTree sb(
          *Transformed(P(std::make_shared<Sphere>(Vec3::Zero(), 1)),
                       Transform::Translate(centre) * Transform::Scale(Vec3::Constant(R))));
      std::mt19937_64 rng(46);
      EvalScratch s;
      SpanList out;
      int violations = 0, checked = 0;
      std::string first;
      auto check = [&](double t, float err, long double exact, const char* what) {
        ++checked;
        if (std::abs(static_cast<long double>(t) - exact) > err) {
          if (!violations)
            first = std::string(what) + " t " + std::to_string(double(t)) + " err " +
                    std::to_string(err) + " off by " + std::to_string(double(t - exact));
          ++violations;
        }
      };
      for (int i = 0; i < kRays; ++i) {
        const Vec3 p = RandomInDisc(rng, st.base.x(), st.base.y(), 0.9 * st.r, st.base.z() + st.h);
        const Vec3 d = RandomDirection(rng, 0.05);
        const Ray ray{p - 3 * st.h * d, d};
        const long double zs = st.base.z() + st.h;  // the face both were built on: see below
        const long double tSeam = (zs - ray.o.z()) / static_cast<long double>(ray.d.z());
        for (const CsgTree* tr : {&a, &b}) {
          tr->Spans(ray, TRange{-kInf, kInf}, out, s);
          if (out.size() != 1) continue;
          const Boundary& e = ray.d.z() > 0 ? (tr == &a ? out[0].out : out[0].in)
                                            : (tr == &a ? out[0].in : out[0].out);
          if (e.face == Cone::kSide) continue;
          check(e.t, e.err, tSeam, tr == &a ? "cylinder A top" : "cylinder B bottom");
        }
        // The sphere |o + t d - c| = R in long double.
        const Ray sr{centre + R * RandomDirection(rng, 0) * 0.9 - 4 * R * d, d};
        using LVec = Eigen::Matrix<long double, 3, 1>;
        const LVec f = sr.o.cast<long double>() - centre.cast<long double>();
        const LVec dl = sr.d.cast<long double>();
        const long double qa = dl.squaredNorm(), qb = f.dot(dl),
                          qc = f.squaredNorm() - static_cast<long double>(R) * R;
        const long double disc = qb * qb - qa * qc;
        if (!(disc > 0)) continue;
        const long double t0 = (-qb - std::sqrt(disc)) / qa, t1 = (-qb + std::sqrt(disc)) / qa;
        for (const CsgTree* tr : {&sa, &sb}) {
          tr->Spans(sr, TRange{-kInf, kInf}, out, s);
          if (out.size() != 1) continue;
          check(out[0].in.t, out[0].in.err, t0, "sphere in");
          check(out[0].out.t, out[0].out.err, t1, "sphere out");
        }
      }
      // (zs: A's top end and B's translation are both the double base.z + h; A's cap sits at
      // p0 + |p1 - p0|, within an ulp of it, which the bounds' |p0| terms cover. The quotient's
      // own rounding in long double is 2^-64 relative, far below the bounds.)
      EXPECT_GT(checked, kRays);
      EXPECT_EQ(violations, 0) << c.Name() << T(tilted) << ": " << first;
    }
}

// The merges' laws with the rounding rule, on random lists whose ends sit on a coarse grid
// jittered by less than their error bounds (seams and slivers everywhere, ties common), over
// several leaves. Lists compare by their boundaries' t.
SpanList JitteredList(std::mt19937_64& rng, uint32_t firstLeaf) {
  // Two leaves per list (a leaf belongs to one operand, as in a tree).
  std::uniform_int_distribution<uint32_t> leaf(firstLeaf, firstLeaf + 1);
  std::uniform_int_distribution<int> count(0, 4), step(1, 3), start(-6, 2), jit(-2, 2);
  std::bernoulli_distribution exact(0.2);
  SpanList l;
  int t = start(rng);
  const int n = count(rng);
  auto end = [&](int g) {
    const bool e = exact(rng);
    return Boundary{g + (e ? 0 : 1e-9 * jit(rng)),
                    static_cast<uint32_t>(leaf(rng)),
                    0,
                    false,
                    false,
                    0,
                    e ? 0.0f : 2.5e-9f};
  };
  for (int i = 0; i < n; ++i) {
    const int a = t, b = t + step(rng);
    l.Append(end(a), end(b));
    t = b + step(rng);
  }
  return l;
}

TEST(Seams, MergeLawsWithErrorBounds) {
  std::mt19937_64 rng(47);
  const TRange whole{-kInf, kInf};
  SpanList x, y, t1, t2;
  int fused = 0, assocUnion = 0, assocInter = 0, nary = 0;
  const int n = 20000;
  for (int it = 0; it < n; ++it) {
    const SpanList a = JitteredList(rng, 1), b = JitteredList(rng, 3), c = JitteredList(rng, 5);
    const std::string where = "iteration " + std::to_string(it);
    ASSERT_TRUE(UnionCommutes(a, b)) << where;
    ASSERT_TRUE(IntersectionCommutes(a, b)) << where;
    if (!UnionAssociates(a, b, c)) ++assocUnion;
    if (!IntersectionAssociates(a, b, c)) ++assocInter;
    // De Morgan and A - B = A n not B hold exactly: complement turns gaps into spans.
    ASSERT_TRUE(DeMorganForUnion(a, b)) << where;
    ASSERT_TRUE(DifferenceIsIntersectionWithComplement(a, b, whole)) << where;
    // The n-ary union agrees with the pairwise one.
    const SpanList* lists[] = {&a, &b, &c};
    std::vector<UnionEvent> events;
    UnionAll(lists, 3, x, events);
    Union(a, b, t1);
    Union(t1, c, y);
    if (!SameSet(x, y)) ++nary;
    Union(a, b, t1);
    size_t exactCount = 0;  // the union without the rule: fewer spans means a seam was fused
    {
      SpanList ae = a, be = b;
      for (SpanList* l : {&ae, &be})
        for (Span& sp : *l) sp.in.err = sp.out.err = 0;
      Union(ae, be, t2);
      exactCount = t2.size();
    }
    if (t1.size() < exactCount) ++fused;
  }
  EXPECT_GT(fused, n / 20);  // the lists do exercise the rule
  // Associativity (and the n-ary union against the pairwise one) can fail only where a span
  // narrower than the bounds lies inside a seam (span.cpp); report how often that happens on
  // these adversarial lists.
  std::printf(
      "seams fused in %d of %d unions; differs: (AuB)uC vs Au(BuC) %d, (AnB)nC vs An(BnC) %d, "
      "UnionAll vs pairwise %d\n",
      fused, n, assocUnion, assocInter, nary);
  EXPECT_LE(nary, n / 100);
  EXPECT_LE(assocUnion, n / 100);
  EXPECT_LE(assocInter, n / 100);
}

}  // namespace
}  // namespace csgrt
