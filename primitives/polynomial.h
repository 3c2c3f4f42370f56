// Real roots of low-degree polynomials, found by isolation rather than by formula: the roots of
// the derivative split the interval into pieces where the polynomial is monotone, and each piece
// whose ends differ in sign holds exactly one root, found by safeguarded Newton (Newton steps
// that stay inside the bracket, bisection otherwise). No complex arithmetic, no case analysis
// of discriminants, and a root is never reported twice or out of order. Used for the torus
// quartic (robustness.md A.4); the tests compare it with Eigen's companion-matrix solver.
#pragma once

namespace csgrt {

inline constexpr int kMaxPolyDegree = 4;

// One real root with the monotone piece [lo, hi] it was isolated in (lo == hi == x when the
// polynomial vanishes exactly at a piece's end). Polishing may move x within [lo, hi] only.
struct PolyRoot {
  double x, lo, hi;
};

// The real roots of c[0] + c[1] x + ... + c[degree] x^degree in [lo, hi], ascending, written
// to roots (room for `degree` entries); returns how many. degree <= kMaxPolyDegree; a zero
// leading coefficient is allowed (the degree then drops).
int RealRootsInInterval(const double* c, int degree, double lo, double hi, PolyRoot* roots);

// p(x) by Horner's rule.
double EvalPoly(const double* c, int degree, double x);

}  // namespace csgrt
