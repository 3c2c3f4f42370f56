// Small helpers for the primitive tests.
#pragma once

#include <cmath>

#include "csg/base/math.h"

namespace csgrt::testing {

// The tolerance for an analytic endpoint t of ray r on a primitive of size `size`: 64 roundings
// of the magnitudes involved (the ray's origin, the hit point, the primitive), as a length,
// divided by |d| cos(angle to the surface normal) to turn a length across the surface into a t
// along the ray. Written once, for every primitive test.
inline double EndpointTol(const Ray& r, double t, double size, double cosine = 1) {
  const double scale = r.o.lpNorm<Eigen::Infinity>() + std::abs(t) * r.d.norm() + size;
  return 64 * kMachineEpsilon * scale / (r.d.norm() * cosine);
}

}  // namespace csgrt::testing
