#include "primitives/torus.h"

#include <sstream>
#include <stdexcept>

#include "primitives/local_frame.h"
#include "primitives/polynomial.h"

namespace csgrt {

Torus::Torus(const Vec3& center, const Vec3& axis, double major, double minor)
    : center_(center), major_(major), minor_(minor) {
  if (!center.allFinite()) throw std::invalid_argument("torus: the centre must be finite");
  const double len = axis.norm();
  if (!axis.allFinite() || !(len > 0) || !std::isfinite(len))
    throw std::invalid_argument("torus: the axis must be finite and non-zero");
  if (!std::isfinite(major) || !std::isfinite(minor) || !(major > 0) || !(minor > 0))
    throw std::invalid_argument("torus: the major and minor radii must be positive and finite");
  axis_ = axis / len;
  ratio_ = minor / major;
  frame_ = LocalFrameFromAxis(axis_);
  Bounds3 b;
  for (int i = 0; i < 3; ++i) {
    const double e = major * std::sqrt(std::max(0.0, 1 - axis_[i] * axis_[i])) + minor;
    b.lo[i] = center[i] - e;
    b.hi[i] = center[i] + e;
  }
  bounds_ = Padded(b, 4);
}

double Torus::Distance(const Vec3& p) const {
  return std::hypot(std::hypot(p.x(), p.y()) - 1, p.z()) - ratio_;
}

bool Torus::ToLocal(const Ray& r, LocalRay* l) const {
  if (!r.IsValid()) return false;
  const Vec3 o = frame_ * (r.o - center_) / major_;
  const Vec3 d = frame_ * r.d;
  const double len = d.norm();
  if (!(len > 0) || !std::isfinite(len)) return false;
  l->dn = d / len;
  // Closest approach to the centre: |s| is the line's distance from it.
  l->shift = -o.dot(l->dn);
  l->s = o + l->shift * l->dn;
  l->tPerU = major_ / len;
  return true;
}

int Torus::LocalRoots(const LocalRay& l, double* u) const {
  const Vec3& s = l.s;
  const Vec3& d = l.dn;
  // Bound test: the torus lies in the sphere of radius 1 + r/R, so every root has
  // |u| <= half-chord of that sphere. The window is widened by a rounding margin so a root at
  // its edge (a touch of the outer equator) is not lost to the margin's own rounding.
  const double outer = 1 + ratio_;
  const double ss = s.squaredNorm();
  const double margin = Gamma(8) * outer * outer;
  if (ss > outer * outer + margin) return 0;
  // The slab |z| <= r/R: a line nearly parallel to the equator plane outside it misses.
  if (d.z() == 0 && std::abs(s.z()) > ratio_) return 0;
  const double halfChord = std::sqrt(std::max(0.0, outer * outer + margin - ss));

  // (|p|^2 + 1 - r^2)^2 - 4 (x^2 + y^2) with p = s + u d (R = 1 units). d.d is kept (not
  // assumed 1) so a rounding error in the normalization does not bias the coefficients.
  const double dd = d.squaredNorm();
  const double m = s.dot(d);  // ~0 at the closest approach; kept for exactness
  const double k = ss + 1 - ratio_ * ratio_;
  const double e2 = d.x() * d.x() + d.y() * d.y();
  const double e1 = s.x() * d.x() + s.y() * d.y();
  const double e0 = s.x() * s.x() + s.y() * s.y();
  const double c[5] = {k * k - 4 * e0, 4 * m * k - 8 * e1, 4 * m * m + 2 * dd * k - 4 * e2,
                       4 * dd * m, dd * dd};
  PolyRoot roots[4];
  const int n = RealRootsInInterval(c, 4, -halfChord, halfChord, roots);

  // Polish on the unexpanded, well-conditioned signed distance: Newton steps kept only when
  // they stay in the root's monotone piece and reduce |distance| (near a double root the
  // derivative vanishes and a step could jump to the neighbour's root).
  for (int i = 0; i < n; ++i) {
    PolyRoot& root = roots[i];
    if (!(root.lo < root.hi)) continue;
    double x = root.x;
    double f = Distance(s + x * d);
    for (int it = 0; it < 3 && f != 0; ++it) {
      const Vec3 p = s + x * d;
      const double rho = std::hypot(p.x(), p.y());
      const double dist = std::hypot(rho - 1, p.z());
      if (!(rho > 0) || !(dist > 0)) break;
      const double drho = (p.x() * d.x() + p.y() * d.y()) / rho;
      const double df = ((rho - 1) * drho + p.z() * d.z()) / dist;
      if (df == 0) break;
      const double next = x - f / df;
      if (!(next >= root.lo && next <= root.hi)) break;
      const double fn = Distance(s + next * d);
      if (!(std::abs(fn) < std::abs(f))) break;
      x = next;
      f = fn;
    }
    root.x = x;
  }
  int distinct = 0;
  for (int i = 0; i < n; ++i)
    if (distinct == 0 || roots[i].x > u[distinct - 1]) u[distinct++] = roots[i].x;
  return distinct;
}

int Torus::Roots(const Ray& r, double* t) const {
  LocalRay l;
  if (!ToLocal(r, &l)) return 0;
  double u[4];
  const int n = LocalRoots(l, u);
  for (int i = 0; i < n; ++i) t[i] = (l.shift + u[i]) * l.tPerU;
  return n;
}

void Torus::Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const {
  out.clear();
  LocalRay l;
  if (!ToLocal(r, &l)) return;
  double u[4];
  const int n = LocalRoots(l, u);
  // Classify each gap between consecutive distinct roots by the signed distance at its
  // midpoint; touching inside gaps fuse (SpanList::Append), so a double root inside a span does
  // not split it, and a tangent touch (a single distinct root, or two with an outside gap)
  // gives nothing. Outside the first and last root the bounded solid is absent.
  for (int i = 0; i + 1 < n; ++i) {
    if (!(Distance(l.s + (0.5 * (u[i] + u[i + 1])) * l.dn) < 0)) continue;
    out.Append(Boundary{(l.shift + u[i]) * l.tPerU, leaf, 0},
               Boundary{(l.shift + u[i + 1]) * l.tPerU, leaf, 0});
  }
  out.Clip(range);
}

bool Torus::Contains(const Vec3& p) const {
  const Vec3 q = frame_ * (p - center_);
  return std::hypot(std::hypot(q.x(), q.y()) - major_, q.z()) <= minor_;
}

Vec3 Torus::Normal(const Vec3& p, uint32_t) const {
  // From the nearest point of the core circle to p.
  const Vec3 q = frame_ * (p - center_);
  const double rho = std::hypot(q.x(), q.y());
  Vec3 n;
  if (rho > 0)
    n = Vec3(q.x() - major_ * q.x() / rho, q.y() - major_ * q.y() / rho, q.z());
  else
    n = Vec3(0, 0, q.z() != 0 ? q.z() : 1);  // on the axis (spindle tori only)
  return frame_.transpose() * n;
}

std::string Torus::ToString() const {
  std::ostringstream s;
  s.precision(17);
  s << "torus{center " << csgrt::ToString(center_) << ", axis " << csgrt::ToString(axis_)
    << ", major " << major_ << ", minor " << minor_ << "}";
  return s.str();
}

}  // namespace csgrt
