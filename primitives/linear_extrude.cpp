#include "primitives/linear_extrude.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "primitives/local_frame.h"
#include "primitives/polynomial.h"
#include "primitives/profile/profile_rings.h"
#include "primitives/tessellate.h"

#include <Eigen/SVD>

namespace csgrt {

LinearExtrude::LinearExtrude(Profile2D profile, double height, bool center, const Vec2& scale,
                             double twistDegrees)
    : profile_(std::move(profile)), height_(height), center_(center), twistDegrees_(twistDegrees) {
  if (!std::isfinite(twistDegrees))
    throw std::invalid_argument("linear_extrude: the twist must be finite");
  if (!std::isfinite(height) || !(height > 0))
    throw std::invalid_argument("linear_extrude: the height must be positive and finite");
  if (!scale.allFinite() || !(scale.x() >= 0) || !(scale.y() >= 0))
    throw std::invalid_argument("linear_extrude: scale must be finite and not negative");
  if (scale.x() != scale.y() && twistDegrees != 0)
    throw std::invalid_argument(
        "linear_extrude: a scale with unequal x and y components and a twist together are not "
        "supported");
  const Bounds2 pb = profile_.Bounds();
  if (pb.Empty()) throw std::invalid_argument("linear_extrude: the profile is empty");
  scale_ = scale.x();
  z0_ = center ? -0.5 * height : 0;
  z1_ = z0_ + height;
  slope_ = (scale_ - 1) / height;
  scaleY_ = scale.y();
  slopeY_ = (scaleY_ - 1) / height;
  uniform_ = scale_ == scaleY_;
  phiRate_ = twistDegrees * kPi / 180 / height;
  const Vec2 top = pb.lo.cwiseProduct(scale), topHi = pb.hi.cwiseProduct(scale);
  Vec2 lo = pb.lo.cwiseMin(top), hi = pb.hi.cwiseMax(topHi);
  if (twistDegrees != 0) {
    // Turned cross-sections stay within the disc through the farthest corner.
    const double r = std::max(1.0, scale_) *
                     std::max({pb.lo.norm(), pb.hi.norm(), Vec2(pb.lo.x(), pb.hi.y()).norm(),
                               Vec2(pb.hi.x(), pb.lo.y()).norm()});
    lo = Vec2(-r, -r);
    hi = Vec2(r, r);
  }
  bounds_ = Padded(Bounds3(Vec3(lo.x(), lo.y(), z0_), Vec3(hi.x(), hi.y(), z1_)), 4);
  if (!bounds_.IsFinite())
    throw std::invalid_argument("linear_extrude: too large (its bounds overflow a double)");
}

namespace {
thread_local SpanList tProfile, tSlab, tMerged;

// Products of polynomials given by ascending coefficients.
template <int N, int M>
void PolyMul(const double (&a)[N], const double (&b)[M], double (&c)[N + M - 1]) {
  for (int i = 0; i < N + M - 1; ++i) c[i] = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < M; ++j) c[i + j] += a[i] * b[j];
}
}  // namespace

// The origin is moved to the ray's closest approach to the solid's centre, so the 2-D line's
// coordinates are of the solid's size (moving it to a cap plane instead costs eps |shift d| in
// every coordinate, far too much for a ray nearly parallel to the caps). With a scale the new
// origin must stay between the caps, where sigma is within [min(1, scale), max(1, scale)].
double LinearExtrude::OriginShift(const Ray& ray) const {
  const Vec3& d = ray.d;
  // A straight prism needs no shift: its caps and axis-parallel walls are then met at the same
  // quotients a box's faces are.
  if (slope_ == 0 && slopeY_ == 0 && phiRate_ == 0) return 0;
  double shift = (bounds_.Center() - ray.o).dot(d) / d.squaredNorm();
  if (slope_ != 0 || slopeY_ != 0) {
    if (d.z() == 0) return shift;
    const double tb = (z0_ - ray.o.z()) / d.z(), tt = (z1_ - ray.o.z()) / d.z();
    const double mid = (0.5 * (z0_ + z1_) - ray.o.z()) / d.z();
    // Beyond the slab: its mid-height crossing, which keeps sigma well inside its range.
    if (!(shift > std::fmin(tb, tt) && shift < std::fmax(tb, tt))) shift = mid;
  }
  return std::isfinite(shift) ? shift : 0;
}

void LinearExtrude::Spans(const Ray& ray, TRange range, uint32_t leaf, SpanList& out) const {
  out.clear();
  if (!ray.IsValid()) return;
  double bt0, bt1;
  if (!bounds_.IntersectP(ray, range, &bt0, &bt1)) return;  // the (padded) bounds are missed
  const Vec3& d = ray.d;
  if ((phiRate_ != 0 || !uniform_) && d.z() != 0) {
    TwistedSpans(ray, range, leaf, out);
    return;
  }
  const double shift = OriginShift(ray);
  const Vec3 o = ray.o + shift * d;
  SpanList& slab = tSlab;
  slab.clear();
  if (d.z() == 0) {
    if (!(o.z() > z0_ && o.z() < z1_)) return;  // a ray in a cap plane touches measure zero
    slab.push_back(Span{Boundary{-kInf}, Boundary{kInf}});
  } else {
    // v = t / sigma(t) at the caps, where sigma is exactly 1 and scale.
    const double tb = (z0_ - o.z()) / d.z(), tt = (z1_ - o.z()) / d.z();
    const double vb = tb;
    const double vt = !uniform_ ? tt : scale_ > 0 ? tt / scale_ : (tt > 0 ? kInf : -kInf);
    Boundary b{vb, leaf, kBottom}, t{vt, leaf, kTop};
    if (vb < vt)
      slab.push_back(Span{b, t});
    else
      slab.push_back(Span{t, b});
  }
  double so = Sigma(o.z());
  double sd = slope_ * d.z();
  if (!(so > 0)) return;
  const Vec2 oxy(o.x(), o.y()), dxy(d.x(), d.y());
  Vec2 c = oxy / so;
  Vec2 dir = dxy - oxy * (sd / so);
  if (!uniform_) {
    // Parallel to the caps (the only case here): each axis has its own constant scale, and
    // the line is parametrized by t itself.
    const Vec2 inv(1 / so, 1 / SigmaY(o.z()));
    if (!(inv.y() > 0) || !std::isfinite(inv.y())) return;
    c = oxy.cwiseProduct(inv);
    dir = dxy.cwiseProduct(inv);
    so = 1;
    sd = 0;
  }
  if (phiRate_ != 0) {
    // A ray parallel to the caps stays at one height: the cross-section there is the profile
    // turned by a fixed angle, and the 2-D line is turned back instead.
    const Eigen::Rotation2Dd rot(Phi(o.z()));
    c = rot * c;
    dir = rot * dir;
  }
  profile_.Spans(c, dir, leaf, tProfile);
  for (Span& sp : tProfile)
    for (Boundary* b : {&sp.in, &sp.out})
      if (b->IsSurface()) b->face += kWall;
  // The cap first: at an equal v (the rim) the cap is taken.
  Intersection(slab, tProfile, tMerged);
  for (Span sp : tMerged) {
    for (Boundary* b : {&sp.in, &sp.out}) {
      if (std::isinf(b->t))
        b->t = shift - so / sd;  // the apex of a scale-0 extrusion
      else
        b->t = shift + so * b->t / (1 - sd * b->t);
    }
    out.Append(sp);
  }
  out.Clip(range);
}

// The ray in the profile plane of a twisted extrusion, from the shifted origin: the point
// p(t) = o + t d (xy), sigma(t) = so + sd t, phi(t) = po + pd t, and q(t) = R(phi) p / sigma.
struct LinearExtrude::TwistTrace {
  const Profile2D* profile;
  Vec2 o, d;
  double so, sd, po, pd;
  double w0, w1;  // the t-window searched
  bool poly;      // unequal scales (no twist): polynomial roots instead of the isolation
  double syo, syd;

  Vec2 P(double t) const { return o + t * d; }
  double S(double t) const { return so + sd * t; }
  Vec2 Q(double t) const {
    if (poly) return P(t).cwiseQuotient(Vec2(S(t), syo + syd * t));
    return Eigen::Rotation2Dd(po + pd * t) * P(t) / S(t);
  }

  // Unequal scales: the element's F as a polynomial in x, t = mid + half x, and its roots.
  void PolyRoots(const ProfileElement& e, uint32_t id,
                 std::vector<std::pair<double, uint32_t>>& roots) const {
    const double mid = 0.5 * (w0 + w1), half = 0.5 * (w1 - w0);
    const double X[2] = {o.x() + d.x() * mid, d.x() * half},
                 Y[2] = {o.y() + d.y() * mid, d.y() * half};
    const double Sx[2] = {so + sd * mid, sd * half}, Sy[2] = {syo + syd * mid, syd * half};
    double xSy[3], ySx[3], SxSy[3];
    PolyMul(X, Sy, xSy);
    PolyMul(Y, Sx, ySx);
    PolyMul(Sx, Sy, SxSy);
    double c[5] = {0, 0, 0, 0, 0};
    int degree;
    if (e.kind == ProfileElement::kSegment) {
      // sigma_x sigma_y cross(e, q - a) = ex y sigma_x - ey x sigma_y - sigma_x sigma_y k.
      const Vec2 ev = e.b - e.a;
      const double k = ev.x() * e.a.y() - ev.y() * e.a.x();
      for (int i = 0; i < 3; ++i) c[i] = ev.x() * ySx[i] - ev.y() * xSy[i] - k * SxSy[i];
      degree = 2;
    } else {
      // W = (x sigma_y - cx sigma_x sigma_y, y sigma_x - cy sigma_x sigma_y); W^T S W - (sigma_x
      // sigma_y)^2.
      const Mat2 Sm = e.inv.transpose() * e.inv;
      double W0[3], W1[3];
      for (int i = 0; i < 3; ++i) {
        W0[i] = xSy[i] - e.c.x() * SxSy[i];
        W1[i] = ySx[i] - e.c.y() * SxSy[i];
      }
      double W00[5], W01[5], W11[5], SS[5];
      PolyMul(W0, W0, W00);
      PolyMul(W0, W1, W01);
      PolyMul(W1, W1, W11);
      PolyMul(SxSy, SxSy, SS);
      for (int i = 0; i < 5; ++i)
        c[i] = Sm(0, 0) * W00[i] + 2 * Sm(0, 1) * W01[i] + Sm(1, 1) * W11[i] - SS[i];
      degree = 4;
    }
    PolyRoot r[4];
    const int n = RealRootsInInterval(c, degree, -1, 1, r);
    for (int i = 0; i < n; ++i) roots.emplace_back(mid + half * r[i].x, id);
  }

  // F, F' and a bound on |F''| over [l, r] (and F's rounding bound at t) for one element.
  struct Eval {
    double f, df, err;
  };
  Eval F(const ProfileElement& e, double t) const {
    const double phi = po + pd * t, c = std::cos(phi), s = std::sin(phi);
    const Vec2 p = P(t);
    const double sig = S(t);
    if (e.kind == ProfileElement::kSegment) {
      // sigma * cross(e, q - a) = cos(phi) cross(e, p) + sin(phi) e . p - sigma cross(e, a).
      const Vec2 ev = e.b - e.a;
      const double k = ev.x() * e.a.y() - ev.y() * e.a.x();
      const double A = ev.x() * p.y() - ev.y() * p.x(), B = ev.dot(p);
      const double dA = ev.x() * d.y() - ev.y() * d.x(), dB = ev.dot(d);
      const double f = c * A + s * B - sig * k;
      const double df = c * dA - s * pd * A + s * dB + c * pd * B - sd * k;
      return {f, df, 16 * kMachineEpsilon * (std::abs(A) + std::abs(B) + std::abs(sig * k))};
    }
    // sigma^2 (|inv (q - c)|^2 - 1) = w^T S w - sigma^2 with w = R(phi) p - sigma c.
    const Mat2 Sm = e.inv.transpose() * e.inv;
    const Vec2 rp(c * p.x() - s * p.y(), s * p.x() + c * p.y());
    const Vec2 rd(c * d.x() - s * d.y(), s * d.x() + c * d.y());
    const Vec2 w = rp - sig * e.c;
    const Vec2 dw = pd * Vec2(-rp.y(), rp.x()) + rd - sd * e.c;
    const double f = w.dot(Sm * w) - sig * sig;
    const double df = 2 * w.dot(Sm * dw) - 2 * sig * sd;
    return {f, df, 16 * kMachineEpsilon * (std::abs(w.dot(Sm * w)) + sig * sig)};
  }
  double M2(const ProfileElement& e, double l, double r) const {
    const double pmax = std::max(P(l).norm(), P(r).norm());
    const double ad = std::abs(pd), dn = d.norm();
    if (e.kind == ProfileElement::kSegment) {
      const double en = (e.b - e.a).norm();
      // A and B are linear with |A|, |B| <= |e| |p| and |A'|, |B'| <= |e| |d|.
      return 2 * (2 * ad * en * dn + ad * ad * en * pmax);
    }
    const double smax = std::max(std::abs(S(l)), std::abs(S(r)));
    const double sn = e.inv.norm() * e.inv.norm();  // Frobenius^2 >= the spectral norm of S
    const double cn = e.c.norm();
    const double wmax = pmax + smax * cn;
    const double dwmax = ad * pmax + dn + std::abs(sd) * cn;
    const double ddwmax = ad * ad * pmax + 2 * ad * dn;
    return 2 * sn * (dwmax * dwmax + wmax * ddwmax) + 2 * sd * sd;
  }

  void Isolate(const ProfileElement& e, uint32_t id, double l, double r, double hmin,
               std::vector<std::pair<double, uint32_t>>& roots) const {
    const double m = 0.5 * (l + r), h = 0.5 * (r - l);
    const Eval em = F(e, m);
    const double m2 = M2(e, l, r);
    if (std::abs(em.df) > m2 * h) {
      // Monotone on [l, r]: a root exactly when the ends differ in sign. Newton steps from the
      // midpoint, kept inside the shrinking bracket (bisection when a step leaves it).
      double fl = F(e, l).f;
      const double fr = F(e, r).f;
      if ((fl < 0) == (fr < 0)) return;
      double a = l, b = r, x = m;
      Eval ex = em;
      for (int it = 0; it < 100 && a < b; ++it) {
        if (ex.f == 0) {
          a = b = x;
          break;
        }
        if ((ex.f < 0) == (fl < 0)) {
          a = x;
          fl = ex.f;
        } else {
          b = x;
        }
        double next = ex.df != 0 ? x - ex.f / ex.df : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (!(next > a && next < b)) break;  // the bracket is one ulp wide
        const bool converged = std::abs(next - x) <= 4 * kMachineEpsilon * std::abs(x);
        x = next;
        ex = F(e, x);
        if (converged) {
          a = b = x;
          break;
        }
      }
      roots.emplace_back(a == b ? a : x, id);
      return;
    }
    if (std::abs(em.f) > std::abs(em.df) * h + 0.5 * m2 * h * h + em.err) return;  // no root
    if (h < hmin) {
      if ((F(e, l).f < 0) != (F(e, r).f < 0)) roots.emplace_back(m, id);
      return;
    }
    Isolate(e, id, l, m, hmin, roots);
    Isolate(e, id, m, r, hmin, roots);
  }

  static void Leaf(const void* ctx, uint32_t leaf, SpanList& out);
};

namespace {
thread_local std::vector<std::pair<double, uint32_t>> tRoots;

double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}
}  // namespace

void LinearExtrude::TwistTrace::Leaf(const void* ctx, uint32_t leaf, SpanList& out) {
  const TwistTrace& tr = *static_cast<const TwistTrace*>(ctx);
  out.clear();
  uint32_t first, count;
  tr.profile->LeafElements(leaf, &first, &count);
  auto& roots = tRoots;
  roots.clear();
  // Pieces over which the section turns by at most a quarter, so M2 stays of F's size.
  const double turn = std::abs(tr.pd) * (tr.w1 - tr.w0);
  const int pieces = int(std::min(4096.0, std::ceil(turn / (0.5 * kPi)) + 1));
  const double hmin = (tr.w1 - tr.w0) * 0x1p-40;
  for (uint32_t i = 0; i < count; ++i) {
    const ProfileElement& e = tr.profile->Element(first + i);
    const size_t before = roots.size();
    // The turn keeps |q| = |p| / sigma: a piece whose radii miss the element's is root-free.
    double elo, ehi;
    if (e.kind == ProfileElement::kSegment) {
      elo = DistanceToSegment(Vec2::Zero(), e.a, e.b);
      ehi = std::max(e.a.norm(), e.b.norm());
    } else {
      const double ext = e.m.norm();  // Frobenius >= the largest semi-axis
      elo = std::max(0.0, e.c.norm() - ext);
      ehi = e.c.norm() + ext;
    }
    elo *= 1 - 1e-9;
    ehi *= 1 + 1e-9;
    for (int k = 0; k < pieces && !tr.poly; ++k) {
      const double l = tr.w0 + (tr.w1 - tr.w0) * k / pieces;
      const double r = k + 1 == pieces ? tr.w1 : tr.w0 + (tr.w1 - tr.w0) * (k + 1) / pieces;
      const double smin = std::min(tr.S(l), tr.S(r)), smax = std::max(tr.S(l), tr.S(r));
      const double rlo = DistanceToSegment(Vec2::Zero(), tr.P(l), tr.P(r)) / smax;
      const double rhi = smin > 0 ? std::max(tr.P(l).norm(), tr.P(r).norm()) / smin : kInf;
      if (rhi < elo || rlo > ehi) continue;
      tr.Isolate(e, first + i, l, r, hmin, roots);
    }
    if (tr.poly) tr.PolyRoots(e, first + i, roots);
    if (e.kind != ProfileElement::kSegment) continue;
    // Keep the roots on the segment (a hair beyond its ends, so a crossing at a vertex is found
    // by at least one of its edges; the membership classification absorbs duplicates).
    size_t w = before;
    const Vec2 ev = e.b - e.a;
    const double ee = ev.squaredNorm();
    for (size_t k = before; k < roots.size(); ++k) {
      const double lambda = (tr.Q(roots[k].first) - e.a).dot(ev) / ee;
      if (lambda >= -1e-9 && lambda <= 1 + 1e-9) roots[w++] = roots[k];
    }
    roots.resize(w);
  }
  std::sort(roots.begin(), roots.end());
  // Classify the gaps (the window's ends included) by the leaf's own membership.
  Boundary prev{tr.w0};
  bool prevIn = false;
  for (size_t k = 0; k <= roots.size(); ++k) {
    const double end = k < roots.size() ? roots[k].first : tr.w1;
    const Boundary endB = k < roots.size() ? Boundary{end, 0, roots[k].second} : Boundary{end};
    if (end > prev.t) {
      const bool in = tr.profile->LeafContains(leaf, tr.Q(0.5 * (prev.t + end)));
      if (in && !prevIn) out.push_back(Span{prev, endB});
      if (in && prevIn) out.back().out = endB;
      prevIn = in;
    }
    if (end >= prev.t) prev = endB;
  }
}

void LinearExtrude::TwistedSpans(const Ray& ray, TRange range, uint32_t leaf, SpanList& out) const {
  const Vec3& d = ray.d;
  const double shift = OriginShift(ray);
  const Vec3 o = ray.o + shift * d;
  const Ray shifted{o, d};
  double tb = (z0_ - o.z()) / d.z(), tt = (z1_ - o.z()) / d.z();
  Boundary b{tb, leaf, kBottom}, t{tt, leaf, kTop};
  if (tb > tt) std::swap(b, t);
  // Search only where the ray is inside the bounds and between the caps. (Not the caller's
  // window: an end clipped here would lose its exact value in the shift back; Clip does it.)
  double w0, w1;
  const TRange window{b.t, t.t};
  if (window.Empty() || !bounds_.IntersectP(shifted, window, &w0, &w1) || !(w0 < w1)) return;
  const TwistTrace trace{&profile_,
                         Vec2(o.x(), o.y()),
                         Vec2(d.x(), d.y()),
                         Sigma(o.z()),
                         slope_ * d.z(),
                         Phi(o.z()),
                         phiRate_ * d.z(),
                         w0,
                         w1,
                         !uniform_,
                         SigmaY(o.z()),
                         slopeY_ * d.z()};
  profile_.Evaluate(&TwistTrace::Leaf, &trace, tProfile);
  for (Span& sp : tProfile)
    for (Boundary* bd : {&sp.in, &sp.out}) {
      if (!bd->IsSurface()) continue;
      const uint32_t e = bd->face;
      bd->leaf = leaf;
      bd->face = kWall + 2 * e;
      bd->flipped = false;  // the 2-D difference's flag: the face's own flip bit says it
      const double dn = Normal(shifted.At(bd->t), bd->face).dot(d);
      if (bd == &sp.in ? dn > 0 : dn < 0) bd->face += 1;
    }
  tSlab.clear();
  tSlab.push_back(Span{b, t});
  // The cap first: at an equal t (the rim) the cap is taken.
  Intersection(tSlab, tProfile, tMerged);
  for (Span sp : tMerged) {
    sp.in.t += shift;
    sp.out.t += shift;
    out.Append(sp);
  }
  out.Clip(range);
}

bool LinearExtrude::Contains(const Vec3& p) const {
  if (!(p.z() >= z0_ && p.z() <= z1_)) return false;
  const double s = Sigma(p.z()), sy = SigmaY(p.z());
  if (!(s > 0) || !(sy > 0)) return false;
  Vec2 q(p.x() / s, p.y() / sy);
  if (phiRate_ != 0) q = Eigen::Rotation2Dd(Phi(p.z())) * q;
  return profile_.Contains(q);
}

Vec3 LinearExtrude::Normal(const Vec3& p, uint32_t face) const {
  if (face == kBottom) return Vec3(0, 0, -1);
  if (face == kTop) return Vec3(0, 0, 1);
  const double s = Sigma(p.z());
  if (!uniform_) {
    // g(x / sigma_x, y / sigma_y) = 0: the gradient is (n_x / sigma_x, n_y / sigma_y,
    // -(n_x q_x sigma_x' / sigma_x + n_y q_y sigma_y' / sigma_y)).
    const double sy = SigmaY(p.z());
    if (!(s > 0) || !(sy > 0)) return Vec3(0, 0, 1);  // the top collapsed to a segment
    const Vec2 q(p.x() / s, p.y() / sy);
    const Vec2 n = profile_.Normal(q, face - kWall);
    return Vec3(n.x() / s, n.y() / sy,
                -(n.x() * q.x() * slope_ / s + n.y() * q.y() * slopeY_ / sy));
  }
  if (!(s > 0)) return Vec3(0, 0, 1);  // the apex
  // The wall is g(q) = 0 with q = R(phi) (x, y) / sigma; its gradient times sigma is
  // (R^T n, sigma phi' n . (J q) - (n . q) sigma'), J the quarter turn.
  const Eigen::Rotation2Dd rot(Phi(p.z()));
  const Vec2 q = rot * Vec2(p.x() / s, p.y() / s);
  const Vec2 n = profile_.Normal(q, face - kWall);
  const Vec2 nxy = rot.inverse() * n;
  const Vec2 jq(-q.y(), q.x());
  return Vec3(nxy.x(), nxy.y(), s * phiRate_ * n.dot(jq) - n.dot(q) * slope_);
}

std::string LinearExtrude::ToString() const {
  std::ostringstream s;
  s.precision(17);
  s << "linear_extrude{height " << height_ << ", center " << (center_ ? "true" : "false")
    << ", scale " << scale_ << (uniform_ ? "" : " ") << (uniform_ ? "" : std::to_string(scaleY_))
    << ", twist " << twistDegrees_ << ", profile " << profile_.ToString() << "}";
  return s.str();
}

}  // namespace csgrt

namespace csgrt {

// Tessellation: the profile's rings (primitives/profile/profile_rings.h; an ellipse as an
// n-gon, n = 8 * 2^level) swept through N + 1 cross-sections, the caps triangulated on the
// rings' vertices, each wall quad split along one diagonal.
//
// Without twist and with a uniform scale one step is exact: each quad is planar (the true wall
// through the two edges is a plane through the apex), so a polygon's mesh is the solid itself
// up to the rounding of the scaled top, and inner or outer sides are exact or bracketing as the
// ring is. An ellipse's ring is c + M rho (cos a_k, sin a_k) with rho = 1 (inscribed: an inner
// mesh) or 1 / cos(pi / n) (circumscribed: outer); in the unit circle's frame its boundary lies
// within h = max |1 - ...| of the circle, so the ring is within |M|_2 h of the ellipse and every
// section within sigma_max |M|_2 h.
//
// With a twist (and with unequal scales) the sections at f = j / N are T(f) q, T(f) the turn
// and scale of height fraction f. A true wall point T(f) q(s) (q(s) on an edge a -> b) and the
// mesh point of the same (s, f) differ by at most
//   |T - lerp(T)| |q|  <=  (1/8) max |T''| |q|max  =  (2 dsigma dphi + sigma_max dphi^2) / 8 |q|max
// (linear interpolation of T across a slice, dphi and dsigma its turn and scale change) plus
// the diagonal's split of the bilinear quad, f (1 - s) |(T0 - T1)(a - b)| <= |T0 - T1| |a - b| / 4
// with |T0 - T1| <= dsigma + 2 sigma_max sin(dphi / 2). Both surfaces are parametrized by the
// same (edge, s, f), so the sum bounds the Hausdorff distance both ways. With step
// 2 pi / (8 * 2^level) (a circle's step at that level), each slice turns by at most step and
// scales by at most step, and the edges are cut into pieces of at most step * |q|max, so both
// terms fall as step^2. These meshes are neither inside nor outside the solid: only kOnSurface.
namespace {

// A top collapsed to a segment (one scale component 0): the top section's vertices lie on one
// line. Coincident ones become one vertex, the cap (all on the line) and triangles with a repeated
// vertex are dropped, and a wall triangle with a side on the line is fanned from its third vertex
// over the top vertices strictly inside that side (the same plane, split): the top ring is a closed
// walk along the line, so its pieces then cancel in pairs and the mesh stays closed.
// The top cap's own points (from topPoints on) lie on the line too, and only the cap uses them.
void CollapseTopToSegment(uint32_t top, uint32_t perSlice, uint32_t topPoints, PolyMesh& m) {
  std::vector<uint32_t> onLine;  // the distinct top vertices, sorted along the line
  std::vector<uint32_t> weld(m.vertices.size());
  std::iota(weld.begin(), weld.end(), 0u);
  for (uint32_t i = top; i < top + perSlice; ++i) {
    const auto same = std::find_if(onLine.begin(), onLine.end(),
                                   [&](uint32_t j) { return m.vertices[j] == m.vertices[i]; });
    if (same != onLine.end())
      weld[i] = *same;
    else
      onLine.push_back(i);
  }
  if (onLine.size() < 2) return;
  // Along the line's direction from the first vertex to the farthest one.
  Vec3 dir = Vec3::Zero();
  for (uint32_t j : onLine) {
    const Vec3 d = m.vertices[j] - m.vertices[onLine[0]];
    if (d.squaredNorm() > dir.squaredNorm()) dir = d;
  }
  auto along = [&](uint32_t j) { return (m.vertices[j] - m.vertices[onLine[0]]).dot(dir); };
  std::sort(onLine.begin(), onLine.end(),
            [&](uint32_t a, uint32_t b) { return along(a) < along(b); });
  std::vector<size_t> rank(m.vertices.size(), size_t(-1));
  for (size_t k = 0; k < onLine.size(); ++k) rank[onLine[k]] = k;
  std::vector<std::array<uint32_t, 3>> kept;
  for (std::array<uint32_t, 3> t : m.triangles) {
    for (uint32_t& v : t) v = weld[v];
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
    int on = 0, off = 0;
    for (int i = 0; i < 3; ++i) {
      if (rank[t[i]] != size_t(-1))
        ++on;
      else
        off = i;
    }
    const bool capPoint = t[0] >= topPoints || t[1] >= topPoints || t[2] >= topPoints;
    if (on == 3 || capPoint) continue;  // the collapsed cap
    if (on < 2) {
      kept.push_back(t);
      continue;
    }
    // The side on the line runs from u to v (the triangle's order after the apex w).
    const uint32_t w = t[off], u = t[(off + 1) % 3], v = t[(off + 2) % 3];
    const size_t ru = rank[u], rv = rank[v];
    const int stepDir = rv > ru ? 1 : -1;
    uint32_t prev = u;
    for (size_t k = ru; k != rv;) {
      k = size_t(ptrdiff_t(k) + stepDir);
      kept.push_back({w, prev, onLine[k]});
      prev = onLine[k];
    }
  }
  m.triangles = std::move(kept);
}

}  // namespace

Tessellation LinearExtrude::Tessellate(int level, TessellationSide side, const Bounds3&) const {
  const bool ruled = phiRate_ == 0 && uniform_;
  ProfileRings rings;
  std::string why;
  double ringDeviation = 0;
  bool polygon = true;
  if (profile_.LeafCount() == 1 && profile_.Element(0).kind == ProfileElement::kEllipse) {
    if (!ruled && side != TessellationSide::kOnSurface)
      throw std::invalid_argument("tessellate: " + std::string(Name()) +
                                  " with a twist or unequal scales has only an on-surface mesh");
    polygon = false;
    const ProfileElement& e = profile_.Element(0);
    const int n = 8 << level;
    const double rho = side == TessellationSide::kOuter ? 1 / std::cos(kPi / n) : 1.0;
    std::vector<Vec2> ring;
    const double h = AppendEllipseRing(e, n, rho, &ring);
    ringDeviation = Eigen::JacobiSVD<Mat2>(e.m).singularValues()(0) * h;
    if (!TriangulateRings({ring}, &rings, &why))
      throw std::invalid_argument("tessellate: " + ToString() + ": " + why);
  } else {
    if (!PolygonProfileRings(profile_, &rings, &why))
      throw std::invalid_argument("tessellate: " + std::string(Name()) + " of " + why +
                                  " has no tessellation yet");
    if (!ruled && side != TessellationSide::kOnSurface)
      throw std::invalid_argument("tessellate: " + std::string(Name()) +
                                  " with a twist or unequal scales has only an on-surface mesh");
  }
  const double twist = std::abs(phiRate_ * height_);
  const double scaleChange = std::max(std::abs(scale_ - 1), std::abs(scaleY_ - 1));
  int slices = 1;
  if (!ruled) {
    // One circle step of this level per slice, in turn and in scale; edges cut to the arc that
    // step sweeps at the largest radius, so the split of each twisted quad is second order too.
    const double step = 2 * kPi / (8 << level);
    slices = std::max({1, int(std::ceil(twist / step)), int(std::ceil(scaleChange / step))});
    double reach = 0;
    for (const auto& r : rings.rings)
      for (const Vec2& q : r) reach = std::max(reach, q.norm());
    rings = CutEdges(rings, reach * step);
  }
  const bool apex = scale_ == 0 && scaleY_ == 0;
  const uint32_t perSlice = uint32_t(rings.VertexCount());
  double qmax = 0, edgeMax = 0;
  for (const auto& r : rings.rings)
    for (size_t k = 0; k < r.size(); ++k) {
      qmax = std::max(qmax, r[k].norm());
      edgeMax = std::max(edgeMax, (r[(k + 1) % r.size()] - r[k]).norm());
    }

  Tessellation out;
  PolyMesh& m = out.mesh;
  for (int j = 0; j <= slices; ++j) {
    if (j == slices && apex) {
      m.vertices.push_back(Vec3(0, 0, z1_));
      break;
    }
    const double f = double(j) / slices;
    const double z = j == slices ? z1_ : z0_ + f * height_;
    const double sx = j == slices ? scale_ : 1 + (scale_ - 1) * f;
    const double sy = j == slices ? scaleY_ : 1 + (scaleY_ - 1) * f;
    // The section at f is turned by -twist * f (OpenSCAD's left-hand rule).
    const double turn = j > 0 ? -twistDegrees_ * f * kPi / 180 : 0;
    const double sn = std::sin(turn), cs = std::cos(turn);
    for (const auto& r : rings.rings)
      for (const Vec2& q : r) {
        const double x = sx * q.x(), y = sy * q.y();
        m.vertices.push_back(Vec3(cs * x - sn * y, sn * x + cs * y, z));
      }
  }
  const uint32_t top = uint32_t(slices) * perSlice;
  // The caps' own points come last: the bottom's, then the top's.
  const uint32_t bottomPoints = uint32_t(m.vertices.size());
  for (const Vec2& q : rings.capPoints) m.vertices.push_back(Vec3(q.x(), q.y(), z0_));
  const uint32_t topPoints = uint32_t(m.vertices.size());
  if (!apex) {
    const double turn = -twistDegrees_ * kPi / 180;
    const double sn = std::sin(turn), cs = std::cos(turn);
    for (const Vec2& q : rings.capPoints) {
      const double x = scale_ * q.x(), y = scaleY_ * q.y();
      m.vertices.push_back(Vec3(cs * x - sn * y, sn * x + cs * y, z1_));
    }
  }
  auto bottomId = [&](uint32_t id) { return id < perSlice ? id : bottomPoints + id - perSlice; };
  auto topId = [&](uint32_t id) { return id < perSlice ? top + id : topPoints + id - perSlice; };
  for (const auto& t : rings.cap) {
    m.triangles.push_back({bottomId(t[0]), bottomId(t[2]), bottomId(t[1])});  // facing -z
    if (!apex) m.triangles.push_back({topId(t[0]), topId(t[1]), topId(t[2])});
  }
  uint32_t first = 0;
  for (const auto& r : rings.rings) {
    const uint32_t n = uint32_t(r.size());
    for (uint32_t k = 0; k < n; ++k) {
      const uint32_t a = first + k, b = first + (k + 1) % n;
      for (uint32_t j = 0; j < uint32_t(slices); ++j) {
        const uint32_t a0 = j * perSlice + a, b0 = j * perSlice + b;
        if (apex && j + 1 == uint32_t(slices)) {
          m.triangles.push_back({a0, b0, top});
          continue;
        }
        const uint32_t a1 = a0 + perSlice, b1 = b0 + perSlice;
        m.triangles.push_back({a0, b0, b1});
        m.triangles.push_back({a0, b1, a1});
      }
    }
    first += n;
  }

  // Rings sharing a vertex: one mesh vertex there, so the caps meet both rings' walls.
  if (rings.touching) WeldCoincidentVertices(m);
  if ((scale_ == 0) != (scaleY_ == 0)) CollapseTopToSegment(top, perSlice, topPoints, m);

  const double sigmaMax = std::max({1.0, scale_, scaleY_});
  double wall = 0;
  if (!ruled) {
    const double dphi = twist / slices;
    const double dsigma = scaleChange / slices;
    wall = qmax * (2 * dsigma * dphi + sigmaMax * dphi * dphi) / 8 +
           0.25 * (dsigma + 2 * sigmaMax * std::sin(0.5 * dphi)) * edgeMax;
  }
  // The sections' vertices are a few roundings from their true points (none for j = 0, nor
  // for an unturned, unscaled section): one product for a ruled solid's top, a cut point, a
  // scale and a turn for the others.
  double rounding = 0;
  if (ruled && scale_ != 1) {
    double vmax = 0;
    for (const auto& r : rings.rings)
      for (const Vec2& v : r) vmax = std::max(vmax, v.cwiseAbs().maxCoeff());
    rounding = Gamma(1) * scale_ * vmax;
  } else if (!ruled) {
    rounding = Gamma(8) * sigmaMax * qmax;
  }
  out.deviation = sigmaMax * ringDeviation + wall + rounding;
  out.exact = polygon && out.deviation == 0;
  return out;
}

}  // namespace csgrt
