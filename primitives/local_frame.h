// A rotation taking a unit axis to +z, shared by the primitives that work in a local frame
// (cone, torus). Rows of the matrix are the local x, y, z axes in object space.
#pragma once

#include "csg/base/math.h"

namespace csgrt {

// Rows (u, v, w) orthonormal, w = axis (unit), right-handed. Frisvad-style construction with the
// Duff et al. (2017) fix: no branch near axis.z = -1, no normalization of a nearly zero vector.
inline Mat3 LocalFrameFromAxis(const Vec3& w) {
  const double sign = std::copysign(1.0, w.z());
  const double a = -1.0 / (sign + w.z());
  const double b = w.x() * w.y() * a;
  const Vec3 u(1 + sign * w.x() * w.x() * a, sign * b, -sign * w.x());
  const Vec3 v(b, sign + w.y() * w.y() * a, -w.y());
  Mat3 m;
  m.row(0) = u;
  m.row(1) = v;
  m.row(2) = w;
  return m;
}

// An axis-aligned box around a disc of radius r centred at c with unit normal w: along axis i
// the disc extends r * sqrt(1 - w_i^2).
inline Bounds3 DiscBounds(const Vec3& c, const Vec3& w, double r) {
  Vec3 e;
  for (int i = 0; i < 3; ++i) e[i] = r * std::sqrt(std::max(0.0, 1 - w[i] * w[i]));
  return Bounds3(c - e, c + e);
}

// Widens b by a relative pad of gamma(n) of its scale, so rounding never makes it too tight.
inline Bounds3 Padded(Bounds3 b, int n) {
  const Vec3 pad = Vec3::Constant(Gamma(n) * std::max(b.Scale(), 1e-300));
  b.lo -= pad;
  b.hi += pad;
  return b;
}

}  // namespace csgrt
