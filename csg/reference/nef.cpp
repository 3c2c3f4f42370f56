// The one translation unit that includes CGAL: Nef booleans over the polyhedral leaves, the
// result's triangles in an AABB tree, and exact ray spans on it (robustness.md B.1, B.2).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "csg/reference/reference.h"

namespace csgrt::reference {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using Point = K::Point_3;
using Vector = K::Vector_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Nef = CGAL::Nef_polyhedron_3<K>;
using Triangle = K::Triangle_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using AabbPrimitive = CGAL::AABB_triangle_primitive<K, TriangleIt>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K, AabbPrimitive>>;

// A leaf's triangles with its transform applied in exact arithmetic: the double matrix entries
// and the double vertex coordinates are exact rationals, so the world points are exact images.
Nef LeafNef(const PolyLeaf& leaf) {
  const PolyMesh& pm = leaf.mesh->polymesh();
  const Mat4& m = leaf.worldFromObject.Matrix();
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> index;
  index.reserve(pm.vertices.size());
  for (const Vec3& v : pm.vertices) {
    FT c[3];
    for (int i = 0; i < 3; ++i)
      c[i] =
          FT(m(i, 0)) * FT(v.x()) + FT(m(i, 1)) * FT(v.y()) + FT(m(i, 2)) * FT(v.z()) + FT(m(i, 3));
    index.push_back(sm.add_vertex(Point(c[0], c[1], c[2])));
  }
  // A mirroring transform turns the outward orientation inward: reverse the triangles.
  const bool flip = leaf.worldFromObject.Determinant() < 0;
  for (const auto& t : pm.triangles) {
    if (flip)
      sm.add_face(index[t[0]], index[t[2]], index[t[1]]);
    else
      sm.add_face(index[t[0]], index[t[1]], index[t[2]]);
  }
  return Nef(sm);
}

// Regularized booleans, as csgrt's span merges are: closure of the interior after each one
// (two boxes touching at a face otherwise intersect to a flat, non-empty set).
Nef Evaluate(const PolyScene& scene, const PolyNode& node) {
  switch (node.kind) {
    case NodeKind::kPrimitive:
      return LeafNef(scene.leaves[node.leaf]);
    case NodeKind::kUnion: {
      Nef r(Nef::EMPTY);
      for (const PolyNode& c : node.children) r = (r + Evaluate(scene, c)).regularization();
      return r;
    }
    case NodeKind::kIntersection: {
      if (node.children.empty()) return Nef(Nef::EMPTY);
      Nef r = Evaluate(scene, node.children[0]);
      for (size_t i = 1; i < node.children.size() && !r.is_empty(); ++i)
        r = (r * Evaluate(scene, node.children[i])).regularization();
      return r;
    }
    case NodeKind::kDifference: {
      if (node.children.empty()) return Nef(Nef::EMPTY);
      Nef r = Evaluate(scene, node.children[0]);
      for (size_t i = 1; i < node.children.size() && !r.is_empty(); ++i)
        r = (r - Evaluate(scene, node.children[i])).regularization();
      return r;
    }
  }
  return Nef(Nef::EMPTY);
}

double ToDouble(const FT& x) { return CGAL::to_double(x); }

}  // namespace

struct NefSolid::Impl {
  Nef nef;
  std::vector<Triangle> triangles;
  std::vector<Vec3> unitNormals;  // rounded, for the ends' cosines only
  AabbTree tree;
};

NefSolid::NefSolid(const PolyScene& scene) : impl_(std::make_unique<Impl>()) {
  impl_->nef = Evaluate(scene, scene.root);
  // Triangles of the result: the polygon soup works for non-manifold results too (two solids
  // sharing only an edge), which a Surface_mesh cannot hold.
  std::vector<Point> points;
  std::vector<std::vector<size_t>> polygons;
  if (!impl_->nef.is_empty())
    CGAL::convert_nef_polyhedron_to_polygon_soup(impl_->nef, points, polygons, true);
  for (const auto& p : polygons) {
    for (size_t i = 1; i + 1 < p.size(); ++i) {
      Triangle t(points[p[0]], points[p[i]], points[p[i + 1]]);
      if (t.is_degenerate()) continue;
      const Vector n = CGAL::cross_product(t[1] - t[0], t[2] - t[0]);
      impl_->unitNormals.push_back(
          Vec3(ToDouble(n.x()), ToDouble(n.y()), ToDouble(n.z())).normalized());
      impl_->triangles.push_back(t);
    }
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
}

NefSolid::~NefSolid() = default;
NefSolid::NefSolid(NefSolid&&) noexcept = default;
NefSolid& NefSolid::operator=(NefSolid&&) noexcept = default;

size_t NefSolid::ResultFacets() const { return impl_->triangles.size(); }
bool NefSolid::Empty() const { return impl_->nef.is_empty(); }

void NefSolid::Spans(const Ray& r, TRange range, RaySpans& out) const {
  out.clear();
  if (!r.IsValid() || impl_->triangles.empty() || !(range.min < range.max)) return;
  const Point o(r.o.x(), r.o.y(), r.o.z());
  const Vector d(r.d.x(), r.d.y(), r.d.z());
  const FT dd = d * d;
  const Vec3 unitD = r.d.normalized();

  // All crossings of the line (a line lying in a triangle gives a segment: both ends), each
  // with the smallest |cos| of the triangles met there.
  using Hit = AabbTree::Intersection_and_primitive_id<K::Line_3>::Type;
  std::vector<Hit> hits;
  impl_->tree.all_intersections(K::Line_3(o, d), std::back_inserter(hits));
  std::vector<std::pair<FT, double>> ts;
  for (const Hit& h : hits) {
    const size_t face = size_t(h.second - impl_->triangles.cbegin());
    const double c = std::abs(unitD.dot(impl_->unitNormals[face]));
    if (const Point* p = boost::get<Point>(&h.first)) {
      ts.push_back({((*p - o) * d) / dd, c});
    } else if (const auto* s = boost::get<K::Segment_3>(&h.first)) {
      ts.push_back({((s->source() - o) * d) / dd, 0.0});
      ts.push_back({((s->target() - o) * d) / dd, 0.0});
    }
  }
  std::sort(ts.begin(), ts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  // Boundaries: the window's ends (where finite) and every distinct crossing strictly inside.
  const bool loFinite = std::isfinite(range.min), hiFinite = std::isfinite(range.max);
  const FT lo = loFinite ? FT(range.min) : FT(0), hi = hiFinite ? FT(range.max) : FT(0);
  std::vector<std::pair<FT, double>> b;
  if (loFinite) b.push_back({lo, 1.0});
  for (auto& [t, c] : ts) {
    if ((loFinite && !(lo < t)) || (hiFinite && !(t < hi))) continue;
    if (!b.empty() && b.back().first == t) {  // exact deduplication: edges, vertices
      b.back().second = std::min(b.back().second, c);
      continue;
    }
    b.push_back({t, c});
  }
  if (hiFinite) b.push_back({hi, 1.0});

  // Classify every gap by its midpoint; a point on the boundary is outside (regularized), so a
  // ray lying in a face gets nothing there. Beyond the outermost crossings the bounded solid is
  // absent, which is why an infinite window needs no more boundaries.
  bool open = false;
  for (size_t i = 0; i + 1 < b.size(); ++i) {
    const Point mid = o + ((b[i].first + b[i + 1].first) / 2) * d;
    const auto located = impl_->nef.locate(mid);
    Nef::Volume_const_handle volume;
    const bool inside = CGAL::assign(volume, located) && volume->mark();
    if (!inside) {
      open = false;
      continue;
    }
    if (open) {  // a crossing between two inside gaps (an internal facet of the soup)
      out.back().tOut = ToDouble(b[i + 1].first);
      out.back().cosOut = b[i + 1].second;
    } else {
      out.push_back(
          RaySpan{ToDouble(b[i].first), ToDouble(b[i + 1].first), b[i].second, b[i + 1].second});
      open = true;
    }
  }
}

}  // namespace csgrt::reference
