// Independent reference answers in __float128 (113-bit significand): reference solids that list
// every t where a line may cross their boundary and classify points, and the regularized spans
// obtained by classifying the midpoint of each gap between sorted crossings (the recipe the CGAL
// reference uses, notes/robustness.md B.2). Nothing here calls csgrt's span code.
#pragma once

#include <memory>
#include <vector>

#include "csg/base/math.h"

namespace csgrt::ref {

__extension__ typedef __float128 Q;  // __extension__: -Wpedantic

Q Sqrt(Q x);
inline Q Abs(Q x) { return x < 0 ? -x : x; }
inline double D(Q x) { return static_cast<double>(x); }

struct QVec {
  Q x = 0, y = 0, z = 0;
  QVec() = default;
  QVec(Q a, Q b, Q c) : x(a), y(b), z(c) {}
  explicit QVec(const Vec3& v) : x(v.x()), y(v.y()), z(v.z()) {}
  QVec operator+(const QVec& o) const { return {x + o.x, y + o.y, z + o.z}; }
  QVec operator-(const QVec& o) const { return {x - o.x, y - o.y, z - o.z}; }
  QVec operator*(Q s) const { return {x * s, y * s, z * s}; }
  Q Dot(const QVec& o) const { return x * o.x + y * o.y + z * o.z; }
  QVec Cross(const QVec& o) const {
    return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
  }
  Q Norm2() const { return Dot(*this); }
  Vec3 ToDouble() const { return Vec3(D(x), D(y), D(z)); }
};

struct QRay {
  QVec o, d;
  QRay() = default;
  QRay(const QVec& a, const QVec& b) : o(a), d(b) {}
  explicit QRay(const Ray& r) : o(r.o), d(r.d) {}  // exact: doubles widen without rounding
  QVec At(Q t) const { return o + d * t; }
};

// Real roots in [lo, hi] of c[0] + c[1] t + ... + c[n] t^n (n <= 4), plus the critical points
// (roots of the derivative): a superset of the sign changes, which is all ReferenceSpans needs.
// Roots are bracketed between consecutive critical points and bisected to full precision.
void PolynomialRoots(const Q* c, int n, std::vector<Q>& out);

class Solid {
 public:
  virtual ~Solid() = default;
  // Appends every t at which the line r may cross the boundary (a superset is fine).
  virtual void Crossings(const QRay& r, std::vector<Q>& ts) const = 0;
  // Membership of the open interior.
  virtual bool Inside(const QVec& p) const = 0;
};
using SolidPtr = std::shared_ptr<const Solid>;

SolidPtr MakeSphere(const QVec& c, Q r);
SolidPtr MakeBox(const QVec& lo, const QVec& hi);
// Capped cone between cap centres p0 and p1 with radii r0, r1 (a cylinder when equal).
SolidPtr MakeCone(const QVec& p0, const QVec& p1, Q r0, Q r1);
// Torus with axis +z about centre c: (sqrt(x^2+y^2) - R)^2 + z^2 < r^2.
SolidPtr MakeTorusZ(const QVec& c, Q major, Q minor);
// Convex polytope: the intersection of the open half-spaces n_i . p < c_i.
struct Plane {
  QVec n;
  Q c;
};
SolidPtr MakeConvex(std::vector<Plane> planes);
// The same solid moved by p -> s p + t (s != 0): the line is carried back exactly in Q.
SolidPtr MakeScaledTranslated(SolidPtr s, Q scale, const QVec& translate);
SolidPtr MakeUnion(std::vector<SolidPtr> c);
SolidPtr MakeIntersection(std::vector<SolidPtr> c);
SolidPtr MakeDifference(std::vector<SolidPtr> c);  // first minus the rest

struct QSpan {
  Q in, out;
};
// Regularized spans of s along r within [tmin, tmax] (tmax may be +inf for bounded solids).
std::vector<QSpan> ReferenceSpans(const Solid& s, const QRay& r, Q tmin, Q tmax);

}  // namespace csgrt::ref
