// The classic figure ((cube n sphere) - three cylinders, as examples/classic.json) moved far
// away and scaled, and secondary rays from every visible hit point of example scenes.
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"

namespace csgrt::stability {
namespace {

using ref::QVec;
NodePtr P(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "", bool known = false) {
  AddCase(v, "scene", std::move(name), std::move(quantity), std::move(run), std::move(note), known);
}

NodePtr Classic() {
  std::vector<NodePtr> cyl;
  for (int a = 0; a < 3; ++a) {
    Vec3 p = Vec3::Zero();
    p[a] = 2;
    cyl.push_back(P(std::make_shared<Cylinder>(-p, p, 0.55)));
  }
  return MakeDifference(
      Nodes(MakeIntersection(Nodes(P(std::make_shared<Box>(Vec3::Constant(-1), Vec3::Ones())),
                                   P(std::make_shared<Sphere>(Vec3::Zero(), 1.35)))),
            MakeUnion(std::move(cyl))));
}

ref::SolidPtr ClassicRef() {
  std::vector<ref::SolidPtr> cyl;
  for (int a = 0; a < 3; ++a) {
    Vec3 p = Vec3::Zero();
    p[a] = 2;
    cyl.push_back(ref::MakeCone(QVec(-p), QVec(p), 0.55, 0.55));
  }
  return ref::MakeDifference({ref::MakeIntersection({ref::MakeBox(QVec(-1, -1, -1), QVec(1, 1, 1)),
                                                     ref::MakeSphere(QVec(0, 0, 0), 1.35)}),
                              ref::MakeUnion(cyl)});
}

// Camera rays of classic.json's view (eye (3.6, 2.8, 4.4), looking at the origin).
std::vector<Ray> ClassicView(int n, double scale = 1, const Vec3& shift = Vec3::Zero()) {
  const Vec3 eye(3.6, 2.8, 4.4);
  const Vec3 w = (-eye).normalized(), u = w.cross(Vec3(0, 1, 0)).normalized(), vv = u.cross(w);
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = 0.3 * (2.0 * (i + 0.5) / n - 1), y = 0.3 * (2.0 * (j + 0.5) / n - 1);
      rays.push_back(Ray{eye * scale + shift, (w + x * u + y * vv) * scale});
    }
  return rays;
}

StabilityMeasurement MovedClassic(double scale, const Vec3& shift) {
  const Transform t = Transform::Translate(shift) * Transform::Scale(Vec3::Constant(scale));
  const CsgTree tree(*Transformed(Classic(), t));
  const auto solid = ref::MakeScaledTranslated(ClassicRef(), scale, QVec(shift));
  return MismatchMeasurement(CompareWithReference(tree, *solid, ClassicView(120, scale, shift),
                                                  TRange{0, kInf},
                                                  2 * scale + shift.cwiseAbs().maxCoeff()));
}

// Secondary (shadow) rays from every visible hit: the renderer's rule, CsgTree::Occluded. A
// self-hit is a blocker on the ray's own leaf within 1e-9 of the scene's size of the origin:
// the rule uses no epsilon, the count only needs to tell a re-hit at t ~ 0 from a real one.
StabilityMeasurement SelfHits(const Node& root, const std::vector<Ray>& primary) {
  const CsgTree tree(root);
  const double size = tree.Bounds().Diagonal().norm();
  const Vec3 lights[4] = {Vec3(6, 9, 7), Vec3(-8, 3, 2), Vec3(1, -9, 5), Vec3(0.3, 0.2, 12)};
  EvalScratch s;
  SpanList spans;
  size_t hits = 0, shadow = 0, self = 0;
  std::string first;
  std::mt19937_64 rng(81);
  for (const Ray& r : primary) {
    tree.Spans(r, TRange{0, kInf}, spans, s);
    if (spans.empty() || !spans[0].in.IsSurface()) continue;
    ++hits;
    const Boundary& b = spans[0].in;
    const Vec3 p = r.At(b.t), n = tree.WorldNormal(r, b);
    std::vector<Vec3> dirs;
    for (const Vec3& l : lights) dirs.push_back(l * (size / 4) - p);
    for (int k = 0; k < 4; ++k) {  // random directions on the lit side, as for soft shadows
      Vec3 d = RandomDirection(rng);
      if (d.dot(n) < 0) d = -d;
      dirs.push_back(d * size);
    }
    for (const Vec3& d : dirs) {
      if (d.dot(n) <= 0) continue;  // the surface faces away: no shadow ray
      ++shadow;
      Boundary blocker;
      const Ray sr{p, d};
      if (tree.Occluded(sr, 1, b.leaf, s, &blocker) && blocker.leaf == b.leaf &&
          std::abs(blocker.t) * d.norm() <= 1e-9 * size) {
        if (!self)
          first = "first: from " + ToString(p) + " along " + ToString(d) +
                  " blocked at t=" + FmtFull(blocker.t);
        ++self;
      }
    }
  }
  return StabilityMeasurement{static_cast<double>(self), 0,
                              std::to_string(hits) + " visible hits, " + std::to_string(shadow) +
                                  " shadow rays" + (first.empty() ? "" : "; " + first)};
}

}  // namespace

void AddSceneCases(std::vector<StabilityCase>& v) {
  const std::string q = "classic-view rays (14400) wrong vs __float128 reference";
  Add(v, "classic_translated_1e6", q, [] { return MovedClassic(1, Vec3(1e6, -1e6, 1e6)); });
  Add(v, "classic_scaled_1e-5", q, [] { return MovedClassic(1e-5, Vec3::Zero()); });
  Add(v, "classic_scaled_1e5", q, [] { return MovedClassic(1e5, Vec3::Zero()); });
  Add(v, "classic_scaled_1e5_translated_1e6", q,
      [] { return MovedClassic(1e5, Vec3(1e6, 1e6, -1e6)); });
  Add(v, "classic_scaled_2^-17_bitwise", "rays whose spans differ at all from the unscaled scene",
      [] {
        // A power-of-two scale is exact in floating point: the spans must be bitwise the same.
        const double s = std::ldexp(1.0, -17);
        const CsgTree a(*Classic()),
            b(*Transformed(Classic(), Transform::Scale(Vec3::Constant(s))));
        const std::vector<Ray> ra = ClassicView(120), rb = ClassicView(120, s);
        StabilityMeasurement m;
        for (size_t i = 0; i < ra.size(); ++i) {
          const SpanList x = Eval(a, ra[i]), y = Eval(b, rb[i]);
          bool same = x.size() == y.size();
          for (size_t k = 0; same && k < x.size(); ++k)
            same = x[k].in.t == y[k].in.t && x[k].out.t == y[k].out.t;
          if (!same) {
            if (m.observed == 0) m.detail = x.ToString() + " vs " + y.ToString();
            ++m.observed;
          }
        }
        return m;
      });
  Add(v, "self_hits_classic", "shadow rays from visible hits that re-hit their own surface",
      [] { return SelfHits(*Classic(), ClassicView(100)); });
  Add(v, "self_hits_classic_far_1e6", "shadow rays from visible hits that re-hit their own surface",
      [] {
        const Vec3 shift(1e6, -1e6, 1e6);
        return SelfHits(*Transformed(Classic(), Transform::Translate(shift)),
                        ClassicView(100, 1, shift));
      });
  Add(v, "self_hits_cube_minus_spheres",
      "shadow rays from visible hits that re-hit their own surface", [] {
        std::vector<NodePtr> kids;
        kids.push_back(P(std::make_shared<Box>(Vec3::Constant(-1), Vec3::Ones())));
        std::mt19937_64 rng(82);
        std::uniform_real_distribution<double> u(-1, 1), r(0.05, 0.25);
        for (int i = 0; i < 200; ++i)
          kids.push_back(P(std::make_shared<Sphere>(Vec3(u(rng), u(rng), u(rng)), r(rng))));
        return SelfHits(*MakeDifference(std::move(kids)), ClassicView(100));
      });
  Add(v, "self_hits_torus_and_thin_torus",
      "shadow rays from visible hits that re-hit their own surface", [] {
        auto root =
            MakeUnion(Nodes(P(std::make_shared<Torus>(Vec3::Zero(), Vec3(0, 1, 0), 1, 0.3)),
                            P(std::make_shared<Torus>(Vec3(0, 0.5, 0), Vec3(1, 1, 0), 0.8, 1e-3))));
        return SelfHits(*root, ClassicView(100));
      });
}

}  // namespace csgrt::stability
