#pragma once

#include "primitives/primitive.h"
#include "primitives/profile/profile2d.h"

namespace csgrt {

// OpenSCAD's rotate_extrude: the profile, read as the (r, z) half-plane (its x is the distance
// from the z axis, its y is z), revolved about z through `angle` degrees. A profile on the
// x <= 0 side is accepted as OpenSCAD accepts it (it is revolved from the -x axis); one with
// points on both sides is an error. |angle| < 360 keeps the wedge between two half-planes
// through the axis: from +x (or -x for an x <= 0 profile) counter-clockwise by angle, or
// clockwise for a negative angle.
//
// Exact: along a ray, r(u) = sqrt(m^2 + a u^2) and z(u) = z0 + dz u from the ray's closest
// approach to the axis (u = t - that t), so the profile is evaluated along this hyperbola
// branch of the half-plane. A straight edge (a cone, cylinder or annulus once revolved) meets
// it where a quadratic in the edge parameter vanishes; which edges are crossed an odd number of
// times is decided from each vertex's side of the branch, computed once per vertex, so the
// crossing count is always even. An ellipse (a torus, or an elliptic torus) meets it at the
// roots of a quartic, isolated in the window where the ray passes the ellipse's box
// (primitives/polynomial.h), polished on the ellipse's distance function and classified by
// midpoints as the torus does.
//
// Faces: kStart and kEnd (the wedge's half-planes), kWall + profile face (2 * element + flip).
class RotateExtrude final : public Primitive {
 public:
  enum Face : uint32_t { kStart = 0, kEnd = 1, kWall = 2 };

  // Throws std::invalid_argument for an angle that is 0, not finite or beyond +-360, an empty
  // profile, or one with points on both sides of the axis (beyond a rounding margin of its
  // bounds).
  explicit RotateExtrude(Profile2D profile, double angleDegrees = 360);

  const char* Name() const override { return "rotate_extrude"; }
  Bounds3 Bounds() const override { return bounds_; }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override;
  bool Contains(const Vec3& p) const override;
  Vec3 Normal(const Vec3& p, uint32_t face) const override;
  std::string ToString() const override;

  // The profile as revolved: mirrored to x >= 0 when it was given on the x <= 0 side.
  const Profile2D& profile() const { return profile_; }
  double angle() const { return angle_; }
  // Whether the profile was given on the x <= 0 side (and is revolved from -x).
  bool mirrored() const { return mirrored_; }

  struct Trace;  // the ray's (r, z) curve, for the leaf crossings

 protected:
  // A closed mesh for the CGAL reference and for hull/minkowski (rotate_extrude.cpp bounds the
  // deviation): on the surface for one polygon (holes and concave outlines included, its paths
  // neither crossing nor touching) or one ellipse; inner and outer meshes for one convex polygon
  // or one ellipse. Other profiles (composite ones) are refused (std::invalid_argument), as is an
  // outer mesh whose grown profile would cross the axis.
  Tessellation Tessellate(int level, TessellationSide side, const Bounds3& clip) const override;

 private:
  bool InWedge(const Vec3& p) const;

  Profile2D profile_;
  double angle_;
  bool mirrored_;
  bool full_;     // |angle| == 360: no wedge
  bool convex_;   // the wedge is at most a half-space: the intersection of the two half-spaces
  Vec3 n0_, n1_;  // outward normals of the start and end half-planes
  Bounds3 bounds_;
};

}  // namespace csgrt
