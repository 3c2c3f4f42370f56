// Basic geometry types shared by the span algebra, the primitives and the renderer.
//
// Names keep the three meanings of "interval" apart: TRange is a ray's t-window, Span (span.h)
// is an inside segment of a solid, Bounds3 is an axis-aligned box.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace csgrt {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kPi = 3.14159265358979323846;
// Unit roundoff of double (pbrt's MachineEpsilon).
inline constexpr double kMachineEpsilon = std::numeric_limits<double>::epsilon() * 0.5;

// pbrt's gamma(n): the relative error bound of n chained floating-point operations.
constexpr double Gamma(int n) { return (n * kMachineEpsilon) / (1 - n * kMachineEpsilon); }

// p(t) = o + t d. The direction need not be unit length: t is measured in units of d, so a ray
// carried into object space by an affine map keeps its t.
struct Ray {
  Vec3 o = Vec3::Zero();
  Vec3 d = Vec3(0, 0, 1);
  Vec3 At(double t) const { return o + t * d; }
  // A ray is usable when every component is finite and the direction is not zero.
  bool IsValid() const { return o.allFinite() && d.allFinite() && d.squaredNorm() > 0; }
};

// A ray's t-window [min, max].
struct TRange {
  double min = 0;
  double max = kInf;
  bool Empty() const { return !(min < max); }
};

// Axis-aligned box. The default value is empty (lo > hi); Infinite() contains everything.
struct Bounds3 {
  Vec3 lo = Vec3::Constant(kInf);
  Vec3 hi = Vec3::Constant(-kInf);

  Bounds3() = default;
  Bounds3(const Vec3& a, const Vec3& b) : lo(a.cwiseMin(b)), hi(a.cwiseMax(b)) {}
  static Bounds3 Infinite() {
    Bounds3 b;
    b.lo = Vec3::Constant(-kInf);
    b.hi = Vec3::Constant(kInf);
    return b;
  }

  bool Empty() const { return lo.x() > hi.x() || lo.y() > hi.y() || lo.z() > hi.z(); }
  bool IsFinite() const { return lo.allFinite() && hi.allFinite(); }
  Vec3 Center() const { return 0.5 * (lo + hi); }
  Vec3 Diagonal() const { return hi - lo; }
  bool Contains(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  bool Overlaps(const Bounds3& o) const {
    return !Empty() && !o.Empty() && (lo.array() <= o.hi.array()).all() &&
           (o.lo.array() <= hi.array()).all();
  }
  Bounds3& Extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    return *this;
  }
  Bounds3& Extend(const Bounds3& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
    return *this;
  }
  // Largest finite extent of the box or of its distance from the origin; a length scale for
  // scale-relative tolerances.
  double Scale() const;
  // The slab test, the one every box query uses (nodes' bounds, the BVH, meshes). Conservative:
  // the t-range is widened by pbrt's 2*gamma(3) so a ray grazing a face is never culled by
  // rounding. Handles d_i == 0 (0 * inf is avoided) and infinite boxes. On a hit, narrows
  // [t0, t1] to the part of range inside the box.
  bool IntersectP(const Ray& r, TRange range, double* t0, double* t1) const {
    return IntersectP(r, r.d.cwiseInverse(), range, t0, t1);
  }
  // The same test with the ray's reciprocal direction precomputed (invDir = r.d.cwiseInverse()),
  // for loops over many boxes. pad grows the box by that much on every side first (a mesh's
  // bound on the rounding of its own triangle test); pad = 0 is the box itself, exactly.
  // Written without branches (selects, min, max) for the BVH loops. Once a > b no later axis can
  // undo it (a only grows, b only shrinks), so one check at the end.
  bool IntersectP(const Ray& r, const Vec3& invDir, TRange range, double* t0, double* t1,
                  double pad = 0) const {
    double a = range.min, b = range.max;
    for (int i = 0; i < 3; ++i) {
      // When d_i == 0 and the origin lies on a slab plane the product is 0 * inf = NaN; the
      // comparisons below are written so a NaN never narrows.
      const double tLo = ((lo[i] - pad) - r.o[i]) * invDir[i];
      const double tHi = ((hi[i] + pad) - r.o[i]) * invDir[i];
      const bool swap = tLo > tHi;  // false when either is NaN
      double tNear = swap ? tHi : tLo;
      double tFar = swap ? tLo : tHi;
      // Widen both ends by their rounding, relative to their magnitude so a negative t (hits
      // behind an orthographic eye) widens too; by a factor, so an infinite end (d_i == 0,
      // origin outside the slab) stays infinite rather than NaN.
      tNear *= tNear > 0 ? 1 - 2 * Gamma(3) : 1 + 2 * Gamma(3);
      tFar *= tFar > 0 ? 1 + 2 * Gamma(3) : 1 - 2 * Gamma(3);
      a = tNear > a ? tNear : a;
      b = tFar < b ? tFar : b;
    }
    if (a > b) return false;
    if (t0) *t0 = a;
    if (t1) *t1 = b;
    return true;
  }

  std::string ToString() const;
};

Bounds3 Union(const Bounds3& a, const Bounds3& b);
Bounds3 Intersect(const Bounds3& a, const Bounds3& b);

// An affine map with its inverse, named by direction as in pbrt (worldFromObject and so on).
// Non-uniform scale, shear and mirror (negative determinant) are all allowed; singular maps are
// rejected where transforms are built.
class Transform {
 public:
  Transform() : m_(Mat4::Identity()), inv_(Mat4::Identity()) {}
  explicit Transform(const Mat4& m);  // m acts on column vectors; must be affine and invertible
  Transform(const Mat4& m, const Mat4& inverse) : m_(m), inv_(inverse) {}

  static Transform Translate(const Vec3& t);
  static Transform Scale(const Vec3& s);
  static Transform Rotate(const Vec3& axis, double degrees);

  const Mat4& Matrix() const { return m_; }
  const Mat4& InverseMatrix() const { return inv_; }
  Transform Inverse() const { return Transform(inv_, m_); }
  bool IsIdentity() const { return m_ == Mat4::Identity(); }
  double Determinant() const { return m_.topLeftCorner<3, 3>().determinant(); }

  Vec3 Point(const Vec3& p) const {
    return m_.topLeftCorner<3, 3>() * p + m_.topRightCorner<3, 1>();
  }
  Vec3 Vector(const Vec3& v) const { return m_.topLeftCorner<3, 3>() * v; }
  // Normals go by the inverse transpose; the result is not renormalized.
  Vec3 Normal(const Vec3& n) const { return inv_.topLeftCorner<3, 3>().transpose() * n; }
  // The direction is not renormalized, so t is the same in both spaces.
  Ray Apply(const Ray& r) const { return Ray{Point(r.o), Vector(r.d)}; }
  Bounds3 Apply(const Bounds3& b) const;

  // this * other: apply other first, then this.
  Transform operator*(const Transform& other) const {
    return Transform(m_ * other.m_, other.inv_ * inv_);
  }

 private:
  Mat4 m_, inv_;
};

std::string ToString(const Vec3& v);

}  // namespace csgrt
