#include "primitives/polynomial.h"

#include <cmath>
#include <utility>

namespace csgrt {

double EvalPoly(const double* c, int degree, double x) {
  double p = c[degree];
  for (int i = degree - 1; i >= 0; --i) p = p * x + c[i];
  return p;
}

namespace {

void EvalWithDerivative(const double* c, int degree, double x, double* p, double* dp) {
  double v = c[degree], dv = 0;
  for (int i = degree - 1; i >= 0; --i) {
    dv = dv * x + v;
    v = v * x + c[i];
  }
  *p = v;
  *dp = dv;
}

// The root in (lo, hi) where p(lo) and p(hi) have opposite signs (Numerical Recipes' rtsafe):
// a Newton step is taken when it lands inside the bracket and shrinks faster than bisection
// would, otherwise the bracket is bisected. Ends when the bracket holds no double between its
// ends or p is exactly 0.
double BracketedRoot(const double* c, int degree, double lo, double hi, double pLo) {
  // Orient so p(lo) < 0 < p(hi).
  if (pLo > 0) std::swap(lo, hi);
  double x = 0.5 * (lo + hi);
  double stepOld = std::abs(hi - lo), step = stepOld;
  for (int it = 0; it < 400; ++it) {
    double p, dp;
    EvalWithDerivative(c, degree, x, &p, &dp);
    if (p == 0) return x;
    if (p < 0)
      lo = x;
    else
      hi = x;
    const double a = std::min(lo, hi), b = std::max(lo, hi);
    const double newton = x - p / dp;
    double next;
    if (dp != 0 && newton > a && newton < b && std::abs(2 * p) < std::abs(stepOld * dp)) {
      stepOld = step;
      step = newton - x;
      next = newton;
    } else {
      stepOld = step;
      step = 0.5 * (hi - lo);
      next = lo + step;
    }
    if (next == x || !(std::nextafter(a, b) < b)) return next;
    x = next;
  }
  return x;
}

}  // namespace

int RealRootsInInterval(const double* c, int degree, double lo, double hi, PolyRoot* roots) {
  while (degree > 0 && c[degree] == 0) --degree;  // a vanishing leading term lowers the degree
  if (degree <= 0 || !(lo <= hi)) return 0;
  if (degree == 1) {
    const double x = -c[0] / c[1];
    if (!(x >= lo && x <= hi)) return 0;
    roots[0] = PolyRoot{x, lo, hi};
    return 1;
  }
  // The critical points split [lo, hi] into monotone pieces.
  double deriv[kMaxPolyDegree];
  for (int i = 1; i <= degree; ++i) deriv[i - 1] = i * c[i];
  PolyRoot crit[kMaxPolyDegree];
  const int nCrit = RealRootsInInterval(deriv, degree - 1, lo, hi, crit);

  int n = 0;
  auto add = [&](double x, double a, double b) {
    if ((n > 0 && roots[n - 1].x == x) || n == degree) return;  // rounding cannot add roots
    roots[n++] = PolyRoot{x, a, b};
  };
  double prev = lo, pPrev = EvalPoly(c, degree, lo);
  if (pPrev == 0) add(lo, lo, lo);
  for (int i = 0; i <= nCrit; ++i) {
    const double x = i < nCrit ? crit[i].x : hi;
    if (!(x > prev)) continue;  // a repeated critical point: an empty piece
    const double px = EvalPoly(c, degree, x);
    if (pPrev != 0 && px != 0 && (pPrev < 0) != (px < 0))
      add(BracketedRoot(c, degree, prev, x, pPrev), prev, x);
    if (px == 0) add(x, x, x);
    prev = x;
    pPrev = px;
  }
  return n;
}

}  // namespace csgrt
