// The closed triangle mesh: validation, analytic cases, and rays aimed exactly at edges and
// vertices (an icosphere, an integer octahedron and cube), checked for well-formed crossings and
// against the analytic sphere; and random rays checked against Contains and a winding number.
#include "primitives/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "primitives/sphere.h"
#include "property_check.h"
#include "test_meshes.h"

namespace csgrt {
namespace {

using testing::BoxMesh;

// ---- Test meshes
// ---------------------------------------------------------------------------------

// Icosahedron split `level` times, every vertex projected onto the sphere (inscribed).
PolyMesh Icosphere(int level, double radius, const Vec3& center = Vec3::Zero()) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  PolyMesh m;
  m.vertices = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
                {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Vec3& v : m.vertices) v.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return mid[key] = uint32_t(m.vertices.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& t : m.triangles) {
      const uint32_t a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  for (Vec3& v : m.vertices) v = center + radius * v;
  return m;
}

// Distance from the centre to the nearest face plane: the radius of the ball inside the mesh.
double InscribedRadius(const PolyMesh& m, const Vec3& center) {
  double r = kInf;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    r = std::min(r, n.dot(a - center));
  }
  return r;
}

// |x| + |y| + |z| <= s: integer vertices.
PolyMesh Octahedron(double s) {
  PolyMesh m;
  m.vertices = {{s, 0, 0}, {-s, 0, 0}, {0, s, 0}, {0, -s, 0}, {0, 0, s}, {0, 0, -s}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

PolyMesh Concat(const std::vector<PolyMesh>& parts) {
  PolyMesh m;
  for (const PolyMesh& p : parts) {
    const uint32_t base = uint32_t(m.vertices.size());
    m.vertices.insert(m.vertices.end(), p.vertices.begin(), p.vertices.end());
    for (auto t : p.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return m;
}

// Generalized winding number (sum of signed solid angles, Van Oosterom & Strackee): an oracle for
// containment independent of any ray.
double WindingNumber(const PolyMesh& m, const Vec3& p) {
  double sum = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * kPi);
}

// Watertight test without the tie rule (inclusive edge tests): how many triangles report a hit.
// Used only to show that the aimed rays really meet exact ties.
int RawInclusiveHits(const PolyMesh& m, const Ray& r) {
  const Vec3 ad = r.d.cwiseAbs();
  int kz = ad.x() >= ad.y() ? (ad.x() >= ad.z() ? 0 : 2) : (ad.y() >= ad.z() ? 1 : 2);
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (r.d[kz] < 0) std::swap(kx, ky);
  const double sx = r.d[kx] / r.d[kz], sy = r.d[ky] / r.d[kz];
  int hits = 0;
  for (const auto& t : m.triangles) {
    double x[3], y[3];
    for (int i = 0; i < 3; ++i) {
      const Vec3 v = m.vertices[t[i]] - r.o;
      x[i] = v[kx] - sx * v[kz];
      y[i] = v[ky] - sy * v[kz];
    }
    const double u = x[2] * y[1] - y[2] * x[1], v = x[0] * y[2] - y[0] * x[2],
                 w = x[1] * y[0] - y[1] * x[0];
    if (((u >= 0 && v >= 0 && w >= 0) || (u <= 0 && v <= 0 && w <= 0)) && u + v + w != 0) ++hits;
  }
  return hits;
}

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const Vec3 v(g(rng), g(rng), g(rng));
    if (v.norm() > 1e-3) return v.normalized();
  }
}

// Crossings over the whole line are well formed: even in number, signs summing to zero, and for
// a convex mesh at most one entering followed by one leaving.
void ExpectWellFormed(const Mesh& mesh, const Ray& r, bool convex, std::vector<Mesh::Crossing>& c) {
  SCOPED_TRACE("ray " + ToString(r.o) + " + t " + ToString(r.d));
  mesh.Crossings(r, TRange{-kInf, kInf}, c);
  int sum = 0;
  for (const auto& x : c) sum += x.sign;
  EXPECT_EQ(c.size() % 2, 0u);
  EXPECT_EQ(sum, 0);
  if (convex) {
    ASSERT_LE(c.size(), 2u);
    // Entering then leaving. A graze at a vertex or edge is a +1 and a -1 at the same point,
    // whose t's may come out in either order by a few ulps (t is accurate to a few ulps of
    // |o| + |t d|; 64 covers it): the winding sum in Spans cancels them either way.
    const double slack =
        c.size() == 2 ? Gamma(64) * (r.o.norm() + std::abs(c[1].t) * r.d.norm()) / r.d.norm() : 0;
    if (c.size() == 2 && c[1].t - c[0].t > slack) {
      EXPECT_EQ(c[0].sign, 1) << c[0].t << " " << c[1].t;
      EXPECT_EQ(c[1].sign, -1);
    }
  }
}

// ---- Validation
// ----------------------------------------------------------------------------------

TEST(MeshValidation, RejectsOpenNonManifoldAndBadIndices) {
  PolyMesh open = BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  open.triangles.pop_back();
  try {
    Mesh m(open);
    FAIL() << "open mesh accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
  PolyMesh flippedOne = BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  std::swap(flippedOne.triangles[3][1], flippedOne.triangles[3][2]);
  EXPECT_THROW(Mesh{flippedOne}, std::invalid_argument);
  // Two cubes sharing an edge ring: an edge used by four triangles.
  PolyMesh doubled = BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const PolyMesh again = doubled;
  doubled.triangles.insert(doubled.triangles.end(), again.triangles.begin(), again.triangles.end());
  EXPECT_THROW(Mesh{doubled}, std::invalid_argument);
  PolyMesh badIndex = BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  badIndex.triangles[0][1] = 8;
  EXPECT_THROW(Mesh{badIndex}, std::invalid_argument);
  PolyMesh nan = BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  nan.vertices[2].x() = std::nan("");
  EXPECT_THROW(Mesh{nan}, std::invalid_argument);
  EXPECT_THROW(Mesh{PolyMesh{}}, std::invalid_argument);
}

TEST(MeshValidation, DropsRepeatedIndexTrianglesAndFlipsInsideOut) {
  PolyMesh m = BoxMesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  m.triangles.push_back({0, 0, 3});
  Mesh a(m);
  EXPECT_EQ(a.DroppedTriangles(), 1u);
  EXPECT_EQ(a.TriangleCount(), 12u);
  EXPECT_FALSE(a.Reoriented());
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  Mesh b(m);
  EXPECT_TRUE(b.Reoriented());
  SpanList s;
  b.Spans(Ray{Vec3(0.3, 0.4, -1), Vec3(0, 0, 1)}, TRange{}, 0, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 2);
}

// ---- Analytic cases
// ------------------------------------------------------------------------------

TEST(Mesh, CubeSpansFacesAndNormals) {
  const Mesh m(BoxMesh(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  EXPECT_STREQ(m.Name(), "mesh");
  SpanList s;
  const Ray r{Vec3(0.5, 0.7, -3), Vec3(0, 0, 2)};
  m.Spans(r, TRange{}, 7, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1.5);
  EXPECT_EQ(s[0].out.t, 2.5);
  EXPECT_EQ(s[0].in.leaf, 7u);
  EXPECT_LT(m.Normal(r.At(1.5), s[0].in.face).dot(r.d), 0);
  EXPECT_GT(m.Normal(r.At(2.5), s[0].out.face).dot(r.d), 0);
  // Clipped by the range, and a ray starting inside.
  m.Spans(r, TRange{2, 2.2}, 7, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.leaf, kNoLeaf);
  EXPECT_EQ(s[0].out.leaf, kNoLeaf);
  m.Spans(Ray{Vec3(1, 1, 1), Vec3(1, 0, 0)}, TRange{}, 0, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 0);
  EXPECT_EQ(s[0].in.leaf, kNoLeaf);
  EXPECT_EQ(s[0].out.t, 1);
  // The main diagonal through two vertices (robustness note B3).
  m.Spans(Ray{Vec3(-1, -1, -1), Vec3(1, 1, 1)}, TRange{}, 0, s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].in.t, 1);
  EXPECT_EQ(s[0].out.t, 3);
  // Misses and invalid rays give nothing.
  m.Spans(Ray{Vec3(5, 5, -1), Vec3(0, 0, 1)}, TRange{}, 0, s);
  EXPECT_TRUE(s.empty());
  m.Spans(Ray{Vec3(1, 1, 1), Vec3(0, 0, 0)}, TRange{}, 0, s);
  EXPECT_TRUE(s.empty());
  EXPECT_TRUE(m.Contains(Vec3(1, 1, 1)));
  EXPECT_FALSE(m.Contains(Vec3(3, 1, 1)));
  EXPECT_TRUE(m.Bounds().Contains(Vec3(2, 2, 2)));
}

// Two shells in one mesh, the inner one inside-out: a hollow ball.
TEST(Mesh, HollowShell) {
  PolyMesh inner = Icosphere(2, 0.5);
  for (auto& t : inner.triangles) std::swap(t[1], t[2]);
  const Mesh m(Concat({Icosphere(2, 1.0), inner}));
  EXPECT_FALSE(m.Reoriented());
  SpanList s;
  m.Spans(Ray{Vec3(0, 0, -3), Vec3(0.001, 0.002, 1)}, TRange{}, 0, s);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FALSE(m.Contains(Vec3(0, 0, 0)));
  EXPECT_TRUE(m.Contains(Vec3(0, 0, 0.75)));
}

// ---- Rays aimed exactly at vertices and edges
// ----------------------------------------------------

struct AimedStats {
  int rays = 0, crossing = 0, grazing = 0, rawTies = 0;
};

// Rays through a target point on the icosphere (a vertex or an edge midpoint, in double): from
// directions inside a 30-degree cone about the inward normal (they enter there), checked against
// the sandwich ball(r_in) within mesh within ball(R); and from random directions (crossings only).
void ShootAt(const Mesh& mesh, const PolyMesh& pm, const Vec3& target, double R, double rIn,
             std::mt19937_64& rng, AimedStats& st) {
  const Sphere outer(Vec3::Zero(), R), inner(Vec3::Zero(), rIn);
  std::vector<Mesh::Crossing> c;
  SpanList s;
  for (int k = 0; k < 8; ++k) {
    Vec3 d = k < 4 ? (-target.normalized() + 0.5 * RandomUnit(rng)).normalized() : RandomUnit(rng);
    if (k < 4 && d.dot(-target.normalized()) < std::cos(kPi / 6)) {
      --k;
      continue;
    }
    const Ray r{target - 3 * R * d, d};
    ++st.rays;
    const int raw = RawInclusiveHits(pm, r);
    ExpectWellFormed(mesh, r, true, c);
    if (c.size() == 2)
      ++st.crossing;
    else
      ++st.grazing;
    if (raw != int(c.size())) ++st.rawTies;
    mesh.Spans(r, TRange{-kInf, kInf}, 0, s);
    ASSERT_TRUE(s.IsValid());
    ASSERT_LE(s.size(), 1u);
    if (k >= 4) continue;
    // Entering at the target: a crossing, never a graze.
    ASSERT_EQ(s.size(), 1u) << "ray through " << ToString(target);
    double o0, o1, i0, i1;
    ASSERT_TRUE(outer.Roots(r, &o0, &o1));
    ASSERT_TRUE(inner.Roots(r, &i0, &i1));
    // Slack for rounding only: crossings and roots are each within a few ulps of the distances
    // involved (|o| + R, with |d| = 1), divided by the entry cosine (>= cos 30 deg here) for the
    // entry; 64 ulps covers both with margin.
    const double tol = Gamma(64) * (r.o.norm() + R) / std::cos(kPi / 6);
    EXPECT_GE(s[0].in.t, o0 - tol);
    EXPECT_LE(s[0].in.t, i0 + tol);
    EXPECT_LE(s[0].out.t, o1 + tol);
    EXPECT_GE(s[0].out.t, i1 - tol);
    // The entry is at the target (a vertex lies on the sphere; a midpoint within h of it).
    EXPECT_NEAR(s[0].in.t, 3 * R, (R - rIn) / std::cos(kPi / 6) + tol);
  }
}

TEST(MeshAimed, IcosphereVerticesAndEdgeMidpoints) {
  const uint64_t seed = 20240601;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  for (double R : {1.0, 1e-3, 1e4}) {
    const PolyMesh pm = Icosphere(3, R);
    const Mesh mesh(pm);
    const double rIn = InscribedRadius(pm, Vec3::Zero());
    AimedStats vert, edge;
    for (const Vec3& v : pm.vertices) ShootAt(mesh, pm, v, R, rIn, rng, vert);
    for (const auto& t : pm.triangles)
      for (int k = 0; k < 3; ++k)
        if (t[k] < t[(k + 1) % 3])
          ShootAt(mesh, pm, 0.5 * (pm.vertices[t[k]] + pm.vertices[t[(k + 1) % 3]]), R, rIn, rng,
                  edge);
    std::printf(
        "[ aimed    ] R=%g h/R=%.3g  vertices: %d rays, %d crossing, %d grazing, %d where the raw "
        "inclusive test miscounts;  edges: %d rays, %d crossing, %d grazing, %d raw miscounts\n",
        R, (R - rIn) / R, vert.rays, vert.crossing, vert.grazing, vert.rawTies, edge.rays,
        edge.crossing, edge.grazing, edge.rawTies);
    EXPECT_GT(vert.rawTies, 0) << "the aimed rays should meet exact ties";
  }
}

// Rays through the centre and a vertex: they pass through two antipodal vertices.
TEST(MeshAimed, IcosphereDiametersThroughVertexPairs) {
  const PolyMesh pm = Icosphere(2, 1.0);
  const Mesh mesh(pm);
  std::vector<Mesh::Crossing> c;
  SpanList s;
  int rays = 0;
  for (const Vec3& v : pm.vertices) {
    const Ray r{-3 * v, v};
    ExpectWellFormed(mesh, r, true, c);
    ASSERT_EQ(c.size(), 2u);
    mesh.Spans(r, TRange{}, 0, s);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(s[0].in.t, 2, Gamma(16) * 4);
    EXPECT_NEAR(s[0].out.t, 4, Gamma(16) * 4);
    ++rays;
  }
  EXPECT_EQ(rays, 162);
}

// Integer octahedron |x|+|y|+|z| <= 2 and integer cube [0,2]^3, axis-aligned rays on a
// half-integer grid: through vertices, along and across edges, in face planes.
TEST(MeshAimed, AxisAlignedRaysThroughIntegerMeshes) {
  const Mesh oct(Octahedron(2));
  const Mesh cube(BoxMesh(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  std::vector<Mesh::Crossing> c;
  SpanList s;
  int rays = 0, nonEmpty = 0, ambiguous = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int sgn : {1, -1})
      for (int i = -6; i <= 6; ++i)
        for (int j = -6; j <= 6; ++j) {
          Vec3 d = Vec3::Zero();
          d[axis] = sgn;
          Vec3 o = Vec3::Zero();
          o[(axis + 1) % 3] = 0.5 * i;
          o[(axis + 2) % 3] = 0.5 * j;
          o[axis] = -5.0 * sgn;
          const Ray r{o, d};
          const double p = o[(axis + 1) % 3], q = o[(axis + 2) % 3];
          // Octahedron: the chord |x| <= 2 - |p| - |q| when that is positive; a single point (a
          // graze) when it is 0.
          ExpectWellFormed(oct, r, true, c);
          oct.Spans(r, TRange{}, 0, s);
          ASSERT_TRUE(s.IsValid());
          const double half = 2 - std::abs(p) - std::abs(q);
          if (half > 0) {
            ASSERT_EQ(s.size(), 1u) << ToString(o) << " " << ToString(d);
            EXPECT_EQ(s[0].in.t, 5 - half);
            EXPECT_EQ(s[0].out.t, 5 + half);
            ++nonEmpty;
          } else {
            EXPECT_TRUE(s.empty()) << ToString(o) << " " << ToString(d);
          }
          // Cube: inside strictly between the faces gives [5, 7] (sgn +) or [3, 5] (sgn -);
          // a ray lying in a face plane (p or q in {0, 2}) gets the spans of the generic
          // neighbouring rays on one side (the tie rule's perturbation): one of the two answers.
          ExpectWellFormed(cube, r, true, c);
          cube.Spans(r, TRange{}, 0, s);
          ASSERT_TRUE(s.IsValid());
          const bool inP = p > 0 && p<2, inQ = q> 0 && q < 2;
          const bool onP = p == 0 || p == 2, onQ = q == 0 || q == 2;
          const double t0 = sgn > 0 ? 5 : 3;
          if (inP && inQ) {
            ASSERT_EQ(s.size(), 1u);
            EXPECT_EQ(s[0].in.t, t0);
            EXPECT_EQ(s[0].out.t, t0 + 2);
          } else if ((inP || onP) && (inQ || onQ)) {
            ++ambiguous;
            if (!s.empty()) {
              ASSERT_EQ(s.size(), 1u);
              EXPECT_EQ(s[0].in.t, t0);
              EXPECT_EQ(s[0].out.t, t0 + 2);
            }
          } else {
            EXPECT_TRUE(s.empty());
          }
          rays += 2;
        }
  std::printf(
      "[ integer  ] %d axis-aligned rays, %d octahedron chords, %d cube rays in face "
      "planes\n",
      rays, nonEmpty, ambiguous);
}

// ---- Random rays: no leaks
// -------------------------------------------------------------------------

// A non-convex closed mesh: an icosphere with seeded radial bumps.
PolyMesh BumpySphere(int level, uint64_t seed) {
  PolyMesh m = Icosphere(level, 1.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.7, 1.2);
  for (Vec3& v : m.vertices) v *= u(rng);
  return m;
}

TEST(MeshRandom, NoLeaksOver100kRays) {
  const uint64_t seed = 987654321;
  SCOPED_TRACE("seed " + std::to_string(seed));
  const PolyMesh pm = BumpySphere(3, seed);
  const Mesh mesh(pm);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::uniform_int_distribution<size_t> pickV(0, pm.vertices.size() - 1),
      pickT(0, pm.triangles.size() - 1);
  const uint64_t fallbacksBefore = Mesh::HeapFallbacks();
  std::vector<Mesh::Crossing> c;
  SpanList s;
  int spanChecks = 0, gapChecks = 0, oracleChecks = 0, badSpan = 0, badGap = 0, badOracle = 0;
  for (int i = 0; i < 100000; ++i) {
    // A third aimed at a vertex, a third at an edge midpoint, a third generic.
    Vec3 target(u(rng), u(rng), u(rng));
    if (i % 3 == 0) {
      target = pm.vertices[pickV(rng)];
    } else if (i % 3 == 1) {
      const auto& t = pm.triangles[pickT(rng)];
      target = 0.5 * (pm.vertices[t[0]] + pm.vertices[t[1]]);
    }
    const Vec3 d = RandomUnit(rng);
    const Ray r{target - 4 * d, d};
    ExpectWellFormed(mesh, r, false, c);
    mesh.Spans(r, TRange{}, 0, s);
    ASSERT_TRUE(s.IsValid()) << s.ToString();
    const bool oracle = i % 20 == 0;
    auto check = [&](double t, bool inside, int& bad) {
      const Vec3 p = r.At(t);
      if (mesh.Contains(p) != inside) {
        if (++bad < 4) {
          std::printf("ray %s + t %s, t=%.17g inside=%d spans %s\n", ToString(r.o).c_str(),
                      ToString(r.d).c_str(), t, inside, s.ToString().c_str());
          for (const auto& x : c) std::printf("   t=%.17g face %u sign %d\n", x.t, x.face, x.sign);
        }
      }
      if (oracle) {
        ++oracleChecks;
        if ((WindingNumber(pm, p) > 0.5) != inside) ++badOracle;
      }
    };
    double prev = 0;
    for (const Span& sp : s) {
      if (sp.in.t > prev) check(0.5 * (prev + sp.in.t), false, badGap), ++gapChecks;
      check(0.5 * (sp.in.t + sp.out.t), true, badSpan), ++spanChecks;
      prev = sp.out.t;
    }
  }
  std::printf(
      "[ random   ] 100000 rays: %d span midpoints, %d gap midpoints checked by Contains "
      "(%d / %d wrong); %d checked by winding number (%d wrong)\n",
      spanChecks, gapChecks, badSpan, badGap, oracleChecks, badOracle);
  EXPECT_EQ(badSpan, 0);
  EXPECT_EQ(badGap, 0);
  EXPECT_EQ(badOracle, 0);
  EXPECT_EQ(Mesh::HeapFallbacks(), fallbacksBefore) << "an ordinary ray used the heap";
}

// The shared property check (random rays and ranges, and as a transformed, mirrored tree leaf).
TEST(MeshProperty, RandomRaysAndTransforms) {
  EXPECT_TRUE(testing::CheckSolidPrimitive(Mesh(BumpySphere(2, 5)), 21));
  EXPECT_TRUE(testing::CheckSolidPrimitive(Mesh(BoxMesh(Vec3(-1, 0, 2), Vec3(1, 3, 2.5))), 22));
  PolyMesh inner = Icosphere(1, 0.5);
  for (auto& t : inner.triangles) std::swap(t[1], t[2]);
  EXPECT_TRUE(testing::CheckSolidPrimitive(Mesh(Concat({Icosphere(2, 1.0), inner})), 23));
}

// More crossings than the inline buffer: still right, and the fallback is counted.
TEST(MeshRandom, ManyLayersUseTheHeapFallback) {
  std::vector<PolyMesh> cubes;
  for (int i = 0; i < 40; ++i) cubes.push_back(BoxMesh(Vec3(2 * i, 0, 0), Vec3(2 * i + 1, 1, 1)));
  const Mesh m(Concat(cubes));
  const uint64_t before = Mesh::HeapFallbacks();
  SpanList s;
  m.Spans(Ray{Vec3(-1, 0.5, 0.5), Vec3(1, 0, 0)}, TRange{}, 0, s);
  EXPECT_EQ(Mesh::HeapFallbacks(), before + 1);
  ASSERT_EQ(s.size(), 40u);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(s[i].in.t, 2 * i + 1);
    EXPECT_EQ(s[i].out.t, 2 * i + 2);
  }
}

}  // namespace
}  // namespace csgrt
