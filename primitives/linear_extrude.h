#pragma once

#include "primitives/primitive.h"
#include "primitives/profile/profile2d.h"

namespace csgrt {

// OpenSCAD's linear_extrude: the profile (in the xy plane) swept along +z from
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
// With twist the cross-section at f is also turned by -twist * f (clockwise seen from +z for a
// positive twist, OpenSCAD's left-hand rule), and the walls are helicoidal. Their crossings are
// found by root isolation with a proven bound on each element's implicit function F(t) along
// the ray (a polygon edge's line, an ellipse's quadric, times sigma): on an interval of
// half-width h around m, |F''| <= M2 (bounded from the ray and the element), so
// |F'(m)| > M2 h proves F monotone there (one sign change = one root, found by Newton steps kept in
// the bracket) and |F(m)| > |F'(m)| h + M2 h^2 / 2 (plus F's rounding bound) proves no root. Other
// intervals are halved down to 2^-40 of the window; one still undecided there holds at most a
// tangency of that width, taken as a root only if F changes sign across it. The gaps between the
// roots are classified by point membership, so a root found twice (at a vertex) changes nothing. A
// scale with unequal components (no twist) makes x / sigma_x and y / sigma_y rational in t: a
// polygon edge's implicit function times sigma_x sigma_y is a quadratic in t (the wall is a
// hyperbolic paraboloid), an ellipse's a quartic; their roots are isolated in the window
// (primitives/polynomial.h) and the gaps classified by membership as for twist.
// `slices` does not apply: the walls are the exact helicoids, not OpenSCAD's slices.
//
// Faces: kBottom, kTop, and kWall + the profile's face (2 * element + flip) for the walls.
class LinearExtrude final : public Primitive {
 public:
  enum Face : uint32_t { kBottom = 0, kTop = 1, kWall = 2 };

  // Throws std::invalid_argument for a height that is not positive and finite, a scale
  // component that is negative or not finite, a twist (in degrees) that is not finite, or an
  // empty profile. A scale with unequal components together with a twist is refused (not
  // implemented).
  LinearExtrude(Profile2D profile, double height, bool center = false,
                const Vec2& scale = Vec2(1, 1), double twistDegrees = 0);

  const char* Name() const override { return "linear_extrude"; }
  Bounds3 Bounds() const override { return bounds_; }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override;
  bool Contains(const Vec3& p) const override;
  Vec3 Normal(const Vec3& p, uint32_t face) const override;
  std::string ToString() const override;

  const Profile2D& profile() const { return profile_; }
  double height() const { return height_; }
  double z0() const { return z0_; }
  Vec2 scale() const { return Vec2(scale_, scaleY_); }
  double twist() const { return twistDegrees_; }

  struct TwistTrace;  // the ray's curve in the profile plane, for the twisted walls

 protected:
  // A closed mesh for the CGAL reference and for hull/minkowski, with a proven deviation
  // (linear_extrude.cpp): the profile is one polygon (holes and concave outlines included, its
  // paths not crossing, touching only at points; exact without twist and with a uniform scale) or
  // one ellipse (an inscribed or circumscribed 8 * 2^level-gon). A twist or unequal scales are cut
  // into slices, which gives an on-surface mesh only. A top collapsed to a point or a segment
  // closes the walls there (no top cap). Composite profiles are refused (std::invalid_argument),
  // naming what is missing.
  Tessellation Tessellate(int level, TessellationSide side, const Bounds3& clip) const override;

 private:
  double OriginShift(const Ray& ray) const;
  double Sigma(double z) const { return 1 + slope_ * (z - z0_); }
  double SigmaY(double z) const { return 1 + slopeY_ * (z - z0_); }
  // The angle the point at height z is turned by to land in the profile (the inverse of the
  // cross-section's turn).
  double Phi(double z) const { return phiRate_ * (z - z0_); }
  void TwistedSpans(const Ray& ray, TRange range, uint32_t leaf, SpanList& out) const;

  Profile2D profile_;
  double height_, z0_, z1_;
  double scale_;
  double slope_;  // (scale - 1) / height: d sigma / dz (x; the only one when uniform)
  double scaleY_, slopeY_;
  bool uniform_;    // equal scale components: the projective-line path
  double phiRate_;  // twist in radians / height: d phi / dz
  bool center_;
  double twistDegrees_;
  Bounds3 bounds_;
};

}  // namespace csgrt
