#include "primitives/profile/profile2d.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace csgrt {

struct Profile2D::Data {
  enum Op : uint8_t { kLeaf, kUnion, kIntersection, kDifference };
  struct Node {
    Op op;
    uint32_t leaf = 0;  // kLeaf only
    std::vector<uint32_t> children;
    Bounds2 bounds;
  };
  // A box tree over a polygon leaf's edges, so a line visits the edges near it only (text
  // outlines have thousands). Nodes in depth-first order: an inner node's first child follows
  // it, `second` is the other; a leaf node holds order[first, first + count).
  struct EdgeNode {
    Bounds2 box;
    uint32_t first = 0, count = 0, second = 0;
  };
  struct Leaf {
    ProfileElement::Kind kind;
    uint32_t first, count;        // element range
    Bounds2 box;                  // of the element's points (segments) or the ellipse
    std::vector<EdgeNode> index;  // empty: few edges, all visited
    std::vector<uint32_t> order;  // edges relative to `first`, in the index's leaf order
  };
  std::vector<Node> nodes;  // children before parents; the root is last
  std::vector<Leaf> leaves;
  std::vector<ProfileElement> elements;
  int depth = 1;  // nodes on the longest root-to-leaf path
};

namespace {

using Data = Profile2D::Data;

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// An ellipse's extent around its centre along each axis: |row i of M|.
Vec2 EllipseExtent(const Mat2& m) {
  return Vec2(std::hypot(m(0, 0), m(0, 1)), std::hypot(m(1, 0), m(1, 1)));
}

Bounds2 ElementBounds(const ProfileElement& e) {
  Bounds2 b;
  if (e.kind == ProfileElement::kSegment) {
    b.Extend(e.a).Extend(e.b);
  } else {
    // Padded by a few roundings of the extent, so the box never cuts the curve.
    const Vec2 ext = EllipseExtent(e.m) * (1 + 8 * kMachineEpsilon);
    b.Extend(Vec2(e.c - ext)).Extend(Vec2(e.c + ext));
  }
  return b;
}

void ComputeBounds(Data& d, uint32_t n) {
  Data::Node& node = d.nodes[n];
  Bounds2 b;
  if (node.op == Data::kLeaf) {
    const Data::Leaf& l = d.leaves[node.leaf];
    for (uint32_t i = 0; i < l.count; ++i) b.Extend(ElementBounds(d.elements[l.first + i]));
  } else if (node.op == Data::kUnion) {
    for (uint32_t c : node.children) b.Extend(d.nodes[c].bounds);
  } else if (node.op == Data::kDifference) {
    b = d.nodes[node.children[0]].bounds;
  } else {
    b = d.nodes[node.children[0]].bounds;
    for (uint32_t c : node.children) {
      b.lo = b.lo.cwiseMax(d.nodes[c].bounds.lo);
      b.hi = b.hi.cwiseMin(d.nodes[c].bounds.hi);
    }
  }
  node.bounds = b;
}

constexpr uint32_t kEdgesPerIndexLeaf = 4;
constexpr uint32_t kIndexedLeafEdges = 16;  // fewer edges are all visited

uint32_t BuildEdgeNodes(const Data& d, Data::Leaf& l, uint32_t lo, uint32_t hi) {
  const uint32_t at = uint32_t(l.index.size());
  l.index.emplace_back();
  Bounds2 box;
  for (uint32_t i = lo; i < hi; ++i) box.Extend(ElementBounds(d.elements[l.first + l.order[i]]));
  l.index[at].box = box;
  if (hi - lo <= kEdgesPerIndexLeaf) {
    l.index[at].first = lo;
    l.index[at].count = hi - lo;
    return at;
  }
  // Median split of the edges' midpoints along the box's longer side.
  const int axis = (box.hi - box.lo).x() >= (box.hi - box.lo).y() ? 0 : 1;
  const uint32_t mid = lo + (hi - lo) / 2;
  std::nth_element(l.order.begin() + lo, l.order.begin() + mid, l.order.begin() + hi,
                   [&](uint32_t x, uint32_t y) {
                     const ProfileElement &ex = d.elements[l.first + x],
                                          &ey = d.elements[l.first + y];
                     return (ex.a + ex.b)[axis] < (ey.a + ey.b)[axis];
                   });
  BuildEdgeNodes(d, l, lo, mid);
  const uint32_t second = BuildEdgeNodes(d, l, mid, hi);
  l.index[at].second = second;
  return at;
}

// The leaf's box and, for a polygon of many edges, its edge index (after any change of points).
void IndexLeaf(const Data& d, Data::Leaf& l) {
  l.box = Bounds2();
  for (uint32_t i = 0; i < l.count; ++i) l.box.Extend(ElementBounds(d.elements[l.first + i]));
  l.index.clear();
  l.order.clear();
  if (l.kind != ProfileElement::kSegment || l.count < kIndexedLeafEdges) return;
  for (uint32_t i = 0; i < l.count; ++i) l.order.push_back(i);
  BuildEdgeNodes(d, l, 0, l.count);
}

std::shared_ptr<Data> LeafData(ProfileElement::Kind kind, std::vector<ProfileElement> elements) {
  auto d = std::make_shared<Data>();
  for (ProfileElement& e : elements) e.leaf = 0;
  d->elements = std::move(elements);
  d->leaves.push_back(Data::Leaf{kind, 0, uint32_t(d->elements.size()), {}, {}, {}});
  IndexLeaf(*d, d->leaves.back());
  d->nodes.push_back(Data::Node{Data::kLeaf, 0, {}, {}});
  ComputeBounds(*d, 0);
  return d;
}

void CheckEllipseMap(const Mat2& m, const char* what) {
  const double det = m.determinant();
  if (!m.allFinite() || !std::isfinite(det) || det == 0)
    throw std::invalid_argument(std::string("profile: ") + what +
                                " map must be finite and invertible");
  const Mat2 inv = m.inverse();
  if (!inv.allFinite())
    throw std::invalid_argument(std::string("profile: ") + what + " map is too close to singular");
}

// Scratch per thread: the span lists of the tree's levels and a line's crossings. Thread-local
// so Spans stays const and thread-safe, and allocates only while a thread warms up.
struct EvalScratch2 {
  std::vector<SpanList> pool;
};
thread_local EvalScratch2 tEval;
thread_local std::vector<std::pair<double, uint32_t>> tCrossings;

struct EvalCtx {
  const Data* d;
  Profile2D::LeafSpansFn fn;
  const void* ctx;
};

void EvalNode(const EvalCtx& e, uint32_t n, SpanList& out, size_t level) {
  const Data::Node& node = e.d->nodes[n];
  if (node.op == Data::kLeaf) {
    e.fn(e.ctx, node.leaf, out);
    return;
  }
  SpanList& tmp = tEval.pool[2 * level];
  SpanList& acc = tEval.pool[2 * level + 1];
  EvalNode(e, node.children[0], out, level + 1);
  for (size_t i = 1; i < node.children.size(); ++i) {
    // An empty intersection or minuend stays empty: the rest is not evaluated.
    if (out.empty() && node.op != Data::kUnion) return;
    EvalNode(e, node.children[i], tmp, level + 1);
    if (node.op == Data::kUnion)
      csgrt::Union(out, tmp, acc);
    else if (node.op == Data::kIntersection)
      csgrt::Intersection(out, tmp, acc);
    else
      csgrt::Difference(out, tmp, acc);
    std::swap(out, acc);
  }
}

bool LeafContainsImpl(const Data& d, uint32_t leaf, const Vec2& p) {
  const Data::Leaf& l = d.leaves[leaf];
  if (l.kind == ProfileElement::kEllipse) {
    const ProfileElement& el = d.elements[l.first];
    return (el.inv * (p - el.c)).squaredNorm() <= 1;
  }
  // Even-odd: the parity of the edges crossed by the ray from p towards +x (half-open in y).
  bool inside = false;
  auto edge = [&](uint32_t i) {
    const ProfileElement& el = d.elements[l.first + i];
    const Vec2 &a = el.a, &b = el.b;
    if ((a.y() > p.y()) == (b.y() > p.y())) return;
    const double x = a.x() + (p.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
    if (x > p.x()) inside = !inside;
  };
  if (l.index.empty()) {
    for (uint32_t i = 0; i < l.count; ++i) edge(i);
    return inside;
  }
  // Many edges: only the edge index's nodes the ray towards +x can meet.
  uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Data::EdgeNode& n = l.index[stack[--top]];
    // A node whose edges all miss the ray's line, or all cross it left of p beyond the
    // rounding of the crossing's x, changes no parity.
    const double slack =
        8 * kMachineEpsilon * std::max(std::abs(n.box.lo.x()), std::abs(n.box.hi.x()));
    if (n.box.lo.y() > p.y() || n.box.hi.y() < p.y() || n.box.hi.x() + slack < p.x()) continue;
    if (n.count > 0) {
      for (uint32_t k = n.first; k < n.first + n.count; ++k) edge(l.order[k]);
    } else {
      stack[top++] = n.second;
      stack[top++] = uint32_t(&n - l.index.data()) + 1;
    }
  }
  return inside;
}

bool ContainsNode(const Data& d, uint32_t n, const Vec2& p) {
  const Data::Node& node = d.nodes[n];
  if (node.op == Data::kLeaf) return LeafContainsImpl(d, node.leaf, p);
  if (node.op == Data::kUnion) {
    for (uint32_t c : node.children)
      if (ContainsNode(d, c, p)) return true;
    return false;
  }
  if (node.op == Data::kIntersection) {
    for (uint32_t c : node.children)
      if (!ContainsNode(d, c, p)) return false;
    return true;
  }
  if (!ContainsNode(d, node.children[0], p)) return false;
  for (size_t i = 1; i < node.children.size(); ++i)
    if (ContainsNode(d, node.children[i], p)) return false;
  return true;
}

Profile2D::Data::Op OpOf(int k) { return static_cast<Data::Op>(k); }

void DescribeNode(const Data& d, uint32_t n, std::ostringstream& s) {
  const Data::Node& node = d.nodes[n];
  if (node.op == Data::kLeaf) {
    const Data::Leaf& l = d.leaves[node.leaf];
    if (l.kind == ProfileElement::kEllipse) {
      const ProfileElement& e = d.elements[l.first];
      s << "ellipse{c (" << e.c.x() << ", " << e.c.y() << "), m [" << e.m(0, 0) << " " << e.m(0, 1)
        << "; " << e.m(1, 0) << " " << e.m(1, 1) << "]}";
    } else {
      s << "polygon{" << l.count << " edges}";
    }
    return;
  }
  static const char* const kNames[] = {"", "union", "intersection", "difference"};
  s << kNames[node.op] << "(";
  for (size_t i = 0; i < node.children.size(); ++i) {
    if (i) s << ", ";
    DescribeNode(d, node.children[i], s);
  }
  s << ")";
}

}  // namespace

Profile2D Profile2D::Polygon(const std::vector<std::vector<Vec2>>& paths) {
  if (paths.empty()) throw std::invalid_argument("polygon: needs at least one path");
  std::vector<ProfileElement> edges;
  for (const auto& path : paths) {
    if (path.size() < 3) throw std::invalid_argument("polygon: every path needs at least 3 points");
    for (size_t i = 0; i < path.size(); ++i) {
      const Vec2& a = path[i];
      const Vec2& b = path[(i + 1) % path.size()];
      if (!a.allFinite()) throw std::invalid_argument("polygon: points must be finite");
      // A repeated point is an edge of zero length: it bounds nothing.
      if (a == b) continue;
      ProfileElement e{ProfileElement::kSegment, a, b, Vec2::Zero(), Mat2::Zero(), Mat2::Zero(), 0};
      edges.push_back(e);
    }
  }
  return Profile2D(LeafData(ProfileElement::kSegment, std::move(edges)));
}

Profile2D Profile2D::Rectangle(const Vec2& lo, const Vec2& hi) {
  if (!lo.allFinite() || !hi.allFinite() || !(lo.x() < hi.x()) || !(lo.y() < hi.y()))
    throw std::invalid_argument("rectangle: corners must be finite with lo < hi");
  return Polygon({{lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())}});
}

Profile2D Profile2D::Ellipse(const Vec2& c, const Mat2& m) {
  if (!c.allFinite()) throw std::invalid_argument("ellipse: the centre must be finite");
  CheckEllipseMap(m, "ellipse");
  ProfileElement e{ProfileElement::kEllipse, Vec2::Zero(), Vec2::Zero(), c, m, m.inverse(), 0};
  return Profile2D(LeafData(ProfileElement::kEllipse, {e}));
}

Profile2D Profile2D::Circle(const Vec2& c, double r) {
  if (!std::isfinite(r) || !(r > 0))
    throw std::invalid_argument("circle: the radius must be positive and finite");
  return Ellipse(c, r * Mat2::Identity());
}

namespace {

Profile2D::Data Combine(int op, const std::vector<std::shared_ptr<const Data>>& parts) {
  Data d;
  std::vector<uint32_t> roots;
  for (const auto& p : parts) {
    const uint32_t nodeBase = uint32_t(d.nodes.size());
    const uint32_t leafBase = uint32_t(d.leaves.size());
    const uint32_t elementBase = uint32_t(d.elements.size());
    for (ProfileElement e : p->elements) {
      e.leaf += leafBase;
      d.elements.push_back(e);
    }
    for (Data::Leaf l : p->leaves) {
      l.first += elementBase;
      d.leaves.push_back(l);
    }
    for (Data::Node n : p->nodes) {
      if (n.op == Data::kLeaf) n.leaf += leafBase;
      for (uint32_t& c : n.children) c += nodeBase;
      d.nodes.push_back(std::move(n));
    }
    roots.push_back(uint32_t(d.nodes.size() - 1));
    d.depth = std::max(d.depth, p->depth + 1);
  }
  d.nodes.push_back(Data::Node{OpOf(op), 0, roots, {}});
  ComputeBounds(d, uint32_t(d.nodes.size() - 1));
  return d;
}

}  // namespace

#define CSGRT_PROFILE_BOOLEAN(NAME, OP)                                                    \
  Profile2D Profile2D::NAME(const std::vector<Profile2D>& parts) {                         \
    if (parts.empty()) throw std::invalid_argument("profile " #NAME ": needs an operand"); \
    if (parts.size() == 1) return parts[0];                                                \
    std::vector<std::shared_ptr<const Data>> datas;                                        \
    for (const Profile2D& p : parts) datas.push_back(p.data_);                             \
    return Profile2D(std::make_shared<Data>(Combine(Data::OP, datas)));                    \
  }
CSGRT_PROFILE_BOOLEAN(Union, kUnion)
CSGRT_PROFILE_BOOLEAN(Intersection, kIntersection)
CSGRT_PROFILE_BOOLEAN(Difference, kDifference)
#undef CSGRT_PROFILE_BOOLEAN

Profile2D Profile2D::Transformed(const Mat2& a, const Vec2& b) const {
  if (!b.allFinite()) throw std::invalid_argument("profile transform: offset must be finite");
  CheckEllipseMap(a, "transform");
  auto d = std::make_shared<Data>(*data_);
  for (ProfileElement& e : d->elements) {
    if (e.kind == ProfileElement::kSegment) {
      e.a = a * e.a + b;
      e.b = a * e.b + b;
      if (!e.a.allFinite() || !e.b.allFinite())
        throw std::invalid_argument("profile transform: a point overflows");
    } else {
      e.c = a * e.c + b;
      e.m = a * e.m;
      CheckEllipseMap(e.m, "transformed ellipse");
      e.inv = e.m.inverse();
    }
  }
  for (uint32_t n = 0; n < d->nodes.size(); ++n) ComputeBounds(*d, n);
  for (Data::Leaf& l : d->leaves) IndexLeaf(*d, l);
  return Profile2D(d);
}

void Profile2D::Evaluate(LeafSpansFn leafSpans, const void* ctx, SpanList& out) const {
  const size_t need = 2 * size_t(data_->depth);
  if (tEval.pool.size() < need) tEval.pool.resize(need);
  EvalNode(EvalCtx{data_.get(), leafSpans, ctx}, uint32_t(data_->nodes.size() - 1), out, 0);
}

size_t Profile2D::LeafCount() const { return data_->leaves.size(); }

void Profile2D::LeafElements(uint32_t leaf, uint32_t* first, uint32_t* count) const {
  *first = data_->leaves[leaf].first;
  *count = data_->leaves[leaf].count;
}

void Profile2D::LeafLineSpans(uint32_t leaf, const Vec2& o, const Vec2& d, SpanList& out) const {
  out.clear();
  const Data::Leaf& l = data_->leaves[leaf];
  const double dd = d.squaredNorm();
  if (l.kind == ProfileElement::kEllipse) {
    // In the unit circle's frame: |p + w d'|^2 = 1, solved from the closest approach to the
    // centre, where it is w = w0 +- sqrt((1 - |p|)(1 + |p|)) / |d'| with no cancellation.
    const ProfileElement& e = data_->elements[l.first];
    const double s0 = (e.c - o).dot(d) / dd;  // from the closest approach to the centre
    const Vec2 oc = e.inv * (o + s0 * d - e.c);
    const Vec2 dc = e.inv * d;
    const double d2 = dc.squaredNorm();
    if (!(d2 > 0)) return;
    const double w0 = -oc.dot(dc) / d2;
    const double p = (oc + w0 * dc).norm();
    const double h2 = (1 - p) * (1 + p);
    if (!(h2 > 0)) return;  // a miss or a tangent touch
    const double h = std::sqrt(h2 / d2);
    out.Append(Boundary{s0 + (w0 - h), 0, l.first}, Boundary{s0 + (w0 + h), 0, l.first});
    return;
  }
  // A polygon: the parity of edge crossings. Each vertex's side of the line is computed from
  // its own coordinates only, so the two edges at a vertex agree on it and the count is even;
  // a vertex exactly on the line counts as the positive side (a symbolic shift of the line),
  // and an edge along the line crosses nothing.
  // Crossings are computed from the line's closest approach to the leaf's centre, so their
  // coordinates stay of the polygon's size however far o is.
  const double s0 = (l.box.Center() - o).dot(d) / dd;
  const Vec2 os = o + s0 * d;
  auto& crossings = tCrossings;
  crossings.clear();
  auto edge = [&](uint32_t i) {
    const ProfileElement& e = data_->elements[l.first + i];
    const Vec2 ao = e.a - os, bo = e.b - os;
    const double sa = Cross(d, ao), sb = Cross(d, bo);
    if ((sa >= 0) == (sb >= 0)) return;
    // An axis-parallel edge is met at one quotient, (x - o.x) / d.x, the one a box's slab or
    // a cap plane computes: solids that share such a face (a square's extrusion on a cube) then
    // meet at bit-identical t, with no seam between them.
    double w;
    if (e.a.x() == e.b.x() && d.x() != 0) {
      w = (e.a.x() - o.x()) / d.x();
    } else if (e.a.y() == e.b.y() && d.y() != 0) {
      w = (e.a.y() - o.y()) / d.y();
    } else {
      const double pa = ao.dot(d), pb = bo.dot(d);
      if (sa == 0)
        w = pa;
      else if (sb == 0)
        w = pb;
      else
        w = pa + (pb - pa) * (sa / (sa - sb));
      w = s0 + w / dd;
    }
    crossings.emplace_back(w, l.first + i);
  };
  if (l.index.empty()) {
    for (uint32_t i = 0; i < l.count; ++i) edge(i);
  } else {
    // A node is skipped when its box lies strictly on one side of the line, beyond the
    // rounding of the corners' side tests (so no edge inside can test as crossing).
    uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Data::EdgeNode& n = l.index[stack[--top]];
      const Vec2 lo = n.box.lo - os, hi = n.box.hi - os;
      const double c[4] = {Cross(d, lo), Cross(d, hi), Cross(d, Vec2(lo.x(), hi.y())),
                           Cross(d, Vec2(hi.x(), lo.y()))};
      const double margin = 8 * kMachineEpsilon * (std::abs(d.x()) + std::abs(d.y())) *
                            std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
      const double cmin = std::min({c[0], c[1], c[2], c[3]}),
                   cmax = std::max({c[0], c[1], c[2], c[3]});
      if (cmin > margin || cmax < -margin) continue;
      if (n.count > 0) {
        for (uint32_t k = n.first; k < n.first + n.count; ++k) edge(l.order[k]);
      } else {
        stack[top++] = n.second;
        stack[top++] = uint32_t(&n - l.index.data()) + 1;
      }
    }
  }
  std::sort(crossings.begin(), crossings.end());
  for (size_t i = 0; i + 1 < crossings.size(); i += 2)
    out.Append(Boundary{crossings[i].first, 0, crossings[i].second},
               Boundary{crossings[i + 1].first, 0, crossings[i + 1].second});
}

namespace {

struct LineCtx {
  const Profile2D* p;
  Vec2 o, d;
};

void LineLeaf(const void* ctx, uint32_t leaf, SpanList& out) {
  const LineCtx& c = *static_cast<const LineCtx*>(ctx);
  c.p->LeafLineSpans(leaf, c.o, c.d, out);
}

}  // namespace

void Profile2D::Spans(const Vec2& o, const Vec2& d, uint32_t leaf, SpanList& out) const {
  out.clear();
  if (!o.allFinite() || !d.allFinite()) return;
  const double dd = d.squaredNorm();
  if (!(dd > 0)) {
    if (Contains(o)) out.push_back(Span{Boundary{-kInf}, Boundary{kInf}});
    return;
  }
  const Bounds2 b = Bounds();
  if (b.Empty()) return;
  const double s0 = (b.Center() - o).dot(d) / dd;
  const Vec2 os = o + s0 * d;  // for the normals: of the region's size
  const LineCtx ctx{this, o, d};
  Evaluate(LineLeaf, &ctx, out);
  for (Span& sp : out) {
    for (Boundary* bd : {&sp.in, &sp.out}) {
      if (!bd->IsSurface()) continue;
      const uint32_t e = bd->face;
      const double dn = ElementNormal(os + (bd->t - s0) * d, e).dot(d);
      const bool flip = bd == &sp.in ? dn > 0 : dn < 0;
      bd->leaf = leaf;
      bd->face = 2 * e + (flip ? 1 : 0);
      bd->flipped = false;
    }
  }
}

bool Profile2D::ConvexPolygonRing(std::vector<Vec2>* out, std::string* why) const {
  if (data_->leaves.size() != 1) return *why = "a composite profile", false;
  const Data::Leaf& l = data_->leaves[0];
  if (l.kind != ProfileElement::kSegment) return *why = "an ellipse", false;
  std::vector<Vec2> ring;
  for (uint32_t i = 0; i < l.count; ++i) {
    const ProfileElement& e = data_->elements[l.first + i];
    if (e.b != data_->elements[l.first + (i + 1) % l.count].a)
      return *why = "a polygon with several paths", false;
    ring.push_back(e.a);
  }
  double turn = 0, area = 0;
  std::vector<Vec2> strict;
  for (size_t i = 0; i < ring.size(); ++i) {
    const Vec2& p = ring[(i + ring.size() - 1) % ring.size()];
    const Vec2& v = ring[i];
    const Vec2& q = ring[(i + 1) % ring.size()];
    const double cr = Cross(v - p, q - v);
    turn += std::atan2(cr, (v - p).dot(q - v));
    area += Cross(v, q);
    if (cr != 0) strict.push_back(v);
  }
  if (area < 0) {
    std::reverse(strict.begin(), strict.end());
    turn = -turn;
  }
  bool convex = strict.size() >= 3 && std::abs(turn - 2 * kPi) < 1e-6;
  for (size_t i = 0; convex && i < strict.size(); ++i)
    convex = Cross(strict[(i + 1) % strict.size()] - strict[i],
                   strict[(i + 2) % strict.size()] - strict[(i + 1) % strict.size()]) > 0;
  if (!convex) return *why = "a non-convex polygon", false;
  *out = std::move(strict);
  return true;
}

namespace {

// The subtree under node n as a profile of its own.
std::shared_ptr<const Data> SubtreeData(const Data& d, uint32_t n) {
  const Data::Node& node = d.nodes[n];
  if (node.op == Data::kLeaf) {
    const Data::Leaf& l = d.leaves[node.leaf];
    return LeafData(l.kind, std::vector<ProfileElement>(d.elements.begin() + l.first,
                                                        d.elements.begin() + l.first + l.count));
  }
  std::vector<std::shared_ptr<const Data>> parts;
  for (uint32_t c : node.children) parts.push_back(SubtreeData(d, c));
  return std::make_shared<Data>(Combine(node.op, parts));
}

void CollectUnionParts(const Data& d, uint32_t n, std::vector<uint32_t>& out) {
  const Data::Node& node = d.nodes[n];
  if (node.op != Data::kUnion) {
    out.push_back(n);
    return;
  }
  for (uint32_t c : node.children) CollectUnionParts(d, c, out);
}

}  // namespace

Profile2D::Op Profile2D::TopOp() const {
  switch (data_->nodes.back().op) {
    case Data::kUnion:
      return Op::kUnion;
    case Data::kIntersection:
      return Op::kIntersection;
    case Data::kDifference:
      return Op::kDifference;
    default:
      return Op::kLeaf;
  }
}

std::vector<Profile2D> Profile2D::Operands() const {
  std::vector<Profile2D> out;
  for (uint32_t c : data_->nodes.back().children) out.push_back(Profile2D(SubtreeData(*data_, c)));
  return out;
}

std::vector<Profile2D> Profile2D::UnionParts() const {
  std::vector<uint32_t> nodes;
  CollectUnionParts(*data_, uint32_t(data_->nodes.size() - 1), nodes);
  if (nodes.size() == 1) return {*this};
  std::vector<Profile2D> out;
  for (uint32_t n : nodes) out.push_back(Profile2D(SubtreeData(*data_, n)));
  return out;
}

bool Profile2D::LeafContains(uint32_t leaf, const Vec2& p) const {
  return LeafContainsImpl(*data_, leaf, p);
}

bool Profile2D::Contains(const Vec2& p) const {
  return ContainsNode(*data_, uint32_t(data_->nodes.size() - 1), p);
}

Bounds2 Profile2D::Bounds() const { return data_->nodes.back().bounds; }

Vec2 Profile2D::ElementNormal(const Vec2& p, uint32_t element) const {
  const ProfileElement& e = data_->elements[element];
  if (e.kind == ProfileElement::kSegment) {
    const Vec2 t = e.b - e.a;
    return Vec2(t.y(), -t.x());
  }
  return e.inv.transpose() * (e.inv * (p - e.c));
}

Vec2 Profile2D::Normal(const Vec2& p, uint32_t face) const {
  const Vec2 n = ElementNormal(p, face >> 1);
  return (face & 1) ? Vec2(-n) : n;
}

size_t Profile2D::ElementCount() const { return data_->elements.size(); }
const ProfileElement& Profile2D::Element(uint32_t e) const { return data_->elements[e]; }

std::string Profile2D::ToString() const {
  std::ostringstream s;
  s.precision(17);
  DescribeNode(*data_, uint32_t(data_->nodes.size() - 1), s);
  return s.str();
}

double AppendEllipseRing(const ProfileElement& e, int n, double rho, std::vector<Vec2>* ring) {
  const size_t first = ring->size();
  const bool flip = e.m.determinant() < 0;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * (flip ? n - k : k) / n;
    ring->push_back(e.c + e.m * Vec2(rho * std::cos(a), rho * std::sin(a)));
  }
  double h = 0;
  for (int k = 0; k < n; ++k) {
    const Vec2 ua = e.inv * ((*ring)[first + k] - e.c);
    const Vec2 ub = e.inv * ((*ring)[first + (k + 1) % n] - e.c);
    const Vec2 ab = ub - ua;
    const double u = std::clamp(-ua.dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    h = std::max({h, std::abs(1 - ua.norm()), std::abs(1 - (ua + u * ab).norm())});
  }
  return h;
}

}  // namespace csgrt
