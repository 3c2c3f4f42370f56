#pragma once

#include "primitives/primitive.h"

namespace csgrt {

// Solid torus: the points within `minor` of the circle of radius `major` around `center` in
// the plane normal to `axis`, i.e. g(p) = (rho - R)^2 + z^2 - r^2 <= 0 in a local frame with
// the axis along z (rho = |(x, y)|). Face 0.
//
// Spindle and horn tori (minor >= major) are accepted: the solid is still the set g <= 0 (a
// ball of radius r swept along the circle). The quartic also has the roots of the
// self-intersecting inner surface ((rho + R)^2 + z^2 = r^2), but those lie inside the solid,
// and spans come from classifying the gaps between roots by g, so they fuse away.
//
// Robustness (robustness.md A.4): the ray is taken to the local frame, its direction
// normalized and lengths measured in units of R; a ray outside the bounding sphere is
// culled; the origin is moved to the line's closest approach to the centre before the quartic's
// coefficients are formed, so they stay O(1) however far the ray starts. The real roots are
// isolated (primitives/polynomial.h), polished by Newton steps on the signed distance
// hypot(rho - R, z) - r (kept only when they reduce it), shifted back and rescaled to the
// caller's t. A double root inside a span (a ray tangent to the inner equator) does not split
// it, and a tangent touch gives no span.
class Torus final : public Primitive {
 public:
  // Throws std::invalid_argument for a non-finite centre, a zero or non-finite axis, or radii
  // that are not positive and finite.
  Torus(const Vec3& center, const Vec3& axis, double major, double minor);

  const char* Name() const override { return "torus"; }
  Bounds3 Bounds() const override { return bounds_; }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override;
  bool Contains(const Vec3& p) const override;
  Vec3 Normal(const Vec3& p, uint32_t face) const override;
  std::string ToString() const override;

  // The distinct roots of the torus quartic along r on the whole line, ascending, in r's t
  // units (at most 4); for tests.
  int Roots(const Ray& r, double* t) const;

  const Vec3& center() const { return center_; }
  const Vec3& axis() const { return axis_; }
  double major() const { return major_; }
  double minor() const { return minor_; }

 private:
  // An n x m grid (torus.cpp bounds its deviation).
  Tessellation Tessellate(int level, TessellationSide side, const Bounds3& clip) const override;

  // The ray in the local frame, in units of R, from its closest approach to the centre:
  // p(u) = s + u dn with |dn| = 1, and t = (shift + u) * tPerU.
  struct LocalRay {
    Vec3 s, dn;
    double shift, tPerU;
  };
  bool ToLocal(const Ray& r, LocalRay* l) const;
  int LocalRoots(const LocalRay& l, double* u) const;
  // The signed distance to the surface, in units of R, at a local scaled point.
  double Distance(const Vec3& p) const;

  Vec3 center_, axis_;
  double major_, minor_;
  double ratio_;  // minor / major: the tube radius in units of R
  Mat3 frame_;
  Bounds3 bounds_;
};

}  // namespace csgrt
