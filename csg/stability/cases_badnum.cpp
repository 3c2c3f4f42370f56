// Bad numbers: NaN and infinite ray components, zero and underflowing directions, NaN ranges,
// huge finite coordinates. The answer is no spans (or valid spans), never a crash.
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"

namespace csgrt::stability {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Invalid rays: one bad component in o or d, or a direction that is zero or squares to zero.
std::vector<Ray> BadRays() {
  std::vector<Ray> rays;
  const Ray good{Vec3(-5, 0.1, 0.2), Vec3(1, 0.01, 0.02)};
  for (double bad : {kNaN, kInf, -kInf})
    for (int i = 0; i < 6; ++i) {
      Ray r = good;
      (i < 3 ? r.o : r.d)[i % 3] = bad;
      rays.push_back(r);
    }
  rays.push_back(Ray{good.o, Vec3::Zero()});
  rays.push_back(Ray{good.o, Vec3(-0.0, 0.0, -0.0)});
  rays.push_back(Ray{good.o, Vec3(1e-170, 0, 0)});  // |d|^2 underflows to 0
  rays.push_back(Ray{Vec3::Constant(kNaN), Vec3::Constant(kNaN)});
  return rays;
}

// Valid but extreme rays: the answer may be empty or not, but must be a valid list.
std::vector<Ray> ExtremeRays() {
  return {Ray{Vec3(-1e300, 0, 0), Vec3(1, 0, 0)},    Ray{Vec3(-1e308, 1e308, 0), Vec3(1, -1, 0)},
          Ray{Vec3(-5, 0, 0), Vec3(1e300, 1, 0)},    Ray{Vec3(-5, 0, 0), Vec3(1e-150, 0, 0)},
          Ray{Vec3(-5, 0, 0), Vec3(4.9e-324, 0, 0)}, Ray{Vec3(0, 0, 0), Vec3(1e-300, 1e-300, 0)},
          Ray{Vec3(-5, 0, 0), Vec3(1, 1e-300, 0)}};
}

std::vector<std::shared_ptr<const Primitive>> AllPrimitives() {
  std::vector<std::shared_ptr<const Primitive>> p{
      std::make_shared<Sphere>(Vec3::Zero(), 1),
      std::make_shared<Box>(Vec3::Constant(-1), Vec3::Ones())};
  p.push_back(std::make_shared<Cylinder>(Vec3(0, 0, -1), Vec3(0, 0, 1), 0.5));
  p.push_back(std::make_shared<Cone>(Vec3(0, 0, -1), Vec3(0, 0, 1), 1, 0));
  p.push_back(std::make_shared<Torus>(Vec3::Zero(), Vec3(0, 0, 1), 1, 0.25));
  return p;
}

}  // namespace

void AddBadNumberCases(std::vector<StabilityCase>& v) {
  AddCase(v, "badnum", "badnum_invalid_rays_tree",
          "invalid rays (NaN/inf/zero d) given spans by CsgTree::Spans", [] {
            std::vector<NodePtr> kids;
            for (auto& p : AllPrimitives()) kids.push_back(MakePrimitive(p));
            auto root =
                MakeDifference(Nodes(MakeUnion(std::move(kids)),
                                     MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 1), 0.3))));
            const CsgTree tree(*root);
            StabilityMeasurement m = ExpectEmpty(tree, BadRays());
            // NaN t-windows too, with a good ray.
            for (TRange range : {TRange{kNaN, kInf}, TRange{0, kNaN}, TRange{kInf, kInf}})
              if (!Eval(tree, Ray{Vec3(-5, 0.1, 0.2), Vec3(1, 0, 0)}, range).empty()) ++m.observed;
            return m;
          });
  AddCase(v, "badnum", "badnum_invalid_rays_primitives",
          "invalid rays given spans by Primitive::Spans (each primitive)", [] {
            StabilityMeasurement m;
            m.bound = 0;
            size_t n = 0;
            std::string per;
            for (auto& p : AllPrimitives()) {
              const double before = m.observed;
              for (const Ray& r : BadRays()) {
                SpanList s;
                p->Spans(r, TRange{-kInf, kInf}, 0, s);
                ++n;
                if (!s.empty()) {
                  if (m.observed == 0)
                    m.detail = std::string(p->Name()) + ": " + Describe(r) + " -> " + s.ToString();
                  ++m.observed;
                }
              }
              per += std::string(" ") + p->Name() + ":" +
                     std::to_string(static_cast<int>(m.observed - before));
            }
            m.detail = std::to_string(n) + " calls, failures per primitive" + per + "; " + m.detail;
            return m;
          });
  AddCase(v, "badnum", "badnum_extreme_finite_rays",
          "extreme finite rays (1e308, 5e-324) giving an invalid list", [] {
            StabilityMeasurement m;
            m.bound = 0;
            for (auto& p : AllPrimitives()) {
              const CsgTree tree(*MakePrimitive(p));
              for (const Ray& r : ExtremeRays())
                for (TRange range : {TRange{0, kInf}, TRange{-kInf, kInf}}) {
                  const SpanList s = Eval(tree, r, range);
                  if (!s.IsValid()) {
                    if (m.observed == 0)
                      m.detail =
                          std::string(p->Name()) + ": " + Describe(r) + " -> " + s.ToString();
                    ++m.observed;
                  }
                }
            }
            return m;
          });
}

}  // namespace csgrt::stability
