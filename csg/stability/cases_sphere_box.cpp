// Spheres far, tiny, huge and grazed; boxes shot along their faces, edges and vertices.
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

namespace csgrt::stability {
namespace {

CsgTree One(std::shared_ptr<const Primitive> p) { return CsgTree(*MakePrimitive(std::move(p))); }

Vec3 Perpendicular(const Vec3& u, std::mt19937_64& rng) {
  Vec3 v;
  do v = RandomDirection(rng).cross(u);
  while (v.squaredNorm() < 1e-3);
  return v.normalized();
}

// A unit-radius-scaled sphere of radius r at distance D in a random direction, shot from the
// origin at perpendicular offsets b in [0, bMax] r. Error along the normal in ulp(D).
StabilityMeasurement FarSphere(double D, double r, double bMax, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ub(0, bMax);
  Comparison total;
  for (int i = 0; i < 200; ++i) {
    const Vec3 u = RandomDirection(rng);
    const Vec3 c = D * u;
    const Sphere s(c, r);
    const CsgTree tree(*MakePrimitive(std::make_shared<Sphere>(c, r)));
    const Vec3 aim = c + ub(rng) * r * Perpendicular(u, rng);
    const Ray ray{Vec3::Zero(), aim.normalized()};
    const Comparison one =
        CompareWithReference(tree, *ref::MakeSphere(ref::QVec(c), r), {ray}, TRange{0, kInf}, D);
    total.rays += one.rays;
    total.countMismatches += one.countMismatches;
    if (one.worstNormalUlps > total.worstNormalUlps || (one.countMismatches && total.worst.empty()))
      total.worst = one.worst;
    total.worstNormalUlps = std::max(total.worstNormalUlps, one.worstNormalUlps);
    total.worstAbs = std::max(total.worstAbs, one.worstAbs);
  }
  return NormalUlpMeasurement(total, 8);
}

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "") {
  AddCase(v, "sphere/box", std::move(name), std::move(quantity), std::move(run), std::move(note));
}

}  // namespace

void AddSphereBoxCases(std::vector<StabilityCase>& v) {
  const std::string ulpQ = "max |dt|*cos(theta) vs __float128, in ulp(distance)";
  Add(v, "sphere_far_1e4", ulpQ, [] { return FarSphere(1e4, 1, 0.9, 1); });
  Add(v, "sphere_far_1e6", ulpQ, [] { return FarSphere(1e6, 1, 0.9, 2); });
  Add(
      v, "sphere_far_1e8", ulpQ, [] { return FarSphere(1e8, 1, 0.9, 3); },
      "the textbook discriminant misses 175 of 2000 hits here (notes A.1)");
  Add(v, "sphere_tiny_r1e-7", ulpQ, [] { return FarSphere(1, 1e-7, 0.9, 4); });
  Add(v, "sphere_tiny_r1e-7_far_1e3", ulpQ, [] { return FarSphere(1e3, 1e-7, 0.9, 5); });

  Add(v, "sphere_huge_r1e6_near_surface", "max |dt|*cos(theta) vs __float128, in ulp(1e6)", [] {
    // Radius 1e6 seen from 1 unit above its surface, in every downward direction that hits.
    const double R = 1e6;
    const CsgTree tree = One(std::make_shared<Sphere>(Vec3::Zero(), R));
    const auto refSphere = ref::MakeSphere(ref::QVec(0, 0, 0), R);
    std::mt19937_64 rng(6);
    std::vector<Ray> rays;
    for (int i = 0; i < 500; ++i) {
      Vec3 d = RandomDirection(rng);
      if (d.z() > -0.002) d.z() = -0.002 - std::abs(d.z());
      rays.push_back(Ray{Vec3(0, 0, R + 1), d});
    }
    return NormalUlpMeasurement(CompareWithReference(tree, *refSphere, rays, TRange{0, kInf}, R),
                                8);
  });

  Add(v, "sphere_tangent_exact", "rays exactly tangent that got a span (expected none)", [] {
    // Tangent in exact arithmetic with dyadic inputs: the answer is a point, regularized away.
    std::vector<Ray> rays;
    for (int k = -3; k <= 3; ++k)
      for (int axis = 0; axis < 3; ++axis) {
        Vec3 o = Vec3::Constant(0.25 * k);
        o[axis] = -7.5;
        Vec3 d = Vec3::Zero();
        d[axis] = 1;
        o[(axis + 1) % 3] = 0.75;  // |offset| in the perpendicular plane equals the radius...
        o[(axis + 2) % 3] = 0;     // ...so the line touches the sphere at one point
        rays.push_back(Ray{o, d});
        rays.push_back(Ray{o + 40 * d, -d});
      }
    return ExpectEmpty(One(std::make_shared<Sphere>(Vec3::Zero(), 0.75)), rays);
  });

  Add(v, "sphere_grazing_1e-4_to_1e-14", "max |dt|*cos(theta) vs __float128, in ulp(5)", [] {
    // Offsets b = r (1 - 10^-k), k = 4..14, in random directions: half-chords down to 1.4e-7.
    const CsgTree tree = One(std::make_shared<Sphere>(Vec3::Zero(), 1));
    const auto refSphere = ref::MakeSphere(ref::QVec(0, 0, 0), 1);
    std::mt19937_64 rng(7);
    std::vector<Ray> rays;
    for (int k = 4; k <= 14; ++k)
      for (int i = 0; i < 20; ++i) {
        const Vec3 d = RandomDirection(rng);
        const Vec3 off = Perpendicular(d, rng) * (1 - std::pow(10.0, -k));
        rays.push_back(Ray{off - 5 * d, d});
      }
    return NormalUlpMeasurement(CompareWithReference(tree, *refSphere, rays, TRange{0, kInf}, 5),
                                8);
  });

  Add(v, "sphere_near_tangent_1e-12", "half-chord rel. error vs closed form", [] {
    // y = 1 - 1e-12 (as rounded): half-chord sqrt(1 - y^2) ~ 1.414e-6, from the double y.
    const double y = 1 - 1e-12;
    const CsgTree tree = One(std::make_shared<Sphere>(Vec3::Zero(), 1));
    const SpanList s = Eval(tree, Ray{Vec3(-5, y, 0), Vec3(1, 0, 0)});
    const ref::Q yq = y;
    const double h = ref::D(ref::Sqrt((1 - yq) * (1 + yq)));
    StabilityMeasurement m;
    // Conditioning: dh = y dy / h with |dy| ~ ulp(5) from the perpendicular foot: relative
    // error kRoundings * ulp(5) / h^2 -> about 2e-3... far too loose to be useful; the foot is
    // exact here (axis-aligned), so only the sqrt and the final subtraction round: bound
    // 8 ulp(5) in t, i.e. relative 8 ulp(5) / h.
    m.bound = 8 * Ulp(5) / h;
    if (s.size() != 1) {
      m.observed = kInf;
      m.detail = "got " + s.ToString();
      return m;
    }
    const double got = 0.5 * (s[0].out.t - s[0].in.t);
    m.observed = std::abs(got - h) / h;
    m.detail = "half-chord " + FmtFull(got) + " vs " + FmtFull(h);
    return m;
  });

  // --- Boxes --------------------------------------------------------------------------------
  Add(v, "box_ray_in_face_plane", "rays lying in a face plane that got a span (expected none)", [] {
    std::vector<Ray> rays;
    for (double c : {0.0, 1.0})
      for (double s : {0.25, 0.5, 0.75}) {
        rays.push_back(Ray{Vec3(-1, c, s), Vec3(1, 0, 0)});
        rays.push_back(Ray{Vec3(s, -1, c), Vec3(0, 1, 0)});
        rays.push_back(Ray{Vec3(c, s, 2), Vec3(0, 0, -1)});
        rays.push_back(Ray{Vec3(-1, c, -1), Vec3(1, 0, 1)});  // oblique, still in y = c
      }
    return ExpectEmpty(One(std::make_shared<Box>(Vec3::Zero(), Vec3::Ones())), rays);
  });
  Add(v, "box_ray_along_edge", "rays along an edge that got a span (expected none)", [] {
    std::vector<Ray> rays;
    for (double a : {0.0, 1.0})
      for (double b : {0.0, 1.0}) {
        rays.push_back(Ray{Vec3(a, b, 2), Vec3(0, 0, -1)});
        rays.push_back(Ray{Vec3(-3, a, b), Vec3(1, 0, 0)});
        rays.push_back(Ray{Vec3(a, -3, b), Vec3(0, 1, 0)});
      }
    return ExpectEmpty(One(std::make_shared<Box>(Vec3::Zero(), Vec3::Ones())), rays);
  });
  Add(v, "box_diagonal_through_vertices", "max |dt| vs closed form [1,2] and [sqrt3,2sqrt3], ulp",
      [] {
        const CsgTree tree = One(std::make_shared<Box>(Vec3::Zero(), Vec3::Ones()));
        StabilityMeasurement m;
        m.bound = 1;  // one subtraction (exact, Sterbenz) and one division per slab: <= 0.5 ulp
        const SpanList a = Eval(tree, Ray{Vec3(-1, -1, -1), Vec3(1, 1, 1)});
        const Vec3 dn = Vec3(1, 1, 1).normalized();
        const SpanList b = Eval(tree, Ray{Vec3(-1, -1, -1), dn});
        if (a.size() != 1 || b.size() != 1) {
          m.observed = kInf;
          m.detail = "got " + a.ToString() + " and " + b.ToString();
          return m;
        }
        // Exact answers for the rounded direction: t = 1/d and 2/d, in __float128.
        const ref::Q t0 = ref::Q(1) / ref::Q(dn.x()), t1 = ref::Q(2) / ref::Q(dn.x());
        m.observed = std::max({std::abs(a[0].in.t - 1) / Ulp(1), std::abs(a[0].out.t - 2) / Ulp(2),
                               std::abs(b[0].in.t - ref::D(t0)) / Ulp(ref::D(t0)),
                               std::abs(b[0].out.t - ref::D(t1)) / Ulp(ref::D(t1))});
        m.detail = "unit d: " + a.ToString() + ", normalized d: " + b.ToString();
        return m;
      });
  Add(v, "box_ray_parallel_just_inside_face",
      "rays 1..2^20 ulp inside a face, max |dt| (exact [1,2])", [] {
        const CsgTree tree = One(std::make_shared<Box>(Vec3::Zero(), Vec3::Ones()));
        StabilityMeasurement m;
        m.bound = 0;
        size_t n = 0;
        for (int k = 0; k <= 20; ++k) {
          const double y = 1 - std::ldexp(1.0, -53 + k);  // 2^k ulps below the face y = 1
          for (double ys : {y, 1 - y}) {
            const SpanList s = Eval(tree, Ray{Vec3(-1, ys, 0.5), Vec3(1, 0, 0)});
            ++n;
            if (s.size() != 1) {
              m.observed = kInf;
              m.detail = "y=" + FmtFull(ys) + " got " + s.ToString();
              return m;
            }
            m.observed = std::max({m.observed, std::abs(s[0].in.t - 1), std::abs(s[0].out.t - 2)});
          }
        }
        m.detail = std::to_string(n) + " rays";
        return m;
      });
  Add(v, "box_near_parallel_1e-12", "exit t vs __float128, in ulp(t)", [] {
    const CsgTree tree = One(std::make_shared<Box>(Vec3::Zero(), Vec3::Ones()));
    const Ray r{Vec3(-1, 1 - 1.5e-12, 0.5), Vec3(1, 1e-12, 0)};
    const SpanList s = Eval(tree, r);
    StabilityMeasurement m;
    m.bound = 1;  // exact subtraction (Sterbenz) then one rounded division
    const ref::Q tExit = (ref::Q(1) - ref::Q(r.o.y())) / ref::Q(r.d.y());
    if (s.size() != 1) {
      m.observed = kInf;
      m.detail = "got " + s.ToString();
      return m;
    }
    m.observed = std::max(std::abs(s[0].in.t - 1),
                          std::abs(s[0].out.t - ref::D(tExit)) / Ulp(ref::D(tExit)));
    m.detail = "spans " + s.ToString() + ", exit expected " + FmtFull(ref::D(tExit));
    return m;
  });
  Add(v, "box_axis_rays_on_slab_planes", "rays wrong vs __float128 reference (of 1664)", [] {
    // Origins with each coordinate on a slab plane, between, or outside; directions with zero
    // components: the 0 * inf cases of a slab test.
    const CsgTree tree = One(std::make_shared<Box>(Vec3::Zero(), Vec3::Ones()));
    const auto refBox = ref::MakeBox(ref::QVec(0, 0, 0), ref::QVec(1, 1, 1));
    std::vector<Ray> rays;
    const double vals[4] = {0, 0.5, 1, -2};
    for (int i = 0; i < 64; ++i)
      for (int j = 0; j < 27; ++j) {
        const Vec3 o(vals[i & 3], vals[(i >> 2) & 3], vals[(i >> 4) & 3]);
        const Vec3 d(j % 3 - 1, (j / 3) % 3 - 1, j / 9 - 1);
        if (d.squaredNorm() == 0) continue;
        rays.push_back(Ray{o, d});
      }
    StabilityMeasurement m =
        MismatchMeasurement(CompareWithReference(tree, *refBox, rays, TRange{-kInf, kInf}, 2, 0));
    return m;
  });
}

}  // namespace csgrt::stability
