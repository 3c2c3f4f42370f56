// Deep and wide trees: no stack overflow, no quadratic time, exact answers.
#include <chrono>
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

namespace csgrt::stability {
namespace {

NodePtr P(std::shared_ptr<const Primitive> p) { return MakePrimitive(std::move(p)); }

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "", bool isolate = false) {
  AddCase(v, "tree", std::move(name), std::move(quantity), std::move(run), std::move(note));
  v.back().isolate = isolate;
}

// x-axis ray from x = -N - 1 through nested cubes [-k, k]^3, k = N..1, as A - (B - (C - ...)):
// the result is the shells between k = N, N-1 | N-2, N-3 | ... (every difference is exact).
StabilityMeasurement RightNestedChain(int n) {
  NodePtr node = P(std::make_shared<Box>(Vec3::Constant(-1), Vec3::Constant(1)));
  for (int k = 2; k <= n; ++k)
    node = MakeDifference(
        Nodes(P(std::make_shared<Box>(Vec3::Constant(-k), Vec3::Constant(k))), std::move(node)));
  const CsgTree tree(*node);
  const double o = -(n + 1.0);
  const SpanList s = Eval(tree, Ray{Vec3(o, 0, 0), Vec3(1, 0, 0)});
  StabilityMeasurement m;
  m.bound = 0;
  // Unit intervals (j, j+1) of x: inside when the cube they lie in, k = max(|j|, |j+1|), is an
  // even number of levels below the outermost.
  std::vector<std::pair<double, double>> want;
  for (int j = -n; j < n; ++j) {
    const int k = std::max(std::abs(j), std::abs(j + 1));
    if ((n - k) % 2 != 0) continue;
    if (!want.empty() && want.back().second == j - o)
      want.back().second = j + 1 - o;
    else
      want.push_back({j - o, j + 1 - o});
  }
  m.detail = "tree depth " + std::to_string(tree.Depth()) + ", " + std::to_string(s.size()) +
             " spans (expected " + std::to_string(want.size()) + ")";
  if (s.size() != want.size()) {
    m.observed = kInf;
    return m;
  }
  for (size_t i = 0; i < want.size(); ++i)
    m.observed = std::max(
        {m.observed, std::abs(s[i].in.t - want[i].first), std::abs(s[i].out.t - want[i].second)});
  return m;
}

// Union of n spheres of radius 0.75 at x = 0, 1, 2, ...: the axis ray sees one span; 64 random
// rays near the axis see a few. Returns seconds for compile + evaluation (best of 3).
double WideUnionSeconds(int n, SpanList* axisSpans, uint64_t* work = nullptr) {
  double best = kInf;
  for (int rep = 0; rep < 3; ++rep) {
    std::vector<NodePtr> kids;
    kids.reserve(n);
    for (int i = 0; i < n; ++i) kids.push_back(P(std::make_shared<Sphere>(Vec3(i, 0, 0), 0.75)));
    NodePtr root = MakeUnion(std::move(kids));
    const auto t0 = std::chrono::steady_clock::now();
    const CsgTree tree(*root);
    EvalScratch s;
    SpanList out;
    tree.Spans(Ray{Vec3(-1, 0, 0), Vec3(1, 0, 0)}, TRange{0, kInf}, out, s);
    if (axisSpans) *axisSpans = out;
    // Work of the ray that crosses every child (the others leave the row early).
    if (work) *work = s.counters.nodesVisited + s.counters.primitiveTests + s.counters.merges;
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int i = 0; i < 64; ++i)
      tree.Spans(Ray{Vec3(-1, u(rng), u(rng)), Vec3(1, 1e-3 * u(rng), 1e-3 * u(rng))},
                 TRange{0, kInf}, out, s);
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// Roots of each sphere in __float128, for the n-ary closed forms.
void RefRoots(const Vec3& c, double r, const Ray& ray, ref::Q* t0, ref::Q* t1) {
  std::vector<ref::Q> ts;
  ref::MakeSphere(ref::QVec(c), r)->Crossings(ref::QRay(ray), ts);
  *t0 = *std::min_element(ts.begin(), ts.end());
  *t1 = *std::max_element(ts.begin(), ts.end());
}

StabilityMeasurement ManySpheres(NodeKind kind, int n) {
  std::mt19937_64 rng(kind == NodeKind::kUnion ? 42 : 43);
  std::uniform_real_distribution<double> off(-0.1, 0.1), rad(1, 1.5);
  std::vector<NodePtr> kids;
  std::vector<std::pair<Vec3, double>> params;
  for (int i = 0; i < n; ++i) {
    params.push_back({Vec3(off(rng), off(rng), off(rng)), rad(rng)});
    kids.push_back(P(std::make_shared<Sphere>(params.back().first, params.back().second)));
  }
  const CsgTree tree(*MakeOperator(kind, std::move(kids)));
  StabilityMeasurement m;
  m.bound = 0;
  for (int k = 0; k < 8; ++k) {
    const Vec3 d = RandomDirection(rng);
    const Ray ray{-5 * d, d};
    ref::Q lo = kind == NodeKind::kUnion ? 1e30 : -1e30, hi = -lo;
    for (const auto& [c, r] : params) {
      ref::Q a, b;
      RefRoots(c, r, ray, &a, &b);
      if (kind == NodeKind::kUnion) {
        lo = std::min(lo, a);
        hi = std::max(hi, b);
      } else {
        lo = std::max(lo, a);
        hi = std::min(hi, b);
      }
    }
    const SpanList s = Eval(tree, ray);
    if (s.size() != 1) return StabilityMeasurement{kInf, 0, "got " + s.ToString()};
    // In ulp(5): the sphere roots are within a few ulp of the distance (sphere_far cases).
    m.observed = std::max({m.observed, std::abs(s[0].in.t - ref::D(lo)) / Ulp(5),
                           std::abs(s[0].out.t - ref::D(hi)) / Ulp(5)});
  }
  m.bound = 8;
  m.detail = std::to_string(n) + " spheres, 8 rays";
  return m;
}

}  // namespace

void AddTreeCases(std::vector<StabilityCase>& v) {
  Add(
      v, "deep_left_chain_difference_1e4", "max |dt| vs closed form (10001 spans)",
      [] {
        NodePtr n = P(std::make_shared<Box>(Vec3(0, -1, -1), Vec3(20000, 1, 1)));
        for (int i = 0; i < 10000; ++i)
          n = MakeDifference(
              Nodes(std::move(n), P(std::make_shared<Sphere>(Vec3(2 * i + 1, 0, 0), 0.5))));
        const CsgTree tree(*n);
        const SpanList s = Eval(tree, Ray{Vec3(-1, 0, 0), Vec3(1, 0, 0)});
        if (s.size() != 10001)
          return StabilityMeasurement{kInf, 0, std::to_string(s.size()) + " spans"};
        StabilityMeasurement m;
        m.bound = 0;  // every root is exactly representable and computed from exact numbers
        for (size_t i = 0; i < s.size(); ++i) {
          const double in = i == 0 ? 1 : 2.0 * i + 0.5, out = i == 10000 ? 20001 : 2.0 * i + 1.5;
          m.observed = std::max({m.observed, std::abs(s[i].in.t - in), std::abs(s[i].out.t - out)});
        }
        m.detail = "tree depth " + std::to_string(tree.Depth());
        return m;
      },
      "", true);
  Add(
      v, "deep_right_chain_difference_1e4", "max |dt| vs closed form (A-(B-(C-...)), 10^4 deep)",
      [] { return RightNestedChain(10000); },
      "was a known failure: the chain does not flatten, and the recursive CsgTree::Compile "
      "overflowed the 8 MB stack between 5,000 and 10,000 levels; compilation is iterative now, "
      "and nodes taller than 512 levels are evaluated with an explicit stack",
      true);
  Add(
      v, "wide_union_1e5_one_span", "max |dt| vs closed form [0.25, 100000.75]",
      [] {
        SpanList s;
        WideUnionSeconds(100000, &s);
        if (s.size() != 1)
          return StabilityMeasurement{kInf, 0, std::to_string(s.size()) + " spans"};
        return StabilityMeasurement{
            std::max(std::abs(s[0].in.t - 0.25), std::abs(s[0].out.t - 100000.75)), 0,
            s.ToString()};
      },
      "", true);
  Add(
      v, "wide_union_work_ratio_1e5_vs_1e4",
      "work(10^5 children) / work(10^4), EvalCounters; time in note",
      [] {
        uint64_t wa = 0, wb = 0;
        const double a = WideUnionSeconds(10000, nullptr, &wa);
        const double b = WideUnionSeconds(100000, nullptr, &wb);
        // Nodes visited + primitive tests + merges of the axis ray, which crosses all n children
        // (deterministic, unlike time on a shared CI machine): linear work gives 10, N log N 12.5,
        // quadratic 100. Bound: N log N.
        return StabilityMeasurement{static_cast<double>(wb) / static_cast<double>(wa), 12.5,
                                    "work " + std::to_string(wa) + " -> " + std::to_string(wb) +
                                        "; time incl. compile 10^4: " + Fmt(a) + " s, 10^5: " +
                                        Fmt(b) + " s (ratio " + Fmt(b / a) + ", best of 3)"};
      },
      "", true);
  Add(v, "union_1e4_spheres_closed_form", "max |dt| vs __float128 [min t_in, max t_out], ulp(5)",
      [] { return ManySpheres(NodeKind::kUnion, 10000); });
  Add(v, "intersection_1e4_spheres_closed_form",
      "max |dt| vs __float128 [max t_in, min t_out], ulp(5)",
      [] { return ManySpheres(NodeKind::kIntersection, 10000); });
}

}  // namespace csgrt::stability
