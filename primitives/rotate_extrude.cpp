#include "primitives/rotate_extrude.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "primitives/local_frame.h"
#include "primitives/polynomial.h"
#include "primitives/tessellate.h"

#include "primitives/profile/profile_rings.h"

#include <Eigen/SVD>

namespace csgrt {

namespace {

// sin and cos of an angle in degrees, exact at the multiples of 90 (so a quarter or half
// revolution bounds its wedge by exact coordinate planes).
void SinCosDegrees(double deg, double* s, double* c) {
  double r = std::fmod(deg, 360.0);
  if (r < 0) r += 360;
  if (r == 0) {
    *s = 0, *c = 1;
  } else if (r == 90) {
    *s = 1, *c = 0;
  } else if (r == 180) {
    *s = 0, *c = -1;
  } else if (r == 270) {
    *s = -1, *c = 0;
  } else {
    *s = std::sin(r * kPi / 180);
    *c = std::cos(r * kPi / 180);
  }
}

// The spans of the half-space n . p <= 0 along a ray, its plane tagged `face`.
void HalfSpaceSpans(const Vec3& n, const Ray& r, uint32_t leaf, uint32_t face, SpanList& out) {
  out.clear();
  const double no = n.dot(r.o), nd = n.dot(r.d);
  if (nd == 0) {
    if (no < 0) out.push_back(Span{Boundary{-kInf}, Boundary{kInf}});
    return;
  }
  const double t = -no / nd;
  if (nd > 0)
    out.push_back(Span{Boundary{-kInf}, Boundary{t, leaf, face}});
  else
    out.push_back(Span{Boundary{t, leaf, face}, Boundary{kInf}});
}

// Products of polynomials given by ascending coefficients.
template <int N, int M>
void PolyMul(const double (&a)[N], const double (&b)[M], double (&c)[N + M - 1]) {
  for (int i = 0; i < N + M - 1; ++i) c[i] = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < M; ++j) c[i + j] += a[i] * b[j];
}

thread_local std::vector<std::pair<double, uint32_t>> tCrossings;
thread_local SpanList tRevolved, tH0, tH1, tWedge;

}  // namespace

// The ray's trace in the (r, z) half-plane, u = t - (the reference point's t):
// r(u)^2 = q^2 + 2 b u + a u^2 = m^2 + a (u + b / a)^2 and z(u) = z0 + dz u. The reference is the
// ray's closest approach to the axis (b = 0, q = m) when that lies near where the ray crosses
// the box, else the nearer end of that crossing: a nearly vertical ray's closest approach may
// lie 1e17 away, where u = t - s0 would keep no digits of t.
struct RotateExtrude::Trace {
  const Profile2D* profile;
  double m, a, z0, dz;
  double q, b;  // the distance from the axis at u = 0, and half the slope of r^2 there

  double R(double u) const {
    return std::sqrt(b == 0 ? m * m + a * u * u : std::max(0.0, q * q + u * (2 * b + a * u)));
  }

  // The crossing u of the trace with the edge's line, refined from the estimate u by Newton
  // steps on the trace's distance to the line in whichever of r or z the edge is steeper in
  // (F(u) = R(u) - r_edge(z(u)) or z(u) - z_edge(R(u))). The estimate carries the roundings of
  // the edge parameter and of the point's (r, z), many near an apex on the axis; F is evaluated
  // directly from the ray, so a step leaves F's own rounding only. A step that does not
  // decrease |F| (a tangent, or no root nearby) is not taken, which keeps the estimate.
  double Polish(double u, double ra, double za, double dr, double dzE) const {
    const bool byZ = std::abs(dr) <= std::abs(dzE);  // r as a function of z along the edge
    const double k = byZ ? dr / dzE : dzE / dr;
    auto f = [&](double x, double* slope) {
      const double r = R(x), z = z0 + dz * x;
      const double dR = r > 0 ? (a * x + b) / r : 0;
      if (byZ) {
        *slope = dR - k * dz;
        return r - (ra + k * (z - za));
      }
      *slope = dz - k * dR;
      return z - (za + k * (r - ra));
    };
    double slope = 0;
    double fu = f(u, &slope);
    for (int step = 0; step < 3 && fu != 0; ++step) {
      if (!(std::abs(slope) > 0)) break;
      const double next = u - fu / slope;
      double nextSlope = 0;
      const double fn = f(next, &nextSlope);
      if (!(std::abs(fn) < std::abs(fu))) break;
      u = next;
      fu = fn;
      slope = nextSlope;
    }
    return u;
  }

  void PolygonLeaf(uint32_t first, uint32_t count, SpanList& out) const {
    auto& crossings = tCrossings;
    crossings.clear();
    for (uint32_t i = 0; i < count; ++i) {
      const ProfileElement& e = profile->Element(first + i);
      const double ra = e.a.x(), za = e.a.y(), rb = e.b.x(), zb = e.b.y();
      // An edge on the axis is never crossed: the trace only touches the axis.
      if (ra == 0 && rb == 0) continue;
      if (dz == 0) {
        // A horizontal ray: the trace is the half-line z = z0, r >= m, run in and out again.
        const bool pa = za - z0 >= 0, pb = zb - z0 >= 0;
        if (pa == pb) continue;
        const double lambda = (z0 - za) / (zb - za);
        const double r = ra + lambda * (rb - ra);
        const double h2 = (r - m) * (r + m);
        if (!(h2 > 0)) continue;
        if (b == 0) {
          const double h = std::sqrt(h2 / a);
          crossings.emplace_back(-h, first + i);
          crossings.emplace_back(h, first + i);
          continue;
        }
        // a u^2 + 2 b u + q^2 - r^2 = 0, whose discriminant is 4 a h2 (a m^2 = a q^2 - b^2).
        const double qq = -(b + std::copysign(std::sqrt(a * h2), b));
        crossings.emplace_back(qq / a, first + i);
        crossings.emplace_back((q - r) * (q + r) / qq, first + i);
        continue;
      }
      // G(r, z) = dz^2 (r - q)(r + q) - 2 b dz (z - z0) - a (z - z0)^2 is positive right of the
      // branch (larger r).
      const double dz2 = dz * dz;
      const double wa = za - z0, wb = zb - z0;
      const double ga = dz2 * (ra - q) * (ra + q) - (2 * b * dz + a * wa) * wa;
      const double gb = dz2 * (rb - q) * (rb + q) - (2 * b * dz + a * wb) * wb;
      // A vertex on the branch counts as left of it: the branch is shifted symbolically to larger
      // r, so a ray along the axis sees a profile's axis edge from inside the half-plane.
      const bool pa = ga > 0, pb = gb > 0;
      const double dr = rb - ra, dzE = zb - za;
      // The crossings are solved in u, not in the edge parameter: on the edge's line
      // dzE R(u) = c0 + c1 u, squared a quadratic whose discriminant is 4 dzE^2 K with
      // K = a (c0 - dzE m)(c0 + dzE m) - 2 b c0 c1 + c1^2 q^2 in factored form. (In the edge
      // parameter the
      // discriminant is the difference of two terms of size a w^2 that agree but for a dz^2
      // term: a nearly horizontal ray, dz ~ 1e-17, lost its crossings to that cancellation.)
      // A root is on the trace when c0 + c1 u has dzE's sign (R >= 0), on the edge when its
      // parameter is in [0, 1]; the vertices' sides decide how many are taken (one or an even
      // count), so the crossing count stays even.
      double us[2];
      int nu = 0;
      if (dzE == 0) {
        us[nu++] = wa / dz;  // a horizontal edge: where the trace reaches its height
      } else {
        const double c0 = dzE * ra - dr * wa, c1 = dr * dz;
        const double au = dzE * dzE * a - c1 * c1, bh = dzE * dzE * b - c0 * c1;
        const double cu = (dzE * q - c0) * (dzE * q + c0);
        const double K = a * (c0 - dzE * m) * (c0 + dzE * m) - 2 * b * c0 * c1 + c1 * c1 * q * q;
        if (K >= 0) {
          const double sq = std::abs(dzE) * std::sqrt(K);
          if (au == 0) {
            if (bh != 0) us[nu++] = -cu / (2 * bh);
          } else {
            const double q = -(bh + std::copysign(sq, bh));
            us[nu++] = q / au;
            us[nu++] = q != 0 ? cu / q : us[0];
          }
        }
        // Drop the roots on the mirrored branch (R < 0), beyond rounding.
        int kept = 0;
        for (int k = 0; k < nu; ++k) {
          const double rhs = c0 + c1 * us[k];
          if (rhs * dzE >= -1e-12 * (std::abs(c0) + std::abs(c1 * us[k])) * std::abs(dzE))
            us[kept++] = us[k];
        }
        nu = kept;
      }
      // Each root's edge parameter, from whichever of r or z the edge is steeper in.
      auto lambdaOf = [&](double u) {
        return std::abs(dzE) >= std::abs(dr) ? (dz * u - wa) / dzE : (R(u) - ra) / dr;
      };
      auto outside = [](double x) { return x < 0 ? -x : (x > 1 ? x - 1 : 0); };
      double roots[2];
      int n = 0;
      if (pa != pb) {
        // Exactly one crossing: the root nearest the edge.
        if (nu == 0) continue;
        double best = us[0];
        if (nu == 2 && outside(lambdaOf(us[1])) < outside(lambdaOf(us[0]))) best = us[1];
        roots[n++] = best;
      } else {
        // Zero or two: two when both roots lie on the edge.
        if (nu != 2 || us[0] == us[1]) continue;
        const double l0 = lambdaOf(us[0]), l1 = lambdaOf(us[1]);
        if (!(l0 >= 0 && l0 <= 1 && l1 >= 0 && l1 <= 1)) continue;
        roots[n++] = us[0];
        roots[n++] = us[1];
      }
      for (int k = 0; k < n; ++k)
        crossings.emplace_back(Polish(roots[k], ra, za, dr, dzE), first + i);
    }
    std::sort(crossings.begin(), crossings.end());
    for (size_t i = 0; i + 1 < crossings.size(); i += 2)
      out.Append(Boundary{crossings[i].first, 0, crossings[i].second},
                 Boundary{crossings[i + 1].first, 0, crossings[i + 1].second});
  }

  void EllipseLeaf(uint32_t element, SpanList& out) const {
    const ProfileElement& e = profile->Element(element);
    // The window of u where the trace is inside the ellipse's box.
    const Vec2 ext(std::hypot(e.m(0, 0), e.m(0, 1)), std::hypot(e.m(1, 0), e.m(1, 1)));
    const double pad = 1 + 8 * kMachineEpsilon;
    const double rhi = e.c.x() + ext.x() * pad;
    const double zlo = e.c.y() - ext.y() * pad, zhi = e.c.y() + ext.y() * pad;
    double ulo = -kInf, uhi = kInf;
    if (!(rhi > m)) return;
    if (a > 0) {
      const double h = std::sqrt((rhi - m) * (rhi + m) / a);
      ulo = -b / a - h, uhi = -b / a + h;
    }
    if (dz != 0) {
      double z0u = (zlo - z0) / dz, z1u = (zhi - z0) / dz;
      if (z0u > z1u) std::swap(z0u, z1u);
      ulo = std::max(ulo, z0u);
      uhi = std::min(uhi, z1u);
    } else if (!(z0 > zlo && z0 < zhi)) {
      return;
    }
    if (!(ulo < uhi) || !std::isfinite(ulo) || !std::isfinite(uhi)) return;
    // u = uc + H x with x in [-1, 1], so the quartic's coefficients are of the window's size.
    const double uc = 0.5 * (ulo + uhi), H = 0.5 * (uhi - ulo);
    const Mat2 S = e.inv.transpose() * e.inv;
    const double cr = e.c.x();
    const double r2[3] = {b == 0 ? m * m + a * uc * uc : q * q + uc * (2 * b + a * uc),
                          2 * (b + a * uc) * H, a * H * H};
    const double Z[2] = {z0 + dz * uc - e.c.y(), dz * H};
    // S11 (r - cr)^2 + 2 S12 (r - cr) Z + S22 Z^2 = 1, with r = sqrt(r2): r L = K, squared.
    const double L[2] = {2 * S(0, 0) * cr - 2 * S(0, 1) * Z[0], -2 * S(0, 1) * Z[1]};
    double Z2[3];
    PolyMul(Z, Z, Z2);
    const double K[3] = {
        S(0, 0) * (r2[0] + cr * cr) - 2 * S(0, 1) * cr * Z[0] + S(1, 1) * Z2[0] - 1,
        S(0, 0) * r2[1] - 2 * S(0, 1) * cr * Z[1] + S(1, 1) * Z2[1],
        S(0, 0) * r2[2] + S(1, 1) * Z2[2]};
    double L2[3], K2[5], r2L2[5];
    PolyMul(L, L, L2);
    PolyMul(K, K, K2);
    PolyMul(r2, L2, r2L2);
    double c[5];
    for (int i = 0; i < 5; ++i) c[i] = r2L2[i] - K2[i];
    PolyRoot roots[4];
    // An ellipse centred on the axis with its axes along r and z (a sphere or spheroid once
    // revolved) has L = 0: the equation is K = 0, whose roots the square would make double.
    const int n = L[0] == 0 && L[1] == 0 ? RealRootsInInterval(K, 2, -1, 1, roots)
                                         : RealRootsInInterval(c, 4, -1, 1, roots);
    // The ellipse's distance-like function |inv (P - c)| - 1 at x, well conditioned.
    auto f = [&](double x) {
      const double u = uc + H * x;
      return (e.inv * (Vec2(R(u), z0 + dz * u) - e.c)).norm() - 1;
    };
    double xs[4];
    int distinct = 0;
    for (int i = 0; i < n; ++i) {
      double x = roots[i].x, fx = f(x);
      // Polish by secant-free Newton on f, kept only while it stays in the root's piece and
      // reduces |f| (near a double root the derivative vanishes).
      for (int it = 0; it < 3 && fx != 0 && roots[i].lo < roots[i].hi; ++it) {
        const double u = uc + H * x;
        const double r = R(u);
        if (!(r > 0)) break;
        const Vec2 q = e.inv * (Vec2(r, z0 + dz * u) - e.c);
        const double qn = q.norm();
        if (!(qn > 0)) break;
        const Vec2 dP((a * u + b) * H / r, dz * H);
        const double df = q.dot(e.inv * dP) / qn;
        if (df == 0) break;
        const double next = x - fx / df;
        if (!(next >= roots[i].lo && next <= roots[i].hi)) break;
        const double fn = f(next);
        if (!(std::abs(fn) < std::abs(fx))) break;
        x = next;
        fx = fn;
      }
      if (distinct == 0 || x > xs[distinct - 1]) xs[distinct++] = x;
    }
    for (int i = 0; i + 1 < distinct; ++i) {
      if (!(f(0.5 * (xs[i] + xs[i + 1])) < 0)) continue;
      out.Append(Boundary{uc + H * xs[i], 0, element}, Boundary{uc + H * xs[i + 1], 0, element});
    }
  }

  static void Leaf(const void* ctx, uint32_t leaf, SpanList& out) {
    const Trace& tr = *static_cast<const Trace*>(ctx);
    out.clear();
    uint32_t first, count;
    tr.profile->LeafElements(leaf, &first, &count);
    if (count == 0) return;
    if (tr.profile->Element(first).kind == ProfileElement::kEllipse)
      tr.EllipseLeaf(first, out);
    else
      tr.PolygonLeaf(first, count, out);
  }
};

RotateExtrude::RotateExtrude(Profile2D profile, double angleDegrees)
    : profile_(std::move(profile)), angle_(angleDegrees) {
  if (!std::isfinite(angleDegrees) || angleDegrees == 0 || std::abs(angleDegrees) > 360)
    throw std::invalid_argument("rotate_extrude: the angle must be finite, non-zero, within +-360");
  const Bounds2 b = profile_.Bounds();
  if (b.Empty()) throw std::invalid_argument("rotate_extrude: the profile is empty");
  // The bounds of a curved leaf are padded by a few roundings; a profile touching the axis
  // must not be refused for that.
  const double margin =
      16 * kMachineEpsilon * std::max(b.hi.cwiseAbs().maxCoeff(), b.lo.cwiseAbs().maxCoeff());
  if (b.lo.x() >= -margin) {
    mirrored_ = false;
  } else if (b.hi.x() <= margin) {
    mirrored_ = true;
    Mat2 flip = Mat2::Identity();
    flip(0, 0) = -1;
    profile_ = profile_.Transformed(flip, Vec2::Zero());
  } else {
    throw std::invalid_argument(
        "rotate_extrude: all points of the profile must have the same x sign (it crosses the "
        "axis)");
  }
  full_ = std::abs(angleDegrees) == 360;
  convex_ = std::abs(angleDegrees) <= 180;
  const double start = (mirrored_ ? 180.0 : 0.0) + std::min(angleDegrees, 0.0);
  const double end = start + std::abs(angleDegrees);
  double s0, c0, s1, c1;
  SinCosDegrees(start, &s0, &c0);
  SinCosDegrees(end, &s1, &c1);
  n0_ = Vec3(s0, -c0, 0);
  n1_ = Vec3(-s1, c1, 0);
  const Bounds2 pb = profile_.Bounds();
  const double R = std::max(0.0, pb.hi.x());
  bounds_ = Padded(Bounds3(Vec3(-R, -R, pb.lo.y()), Vec3(R, R, pb.hi.y())), 4);
  if (!bounds_.IsFinite())
    throw std::invalid_argument("rotate_extrude: too large (its bounds overflow a double)");
}

bool RotateExtrude::InWedge(const Vec3& p) const {
  if (full_) return true;
  const bool in0 = n0_.dot(p) <= 0, in1 = n1_.dot(p) <= 0;
  return convex_ ? in0 && in1 : in0 || in1;
}

void RotateExtrude::Spans(const Ray& ray, TRange range, uint32_t leaf, SpanList& out) const {
  out.clear();
  if (!ray.IsValid()) return;
  double bt0, bt1;
  if (!bounds_.IntersectP(ray, range, &bt0, &bt1)) return;
  const Vec3& o = ray.o;
  const Vec3& d = ray.d;
  const double a = d.x() * d.x() + d.y() * d.y();
  // The trace's reference point (Trace): the closest approach to the axis, or the nearer end of
  // the box's crossing when that lies farther than a few box sizes from it (nearer, u's
  // magnitudes stay of the box's size).
  double s0 = a > 0 ? -(o.x() * d.x() + o.y() * d.y()) / a : 0.5 * (bt0 + bt1);
  const double near = 4 * std::max(bt1 - bt0, bounds_.Diagonal().norm() / d.norm());
  const bool fold = s0 >= bt0 - near && s0 <= bt1 + near;
  if (!fold) s0 = std::clamp(s0, bt0, bt1);
  const Vec3 p0 = o + s0 * d;
  const double q = std::hypot(p0.x(), p0.y());
  const double slope = fold ? 0 : p0.x() * d.x() + p0.y() * d.y();
  const double m = fold ? q : std::abs(p0.x() * d.y() - p0.y() * d.x()) / std::sqrt(a);
  const Trace trace{&profile_, m, a, p0.z(), d.z(), q, slope};
  SpanList& rev = full_ ? out : tRevolved;
  profile_.Evaluate(&Trace::Leaf, &trace, rev);
  for (Span& sp : rev)
    for (Boundary* b : {&sp.in, &sp.out}) {
      b->t += s0;
      if (!b->IsSurface()) continue;
      const uint32_t e = b->face;
      const Vec3 p = ray.At(b->t);
      const double rp = std::hypot(p.x(), p.y());
      const Vec2 n2 = profile_.ElementNormal(Vec2(rp, p.z()), e);
      const Vec3 n =
          rp > 0 ? Vec3(n2.x() * p.x() / rp, n2.x() * p.y() / rp, n2.y()) : Vec3(0, 0, n2.y());
      const double dn = n.dot(d);
      const bool flip = b == &sp.in ? dn > 0 : dn < 0;
      b->leaf = leaf;
      b->face = kWall + 2 * e + (flip ? 1 : 0);
      b->flipped = false;
    }
  if (!full_) {
    HalfSpaceSpans(n0_, ray, leaf, kStart, tH0);
    HalfSpaceSpans(n1_, ray, leaf, kEnd, tH1);
    if (convex_)
      Intersection(tH0, tH1, tWedge);
    else
      csgrt::Union(tH0, tH1, tWedge);
    // The wedge's planes first: at an equal t the half-plane is taken.
    Intersection(tWedge, rev, out);
  }
  out.Clip(range);
}

bool RotateExtrude::Contains(const Vec3& p) const {
  return InWedge(p) && profile_.Contains(Vec2(std::hypot(p.x(), p.y()), p.z()));
}

Vec3 RotateExtrude::Normal(const Vec3& p, uint32_t face) const {
  if (face == kStart) return n0_;
  if (face == kEnd) return n1_;
  const double r = std::hypot(p.x(), p.y());
  const Vec2 n2 = profile_.Normal(Vec2(r, p.z()), face - kWall);
  if (!(r > 0)) return Vec3(0, 0, n2.y() != 0 ? n2.y() : 1);  // on the axis
  return Vec3(n2.x() * p.x() / r, n2.x() * p.y() / r, n2.y());
}

std::string RotateExtrude::ToString() const {
  std::ostringstream s;
  s.precision(17);
  s << "rotate_extrude{angle " << angle_ << (mirrored_ ? ", from -x" : "") << ", profile "
    << profile_.ToString() << "}";
  return s.str();
}

}  // namespace csgrt

namespace csgrt {

// Tessellation: rings Q in the (r, z) half-plane revolved in n = 8 * 2^level steps (n per full
// turn, at least one for a wedge), ring vertices on the axis shared; a wedge's end caps are the
// rings' triangulation (primitives/profile/profile_rings.h). Each wall quad is planar (an
// isosceles trapezoid), so an outline or hole of any shape revolves the same way.
//
// Between two steps the mesh's section at angle theta is Q with r scaled by
// g = cos(pi / n) / cos(theta - mid) in [c, 1], c = cos(pi / n), which moves a point by at most
// delta = r_max (1 - c). So:
//   kOnSurface: Q = the profile (any polygon whose paths neither cross nor touch; an ellipse:
//               its inscribed 8 * 2^level-gon);
//   kInner (one convex polygon or one ellipse): Q shrunk so that its delta-neighbourhood stays in
//   the profile (a polygon towards
//           its vertex centroid by delta / inradius, an ellipse about its centre by
//           delta / sigma_min(M), then inscribed): every section S_g(Q) is in the profile;
//   kOuter (the same): Q grown to hold the profile's delta'-neighbourhood, delta' = r_max (1 / c -
//   1)
//           (an ellipse then circumscribed), so every S_g(Q) holds the profile.
// Deviation: the ring's own distance from the profile boundary (the shrink or growth plus the
// ellipse polygon's, as in linear_extrude) plus the step's r_max (1 - c).
Tessellation RotateExtrude::Tessellate(int level, TessellationSide side, const Bounds3&) const {
  const int n =
      full_ ? 8 << level : std::max(1, int(std::ceil((8 << level) * std::abs(angle_) / 360)));
  const double c = std::cos(kPi / (full_ ? n : n * 360 / std::abs(angle_)));
  const Bounds2 pb = profile_.Bounds();
  const double rmax = std::max(0.0, pb.hi.x());
  double delta = 0;
  if (side == TessellationSide::kInner) delta = rmax * (1 - c);
  if (side == TessellationSide::kOuter) delta = rmax * (1 / c - 1);
  std::vector<Vec2> ring;
  ProfileRings shape;  // the rings revolved and the wedge's cap
  double ringDeviation = 0;
  std::string why;
  if (profile_.LeafCount() == 1 && profile_.Element(0).kind == ProfileElement::kEllipse) {
    const ProfileElement& e = profile_.Element(0);
    const Eigen::JacobiSVD<Mat2> svd(e.m);
    const double smax = svd.singularValues()(0), smin = svd.singularValues()(1);
    const double k = delta / smin;
    const double grow = side == TessellationSide::kInner ? 1 - k : 1 + k;
    if (!(grow > 0))
      throw std::invalid_argument("tessellate: " + ToString() + " is too thin for an inner" +
                                  " tessellation at level " + std::to_string(level));
    const int m = 8 << level;
    const double rho = side == TessellationSide::kOuter ? grow / std::cos(kPi / m) : grow;
    // The polygon's distance from the ellipse, in the unit frame, times the map's stretch.
    const double h = AppendEllipseRing(e, m, rho, &ring);
    ringDeviation = smax * h;
  } else if (profile_.ConvexPolygonRing(&ring, &why)) {
    Vec2 cen = Vec2::Zero();
    for (const Vec2& v : ring) cen += v;
    cen /= double(ring.size());
    double inradius = kInf, outradius = 0;
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
      const Vec2 t = (b - a).normalized();
      inradius = std::min(inradius, std::abs(t.x() * (cen - a).y() - t.y() * (cen - a).x()));
      outradius = std::max(outradius, (a - cen).norm());
    }
    const double k = delta / inradius;
    if (side == TessellationSide::kInner && !(k < 1))
      throw std::invalid_argument("tessellate: " + ToString() + " is too thin for an inner" +
                                  " tessellation at level " + std::to_string(level));
    const double grow = side == TessellationSide::kInner ? 1 - k : 1 + k;
    for (Vec2& v : ring) v = cen + grow * (v - cen);
    ringDeviation = k * outradius;
  } else if (side == TessellationSide::kOnSurface && PolygonProfileRings(profile_, &shape, &why)) {
    // Any polygon on the surface: the rings as they are (no shrink or growth to bound).
  } else {
    throw std::invalid_argument("tessellate: " + std::string(Name()) + " of " +
                                (why.empty() ? std::string("a composite profile") : why) +
                                (side == TessellationSide::kOnSurface
                                     ? std::string(" has no tessellation yet")
                                     : std::string(" has only an on-surface mesh")));
  }
  if (shape.rings.empty() && !TriangulateRings({ring}, &shape, &why))
    throw std::invalid_argument("tessellate: " + ToString() + ": " + why);
  for (const auto& r : shape.rings)
    for (const Vec2& v : r)
      if (v.x() < 0)
        throw std::invalid_argument("tessellate: " + ToString() + ": the grown profile of an" +
                                    " outer tessellation crosses the axis");
  // Angles of the steps: a full turn from 0, a wedge from its start half-plane to its end.
  const double startDeg = (mirrored_ ? 180.0 : 0.0) + std::min(angle_, 0.0);
  const int steps = full_ ? n : n + 1;
  std::vector<double> cs(steps), sn(steps);
  for (int k = 0; k < steps; ++k)
    SinCosDegrees(startDeg + std::abs(angle_) * k / n, &sn[k], &cs[k]);
  Tessellation out;
  PolyMesh& mesh = out.mesh;
  // idx[v][k]: vertex v of the rings (concatenated, as the cap indexes them) at step k.
  std::vector<std::vector<uint32_t>> idx;
  double rmaxRing = 0;
  for (const auto& r : shape.rings)
    for (const Vec2& v : r) {
      idx.emplace_back(steps);
      rmaxRing = std::max(rmaxRing, v.x());
      for (int k = 0; k < steps; ++k) {
        if (v.x() == 0 && k > 0) {
          idx.back()[k] = idx.back()[0];  // on the axis: one vertex
          continue;
        }
        idx.back()[k] = uint32_t(mesh.vertices.size());
        mesh.vertices.push_back(Vec3(v.x() * cs[k], v.x() * sn[k], v.y()));
      }
    }
  // Counter-clockwise outlines (clockwise holes), revolved counter-clockwise: (A, C, B) and
  // (A, D, C) face outward, A = a_k, B = b_k, C = b_k+1, D = a_k+1; a side on the axis collapses
  // to one triangle.
  size_t first = 0;
  for (const auto& r : shape.rings) {
    const size_t m = r.size();
    for (size_t i = 0; i < m; ++i) {
      const size_t a = first + i, b = first + (i + 1) % m;
      for (int k = 0; k < n; ++k) {
        const int k1 = full_ ? (k + 1) % n : k + 1;
        const uint32_t A = idx[a][k], B = idx[b][k], C = idx[b][k1], D = idx[a][k1];
        if (B != C) mesh.triangles.push_back({A, C, B});
        if (A != D) mesh.triangles.push_back({A, D, C});
      }
    }
    first += m;
  }
  if (!full_) {
    // The start cap faces n0 (counter-clockwise in (r, z) there), the end cap n1.
    for (const auto& t : shape.cap) {
      mesh.triangles.push_back({idx[t[0]][0], idx[t[1]][0], idx[t[2]][0]});
      mesh.triangles.push_back({idx[t[0]][n], idx[t[2]][n], idx[t[1]][n]});
    }
  }
  // Rings sharing a vertex: one mesh vertex there, so the caps meet both rings' walls.
  if (shape.touching) WeldCoincidentVertices(mesh);
  out.deviation = ringDeviation + rmaxRing * (1 - c);
  return out;
}

}  // namespace csgrt
