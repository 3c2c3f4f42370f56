// The shared property check for solid primitives (sphere, box, cone, torus, half-space, mesh):
// thousands of seeded random rays, and for each one
//   - the spans are valid: sorted, strictly disjoint, no NaN (SpanList::IsValid);
//   - every span's midpoint is Contains(), every gap's midpoint is not (the gaps before the
//     first and after the last span within the ray's range too);
//   - random points along the ray agree with the spans;
//   - a surface end carries the leaf it was asked for, a non-surface end lies on the range's
//     end, and the normal there is finite, non-zero and faces the right way (against the ray
//     where it enters, along it where it leaves);
// and the same for the primitive as a transformed leaf of a CsgTree (non-uniform scale, shear,
// mirror), against the tree's own Contains and WorldNormal.
//
// No tolerance is used: random rays hit a boundary so closely that rounding decides a
// midpoint's side with a probability far below one in the number of rays. A failure prints the
// seed and the ray; re-run that seed to reproduce it.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "csg/tree.h"
#include "primitives/primitive.h"

namespace csgrt::testing {

inline std::string Describe(const Ray& r, TRange range) {
  std::ostringstream s;
  s.precision(17);
  s << "ray o=" << ToString(r.o) << " d=" << ToString(r.d) << " range [" << range.min << ", "
    << range.max << "]";
  return s.str();
}

// A random affine map with non-uniform scale, shear, a rotation, a translation and (when
// `mirror`) a negative determinant.
inline Transform RandomTransform(std::mt19937_64& rng, bool mirror) {
  std::uniform_real_distribution<double> u(-1, 1), mag(0.3, 3);
  Mat4 m = Mat4::Identity();
  Mat3 scale = Mat3::Identity();
  for (int i = 0; i < 3; ++i) scale(i, i) = mag(rng);
  if (mirror) scale(std::uniform_int_distribution<int>(0, 2)(rng), 0) *= -1;
  Mat3 shear = Mat3::Identity();
  shear(0, 1) = 0.5 * u(rng);
  shear(0, 2) = 0.5 * u(rng);
  shear(1, 2) = 0.5 * u(rng);
  const Vec3 axis(u(rng), u(rng), u(rng));
  const Mat3 rot =
      Eigen::AngleAxisd(kPi * u(rng), (axis + Vec3(0, 0, 1e-3)).normalized()).toRotationMatrix();
  m.topLeftCorner<3, 3>() = rot * shear * scale;
  m.topRightCorner<3, 1>() = Vec3(3 * u(rng), 3 * u(rng), 3 * u(rng));
  return Transform(m);
}

// A random ray around a finite region: mostly aimed at a point inside it (so most rays hit),
// some in random directions, some axis-aligned (zero direction components); origins inside or
// up to ten region-sizes away; direction lengths from 0.1 to 10 (t is in the ray's units).
inline Ray RandomRay(std::mt19937_64& rng, const Bounds3& region) {
  std::uniform_real_distribution<double> u01(0, 1), u(-1, 1);
  const Vec3 c = region.Center();
  const Vec3 half = 0.5 * region.Diagonal();
  const double size = half.norm();
  auto inRegion = [&] { return Vec3(c + half.cwiseProduct(Vec3(u(rng), u(rng), u(rng)))); };
  Ray r;
  const double far = u01(rng) < 0.5 ? 1.2 : 10;
  r.o = u01(rng) < 0.2 ? inRegion() : Vec3(c + far * size * Vec3(u(rng), u(rng), u(rng)));
  const double kind = u01(rng);
  if (kind < 0.7) {
    r.d = inRegion() - r.o;
    if (r.d.squaredNorm() == 0) r.d = Vec3(1, 0, 0);
  } else if (kind < 0.85) {
    r.d = Vec3(u(rng), u(rng), u(rng));
  } else {
    r.d = Vec3::Zero();
    const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
    r.d[axis] = u01(rng) < 0.5 ? -1 : 1;
    if (u01(rng) < 0.3) r.d[(axis + 1) % 3] = u(rng);  // one zero component only
    r.o = inRegion();
    r.o[axis] = c[axis] - r.d[axis] * far * size;
  }
  r.d = r.d.normalized() * std::exp(std::log(10.0) * u(rng));
  return r;
}

// Half [0, inf), a fifth the whole line, the rest a random finite window around the region.
inline TRange RandomRange(std::mt19937_64& rng, const Ray& r, const Bounds3& region) {
  std::uniform_real_distribution<double> u01(0, 1);
  const double kind = u01(rng);
  if (kind < 0.5) return TRange{0, kInf};
  if (kind < 0.7) return TRange{-kInf, kInf};
  double t0 = -1, t1 = 1;
  if (!region.IntersectP(r, TRange{-kInf, kInf}, &t0, &t1)) t0 = -1, t1 = 1;
  const double w = t1 - t0;
  double a = t0 + w * (1.4 * u01(rng) - 0.2), b = t0 + w * (1.4 * u01(rng) - 0.2);
  if (a > b) std::swap(a, b);
  return TRange{a, b};
}

// A finite t to sample an interval with: its midpoint, or a point beyond its finite end when
// the other end is infinite; NaN when both are infinite.
inline double SampleT(double a, double b) {
  if (std::isfinite(a) && std::isfinite(b)) return 0.5 * (a + b);
  if (std::isfinite(a)) return a + 1 + std::abs(a);
  if (std::isfinite(b)) return b - 1 - std::abs(b);
  return std::numeric_limits<double>::quiet_NaN();
}

// Checks one ray's spans against a membership oracle and a normal oracle. `leaf` is the leaf
// surface ends must carry, or kNoLeaf to accept any.
inline ::testing::AssertionResult CheckRaySpans(const SpanList& s, const Ray& r, TRange range,
                                                uint32_t leaf, const Bounds3& region,
                                                const std::function<bool(const Vec3&)>& contains,
                                                const std::function<Vec3(const Boundary&)>& normal,
                                                std::mt19937_64& rng) {
  auto fail = [&](const std::string& what) {
    return ::testing::AssertionFailure()
           << what << "; " << Describe(r, range) << " spans " << s.ToString();
  };
  if (!s.IsValid()) return fail("invalid span list");
  for (const Span& sp : s) {
    if (sp.in.t < range.min || sp.out.t > range.max) return fail("span outside the range");
    for (const Boundary* b : {&sp.in, &sp.out}) {
      const bool entering = b == &sp.in;
      if (!b->IsSurface()) {
        if (b->t != (entering ? range.min : range.max)) return fail("non-surface end inside");
        continue;
      }
      if (leaf != kNoLeaf && b->leaf != leaf) return fail("wrong leaf id");
      const Vec3 n = normal(*b);
      if (!n.allFinite() || n.squaredNorm() == 0) return fail("bad normal");
      const double dn = r.d.dot(n);
      if (entering ? dn > 0 : dn < 0)
        return fail(std::string("normal faces the wrong way at t=") + std::to_string(b->t));
    }
  }
  // Midpoints of spans inside, of gaps outside (including the range's ends).
  double prev = range.min;
  for (size_t i = 0; i <= s.size(); ++i) {
    const double gapEnd = i < s.size() ? s[i].in.t : range.max;
    const double g = SampleT(prev, gapEnd);
    if (prev < gapEnd && std::isfinite(g) && contains(r.At(g)))
      return fail("gap midpoint inside at t=" + std::to_string(g));
    if (i == s.size()) break;
    const double m = SampleT(s[i].in.t, s[i].out.t);
    if (std::isfinite(m) && !contains(r.At(m)))
      return fail("span midpoint outside at t=" + std::to_string(m));
    prev = s[i].out.t;
  }
  // Random points in the ray's window through the region.
  double t0, t1;
  if (region.IntersectP(r, range, &t0, &t1) && std::isfinite(t0) && std::isfinite(t1)) {
    std::uniform_real_distribution<double> ut(t0, t1);
    for (int k = 0; k < 8; ++k) {
      const double t = ut(rng);
      if (s.ContainsT(t) != contains(r.At(t)))
        return fail("membership disagrees at t=" + std::to_string(t));
    }
  }
  return ::testing::AssertionSuccess();
}

// A finite region to shoot rays at: the primitive's bounds, or `region` for an unbounded one.
inline Bounds3 RegionOf(const Primitive& p, const Bounds3* region) {
  if (region) return *region;
  return p.Bounds();
}

// The full property check: `rays` rays in object space, then as many through CsgTrees with one
// transformed leaf (a new random transform every 100 rays, every other one mirrored).
inline ::testing::AssertionResult CheckSolidPrimitive(const Primitive& prim, uint64_t seed,
                                                      int rays = 4000,
                                                      const Bounds3* region = nullptr) {
  std::mt19937_64 rng(seed);
  const Bounds3 box = RegionOf(prim, region);
  if (!box.IsFinite() || box.Empty())
    return ::testing::AssertionFailure() << "give a finite region for " << prim.ToString();
  const uint32_t leaf = 7;
  SpanList s;
  for (int i = 0; i < rays; ++i) {
    const Ray r = RandomRay(rng, box);
    const TRange range = RandomRange(rng, r, box);
    prim.Spans(r, range, leaf, s);
    auto res = CheckRaySpans(
        s, r, range, leaf, box, [&](const Vec3& p) { return prim.Contains(p); },
        [&](const Boundary& b) { return prim.Normal(r.At(b.t), b.face); }, rng);
    if (!res)
      return ::testing::AssertionFailure()
             << prim.ToString() << " seed " << seed << " ray " << i << ": " << res.message();
  }
  // The same through a CsgTree with one transformed leaf.
  std::shared_ptr<const Primitive> shared(&prim, [](const Primitive*) {});
  EvalScratch scratch;
  for (int i = 0; i < rays;) {
    const Transform xf = RandomTransform(rng, (i / 100) % 2 == 1);
    CsgTree tree(*Transformed(MakePrimitive(shared), xf));
    const Bounds3 worldBox = xf.Apply(box);
    for (int k = 0; k < 100 && i < rays; ++k, ++i) {
      const Ray r = RandomRay(rng, worldBox);
      const TRange range = RandomRange(rng, r, worldBox);
      tree.Spans(r, range, s, scratch);
      auto res = CheckRaySpans(
          s, r, range, 0, worldBox, [&](const Vec3& p) { return tree.Contains(p); },
          [&](const Boundary& b) { return tree.WorldNormal(r, b); }, rng);
      if (!res)
        return ::testing::AssertionFailure()
               << prim.ToString() << " seed " << seed << " transformed ray " << i << " det "
               << xf.Determinant() << ": " << res.message();
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace csgrt::testing
