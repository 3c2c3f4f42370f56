#include "csg/stability/reference.h"

#include <quadmath.h>

#include <algorithm>

namespace csgrt::ref {

Q Sqrt(Q x) { return sqrtq(x); }

namespace {

Q Horner(const Q* c, int n, Q t) {
  Q v = c[n];
  for (int i = n - 1; i >= 0; --i) v = v * t + c[i];
  return v;
}

int Sign(Q v) { return v > 0 ? 1 : v < 0 ? -1 : 0; }

// Sorted real roots of the degree-n polynomial c in [lo, hi].
void RootsIn(const Q* c, int n, Q lo, Q hi, std::vector<Q>& roots) {
  while (n > 0 && c[n] == 0) --n;
  if (n == 0) return;
  if (n == 1) {
    const Q r = -c[0] / c[1];
    if (r >= lo && r <= hi) roots.push_back(r);
    return;
  }
  // Between consecutive critical points the polynomial is monotone: at most one root each.
  Q dc[4];
  for (int i = 0; i < n; ++i) dc[i] = c[i + 1] * (i + 1);
  std::vector<Q> crit;
  RootsIn(dc, n - 1, lo, hi, crit);
  std::vector<Q> pts{lo};
  pts.insert(pts.end(), crit.begin(), crit.end());
  pts.push_back(hi);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    Q a = pts[i], b = pts[i + 1];
    const int sa = Sign(Horner(c, n, a)), sb = Sign(Horner(c, n, b));
    if (sa == 0) {
      roots.push_back(a);
      continue;
    }
    if (sb == 0 || sa == sb) continue;  // a zero at b is found as the next interval's start
    for (int it = 0; it < 400; ++it) {  // bisect to the last bit
      const Q m = (a + b) / 2;
      if (!(m > a && m < b)) break;
      if (Sign(Horner(c, n, m)) == sa)
        a = m;
      else
        b = m;
    }
    roots.push_back((a + b) / 2);
  }
  if (Sign(Horner(c, n, hi)) == 0) roots.push_back(hi);
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
}

class SphereSolid final : public Solid {
 public:
  SphereSolid(const QVec& c, Q r) : c_(c), r_(r) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    const QVec f = r.o - c_;
    const Q c[3] = {f.Norm2() - r_ * r_, 2 * f.Dot(r.d), r.d.Norm2()};
    PolynomialRoots(c, 2, ts);
  }
  bool Inside(const QVec& p) const override { return (p - c_).Norm2() < r_ * r_; }

 private:
  QVec c_;
  Q r_;
};

class ConvexSolid final : public Solid {
 public:
  explicit ConvexSolid(std::vector<Plane> p) : planes_(std::move(p)) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    for (const Plane& p : planes_) {
      const Q nd = p.n.Dot(r.d);
      if (nd != 0) ts.push_back((p.c - p.n.Dot(r.o)) / nd);
    }
  }
  bool Inside(const QVec& q) const override {
    for (const Plane& p : planes_)
      if (!(p.n.Dot(q) < p.c)) return false;
    return true;
  }

 private:
  std::vector<Plane> planes_;
};

class ConeSolid final : public Solid {
 public:
  ConeSolid(const QVec& p0, const QVec& p1, Q r0, Q r1)
      : p0_(p0), a_(p1 - p0), l2_(a_.Norm2()), r0_(r0), r1_(r1) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    const QVec q0 = r.o - p0_;
    const Q s0 = q0.Dot(a_), s1 = r.d.Dot(a_);
    if (s1 != 0) {
      ts.push_back(-s0 / s1);
      ts.push_back((l2_ - s0) / s1);
    }
    // Side: (|q|^2 L2 - s^2) L2 = (r0 L2 + (r1 - r0) s)^2, quadratic in t.
    const Q qq[3] = {q0.Norm2(), 2 * q0.Dot(r.d), r.d.Norm2()};
    const Q ss[3] = {s0 * s0, 2 * s0 * s1, s1 * s1};
    const Q k = r1_ - r0_;
    const Q m0 = r0_ * l2_ + k * s0, m1 = k * s1;
    const Q rr[3] = {m0 * m0, 2 * m0 * m1, m1 * m1};
    Q c[3];
    for (int i = 0; i < 3; ++i) c[i] = (qq[i] * l2_ - ss[i]) * l2_ - rr[i];
    PolynomialRoots(c, 2, ts);
  }
  bool Inside(const QVec& p) const override {
    const QVec q = p - p0_;
    const Q s = q.Dot(a_);
    if (!(s > 0 && s < l2_)) return false;
    const Q rad = r0_ * l2_ + (r1_ - r0_) * s;
    return (q.Norm2() * l2_ - s * s) * l2_ < rad * rad;
  }

 private:
  QVec p0_, a_;
  Q l2_, r0_, r1_;
};

class TorusSolid final : public Solid {
 public:
  TorusSolid(const QVec& c, Q major, Q minor) : c_(c), R_(major), r_(minor) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    // Move the origin to the closest approach to the centre first, so the coefficients stay of
    // the torus's size (in Q this is about accuracy to spare, not necessity).
    const QVec f = r.o - c_;
    const Q a = r.d.Norm2();
    const Q shift = -f.Dot(r.d) / a;
    const QVec o = f + r.d * shift;
    const QVec& d = r.d;
    const Q b = 2 * o.Dot(d), k = o.Norm2() + R_ * R_ - r_ * r_, R2 = R_ * R_;
    const Q c[5] = {k * k - 4 * R2 * (o.x * o.x + o.y * o.y),
                    2 * b * k - 8 * R2 * (o.x * d.x + o.y * d.y),
                    b * b + 2 * a * k - 4 * R2 * (d.x * d.x + d.y * d.y), 2 * a * b, a * a};
    std::vector<Q> s;
    PolynomialRoots(c, 4, s);
    for (Q v : s) ts.push_back(v + shift);
  }
  bool Inside(const QVec& p) const override {
    const QVec q = p - c_;
    const Q rho = Sqrt(q.x * q.x + q.y * q.y) - R_;
    return rho * rho + q.z * q.z < r_ * r_;
  }

 private:
  QVec c_;
  Q R_, r_;
};

class MovedSolid final : public Solid {
 public:
  MovedSolid(SolidPtr s, Q scale, const QVec& t) : s_(std::move(s)), scale_(scale), t_(t) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    s_->Crossings(QRay((r.o - t_) * (1 / scale_), r.d * (1 / scale_)), ts);
  }
  bool Inside(const QVec& p) const override { return s_->Inside((p - t_) * (1 / scale_)); }

 private:
  SolidPtr s_;
  Q scale_;
  QVec t_;
};

enum class Op { kUnion, kIntersection, kDifference };

class BooleanSolid final : public Solid {
 public:
  BooleanSolid(Op op, std::vector<SolidPtr> c) : op_(op), c_(std::move(c)) {}
  void Crossings(const QRay& r, std::vector<Q>& ts) const override {
    for (const SolidPtr& s : c_) s->Crossings(r, ts);
  }
  bool Inside(const QVec& p) const override {
    switch (op_) {
      case Op::kUnion:
        for (const SolidPtr& s : c_)
          if (s->Inside(p)) return true;
        return false;
      case Op::kIntersection:
        for (const SolidPtr& s : c_)
          if (!s->Inside(p)) return false;
        return true;
      case Op::kDifference:
        if (!c_[0]->Inside(p)) return false;
        for (size_t i = 1; i < c_.size(); ++i)
          if (c_[i]->Inside(p)) return false;
        return true;
    }
    return false;
  }

 private:
  Op op_;
  std::vector<SolidPtr> c_;
};

}  // namespace

void PolynomialRoots(const Q* c, int n, std::vector<Q>& out) {
  while (n > 0 && c[n] == 0) --n;
  if (n <= 0) return;
  // Cauchy's bound: every root lies within 1 + max |c_i / c_n|.
  Q bound = 0;
  for (int i = 0; i < n; ++i) bound = std::max(bound, Abs(c[i] / c[n]));
  bound += 1;
  RootsIn(c, n, -bound, bound, out);
  if (n >= 2) {
    Q dc[4];
    for (int i = 0; i < n; ++i) dc[i] = c[i + 1] * (i + 1);
    RootsIn(dc, n - 1, -bound, bound, out);  // double roots touch without a sign change
  }
}

SolidPtr MakeSphere(const QVec& c, Q r) { return std::make_shared<SphereSolid>(c, r); }
SolidPtr MakeBox(const QVec& lo, const QVec& hi) {
  return MakeConvex({{{-1, 0, 0}, -lo.x},
                     {{1, 0, 0}, hi.x},
                     {{0, -1, 0}, -lo.y},
                     {{0, 1, 0}, hi.y},
                     {{0, 0, -1}, -lo.z},
                     {{0, 0, 1}, hi.z}});
}
SolidPtr MakeCone(const QVec& p0, const QVec& p1, Q r0, Q r1) {
  return std::make_shared<ConeSolid>(p0, p1, r0, r1);
}
SolidPtr MakeTorusZ(const QVec& c, Q major, Q minor) {
  return std::make_shared<TorusSolid>(c, major, minor);
}
SolidPtr MakeConvex(std::vector<Plane> planes) {
  return std::make_shared<ConvexSolid>(std::move(planes));
}
SolidPtr MakeScaledTranslated(SolidPtr s, Q scale, const QVec& translate) {
  return std::make_shared<MovedSolid>(std::move(s), scale, translate);
}
SolidPtr MakeUnion(std::vector<SolidPtr> c) {
  return std::make_shared<BooleanSolid>(Op::kUnion, std::move(c));
}
SolidPtr MakeIntersection(std::vector<SolidPtr> c) {
  return std::make_shared<BooleanSolid>(Op::kIntersection, std::move(c));
}
SolidPtr MakeDifference(std::vector<SolidPtr> c) {
  return std::make_shared<BooleanSolid>(Op::kDifference, std::move(c));
}

std::vector<QSpan> ReferenceSpans(const Solid& s, const QRay& r, Q tmin, Q tmax) {
  std::vector<Q> ts;
  s.Crossings(r, ts);
  std::vector<Q> pts;
  for (Q t : ts)
    if (t > tmin && t < tmax) pts.push_back(t);
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  const bool lowInf = tmin<-1e300, highInf = tmax> 1e300;
  std::vector<QSpan> out;
  // Gaps: (tmin, p0), (p0, p1), ..., (pn, tmax); an infinite end is sampled one unit beyond.
  std::vector<Q> ends;
  ends.push_back(tmin);
  ends.insert(ends.end(), pts.begin(), pts.end());
  ends.push_back(tmax);
  for (size_t i = 0; i + 1 < ends.size(); ++i) {
    const Q a = ends[i], b = ends[i + 1];
    Q mid;
    if (i == 0 && lowInf)
      mid = pts.empty() ? 0 : pts.front() - 1;
    else if (i + 2 == ends.size() && highInf)
      mid = pts.empty() ? (lowInf ? 0 : a + 1) : pts.back() + 1;
    else
      mid = (a + b) / 2;
    if (!(b > a) || !s.Inside(r.At(mid))) continue;
    if (!out.empty() && out.back().out == a)
      out.back().out = b;
    else
      out.push_back(QSpan{a, b});
  }
  return out;
}

}  // namespace csgrt::ref
