#include "primitives/linear_extrude.h"

#include <sstream>
#include <stdexcept>

#include "primitives/local_frame.h"

namespace csgrt {

LinearExtrude::LinearExtrude(Profile2D profile, double height, bool center, const Vec2& scale)
    : profile_(std::move(profile)), height_(height), center_(center) {
  if (!std::isfinite(height) || !(height > 0))
    throw std::invalid_argument("linear_extrude: the height must be positive and finite");
  if (!scale.allFinite() || !(scale.x() >= 0) || !(scale.y() >= 0))
    throw std::invalid_argument("linear_extrude: scale must be finite and not negative");
  if (scale.x() != scale.y())
    throw std::invalid_argument(
        "linear_extrude: a scale with unequal x and y components is not supported yet");
  const Bounds2 pb = profile_.Bounds();
  if (pb.Empty()) throw std::invalid_argument("linear_extrude: the profile is empty");
  scale_ = scale.x();
  z0_ = center ? -0.5 * height : 0;
  z1_ = z0_ + height;
  slope_ = (scale_ - 1) / height;
  const Vec2 lo = pb.lo.cwiseMin(scale_ * pb.lo), hi = pb.hi.cwiseMax(scale_ * pb.hi);
  bounds_ = Padded(Bounds3(Vec3(lo.x(), lo.y(), z0_), Vec3(hi.x(), hi.y(), z1_)), 4);
  if (!bounds_.IsFinite())
    throw std::invalid_argument("linear_extrude: too large (its bounds overflow a double)");
}

namespace {
thread_local SpanList tProfile, tSlab, tMerged;
}

void LinearExtrude::Spans(const Ray& ray, TRange range, uint32_t leaf, SpanList& out) const {
  out.clear();
  if (!ray.IsValid()) return;
  const Vec3& d = ray.d;
  // Move the origin to the ray's crossing of the mid-height plane, so sigma there is well
  // inside (0, 1] or [1, scale] and the 2-D line's coordinates are of the solid's size.
  const double shift = d.z() != 0 ? (0.5 * (z0_ + z1_) - ray.o.z()) / d.z() : 0;
  const Vec3 o = ray.o + shift * d;
  SpanList& slab = tSlab;
  slab.clear();
  if (d.z() == 0) {
    if (!(o.z() > z0_ && o.z() < z1_)) return;  // a ray in a cap plane touches measure zero
    slab.push_back(Span{Boundary{-kInf}, Boundary{kInf}});
  } else {
    // v = t / sigma(t) at the caps, where sigma is exactly 1 and scale.
    const double tb = (z0_ - o.z()) / d.z(), tt = (z1_ - o.z()) / d.z();
    const double vb = tb;
    const double vt = scale_ > 0 ? tt / scale_ : (tt > 0 ? kInf : -kInf);
    Boundary b{vb, leaf, kBottom}, t{vt, leaf, kTop};
    if (vb < vt)
      slab.push_back(Span{b, t});
    else
      slab.push_back(Span{t, b});
  }
  const double so = Sigma(o.z());
  const double sd = slope_ * d.z();
  if (!(so > 0)) return;
  const Vec2 oxy(o.x(), o.y()), dxy(d.x(), d.y());
  const Vec2 c = oxy / so;
  const Vec2 dir = dxy - oxy * (sd / so);
  profile_.Spans(c, dir, leaf, tProfile);
  for (Span& sp : tProfile)
    for (Boundary* b : {&sp.in, &sp.out})
      if (b->IsSurface()) b->face += kWall;
  // The cap first: at an equal v (the rim) the cap is taken.
  Intersection(slab, tProfile, tMerged);
  for (Span sp : tMerged) {
    for (Boundary* b : {&sp.in, &sp.out}) {
      if (std::isinf(b->t))
        b->t = shift - so / sd;  // the apex of a scale-0 extrusion
      else
        b->t = shift + so * b->t / (1 - sd * b->t);
    }
    out.Append(sp);
  }
  out.Clip(range);
}

bool LinearExtrude::Contains(const Vec3& p) const {
  if (!(p.z() >= z0_ && p.z() <= z1_)) return false;
  const double s = Sigma(p.z());
  if (!(s > 0)) return false;
  return profile_.Contains(Vec2(p.x() / s, p.y() / s));
}

Vec3 LinearExtrude::Normal(const Vec3& p, uint32_t face) const {
  if (face == kBottom) return Vec3(0, 0, -1);
  if (face == kTop) return Vec3(0, 0, 1);
  const double s = Sigma(p.z());
  if (!(s > 0)) return Vec3(0, 0, 1);  // the apex
  const Vec2 q(p.x() / s, p.y() / s);
  const Vec2 n = profile_.Normal(q, face - kWall);
  // The wall is g(x / sigma, y / sigma) = 0; its gradient is (n, -(n . q) sigma') / sigma.
  return Vec3(n.x(), n.y(), -n.dot(q) * slope_);
}

std::string LinearExtrude::ToString() const {
  std::ostringstream s;
  s.precision(17);
  s << "linear_extrude{height " << height_ << ", center " << (center_ ? "true" : "false")
    << ", scale " << scale_ << ", profile " << profile_.ToString() << "}";
  return s.str();
}

}  // namespace csgrt
