// Tori: the quartic is the stiffest equation here. Far, thin, grazing, through the hole, in the
// equatorial plane, tangent to the inner equator.
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/torus.h"

namespace csgrt::stability {
namespace {

using ref::QVec;
NodePtr P(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "", bool known = false) {
  AddCase(v, "torus", std::move(name), std::move(quantity), std::move(run), std::move(note), known);
}

// Error along the normal in units of u = ulp(D) + (R/r) ulp(R). Why: the origin is moved to the
// closest approach (rounding ~ ulp(D)), then the quartic's coefficients, of size R^4, carry
// rounding eps R^4 while its slope at a root is ~ 8 R^2 r cos(theta): a root loses R/r relative
// digits (notes A.4). The bound is kRoundings of these units.
StabilityMeasurement TorusRays(const Vec3& c, double R, double r, const std::vector<Ray>& rays,
                               double D) {
  const CsgTree tree(*P(std::make_shared<Torus>(c, Vec3(0, 0, 1), R, r)));
  const auto solid = ref::MakeTorusZ(QVec(c), R, r);
  const Comparison cmp = CompareWithReference(tree, *solid, rays, TRange{0, kInf}, D);
  const double unit = Ulp(D) + (R / r) * Ulp(R);
  StabilityMeasurement m = NormalUlpMeasurement(cmp, kRoundings);
  if (std::isfinite(m.observed)) m.observed = m.observed * Ulp(D) / unit;
  m.detail = "unit " + Fmt(unit) + "; " + m.detail;
  return m;
}

// Rays from distance D aimed at random points of the tube.
std::vector<Ray> ThroughTube(const Vec3& c, double R, double r, double D, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ang(0, 2 * kPi), rad(0, 0.95);
  std::vector<Ray> rays;
  for (int i = 0; i < 300; ++i) {
    const double a = ang(rng), b = ang(rng), s = rad(rng) * r;
    const Vec3 target = c + Vec3((R + s * std::cos(b)) * std::cos(a),
                                 (R + s * std::cos(b)) * std::sin(a), s * std::sin(b));
    const Vec3 d = RandomDirection(rng);
    rays.push_back(Ray{target - D * d, d});
  }
  return rays;
}

}  // namespace

void AddTorusCases(std::vector<StabilityCase>& v) {
  const std::string q = "max |dt|*cos / (ulp(D) + (R/r) ulp(R)) vs __float128";
  Add(v, "torus_far_1e3", q, [] {
    return TorusRays(Vec3::Zero(), 1, 0.25, ThroughTube(Vec3::Zero(), 1, 0.25, 1e3, 61), 1e3);
  });
  Add(
      v, "torus_far_1e5", q,
      [] {
        return TorusRays(Vec3::Zero(), 1, 0.25, ThroughTube(Vec3::Zero(), 1, 0.25, 1e5, 62), 1e5);
      },
      "the unshifted quartic misses or invents ~1/3 of the roots here (notes A.4)");
  Add(v, "torus_thin_1e-3", q, [] {
    return TorusRays(Vec3::Zero(), 1, 1e-3, ThroughTube(Vec3::Zero(), 1, 1e-3, 10, 63), 10);
  });
  Add(v, "torus_thin_1e-3_far_1e4", q, [] {
    return TorusRays(Vec3::Zero(), 1, 1e-3, ThroughTube(Vec3::Zero(), 1, 1e-3, 1e4, 64), 1e4);
  });
  Add(v, "torus_distant_centre_1e6", q, [] {
    const Vec3 c(1e6, 2e5, -3e5);
    return TorusRays(c, 1, 0.25, ThroughTube(c, 1, 0.25, 5, 65), 1.1e6);
  });
  Add(v, "torus_grazing_1e-4_to_1e-8", q, [] {
    // T3: the line z = (1 - delta) r in a meridian plane; roots 10 +- 1 +- sqrt(r^2 - z0^2).
    std::vector<Ray> rays;
    for (double delta : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8})
      rays.push_back(Ray{Vec3(-10, 0, (1 - delta) * 0.25), Vec3(1, 0, 0)});
    return TorusRays(Vec3::Zero(), 1, 0.25, rays, 10);
  });
  Add(v, "torus_tangent_top_exact", "rays touching the top circle z = r that got a span", [] {
    const CsgTree tree(*P(std::make_shared<Torus>(Vec3::Zero(), Vec3(0, 0, 1), 1, 0.25)));
    std::vector<Ray> rays;
    for (double y : {0.0, 0.5, -0.25}) rays.push_back(Ray{Vec3(-10, y, 0.25), Vec3(1, 0, 0)});
    return ExpectEmpty(tree, rays);
  });
  Add(v, "torus_axis_hole", "rays along the axis through the hole that got a span", [] {
    const CsgTree tree(*P(std::make_shared<Torus>(Vec3::Zero(), Vec3(0, 0, 1), 1, 0.25)));
    std::vector<Ray> rays;
    for (double x : {0.0, 0.25, 0.5, 0.6})  // rho = 1.118 x < R - r
      for (double dz : {1.0, -1.0}) rays.push_back(Ray{Vec3(x, 0.5 * x, -5 * dz), Vec3(0, 0, dz)});
    rays.push_back(Ray{Vec3(0, 0, -1e6), Vec3(0, 0, 1)});
    return ExpectEmpty(tree, rays);
  });
  Add(v, "torus_equatorial_through_centre", "max |dt| vs closed form (T5), ulp(5)", [] {
    const CsgTree tree(*P(std::make_shared<Torus>(Vec3::Zero(), Vec3(0, 0, 1), 1, 0.25)));
    const SpanList s = Eval(tree, Ray{Vec3(-5, 0, 0), Vec3(1, 0, 0)});
    if (s.size() != 2) return StabilityMeasurement{kInf, 8, s.ToString()};
    const double want[4] = {3.75, 4.25, 5.75, 6.25};
    double e = 0;
    for (int i = 0; i < 4; ++i) e = std::max(e, std::abs(s.BoundaryAt(i).t - want[i]) / Ulp(5));
    return StabilityMeasurement{e, kRoundings, s.ToString()};
  });
  Add(v, "torus_inner_equator_tangent", "max |dt| vs closed form [4,6] (T6, one span), ulp(5)", [] {
    // y = R - r: a double root at x = 0 inside the span must not split it.
    const CsgTree tree(*P(std::make_shared<Torus>(Vec3::Zero(), Vec3(0, 0, 1), 1, 0.25)));
    const SpanList s = Eval(tree, Ray{Vec3(-5, 0.75, 0), Vec3(1, 0, 0)});
    if (s.size() != 1) return StabilityMeasurement{kInf, kRoundings, s.ToString()};
    return StabilityMeasurement{
        std::max(std::abs(s[0].in.t - 4), std::abs(s[0].out.t - 6)) / Ulp(5), kRoundings,
        s.ToString()};
  });
  Add(v, "a_minus_a_torus", "rays through A with a span in A - A (expected none)", [] {
    auto t = std::make_shared<Torus>(Vec3(0.1, 0.2, 0.3), Vec3(1, 2, 3), 1, 0.3);
    return ExpectEmpty(CsgTree(*MakeDifference(Nodes(P(t), P(t)))),
                       RaysThrough(t->Bounds(), 1000, 66), TRange{0, kInf});
  });
}

}  // namespace csgrt::stability
