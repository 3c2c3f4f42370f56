#include "render/camera.h"

#include <cmath>
#include <stdexcept>

namespace csgrt {

ViewCamera::ViewCamera(const Camera& c, int width, int height)
    : orthographic_(c.kind == Camera::Kind::kOrthographic), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("camera: the image is empty");
  if (!c.eye.allFinite()) throw std::invalid_argument("camera: the eye is not finite");
  const double dlen = c.direction.norm();
  if (!(dlen > 0) || !std::isfinite(dlen))
    throw std::invalid_argument("camera: the viewing direction is zero or not finite");
  forward_ = c.direction / dlen;
  // Re-orthogonalize up against the direction (Gram-Schmidt by cross products).
  const Vec3 r = forward_.cross(c.up);
  const double rlen = r.norm();
  // Scale-free test: |f x up| = |up| sin(angle); an up within ~1e-12 rad of the direction
  // leaves no usable right vector.
  if (!(rlen > 1e-12 * c.up.norm()) || !std::isfinite(rlen))
    throw std::invalid_argument("camera: up is zero or parallel to the viewing direction");
  right_ = r / rlen;
  up_ = right_.cross(forward_);
  eye_ = c.eye;
  const double aspect = static_cast<double>(width) / height;
  if (orthographic_) {
    if (!(c.size > 0) || !std::isfinite(c.size))
      throw std::invalid_argument("camera: orthographic size must be positive and finite");
    halfHeight_ = 0.5 * c.size;
    tmin_ = c.hitsBehindEye ? -kInf : 0;
  } else {
    if (!(c.fovDegrees > 0 && c.fovDegrees < 180))
      throw std::invalid_argument("camera: fov must be between 0 and 180 degrees");
    halfHeight_ = std::tan(0.5 * c.fovDegrees * kPi / 180);
    tmin_ = 0;
  }
  halfWidth_ = halfHeight_ * aspect;
}

bool ViewCamera::DepthRange(const Bounds3& b, double* near, double* far) const {
  if (b.Empty() || !b.IsFinite()) return false;
  double lo = kInf, hi = -kInf;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(),
                      (k & 4) ? b.hi.z() : b.lo.z());
    const Vec3 v = corner - eye_;
    const double d = orthographic_ ? v.dot(forward_) : v.norm();
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  if (orthographic_) {
    if (tmin_ == 0) lo = std::max(lo, 0.0);
  } else {
    // The nearest point of the box, not its nearest corner.
    const Vec3 closest = eye_.cwiseMax(b.lo).cwiseMin(b.hi);
    lo = (closest - eye_).norm();
  }
  if (!(hi > lo)) hi = lo + 1;  // a flat box seen edge-on: any non-empty range
  *near = lo;
  *far = hi;
  return true;
}

Camera FrameBounds(const Camera& camera, const Bounds3& b, double aspect) {
  Camera c = camera;
  if (b.Empty() || !b.IsFinite()) return c;
  const Vec3 center = b.Center();
  const double radius = std::max(0.5 * b.Diagonal().norm(), 1e-300);
  const double margin = 1.1;
  const Vec3 dir = c.direction.normalized();
  if (c.kind == Camera::Kind::kOrthographic) {
    // The view's smaller side must hold the sphere's diameter.
    c.size = 2 * radius * margin / std::min(1.0, aspect);
    c.eye = center - dir * (2 * radius);
  } else {
    const double halfV = 0.5 * c.fovDegrees * kPi / 180;
    const double halfH = std::atan(std::tan(halfV) * aspect);
    const double half = std::min(halfV, halfH);
    c.eye = center - dir * (radius * margin / std::sin(half));
  }
  return c;
}

SampleGrid SampleGrid::For(int samples) {
  SampleGrid g;
  if (samples <= 1) return g;
  g.nx = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(samples))));
  g.ny = (samples + g.nx - 1) / g.nx;
  return g;
}

}  // namespace csgrt
