#pragma once

#include "primitives/primitive.h"

namespace csgrt {

// A lone triangle: a surface, not a solid. It renders (Hit, from both sides) but bounds no
// volume, so it has no spans and cannot be a CSG operand. The intersection is the seed's
// barycentric one by Cramer's rule (MIT 6.837, Ray Casting II): solve
//   [a-b  a-c  d] [beta gamma t]^T = a - o,
// hit when beta >= 0, gamma >= 0, beta + gamma <= 1. Closed meshes use the watertight test in
// primitives/mesh.*; this one is kept as the seed's and as a reference for it.
class Triangle final : public Primitive {
 public:
  // Throws std::invalid_argument for non-finite vertices or a zero-area triangle.
  Triangle(const Vec3& a, const Vec3& b, const Vec3& c);

  const char* Name() const override { return "triangle"; }
  Bounds3 Bounds() const override;
  void Spans(const Ray&, TRange, uint32_t, SpanList& out) const override { out.clear(); }
  bool Contains(const Vec3&) const override { return false; }
  // The geometric normal (b - a) x (c - a): right-hand rule of the vertex order.
  Vec3 Normal(const Vec3&, uint32_t) const override { return normal_; }
  bool IsSolid() const override { return false; }
  // The crossing with range.min < t < range.max; face 0.
  bool Hit(const Ray& r, TRange range, double* t, uint32_t* face) const override;
  std::string ToString() const override;

  // Barycentric coordinates and t of the ray's crossing with the triangle's plane; false when
  // the ray is parallel to it (or invalid).
  bool Solve(const Ray& r, double* beta, double* gamma, double* t) const;

  const Vec3& a() const { return a_; }
  const Vec3& b() const { return b_; }
  const Vec3& c() const { return c_; }

 private:
  Vec3 a_, b_, c_;
  Vec3 normal_;
};

}  // namespace csgrt
