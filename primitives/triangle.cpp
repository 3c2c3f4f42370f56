#include "primitives/triangle.h"

#include <sstream>
#include <stdexcept>

#include "primitives/local_frame.h"

namespace csgrt {

namespace {

// det [x y z] with x, y, z as columns.
double Det3(const Vec3& x, const Vec3& y, const Vec3& z) { return x.dot(y.cross(z)); }

}  // namespace

Triangle::Triangle(const Vec3& a, const Vec3& b, const Vec3& c) : a_(a), b_(b), c_(c) {
  if (!a.allFinite() || !b.allFinite() || !c.allFinite())
    throw std::invalid_argument("triangle: vertices must be finite");
  normal_ = (b - a).cross(c - a);
  if (!normal_.allFinite())
    throw std::invalid_argument("triangle: too large (its normal overflows a double)");
  if (normal_.squaredNorm() == 0)
    throw std::invalid_argument("triangle: the vertices are collinear (zero area)");
}

Bounds3 Triangle::Bounds() const {
  Bounds3 box(a_, b_);
  box.Extend(c_);
  return Padded(box, 2);
}

bool Triangle::Solve(const Ray& r, double* beta, double* gamma, double* t) const {
  if (!r.IsValid()) return false;
  // Cramer's rule on A [beta gamma t]^T = a - o with the columns of A = (a-b, a-c, d).
  const Vec3 ab = a_ - b_, ac = a_ - c_, ao = a_ - r.o;
  const double det = Det3(ab, ac, r.d);
  if (det == 0 || !std::isfinite(det)) return false;  // parallel to the plane
  *beta = Det3(ao, ac, r.d) / det;
  *gamma = Det3(ab, ao, r.d) / det;
  *t = Det3(ab, ac, ao) / det;
  return true;
}

bool Triangle::Hit(const Ray& r, TRange range, double* t, uint32_t* face) const {
  double beta, gamma, th;
  if (!Solve(r, &beta, &gamma, &th)) return false;
  if (!(beta >= 0 && gamma >= 0 && beta + gamma <= 1)) return false;
  if (!(th > range.min && th < range.max)) return false;
  *t = th;
  *face = 0;
  return true;
}

std::string Triangle::ToString() const {
  return "triangle{" + csgrt::ToString(a_) + ", " + csgrt::ToString(b_) + ", " +
         csgrt::ToString(c_) + "}";
}

}  // namespace csgrt
