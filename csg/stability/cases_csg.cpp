// Coincident faces, shared faces, tangent solids and thin walls, with spheres and boxes.
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

namespace csgrt::stability {
namespace {

using ref::QVec;

std::shared_ptr<Box> B(const Vec3& lo, const Vec3& hi) { return std::make_shared<Box>(lo, hi); }
std::shared_ptr<Sphere> S(const Vec3& c, double r) { return std::make_shared<Sphere>(c, r); }
NodePtr P(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }
ref::SolidPtr RB(const Vec3& lo, const Vec3& hi) { return ref::MakeBox(QVec(lo), QVec(hi)); }
ref::SolidPtr RS(const Vec3& c, double r) { return ref::MakeSphere(QVec(c), r); }

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "", bool known = false) {
  AddCase(v, "csg", std::move(name), std::move(quantity), std::move(run), std::move(note), known);
}

// csgrt against the reference on random rays through the box around the solid, plus extra rays.
StabilityMeasurement Versus(const Node& root, const ref::Solid& solid, std::vector<Ray> extra,
                            size_t n, uint64_t seed, bool mergeSlivers = false) {
  const CsgTree tree(root);
  Bounds3 b = tree.Bounds();
  std::vector<Ray> rays = RaysThrough(b, n, seed);
  rays.insert(rays.end(), extra.begin(), extra.end());
  return MismatchMeasurement(CompareWithReference(tree, solid, rays, TRange{0, kInf},
                                                  b.Diagonal().norm() + b.Scale(), kRoundings,
                                                  mergeSlivers));
}

// Axis-aligned rays through a grid of points, along each axis both ways.
std::vector<Ray> AxisRays(const Bounds3& b, int n) {
  std::vector<Ray> rays;
  const Vec3 size = b.Diagonal();
  for (int axis = 0; axis < 3; ++axis)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (double sign : {-1.0, 1.0}) {
          Vec3 o = b.lo;
          o[(axis + 1) % 3] += size[(axis + 1) % 3] * i / n;
          o[(axis + 2) % 3] += size[(axis + 2) % 3] * j / n;
          o[axis] = sign > 0 ? b.lo[axis] - 1 : b.hi[axis] + 1;
          Vec3 d = Vec3::Zero();
          d[axis] = sign;
          rays.push_back(Ray{o, d});
        }
  return rays;
}

StabilityMeasurement SelfDifference(std::shared_ptr<const Primitive> p, const Transform& t) {
  auto root = MakeDifference(Nodes(Transformed(P(p), t), Transformed(P(p), t)));
  const CsgTree tree(*root);
  Bounds3 b = t.Apply(p->Bounds());
  return ExpectEmpty(tree, RaysThrough(b, 1000, 11), TRange{0, kInf});
}

}  // namespace

void AddCsgCases(std::vector<StabilityCase>& v) {
  const std::string emptyQ = "rays through A with a span in A - A (expected none)";
  const Transform tilt = Transform::Translate(Vec3(0.3, -0.2, 0.1)) *
                         Transform::Rotate(Vec3(1, 2, 3), 37) * Transform::Scale(Vec3(1, 2, 0.5));
  Add(v, "a_minus_a_sphere", emptyQ,
      [] { return SelfDifference(S(Vec3(0.1, 0.2, 0.3), 1.5), Transform()); });
  Add(v, "a_minus_a_box", emptyQ,
      [] { return SelfDifference(B(Vec3(-1, -2, -3), Vec3(1, 0.5, 3)), Transform()); });
  Add(v, "a_minus_a_sphere_transformed", emptyQ,
      [tilt] { return SelfDifference(S(Vec3(0.1, 0.2, 0.3), 1.5), tilt); });
  Add(v, "a_minus_a_box_transformed", emptyQ,
      [tilt] { return SelfDifference(B(Vec3(-1, -2, -3), Vec3(1, 0.5, 3)), tilt); });
  Add(v, "a_minus_a_box_separate_objects", emptyQ, [] {
    // Two equal boxes built separately: same floats, so the same slab quotients.
    auto root = MakeDifference(
        Nodes(P(B(Vec3(-1, -2, -3), Vec3(1, 0.5, 3))), P(B(Vec3(-1, -2, -3), Vec3(1, 0.5, 3)))));
    return ExpectEmpty(CsgTree(*root),
                       RaysThrough(Bounds3(Vec3(-1, -2, -3), Vec3(1, 0.5, 3)), 1000, 12),
                       TRange{0, kInf});
  });
  Add(
      v, "a_minus_a_sphere_built_differently", emptyQ,
      [] {
        // sphere(c, 3) minus the unit sphere scaled by 3 and moved to c: equal solids, different
        // floats. Exact answer: empty.
        const Vec3 c(0.1, 0.2, 0.3);
        auto root =
            MakeDifference(Nodes(P(S(c, 3)), Transformed(P(S(Vec3::Zero(), 1)),
                                                         Transform::Translate(c) *
                                                             Transform::Scale(Vec3::Constant(3)))));
        return ExpectEmpty(CsgTree(*root),
                           RaysThrough(Bounds3(c.array() - 3, c.array() + 3), 1000, 13),
                           TRange{0, kInf});
      },
      "was a known failure: two roundings of one sphere left ulp-wide slivers; each span end "
      "now carries a bound on its rounding error (span.h) and the difference drops a sliver "
      "whose ends lie on different leaves within their bounds");

  // Box minus a box that shares one, two or three of its faces.
  const Bounds3 unit(Vec3::Zero(), Vec3::Ones());
  struct Pocket {
    const char* name;
    Vec3 lo, hi;
  };
  for (const Pocket& k :
       {Pocket{"box_minus_box_sharing_1_face", Vec3(.25, .25, .5), Vec3(.75, .75, 1)},
        Pocket{"box_minus_box_sharing_2_faces", Vec3(.25, .5, .5), Vec3(.75, 1, 1)},
        Pocket{"box_minus_box_sharing_3_faces", Vec3(.5, .5, .5), Vec3(1, 1, 1)}}) {
    Add(v, k.name, "rays wrong vs __float128 reference (random + grid on shared faces)", [k, unit] {
      auto root = MakeDifference(Nodes(P(B(Vec3::Zero(), Vec3::Ones())), P(B(k.lo, k.hi))));
      auto solid = ref::MakeDifference({RB(Vec3::Zero(), Vec3::Ones()), RB(k.lo, k.hi)});
      // Grid rays at irrational-ish offsets (not in any face plane) crossing the shared faces.
      std::vector<Ray> extra =
          AxisRays(Bounds3(Vec3::Constant(0.0137), Vec3::Constant(0.9871)), 16);
      return Versus(*root, *solid, extra, 3000, 21);
    });
  }
  Add(v, "box_minus_box_pocket_axis_rays", "max |dt| vs closed form (C3: [1.5,2] and [1,2])", [] {
    auto root = MakeDifference(
        Nodes(P(B(Vec3::Zero(), Vec3::Ones())), P(B(Vec3(.25, .25, .5), Vec3(.75, .75, 1)))));
    const CsgTree tree(*root);
    const SpanList a = Eval(tree, Ray{Vec3(0.5, 0.5, 2), Vec3(0, 0, -1)});
    const SpanList b = Eval(tree, Ray{Vec3(0.1, 0.5, 2), Vec3(0, 0, -1)});
    StabilityMeasurement m;
    m.bound = 0;
    m.detail = a.ToString() + " " + b.ToString();
    if (a.size() != 1 || b.size() != 1) {
      m.observed = kInf;
      return m;
    }
    m.observed = std::max({std::abs(a[0].in.t - 1.5), std::abs(a[0].out.t - 2),
                           std::abs(b[0].in.t - 1), std::abs(b[0].out.t - 2)});
    return m;
  });

  Add(v, "union_boxes_sharing_face", "rays wrong vs reference (one span, no inner surface)", [] {
    auto root =
        MakeUnion(Nodes(P(B(Vec3::Zero(), Vec3::Ones())), P(B(Vec3(1, 0, 0), Vec3(2, 1, 1)))));
    auto solid = ref::MakeUnion({RB(Vec3::Zero(), Vec3::Ones()), RB(Vec3(1, 0, 0), Vec3(2, 1, 1))});
    std::vector<Ray> extra;
    for (double y : {0.1, 0.5, 0.9})
      for (double z : {0.1, 0.5, 0.9}) {
        extra.push_back(Ray{Vec3(-1, y, z), Vec3(1, 0, 0)});
        extra.push_back(Ray{Vec3(3, y, z), Vec3(-1, 0, 0)});
      }
    return Versus(*root, *solid, extra, 3000, 22);
  });
  Add(v, "intersection_boxes_touching_face", emptyQ + " (A n B, touching)", [] {
    auto root = MakeIntersection(
        Nodes(P(B(Vec3::Zero(), Vec3::Ones())), P(B(Vec3(1, 0, 0), Vec3(2, 1, 1)))));
    return ExpectEmpty(CsgTree(*root), RaysThrough(Bounds3(Vec3::Zero(), Vec3(2, 1, 1)), 2000, 23));
  });
  Add(v, "origin_on_shared_face", "rays from the inner face of A u B not inside at t=0+", [] {
    auto root =
        MakeUnion(Nodes(P(B(Vec3::Zero(), Vec3::Ones())), P(B(Vec3(1, 0, 0), Vec3(2, 1, 1)))));
    const CsgTree tree(*root);
    std::mt19937_64 rng(24);
    StabilityMeasurement m;
    m.bound = 0;
    for (int i = 0; i < 1000; ++i) {
      const Ray r{Vec3(1, 0.5, 0.5), RandomDirection(rng)};
      const SpanList s = Eval(tree, r);
      if (s.empty() || s[0].in.t != 0) {
        if (m.observed == 0) m.detail = Describe(r) + " gave " + s.ToString();
        ++m.observed;
      }
    }
    return m;
  });

  // Tangent solids.
  Add(v, "tangent_spheres_union", "rays wrong vs reference (through the touching point)", [] {
    auto root = MakeUnion(Nodes(P(S(Vec3(-1, 0, 0), 1)), P(S(Vec3(1, 0, 0), 1))));
    auto solid = ref::MakeUnion({RS(Vec3(-1, 0, 0), 1), RS(Vec3(1, 0, 0), 1)});
    std::mt19937_64 rng(25);
    std::vector<Ray> extra{Ray{Vec3(-3, 0, 0), Vec3(1, 0, 0)}, Ray{Vec3(0, -3, 0), Vec3(0, 1, 0)},
                           Ray{Vec3(0, 0, 3), Vec3(0, 0, -1)}};
    for (int i = 0; i < 500; ++i) {
      const Vec3 d = RandomDirection(rng);
      extra.push_back(Ray{-3 * d, d});  // through the touching point
    }
    return Versus(*root, *solid, extra, 1000, 26, true);
  });
  Add(v, "tangent_spheres_intersection", emptyQ + " (spheres touching at a point)", [] {
    auto root = MakeIntersection(Nodes(P(S(Vec3(-1, 0, 0), 1)), P(S(Vec3(1, 0, 0), 1))));
    std::vector<Ray> rays =
        RaysThrough(Bounds3(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)), 1000, 27);
    rays.push_back(Ray{Vec3(-3, 0, 0), Vec3(1, 0, 0)});
    return ExpectEmpty(CsgTree(*root), rays);
  });
  Add(v, "sphere_touching_box_face", "rays wrong vs reference (union, through the contact)", [] {
    auto root = MakeUnion(Nodes(P(B(Vec3(-1, -1, 0), Vec3(1, 1, 1))), P(S(Vec3(0, 0, 2), 1))));
    auto solid = ref::MakeUnion({RB(Vec3(-1, -1, 0), Vec3(1, 1, 1)), RS(Vec3(0, 0, 2), 1)});
    std::mt19937_64 rng(28);
    std::vector<Ray> extra{Ray{Vec3(0, 0, 5), Vec3(0, 0, -1)}, Ray{Vec3(-3, 0, 1), Vec3(1, 0, 0)}};
    for (int i = 0; i < 500; ++i) {
      const Vec3 d = RandomDirection(rng);
      extra.push_back(Ray{Vec3(0, 0, 1) - 4 * d, d});
    }
    return Versus(*root, *solid, extra, 1000, 29, true);
  });

  // Thin walls.
  Add(v, "thin_wall_hollow_box_1e-6", "rays wrong vs reference (walls 1e-6 thick)", [] {
    const double w = 1e-6;
    auto root = MakeDifference(
        Nodes(P(B(Vec3::Zero(), Vec3::Ones())), P(B(Vec3::Constant(w), Vec3::Constant(1 - w)))));
    auto solid = ref::MakeDifference(
        {RB(Vec3::Zero(), Vec3::Ones()), RB(Vec3::Constant(w), Vec3::Constant(1 - w))});
    return Versus(*root, *solid, AxisRays(Bounds3(Vec3::Constant(0.01), Vec3::Constant(0.99)), 8),
                  3000, 30);
  });
  Add(v, "thin_wall_sphere_shell_1e-6", "rays wrong vs reference (shell 1e-6 thick)", [] {
    auto root = MakeDifference(Nodes(P(S(Vec3::Zero(), 1)), P(S(Vec3::Zero(), 1 - 1e-6))));
    auto solid = ref::MakeDifference({RS(Vec3::Zero(), 1), RS(Vec3::Zero(), 1 - 1e-6)});
    return Versus(*root, *solid, {}, 3000, 31);
  });
  Add(v, "thin_skin_1e-12_kept", "rays wrong vs reference (C6: skin 1e-12 under the top)", [] {
    auto root = MakeDifference(Nodes(P(B(Vec3::Zero(), Vec3::Ones())),
                                     P(B(Vec3(.25, .25, .5), Vec3(.75, .75, 1 - 1e-12)))));
    auto solid = ref::MakeDifference(
        {RB(Vec3::Zero(), Vec3::Ones()), RB(Vec3(.25, .25, .5), Vec3(.75, .75, 1 - 1e-12))});
    return Versus(*root, *solid, AxisRays(Bounds3(Vec3::Constant(0.3), Vec3::Constant(0.7)), 8),
                  1000, 32);
  });
  Add(v, "near_coincident_shell_1e-15", "invalid span lists (inverted, NaN, unsorted)", [] {
    auto root = MakeDifference(Nodes(P(S(Vec3::Zero(), 1)), P(S(Vec3::Zero(), 1 - 1e-15))));
    const CsgTree tree(*root);
    StabilityMeasurement m;
    m.bound = 0;
    for (const Ray& r : RaysThrough(tree.Bounds(), 3000, 33))
      if (!Eval(tree, r).IsValid()) ++m.observed;
    return m;
  });
  Add(v, "nested_shells", "max |dt| vs closed form (D4: s10-s9 u s8-s7 ...)", [] {
    std::vector<NodePtr> kids;
    for (int k = 10; k >= 2; k -= 2)
      kids.push_back(MakeDifference(Nodes(P(S(Vec3::Zero(), k)), P(S(Vec3::Zero(), k - 1)))));
    const CsgTree tree(*MakeUnion(std::move(kids)));
    const SpanList s = Eval(tree, Ray{Vec3(-20, 0, 0), Vec3(1, 0, 0)});
    StabilityMeasurement m;
    m.bound = 0;  // exact: every root is an integer computed from exact integers
    m.detail = s.ToString();
    if (s.size() != 10) return StabilityMeasurement{kInf, 0, s.ToString()};
    for (int i = 0; i < 5; ++i) {
      const double k = 10 - 2 * i;
      m.observed =
          std::max({m.observed, std::abs(s[i].in.t - (20 - k)), std::abs(s[i].out.t - (21 - k)),
                    std::abs(s[9 - i].in.t - (19 + k)), std::abs(s[9 - i].out.t - (20 + k))});
    }
    return m;
  });
}

}  // namespace csgrt::stability
