// Crossings within rounding of an edge of a triangle nearly parallel to the ray, and through
// slivers: the t of such a crossing must be that of the triangle the exact ray crosses. Checked
// against every triangle intersected in __float128 (Moller-Trumbore on the exact double inputs),
// independent of Mesh's crossing rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "primitives/mesh.h"
#include "primitives/tessellate.h"
#include "primitives/torus.h"
#include "test_util.h"

namespace csgrt {
namespace {

using Q = __float128;

struct QVec3 {
  Q x, y, z;
  QVec3 operator-(const QVec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Q Dot(const QVec3& o) const { return x * o.x + y * o.y + z * o.z; }
  QVec3 Cross(const QVec3& o) const {
    return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x};
  }
};
QVec3 ToQ(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

struct RefCrossing {
  double t;
  int sign;
  double cosine;  // |cos| between the ray and the face's normal
};

// Every triangle the line crosses strictly inside (no ray here passes within 1e-20 of an edge
// in barycentric terms, far above __float128's rounding, so no tie rule is needed; checked).
std::vector<RefCrossing> ReferenceCrossings(const PolyMesh& m, const Ray& r) {
  const QVec3 o = ToQ(r.o), d = ToQ(r.d);
  std::vector<RefCrossing> out;
  for (const auto& tri : m.triangles) {
    const QVec3 a = ToQ(m.vertices[tri[0]]), e1 = ToQ(m.vertices[tri[1]]) - a,
                e2 = ToQ(m.vertices[tri[2]]) - a;
    const QVec3 p = d.Cross(e2);
    const Q det = e1.Dot(p);
    if (det == 0) continue;
    const QVec3 s = o - a;
    const Q u = s.Dot(p) / det;
    const QVec3 q = s.Cross(e1);
    const Q v = d.Dot(q) / det;
    const Q margin = std::min({u, v, 1 - u - v});
    EXPECT_TRUE(margin > Q(1e-20) || margin < Q(-1e-20)) << "a tie: the reference needs a rule";
    if (margin <= 0) continue;
    const QVec3 n = e1.Cross(e2);
    const double cosine =
        std::abs(double(n.Dot(d))) / (std::sqrt(double(n.Dot(n))) * std::sqrt(double(d.Dot(d))));
    out.push_back({double(e2.Dot(q) / det), det > 0 ? 1 : -1, cosine});  // d . n < 0: entering
  }
  std::sort(out.begin(), out.end(),
            [](const RefCrossing& x, const RefCrossing& y) { return x.t < y.t; });
  return out;
}

struct RefSpan {
  RefCrossing in, out;
};

// Spans from the running sum of the signs along the whole line, kept where t >= 0.
std::vector<RefSpan> ReferenceSpans(const PolyMesh& m, const Ray& r) {
  std::vector<RefSpan> spans;
  int sum = 0;
  RefCrossing in{};
  for (const RefCrossing& c : ReferenceCrossings(m, r)) {
    const int before = sum;
    sum += c.sign;
    if (before <= 0 && sum > 0) in = c;
    if (before > 0 && sum <= 0 && c.t > 0) spans.push_back({in, c});
  }
  return spans;
}

void ExpectSpansMatchReference(const Mesh& mesh, const PolyMesh& reference, const Ray& r) {
  SpanList got;
  mesh.Spans(r, TRange{0, kInf}, 0, got);
  const std::vector<RefSpan> want = ReferenceSpans(reference, r);
  ASSERT_EQ(got.size(), want.size()) << got.ToString();
  const double size = mesh.Bounds().Diagonal().norm();
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i].in.t, want[i].in.t,
                testing::EndpointTol(r, want[i].in.t, size, want[i].in.cosine));
    EXPECT_NEAR(got[i].out.t, want[i].out.t,
                testing::EndpointTol(r, want[i].out.t, size, want[i].out.cosine));
  }
}

// Found by `csgrt check examples/torus.json`: the ray passes within rounding of edge (13, 14) of
// the level-0 torus mesh, whose triangle (9, 13, 14) is parallel to it up to cos = 6e-17. The
// rounding gave the crossing to that triangle, whose weights put it at t = 6.148 instead of the
// 6.334 where the exact ray enters the well-conditioned neighbour (13, 18, 14); Spans then
// merged it with the exit at 6.387 into a graze and the span was lost.
const Ray kNearlyParallelRay{{1.5729648685012589, 3.74172531062933, -5.2432686922989626},
                             {-0.3448696938769984, -0.58844705777219508, 0.73129676222750528}};

PolyMesh TorusLevel0() {
  const Torus torus(Vec3(0, 0, 0), Vec3(0, 1, 0), 1.2, 0.35);
  return Tessellate(torus, 0, TessellationSide::kOnSurface, Bounds3({-2, -1, -2}, {2, 1, 2})).mesh;
}

TEST(MeshEdge, CrossingNearAnEdgeOfANearlyParallelTriangleTakesTheNeighboursT) {
  const PolyMesh poly = TorusLevel0();
  const Mesh mesh(poly);
  const std::vector<RefSpan> want = ReferenceSpans(poly, kNearlyParallelRay);
  ASSERT_EQ(want.size(), 1u);
  // The expectation comes from well-conditioned triangles.
  EXPECT_GT(want[0].in.cosine, 0.1);
  EXPECT_GT(want[0].out.cosine, 0.1);
  ExpectSpansMatchReference(mesh, poly, kNearlyParallelRay);

  // The crossing is reported on the neighbour the exact ray crosses, with its normal.
  std::vector<Mesh::Crossing> c;
  mesh.Crossings(kNearlyParallelRay, TRange{-kInf, kInf}, c);
  ASSERT_EQ(c.size(), 2u);
  const Vec3 n = mesh.Normal(kNearlyParallelRay.At(c[0].t), c[0].face);
  EXPECT_NEAR(std::abs(n.normalized().dot(kNearlyParallelRay.d)), want[0].in.cosine, 1e-12);
}

TEST(MeshEdge, InsideOutMeshIsFlippedWithItsNeighbours) {
  // The same surface listed inward: flipped at construction, and the neighbours across edges
  // must follow the flip.
  PolyMesh poly = TorusLevel0();
  for (auto& t : poly.triangles) std::swap(t[1], t[2]);
  const Mesh mesh(poly);
  ASSERT_TRUE(mesh.Reoriented());
  ExpectSpansMatchReference(mesh, TorusLevel0(), kNearlyParallelRay);
}

TEST(MeshEdge, SliverTriangleGivesTheExactPlane) {
  // [-1, 1]^3 with its +z face fanned at a vertex 1e-12 inside the edge 4-5: the weights of the
  // sliver (4, 5, p) are off by ~1e-4, which put t off by 3e-6 (csg/stability's
  // mesh_sliver_triangle_1e-12); every crossing of z = 1 must be at its plane.
  PolyMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  m.vertices.push_back(Vec3(0.25, -1 + 1e-12, 1));
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 8}, {5, 7, 8}, {7, 4, 8}, {4, 7, 6}, {0, 1, 5},
                 {0, 5, 4}, {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  const Mesh mesh(m);
  // Aimed inside the sliver (5e-13 from its long edges) from many directions.
  for (int i = 0; i < 64; ++i) {
    const double a = 0.1 * i, b = 0.3 + 0.02 * i;
    const Vec3 d(std::cos(a) * std::sin(b), std::sin(a) * std::sin(b), -std::cos(b));
    const Vec3 aim(-0.6 + 0.02 * i, -1 + 5e-13, 1);
    ExpectSpansMatchReference(mesh, m, Ray{aim - 4 * d, d});
  }
}

}  // namespace
}  // namespace csgrt
