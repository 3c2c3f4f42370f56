// Cylinders and cones: coincident caps (the POV-Ray pitfall), grazing rays, apex rays, A - A.
#include <cmath>
#include <memory>
#include <random>

#include "csg/stability/cases.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"

namespace csgrt::stability {
namespace {

using ref::QVec;
NodePtr P(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "", bool known = false) {
  AddCase(v, "cylinder/cone", std::move(name), std::move(quantity), std::move(run), std::move(note),
          known);
}

StabilityMeasurement SelfDifference(std::shared_ptr<const Primitive> p, const Bounds3& region) {
  auto root = MakeDifference(Nodes(P(p), P(p)));
  return ExpectEmpty(CsgTree(*root), RaysThrough(region, 1000, 51), TRange{0, kInf});
}

// First-hit distance images of box{-1,1} - cylinder{-z..z, 0.5} (caps on the box faces), from
// an orthographic view down the axis and a perspective view; a speckle is a pixel whose first
// hit differs from the __float128 reference beyond the error model. Pixels whose reference
// answer changes when the cylinder radius moves by 1e-12 relative are ambiguous (on the circle)
// and are not counted.
StabilityMeasurement CapSpeckles(double capOffset) {
  auto root = MakeDifference(Nodes(
      P(std::make_shared<Box>(Vec3::Constant(-1), Vec3::Ones())),
      P(std::make_shared<Cylinder>(Vec3(0, 0, -1 - capOffset), Vec3(0, 0, 1 + capOffset), 0.5))));
  const CsgTree tree(*root);
  auto refWith = [&](double r) {
    return ref::MakeDifference(
        {ref::MakeBox(QVec(-1, -1, -1), QVec(1, 1, 1)),
         ref::MakeCone(QVec(0, 0, -1 - capOffset), QVec(0, 0, 1 + capOffset), r, r)});
  };
  const auto exact = refWith(0.5), inner = refWith(0.5 * (1 - 1e-12)),
             outer = refWith(0.5 * (1 + 1e-12));
  std::vector<Ray> rays;
  const int n = 160;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -1.2 + 2.4 * (i + 0.5) / n, y = -1.2 + 2.4 * (j + 0.5) / n;
      rays.push_back(Ray{Vec3(x, y, 3), Vec3(0, 0, -1)});  // down the axis onto the cap
      const Vec3 eye(2.2, 1.7, 3.1);
      const Vec3 target(x * 0.8, y * 0.8, 0.5);
      rays.push_back(Ray{eye, (target - eye).normalized()});
    }
  StabilityMeasurement m;
  m.bound = 0;
  size_t ambiguous = 0, hitsHole = 0;
  EvalScratch s;
  SpanList got;
  for (const Ray& r : rays) {
    auto first = [&](const ref::Solid& sol) {
      auto sp = RefSpans(sol, r, TRange{0, kInf});
      return sp.empty() ? kInf : ref::D(sp.front().in);
    };
    const double want = first(*exact);
    if (first(*inner) != first(*outer)) {
      ++ambiguous;
      continue;
    }
    tree.Spans(r, TRange{0, kInf}, got, s);
    const double t = got.empty() ? kInf : got[0].in.t;
    if (want > 3.5 || want == kInf) ++hitsHole;
    const double tol = got.empty() ? 0 : EndpointTolerance(tree, r, got[0].in, 3);
    if (!(t == want || std::abs(t - want) <= tol)) {
      if (m.observed == 0)
        m.detail = "first speckle: " + Describe(r) + " t=" + FmtFull(t) + " want " + FmtFull(want);
      ++m.observed;
    }
  }
  m.detail = std::to_string(rays.size()) + " pixels (" + std::to_string(hitsHole) +
             " through the hole), " + std::to_string(ambiguous) + " on the circle not counted" +
             (m.detail.empty() ? "" : "; " + m.detail);
  return m;
}

}  // namespace

void AddConeCases(std::vector<StabilityCase>& v) {
  const std::string emptyQ = "rays through A with a span in A - A (expected none)";
  Add(v, "a_minus_a_cylinder", emptyQ, [] {
    return SelfDifference(std::make_shared<Cylinder>(Vec3(0.1, -1, 0.3), Vec3(0.7, 1.2, -0.4), 0.6),
                          Bounds3(Vec3(-1, -2, -1), Vec3(2, 2, 1)));
  });
  Add(v, "a_minus_a_cone", emptyQ, [] {
    return SelfDifference(std::make_shared<Cone>(Vec3(0.1, -1, 0.3), Vec3(0.7, 1.2, -0.4), 0.9, 0),
                          Bounds3(Vec3(-1, -2, -1), Vec3(2, 2, 1)));
  });
  Add(v, "a_minus_a_halfspace", emptyQ, [] {
    return SelfDifference(std::make_shared<HalfSpace>(Vec3(1, 2, 3), 0.5),
                          Bounds3(Vec3(-2, -2, -2), Vec3(2, 2, 2)));
  });
  Add(
      v, "box_minus_cylinder_caps_on_faces", "speckle pixels in 2 first-hit images (51200 px)",
      [] { return CapSpeckles(0); },
      "POV-Ray's documented pitfall; OpenSCAD users lengthen the cutter by hand. No fudge here");
  Add(v, "cylinder_tangent_exact", "rays exactly tangent to the side that got a span", [] {
    const CsgTree tree(*P(std::make_shared<Cylinder>(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5)));
    std::vector<Ray> rays;
    for (double z : {-0.75, -0.25, 0.0, 0.5, 0.875})
      for (double y : {0.5, -0.5}) {
        rays.push_back(Ray{Vec3(-3, y, z), Vec3(1, 0, 0)});
        rays.push_back(Ray{Vec3(y, 3, z), Vec3(0, -1, 0)});
        rays.push_back(Ray{Vec3(-3, y, -2), Vec3(1, 0, 0.5)});  // oblique, still tangent
      }
    return ExpectEmpty(tree, rays);
  });
  Add(v, "cylinder_grazing_1e-4_to_1e-14", "max |dt|*cos(theta) vs __float128, in ulp(5)", [] {
    const CsgTree tree(*P(std::make_shared<Cylinder>(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5)));
    const auto solid = ref::MakeCone(QVec(0, 0, -1), QVec(0, 0, 1), 0.5, 0.5);
    std::mt19937_64 rng(52);
    std::uniform_real_distribution<double> u(-0.9, 0.9), ang(0, 2 * kPi);
    std::vector<Ray> rays;
    for (int k = 4; k <= 14; ++k)
      for (int i = 0; i < 20; ++i) {
        const double a = ang(rng), b = 0.5 * (1 - std::pow(10.0, -k));
        const Vec3 dir(-std::sin(a), std::cos(a), 0.2 * u(rng));
        const Vec3 foot(b * std::cos(a), b * std::sin(a), 0.5 * u(rng));
        rays.push_back(Ray{foot - 4 * dir, dir});
      }
    // kRoundings: the side is solved in the cone's local frame (a rotation, a quadratic).
    return NormalUlpMeasurement(CompareWithReference(tree, *solid, rays, TRange{0, kInf}, 5),
                                kRoundings);
  });
  Add(v, "cylinder_far_1e6", "max |dt|*cos(theta) vs __float128, in ulp(1e6)", [] {
    const Vec3 c(1e6, -3e5, 2e5);
    const CsgTree tree(
        *P(std::make_shared<Cylinder>(c - Vec3(0.3, 0.5, 0.8), c + Vec3(0.3, 0.5, 0.8), 0.4)));
    const auto solid =
        ref::MakeCone(QVec(c - Vec3(0.3, 0.5, 0.8)), QVec(c + Vec3(0.3, 0.5, 0.8)), 0.4, 0.4);
    std::mt19937_64 rng(53);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    std::vector<Ray> rays;
    for (int i = 0; i < 300; ++i)
      rays.push_back(Ray{Vec3::Zero(), (c + Vec3(u(rng), u(rng), u(rng))).normalized()});
    return NormalUlpMeasurement(CompareWithReference(tree, *solid, rays, TRange{0, kInf}, 1.2e6),
                                kRoundings);
  });
  Add(
      v, "cone_rays_through_apex", "rays wrong vs __float128 reference (aimed at the apex)",
      [] {
        const CsgTree tree(*P(std::make_shared<Cone>(Vec3(0, 0, -1), Vec3(0, 0, 1), 1, 0)));
        const auto solid = ref::MakeCone(QVec(0, 0, -1), QVec(0, 0, 1), 1, 0);
        std::mt19937_64 rng(54);
        std::vector<Ray> rays{Ray{Vec3(0, 0, 3), Vec3(0, 0, -1)}};
        for (int i = 0; i < 1000; ++i) {
          const Vec3 d = RandomDirection(rng);
          rays.push_back(Ray{Vec3(0, 0, 1) - 3 * d, d});
        }
        // The apex is a point: lines through it touch or cross there (mergeSlivers).
        return MismatchMeasurement(
            CompareWithReference(tree, *solid, rays, TRange{0, kInf}, 4, kRoundings, true));
      },
      "was a known failure: a line through the apex outside the cone's angle has a double root "
      "there, and solved around the axis midpoint the roots split into a spurious span ~3e-8 "
      "long, e.g. Cone((0,0,-1),(0,0,1),1,0), "
      "o=(-0.28126210200298479,1.4236576902270228,3.6256599953219992), "
      "d=(0.093754034000994926,-0.47455256340900759,-0.87521999844066645) -> "
      "[3.0000000000000004, 3.0000000343549589]; primitives/cone.cpp now solves a cone with an "
      "apex around the apex");

  // Stacked cylinders 1e6 from the origin: A built in place, B of the same radius built at the
  // origin and translated onto A's top face. In exact arithmetic they share the face; in
  // doubles the two caps' t differ by ulps of 1e6 on oblique rays.
  struct Stacked {
    Vec3 base = Vec3(1e6 + 0.3, 1e6 - 0.2, 1e6 + 0.1);
    NodePtr A(double r) const { return P(std::make_shared<Cylinder>(base, Top(), r)); }
    NodePtr B(double r) const {
      return Transformed(P(std::make_shared<Cylinder>(Vec3::Zero(), Vec3(0, 0, 1), r)),
                         Transform::Translate(Top()));
    }
    Vec3 Top() const { return base + Vec3(0, 0, 1); }
    // Oblique rays through the shared face, within 0.9 of its radius.
    std::vector<Ray> SeamRays(uint64_t seed) const {
      std::mt19937_64 rng(seed);
      std::uniform_real_distribution<double> u(-0.9 / std::sqrt(2.0), 0.9 / std::sqrt(2.0));
      std::vector<Ray> rays;
      while (rays.size() < 2000) {
        const Vec3 d = RandomDirection(rng);
        if (std::abs(d.z()) < 0.05) continue;
        rays.push_back(Ray{Top() + Vec3(u(rng), u(rng), 0) - 4 * d, d});
      }
      return rays;
    }
  };
  Add(v, "stacked_cylinders_far_1e6_union",
      "rays wrong vs __float128 reference (one span where the solid is one)", [] {
        const Stacked s;
        const CsgTree tree(*MakeUnion(Nodes(s.A(1), s.B(1))));
        const auto solid = ref::MakeCone(QVec(s.base), QVec(s.base + Vec3(0, 0, 2)), 1, 1);
        std::vector<Ray> rays = s.SeamRays(55);
        const std::vector<Ray> more = RaysThrough(tree.Bounds(), 1000, 56);
        rays.insert(rays.end(), more.begin(), more.end());
        return MismatchMeasurement(
            CompareWithReference(tree, *solid, rays, TRange{0, kInf}, 1e6, kRoundings));
      });
  Add(v, "stacked_cylinders_far_1e6_cut", "rays with a span in T - A - B (expected none)", [] {
    // T, one cylinder as tall as both, minus A and B, wider: a gap between A and B would leave
    // a sliver of T (a speckle).
    const Stacked s;
    const CsgTree tree(*MakeDifference(Nodes(
        P(std::make_shared<Cylinder>(s.base, s.base + Vec3(0, 0, 2), 1)), s.A(1.5), s.B(1.5))));
    return ExpectEmpty(tree, s.SeamRays(57), TRange{0, kInf});
  });
}

}  // namespace csgrt::stability
