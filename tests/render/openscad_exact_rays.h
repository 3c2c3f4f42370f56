// The exact mode's check that the 2-D tests share (openscad_2d_test.cpp, openscad_2d_ops_test.cpp):
// csgrt's spans of a .csg model against the crossings of a membership function written from the
// definitions (openscad_test_helpers.h's Crossings, without the span code).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "csg/tree.h"
#include "render/openscad_test_helpers.h"
#include "render/readers/scene_load.h"

namespace csgrt {

// Random rays through the box [lo, hi] (from a generator seeded with seed); every span end of
// csgrt's tree equals a crossing of `inside` within tolerance (on t along unit rays). Rays that
// graze a surface (a crossing pair within 1e-3 of the box's diagonal) are skipped; at least 80%
// of the rays must be compared, and a fifth of those must hit the solid.
inline void ExpectExactAlongRays(const std::string& csg, const Membership& inside, const Vec3& lo,
                                 const Vec3& hi, double tolerance, int rays, uint32_t seed) {
  SCOPED_TRACE(csg);
  const CsgTree tree = CompileSceneTree(Csg(csg));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 size = hi - lo;
  const double scale = size.norm();
  int compared = 0, nonEmpty = 0;
  EvalScratch scratch;
  for (int i = 0; i < rays; ++i) {
    const Vec3 target = lo + size.cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    Vec3 dir(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    if (dir.norm() < 0.1) continue;
    dir.normalize();
    const Ray r{target - scale * dir, dir};
    SpanList spans;
    tree.Spans(r, TRange{0, 2 * scale}, spans, scratch);
    const std::vector<double> want = Crossings(inside, r, 0, 2 * scale, 20000);
    bool grazing = false;
    for (size_t k = 1; k < want.size(); ++k) grazing |= want[k] - want[k - 1] < 1e-3 * scale;
    if (grazing) continue;
    ++compared;
    nonEmpty += !want.empty();
    ASSERT_EQ(spans.size() * 2, want.size())
        << "ray " << i << " " << ToString(r.o) << " " << ToString(r.d) << ": " << spans.ToString();
    for (size_t k = 0; k < want.size(); ++k)
      EXPECT_NEAR(spans.BoundaryAt(k).t, want[k], tolerance) << "ray " << i << " end " << k;
  }
  EXPECT_GT(compared, rays * 8 / 10);
  EXPECT_GT(nonEmpty, compared / 5) << "too few rays hit the solid to test it";
}

// Inside the polygon by the even-odd rule.
inline bool InPolygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

}  // namespace csgrt
