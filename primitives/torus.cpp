#include "primitives/torus.h"

#include <sstream>
#include <stdexcept>
#include <string>

#include "primitives/local_frame.h"
#include "primitives/polynomial.h"
#include "primitives/tessellate.h"

namespace csgrt {

Torus::Torus(const Vec3& center, const Vec3& axis, double major, double minor)
    : center_(center), major_(major), minor_(minor) {
  if (!center.allFinite()) throw std::invalid_argument("torus: the centre must be finite");
  if (!axis.allFinite() || axis.cwiseAbs().maxCoeff() == 0)
    throw std::invalid_argument("torus: the axis must be finite and non-zero");
  // Scaled by its largest component first, so a huge or tiny axis does not over- or underflow.
  const Vec3 scaled = axis / axis.cwiseAbs().maxCoeff();
  if (!std::isfinite(major) || !std::isfinite(minor) || !(major > 0) || !(minor > 0))
    throw std::invalid_argument("torus: the major and minor radii must be positive and finite");
  axis_ = scaled.normalized();
  ratio_ = minor / major;
  // The roots are found in units of the major radius: the tube must be expressible in them.
  if (!std::isfinite(ratio_) || !(ratio_ > 0) || !std::isfinite(major + minor))
    throw std::invalid_argument("torus: the minor to major radius ratio overflows a double");
  frame_ = LocalFrameFromAxis(axis_);
  Bounds3 b;
  for (int i = 0; i < 3; ++i) {
    const double e = major * std::sqrt(std::max(0.0, 1 - axis_[i] * axis_[i])) + minor;
    b.lo[i] = center[i] - e;
    b.hi[i] = center[i] + e;
  }
  bounds_ = Padded(b, 4);
  if (!bounds_.IsFinite())
    throw std::invalid_argument("torus: too large (its bounds overflow a double)");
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

// Tessellation: an n x m grid.
//
// Vertex (i, j) sits at angle 2 pi i / n around the axis and 2 pi j / m around the tube, on a
// cross-section polygon of radius r' about the tube's centre circle, at distance rho from the
// axis. Chords around the axis cut inwards by at most delta = (R + r)(1 - cos(pi / n)) (the
// largest rho times the sagitta factor), chords around the tube by r'(1 - cos(pi / m)).
//   kOnSurface: r' = r (vertices on the torus; the mesh is neither inside nor outside).
//   kInner: r' = r - delta, so the around-axis chords cannot leave the tube (robustness.md B.5).
//   kOuter: the polygon circumscribes the disc of radius r + delta (vertex radius
//           (r + delta) / cos(pi / m)) and rho is stretched by 1 / cos(pi / n).
// Deviation: every facet point is within the two chord sagittas of the facet's vertices' swept
// cross-sections, and the torus distance |hypot(rho - R, z) - r| is 1-Lipschitz, so
//   h = max_v |dist(v)| + rho_max (1 - cos(pi / n)) + r' (1 - cos(pi / m)),
// with dist(v) and rho_max computed from the produced vertices.
Tessellation Torus::Tessellate(int level, TessellationSide side, const Bounds3&) const {
  const int n = 8 << level, m = 4 << level;
  const double R = major_, r = minor_;
  const double delta = (R + r) * (1 - std::cos(kPi / n));
  double tube = r, rhoScale = 1;
  if (side == TessellationSide::kInner) {
    tube = r - delta;
    if (!(tube > 0))
      throw std::invalid_argument("tessellate: " + ToString() + " is too thin for an inner" +
                                  " tessellation at level " + std::to_string(level));
  } else if (side == TessellationSide::kOuter) {
    tube = (r + delta) / std::cos(kPi / m);
    rhoScale = 1 / std::cos(kPi / n);
  }
  const Vec3 w = axis_;
  const Mat3 frame = LocalFrameFromAxis(w);
  const Vec3 u = frame.row(0), v = frame.row(1);
  Tessellation out;
  PolyMesh& mesh = out.mesh;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    const Vec3 radial = std::cos(a) * u + std::sin(a) * v;
    for (int j = 0; j < m; ++j) {
      const double b = 2 * kPi * j / m;
      const double rho = (R + tube * std::cos(b)) * rhoScale;
      mesh.vertices.push_back(center_ + rho * radial + (tube * std::sin(b)) * w);
    }
  }
  auto at = [&](int i, int j) { return uint32_t((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      // Outward: around the axis (u -> v) then around the tube (radial -> w).
      mesh.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  double vertexDistance = 0, rhoMax = 0;
  for (const Vec3& p : mesh.vertices) {
    const Vec3 q = p - center_;
    const double z = q.dot(w);
    const double rho = (q - z * w).norm();
    rhoMax = std::max(rhoMax, rho);
    vertexDistance = std::max(vertexDistance, std::abs(std::hypot(rho - R, z) - r));
  }
  out.deviation =
      vertexDistance + rhoMax * (1 - std::cos(kPi / n)) + tube * (1 - std::cos(kPi / m));
  return out;
}

}  // namespace csgrt
