#pragma once

#include "primitives/primitive.h"

namespace csgrt {

// The solid half-space normal . p <= offset (the scene formats' "halfspace" and MIT "Plane").
// The normal is used as given (not normalized), so offset is in units of |normal|. Unbounded:
// its spans may start at -inf or end at +inf, and those ends carry no surface (leaf kNoLeaf).
// Bounds are infinite, except along the one axis an axis-aligned normal bounds. A ray parallel
// to the plane is inside everywhere or nowhere; lying exactly in the plane, it gets nothing
// (regularized).
class HalfSpace final : public Primitive {
 public:
  // Throws std::invalid_argument for a zero or non-finite normal or a non-finite offset.
  HalfSpace(const Vec3& normal, double offset);

  const char* Name() const override { return "halfspace"; }
  Bounds3 Bounds() const override { return bounds_; }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override;
  bool Contains(const Vec3& p) const override { return normal_.dot(p) <= offset_; }
  Vec3 Normal(const Vec3&, uint32_t) const override { return normal_; }
  std::string ToString() const override;

  const Vec3& normal() const { return normal_; }
  double offset() const { return offset_; }

 private:
  // Exact up to the measured rounding of the cut points: the polytope it cuts from `clip`.
  Tessellation Tessellate(int level, TessellationSide side, const Bounds3& clip) const override;

  Vec3 normal_;
  double offset_;
  Bounds3 bounds_;
};

}  // namespace csgrt
