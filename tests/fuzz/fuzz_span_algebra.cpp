// libFuzzer harness: the span algebra (csg/base/span.h) and random CSG trees (csg/tree.h).
//
// First byte even: span lists built from the input (ties, zero-length spans, +-inf ends) go
// through Union, Intersection, Difference, UnionAll, Complement and Clip; every result must keep
// the invariants and agree with the boolean of its operands at every point between two
// boundaries (regularized sets: membership there is exact, no tolerance needed).
// First byte odd: a random tree of every solid primitive with transforms (mirrors included),
// then rays with random windows; the tree's spans must keep the invariants.
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include "csg/node.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"
#include "tests/fuzz/fuzz_util.h"

namespace csgrt::fuzz {
namespace {

// Boundary values: a small grid (so equal values are common) plus the special ones.
double Value(Bytes& in) {
  const uint8_t k = in.U8();
  switch (k % 16) {
    case 0:
      return -kInf;
    case 1:
      return kInf;
    case 2:
      return 0.0;
    case 3:
      return in.RawDouble();  // anything, NaN included: Append must not let it in
    default:
      return (k >> 2) - 32.0 + (in.U8() % 4) * 0.25;
  }
}

SpanList RandomList(Bytes& in, uint32_t leaf) {
  const int n = in.Int(0, 6);
  std::vector<double> v;
  for (int i = 0; i < 2 * n; ++i) v.push_back(Value(in));
  std::erase_if(v, [](double d) { return std::isnan(d); });
  std::sort(v.begin(), v.end());
  SpanList s;
  for (size_t i = 0; i + 1 < v.size(); i += 2)
    s.Append(Boundary{v[i], leaf, static_cast<uint32_t>(i), false},
             Boundary{v[i + 1], leaf, static_cast<uint32_t>(i + 1), false});
  CheckSpans(s, TRange{-kInf, kInf}, "Append");
  return s;
}

// Points strictly between two consecutive distinct boundary values of the lists, and one beyond
// each end: where membership is decided without ties.
std::vector<double> Probes(const std::vector<const SpanList*>& lists, TRange range) {
  std::vector<double> t = {range.min, range.max};
  for (const SpanList* l : lists)
    for (size_t k = 0; k < 2 * l->size(); ++k) t.push_back(l->BoundaryAt(k).t);
  std::erase_if(t, [](double d) { return !std::isfinite(d); });
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  if (t.empty()) return {0.0};
  // Strictly between two values, or the next double beyond an end: at huge magnitudes t + 1 == t
  // and the midpoint of neighbouring doubles is one of them, which would probe a boundary.
  std::vector<double> p;
  auto add = [&](double x, double lo, double hi) {
    if (std::isfinite(x) && lo < x && x < hi) p.push_back(x);
  };
  add(std::nextafter(t.front(), -kInf), -kInf, t.front());
  for (size_t i = 0; i + 1 < t.size(); ++i) add(0.5 * t[i] + 0.5 * t[i + 1], t[i], t[i + 1]);
  add(std::nextafter(t.back(), kInf), t.back(), kInf);
  return p;
}

bool InRange(double t, TRange r) { return r.min < t && t < r.max; }

void SpanListCase(Bytes& in) {
  const SpanList a = RandomList(in, 0), b = RandomList(in, 1);
  const TRange all{-kInf, kInf};
  SpanList u, x, d;
  Union(a, b, u);
  Intersection(a, b, x);
  Difference(a, b, d);
  CheckSpans(u, all, "Union");
  CheckSpans(x, all, "Intersection");
  CheckSpans(d, all, "Difference");
  for (double t : Probes({&a, &b}, all)) {
    const bool ia = a.ContainsT(t), ib = b.ContainsT(t);
    if (u.ContainsT(t) != (ia || ib))
      Fail("Union membership at " + std::to_string(t) + ": " + u.ToString());
    if (x.ContainsT(t) != (ia && ib)) Fail("Intersection membership at " + std::to_string(t));
    if (d.ContainsT(t) != (ia && !ib)) Fail("Difference membership at " + std::to_string(t));
  }

  // n-ary union against the folded binary one.
  const int n = in.Int(1, 5);
  std::vector<SpanList> lists;
  for (int i = 0; i < n; ++i) lists.push_back(RandomList(in, static_cast<uint32_t>(i)));
  std::vector<const SpanList*> ptrs;
  for (const SpanList& l : lists) ptrs.push_back(&l);
  std::vector<UnionEvent> events;
  SpanList all_u;
  UnionAll(ptrs.data(), ptrs.size(), all_u, events);
  CheckSpans(all_u, all, "UnionAll");
  std::vector<const SpanList*> probed = ptrs;
  probed.push_back(&all_u);
  for (double t : Probes(probed, all)) {
    bool any = false;
    for (const SpanList& l : lists) any = any || l.ContainsT(t);
    if (all_u.ContainsT(t) != any) {
      std::string shown;
      for (const SpanList& l : lists) shown += l.ToString() + " ";
      char at[64];
      std::snprintf(at, sizeof at, "%.17g (union says %d)", t, all_u.ContainsT(t) ? 1 : 0);
      Fail("UnionAll membership at " + std::string(at) + ": " + shown + "-> " + all_u.ToString());
    }
  }

  // Complement and Clip within a window (possibly empty or a point).
  double lo = Value(in), hi = Value(in);
  if (std::isnan(lo)) lo = -kInf;
  if (std::isnan(hi)) hi = kInf;
  if (hi < lo) std::swap(lo, hi);
  const TRange window{lo, hi};
  SpanList c;
  Complement(a, window, c);
  CheckSpans(c, window, "Complement");
  SpanList clipped = a;
  clipped.Clip(window);
  CheckSpans(clipped, window, "Clip");
  for (double t : Probes({&a}, window)) {
    if (!InRange(t, window)) continue;
    if (c.ContainsT(t) == a.ContainsT(t)) Fail("Complement membership at " + std::to_string(t));
    if (clipped.ContainsT(t) != a.ContainsT(t)) Fail("Clip membership at " + std::to_string(t));
  }
}

Vec3 Point(Bytes& in, double r) { return Vec3(in.Grid(-r, r), in.Grid(-r, r), in.Grid(-r, r)); }

NodePtr RandomLeaf(Bytes& in) {
  std::shared_ptr<const Primitive> p;
  const Vec3 c = Point(in, 2);
  const double size = in.Grid(0.05, 1.5);
  try {
    switch (in.Int(0, 5)) {
      case 0:
        p = std::make_shared<Sphere>(c, size);
        break;
      case 1:
        p = std::make_shared<Box>(c - Point(in, 1).cwiseAbs() - Vec3::Constant(0.01),
                                  c + Point(in, 1).cwiseAbs());
        break;
      case 2:
        p = std::make_shared<Cylinder>(c, Point(in, 2), size);
        break;
      case 3:
        p = std::make_shared<Cone>(c, Point(in, 2), in.Grid(0, 1), size);
        break;
      case 4:
        p = std::make_shared<Torus>(c, Point(in, 1), size, size * in.Grid(0.05, 0.95));
        break;
      default:
        p = std::make_shared<HalfSpace>(Point(in, 1), in.Grid(-1, 1));
        break;
    }
  } catch (const std::invalid_argument&) {
    p = std::make_shared<Sphere>(c, size);  // degenerate parameters (p0 == p1, zero axis)
  }
  return MakePrimitive(p);
}

Transform RandomTransform(Bytes& in) {
  switch (in.Int(0, 3)) {
    case 0:
      return Transform::Translate(Point(in, 2));
    case 1: {
      Vec3 s(in.Grid(0.2, 3), in.Grid(0.2, 3), in.Grid(0.2, 3));
      if (in.U8() & 1) s[in.Int(0, 2)] *= -1;  // a mirror
      return Transform::Scale(s);
    }
    case 2:
      return Transform::Rotate(Point(in, 1) + Vec3(0, 0, 1e-3), in.Grid(-180, 180));
    default:
      return Transform();
  }
}

NodePtr RandomTree(Bytes& in, int depth) {
  const uint8_t k = in.U8();
  NodePtr n;
  if (depth == 0 || k % 4 == 0) {
    n = RandomLeaf(in);
  } else {
    const int count = in.Int(1, 4);
    std::vector<NodePtr> children;
    for (int i = 0; i < count; ++i) children.push_back(RandomTree(in, depth - 1));
    const NodeKind kind = k % 4 == 1   ? NodeKind::kUnion
                          : k % 4 == 2 ? NodeKind::kIntersection
                                       : NodeKind::kDifference;
    n = MakeOperator(kind, std::move(children));
  }
  if (k & 0x10) n = Transformed(std::move(n), RandomTransform(in));
  return n;
}

void TreeCase(Bytes& in) {
  const NodePtr root = RandomTree(in, 4);
  CsgTree::Options options;
  options.flatten = in.U8() & 1;
  options.prune = in.U8() & 1;
  options.bvhMinChildren = static_cast<size_t>(in.Int(2, 5));
  const CsgTree tree(*root, options);
  EvalScratch scratch;
  SpanList s;
  for (int i = 0; i < 16 && !in.Empty(); ++i) {
    Ray r;
    r.o = Point(in, 5);
    r.d = Point(in, 1);
    if (in.U8() & 1) r.d[in.Int(0, 2)] = 0;  // axis-parallel rays: zero direction components
    if (r.d.squaredNorm() == 0) r.d = Vec3(0, 0, 1);
    double lo = in.U8() & 1 ? -kInf : in.Grid(-5, 5);
    double hi = in.U8() & 1 ? kInf : in.Grid(-5, 5);
    if (hi < lo) std::swap(lo, hi);
    const TRange window{lo, hi};
    tree.Spans(r, window, s, scratch);
    CheckSpans(s, window, "CsgTree::Spans");
    Boundary hit;
    if (tree.FirstHit(r, window, &hit, scratch)) {
      if (std::isnan(hit.t)) Fail("FirstHit NaN");
      if (!InRange(hit.t, window) && hit.t != window.min && hit.t != window.max)
        Fail("FirstHit outside the window");
    }
  }
}

}  // namespace
}  // namespace csgrt::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  csgrt::fuzz::Bytes in(data, size);
  if (in.U8() & 1)
    csgrt::fuzz::TreeCase(in);
  else
    csgrt::fuzz::SpanListCase(in);
  return 0;
}
