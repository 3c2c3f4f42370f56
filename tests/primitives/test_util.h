// Small helpers for the primitive tests.
#pragma once

#include <algorithm>
#include <cmath>

#include "csg/base/math.h"
#include "csg/base/span.h"
#include "primitives/primitive.h"

namespace csgrt::testing {

// The tolerance for an analytic endpoint t of ray r on a primitive of size `size`: 64 roundings
// of the magnitudes involved (the ray's origin, the hit point, the primitive), as a length,
// divided by |d| cos(angle to the surface normal) to turn a length across the surface into a t
// along the ray. Written once, for every primitive test.
inline double EndpointTol(const Ray& r, double t, double size, double cosine = 1) {
  const double scale = r.o.lpNorm<Eigen::Infinity>() + std::abs(t) * r.d.norm() + size;
  return 64 * kMachineEpsilon * scale / (r.d.norm() * cosine);
}

// The distance from x to the true surface of p, measured along the line through x in direction
// n both ways: the nearest span end of p's spans along that line (a span end is a surface
// point, so this bounds the distance from above). The line is tilted a little off n: a ray
// exactly along a cap's normal (horizontal up to 1e-17) meets a rotate_extrude edge case of the
// exact spans that the tessellation tests are not about.
inline double SurfaceDistanceAlong(const Primitive& p, const Vec3& x, const Vec3& n) {
  SpanList spans;
  p.Spans(Ray{x, n.normalized() + Vec3(1e-3, 2e-3, 3e-3)}, TRange{-kInf, kInf}, 1, spans);
  double best = kInf;
  for (const Span& s : spans) best = std::min({best, std::abs(s.in.t), std::abs(s.out.t)});
  return best;
}

}  // namespace csgrt::testing
