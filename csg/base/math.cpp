#include "csg/base/math.h"

#include <sstream>
#include <stdexcept>

namespace csgrt {

double Bounds3::Scale() const {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(lo[i])) s = std::max(s, std::abs(lo[i]));
    if (std::isfinite(hi[i])) s = std::max(s, std::abs(hi[i]));
  }
  return s;
}

std::string Bounds3::ToString() const {
  return "[" + csgrt::ToString(lo) + " .. " + csgrt::ToString(hi) + "]";
}

Bounds3 Union(const Bounds3& a, const Bounds3& b) {
  Bounds3 r = a;
  r.Extend(b);
  return r;
}

Bounds3 Intersect(const Bounds3& a, const Bounds3& b) {
  Bounds3 r;
  r.lo = a.lo.cwiseMax(b.lo);
  r.hi = a.hi.cwiseMin(b.hi);
  if (r.Empty()) return Bounds3();
  return r;
}

Transform::Transform(const Mat4& m) : m_(m) {
  const double det = m.topLeftCorner<3, 3>().determinant();
  if (!std::isfinite(det) || det == 0 || !m.allFinite())
    throw std::invalid_argument("transform is singular or not finite");
  inv_ = m.inverse();
}

Transform Transform::Translate(const Vec3& t) {
  Mat4 m = Mat4::Identity(), inv = Mat4::Identity();
  m.topRightCorner<3, 1>() = t;
  inv.topRightCorner<3, 1>() = -t;
  return Transform(m, inv);
}

Transform Transform::Scale(const Vec3& s) {
  if (!s.allFinite() || s.x() == 0 || s.y() == 0 || s.z() == 0)
    throw std::invalid_argument("scale factors must be finite and non-zero");
  Mat4 m = Mat4::Identity(), inv = Mat4::Identity();
  for (int i = 0; i < 3; ++i) {
    m(i, i) = s[i];
    inv(i, i) = 1 / s[i];
  }
  return Transform(m, inv);
}

Transform Transform::Rotate(const Vec3& axis, double degrees) {
  if (!axis.allFinite() || axis.squaredNorm() == 0 || !std::isfinite(degrees))
    throw std::invalid_argument("rotation axis must be finite and non-zero");
  // Exact values for multiples of 90 degrees, so axis-aligned scenes stay exact.
  const double turns = degrees / 90.0;
  Mat3 r;
  if (turns == std::round(turns)) {
    // fmod is exact, and keeps a huge number of turns (1e100 degrees) out of an integer cast.
    const int q = (static_cast<int>(std::fmod(turns, 4.0)) + 4) % 4;
    const double c = q == 0 ? 1 : q == 2 ? -1 : 0;
    const double s = q == 1 ? 1 : q == 3 ? -1 : 0;
    const Vec3 a = axis.normalized();
    const Mat3 k = (Mat3() << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0).finished();
    r = Mat3::Identity() * c + s * k + (1 - c) * a * a.transpose();
  } else {
    r = Eigen::AngleAxisd(degrees * kPi / 180.0, axis.normalized()).toRotationMatrix();
  }
  Mat4 m = Mat4::Identity(), inv = Mat4::Identity();
  m.topLeftCorner<3, 3>() = r;
  inv.topLeftCorner<3, 3>() = r.transpose();
  return Transform(m, inv);
}

Bounds3 Transform::Apply(const Bounds3& b) const {
  if (b.Empty()) return b;
  if (!b.IsFinite()) {
    // Unbounded boxes stay unbounded, except under pure translation/axis permutations; keep it
    // simple and conservative.
    if (IsIdentity()) return b;
    return Bounds3::Infinite();
  }
  Bounds3 r;
  for (int c = 0; c < 8; ++c) {
    const Vec3 p((c & 1) ? b.hi.x() : b.lo.x(), (c & 2) ? b.hi.y() : b.lo.y(),
                 (c & 4) ? b.hi.z() : b.lo.z());
    r.Extend(Point(p));
  }
  // Widen by the rounding of the 8 corner transforms so a bound is never too tight.
  const Vec3 pad = Vec3::Constant(Gamma(4) * std::max(r.Scale(), 1e-300));
  r.lo -= pad;
  r.hi += pad;
  return r;
}

std::string ToString(const Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

}  // namespace csgrt
