#include "primitives/sphere.h"

#include <stdexcept>

namespace csgrt {

Sphere::Sphere(const Vec3& center, double radius) : center_(center), radius_(radius) {
  if (!center.allFinite() || !std::isfinite(radius) || !(radius > 0))
    throw std::invalid_argument("sphere: radius must be positive and finite");
}

Bounds3 Sphere::Bounds() const {
  const Vec3 r = Vec3::Constant(radius_ * (1 + Gamma(2)));
  return Bounds3(center_ - r, center_ + r);
}

bool Sphere::Roots(const Ray& r, double* t0, double* t1) const {
  // Translate first: the geometry is relative to the centre.
  const Vec3 f = r.o - center_;
  const double a = r.d.squaredNorm();
  if (!(a > 0) || !std::isfinite(a)) return false;
  const double bh = f.dot(r.d);  // b/2
  // Foot of the perpendicular from the centre onto the line: disc/4 = a (r - |l|)(r + |l|) has
  // no cancellation when the sphere is far from the origin or small.
  const Vec3 l = f - (bh / a) * r.d;
  const double ll = l.norm();
  const double disc = a * (radius_ - ll) * (radius_ + ll);
  if (!(disc > 0)) return false;  // a miss, or a tangent point (a zero-length span)
  const double c = (f.squaredNorm() - radius_ * radius_);
  // Stable quadratic: q has no cancellation; t = q/a and t = c/q.
  const double q = -(bh + std::copysign(std::sqrt(disc), bh));
  double x0 = q / a;
  double x1 = q != 0 ? c / q : -x0;
  if (x0 > x1) std::swap(x0, x1);
  *t0 = x0;
  *t1 = x1;
  return x0 < x1;
}

void Sphere::Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const {
  out.clear();
  double t0, t1;
  if (!Roots(r, &t0, &t1)) return;
  Span s{Boundary{t0, leaf, 0}, Boundary{t1, leaf, 0}};
  if (s.in.t < range.min) s.in = Boundary{range.min};
  if (s.out.t > range.max) s.out = Boundary{range.max};
  out.Append(s);
}

bool Sphere::Contains(const Vec3& p) const { return (p - center_).norm() <= radius_; }

Vec3 Sphere::Normal(const Vec3& p, uint32_t) const { return p - center_; }

std::string Sphere::ToString() const {
  return "sphere{center " + csgrt::ToString(center_) + ", radius " + std::to_string(radius_) + "}";
}

}  // namespace csgrt
