// The root isolation solver against known roots and against Eigen's companion-matrix solver
// (unsupported/Eigen/Polynomials, used here as a test oracle only).
#include "primitives/polynomial.h"

#include <gtest/gtest.h>

#include <random>
#include <unsupported/Eigen/Polynomials>
#include <vector>

#include "csg/base/math.h"

namespace csgrt {
namespace {

// c(x) = lead * prod (x - r_i) * (x^2 + p x + q) for the complex pairs, ascending coefficients.
std::vector<double> FromRoots(const std::vector<double>& real, double lead,
                              const std::vector<std::pair<double, double>>& quadratics = {}) {
  std::vector<double> c{lead};
  auto mul = [&](const std::vector<double>& f) {
    std::vector<double> r(c.size() + f.size() - 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i)
      for (size_t j = 0; j < f.size(); ++j) r[i + j] += c[i] * f[j];
    c = r;
  };
  for (double x : real) mul({-x, 1});
  for (auto [p, q] : quadratics) mul({q, p, 1});
  return c;
}

// The rounding bound of evaluating c near x, divided by |c'(x)|: how far a computed root may
// be from the true one (the condition of a simple root).
double RootTol(const std::vector<double>& c, double x) {
  double absSum = 0, dp = 0, xi = 1;
  for (size_t i = 0; i < c.size(); ++i, xi *= x) absSum += std::abs(c[i]) * std::abs(xi);
  xi = 1;
  for (size_t i = 1; i < c.size(); ++i, xi *= x) dp += i * c[i] * xi;
  return Gamma(4 * int(c.size())) * absSum / std::abs(dp) * 4;
}

TEST(Polynomial, KnownRoots) {
  const auto c = FromRoots({-1.5, 0.25, 0.5, 2}, 1);
  PolyRoot r[4];
  ASSERT_EQ(RealRootsInInterval(c.data(), 4, -10, 10, r), 4);
  const double want[4] = {-1.5, 0.25, 0.5, 2};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r[i].x, want[i], RootTol(c, want[i]));
  // Only the ones in the window.
  EXPECT_EQ(RealRootsInInterval(c.data(), 4, 0, 1, r), 2);
  // A double root at 1 (exact in the coefficients): reported once.
  const auto d = FromRoots({1, 1, -2, 3}, 2);
  const int n = RealRootsInInterval(d.data(), 4, -10, 10, r);
  ASSERT_GE(n, 3);
  EXPECT_NEAR(r[0].x, -2, RootTol(d, -2));
  EXPECT_NEAR(r[n - 1].x, 3, RootTol(d, 3));
  // No real roots.
  const auto e = FromRoots({}, 1, {{0, 1}, {1, 2}});
  EXPECT_EQ(RealRootsInInterval(e.data(), 4, -100, 100, r), 0);
  // A vanishing leading coefficient lowers the degree.
  const double lin[5] = {-3, 2, 0, 0, 0};
  ASSERT_EQ(RealRootsInInterval(lin, 4, -10, 10, r), 1);
  EXPECT_EQ(r[0].x, 1.5);
}

TEST(Polynomial, AgreesWithEigenOnRandomQuartics) {
  const uint64_t seed = 0x9017;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2);
  int compared = 0;
  for (int it = 0; it < 20000; ++it) {
    std::vector<double> c;
    const int kind = it % 3;
    if (kind == 0)
      c = FromRoots({u(rng), u(rng), u(rng), u(rng)}, u(rng));
    else if (kind == 1)
      c = FromRoots({u(rng), u(rng)}, u(rng), {{u(rng), 4 + u(rng)}});
    else
      c = {u(rng), u(rng), u(rng), u(rng), u(rng)};
    if (c[4] == 0) continue;
    Eigen::Matrix<double, 5, 1> coeffs;
    for (int i = 0; i < 5; ++i) coeffs[i] = c[i];
    Eigen::PolynomialSolver<double, 4> solver(coeffs);
    std::vector<double> ref;
    // A root whose imaginary part is below a rounding-relative threshold counts as real.
    solver.realRoots(ref, 1e-7);
    std::sort(ref.begin(), ref.end());
    // Keep only cases with well-separated real roots: close pairs are ill-conditioned for both.
    bool separated = true;
    for (size_t i = 1; i < ref.size(); ++i) separated = separated && ref[i] - ref[i - 1] > 1e-3;
    for (const auto& z : solver.roots())
      if (std::abs(z.imag()) > 0 && std::abs(z.imag()) < 1e-3) separated = false;
    if (!separated) continue;
    PolyRoot r[4];
    // Cauchy's bound: every root has |x| <= 1 + max |c_i / c_4|.
    double bound = 0;
    for (int i = 0; i < 4; ++i) bound = std::max(bound, std::abs(c[i] / c[4]));
    const int n = RealRootsInInterval(c.data(), 4, -1 - bound, 1 + bound, r);
    ASSERT_EQ(size_t(n), ref.size())
        << "seed " << seed << " iteration " << it << " c " << coeffs.transpose() << " eigen "
        << solver.roots().transpose();
    for (int i = 0; i < n; ++i) {
      // Eigen's eigenvalues carry the QR iteration's backward error on the companion matrix,
      // far above Horner's; 1000 times our own bound covers it.
      EXPECT_NEAR(r[i].x, ref[i], 1e3 * RootTol(c, ref[i]))
          << "seed " << seed << " iteration " << it;
      EXPECT_LE(r[i].lo, r[i].x);
      EXPECT_GE(r[i].hi, r[i].x);
    }
    ++compared;
  }
  EXPECT_GT(compared, 15000);
}

}  // namespace
}  // namespace csgrt
