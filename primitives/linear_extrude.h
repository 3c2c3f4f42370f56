#pragma once

#include "primitives/primitive.h"
#include "primitives/profile/profile2d.h"

namespace csgrt {

// OpenSCAD's linear_extrude without twist: the profile (in the xy plane) swept along +z from
// z0 to z0 + height (z0 = 0, or -height/2 when centred), its cross-section at height fraction f
// being the profile scaled by sigma(f) = 1 + (scale - 1) f about the z axis. scale 0 is allowed
// (the top is a point: a pyramid or cone).
//
// Exact: with a uniform scale every wall is ruled by straight lines through the apex (a polygon
// edge sweeps a plane, a circle a cone), and the central projection from the apex maps the ray
// to a 2-D line: a point is inside iff (x, y) / sigma(z) is in the profile, and along the ray
// (x, y) / sigma is the line C + v D in the projective parameter v = t / sigma(t), which is
// increasing in t inside the slab. So the spans are the profile's 2-D spans along that line,
// intersected with the cap slab, each v mapped back to t = sigma_o v / (1 - sigma_d v).
//
// Faces: kBottom, kTop, and kWall + the profile's face (2 * element + flip) for the walls.
class LinearExtrude final : public Primitive {
 public:
  enum Face : uint32_t { kBottom = 0, kTop = 1, kWall = 2 };

  // Throws std::invalid_argument for a height that is not positive and finite, a scale
  // component that is negative or not finite, or an empty profile. A scale with unequal
  // components (a hyperbolic-paraboloid wall) is refused for now, as is twist: neither is
  // implemented.
  LinearExtrude(Profile2D profile, double height, bool center = false,
                const Vec2& scale = Vec2(1, 1));

  const char* Name() const override { return "linear_extrude"; }
  Bounds3 Bounds() const override { return bounds_; }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override;
  bool Contains(const Vec3& p) const override;
  Vec3 Normal(const Vec3& p, uint32_t face) const override;
  std::string ToString() const override;

  const Profile2D& profile() const { return profile_; }
  double height() const { return height_; }
  double z0() const { return z0_; }
  double scale() const { return scale_; }

 private:
  double Sigma(double z) const { return 1 + slope_ * (z - z0_); }

  Profile2D profile_;
  double height_, z0_, z1_;
  double scale_;
  double slope_;  // (scale - 1) / height: d sigma / dz
  bool center_;
  Bounds3 bounds_;
};

}  // namespace csgrt
