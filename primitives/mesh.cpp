#include "primitives/mesh.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <unordered_map>

namespace csgrt {

std::atomic<uint64_t> Mesh::heapFallbacks_{0};

namespace {

// ---- Exact sign of a*b - c*d -------------------------------------------------------------------
// The products are split exactly with fma (error-free unless they underflow), and the four terms
// are summed into a non-overlapping expansion (Shewchuk's Grow-Expansion); its most significant
// non-zero component has the sign of the exact value.
void TwoSum(double a, double b, double* s, double* e) {
  *s = a + b;
  const double bv = *s - a;
  *e = (a - (*s - bv)) + (b - bv);
}

int ExactSignOfDifferenceOfProducts(double a, double b, double c, double d) {
  const double p = a * b, pe = std::fma(a, b, -p);
  const double q = c * d, qe = std::fma(c, d, -q);
  const double terms[4] = {pe, -qe, p, -q};
  double h[4];
  int n = 0;
  for (double x : terms) {
    double carry = x;
    for (int i = 0; i < n; ++i) TwoSum(carry, h[i], &carry, &h[i]);
    h[n++] = carry;
  }
  for (int i = n - 1; i >= 0; --i)
    if (h[i] != 0) return h[i] > 0 ? 1 : -1;
  return 0;
}

int Sign(double x) { return (x > 0) - (x < 0); }

void TwoProduct(double a, double b, double* p, double* e) {
  *p = a * b;
  *e = std::fma(a, b, -*p);
}

// Exact sign of d . ((q - o) x (p - o)), the sign the edge function of (p, q) has for the exact
// ray and vertices (E d_kz^2 = d_kz d . (Q x P) in the permuted axes, whose orientation flips
// exactly when d_kz < 0). Each difference is split exactly into two doubles, each of the 96
// products of three into four (exact unless they underflow), and their sum is grown into an
// expansion as above. For rare use: a crossing within rounding of an edge.
int ExactEdgeSign(const Vec3& d, const Vec3& o, const Vec3& p, const Vec3& q) {
  double P[3][2], Q[3][2];
  for (int i = 0; i < 3; ++i) {
    TwoSum(p[i], -o[i], &P[i][0], &P[i][1]);
    TwoSum(q[i], -o[i], &Q[i][0], &Q[i][1]);
  }
  double h[96];
  int n = 0;
  auto grow = [&](double x) {
    if (x == 0) return;
    for (int i = 0; i < n; ++i) TwoSum(x, h[i], &x, &h[i]);
    h[n++] = x;
  };
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    // The i-th component of Q x P, times d_i: d_i (Q_j P_k - Q_k P_j).
    for (int sign : {1, -1}) {
      const int a = sign > 0 ? j : k, b = sign > 0 ? k : j;
      for (double qa : Q[a])
        for (double pb : P[b]) {
          double x, xe, y, ye;
          TwoProduct(qa, pb, &x, &xe);
          TwoProduct(sign * d[i], x, &y, &ye);
          grow(y), grow(ye);
          TwoProduct(sign * d[i], xe, &y, &ye);
          grow(y), grow(ye);
        }
    }
  }
  for (int i = n - 1; i >= 0; --i)
    if (h[i] != 0) return h[i] > 0 ? 1 : -1;
  return 0;
}

// ---- The crossing rule
// --------------------------------------------------------------------------- Woop, Benthin & Wald
// (JCGT 2013): the ray becomes the +z axis after translating by -o, permuting axes and shearing;
// each vertex is transformed on its own, so the 2D edge function of an edge shared by two triangles
// is exactly the negation in the other one.
//
// Which triangles does the ray cross? Those whose projected triangle contains the origin of the
// 2D plane. Two refinements make this an exact, consistent predicate on the transformed vertices:
//  1. Sign: a computed edge function Qx*Py - Qy*Px that is non-zero already has the exact sign
//     (rounding is monotone, so fl(Qx*Py) and fl(Qy*Px) never swap order); one that rounds to 0
//     is recomputed exactly.
//  2. Ties (exactly 0: the ray passes through the edge's line, e.g. through an edge or a vertex):
//     the origin is perturbed symbolically to (eps, eps^2), which gives the edge function the
//     sign of (Qy - Py), or of (Px - Qx) when that is 0. The sign of a difference of doubles is
//     exact and flips with the edge's direction, so of two triangles sharing the edge exactly one
//     claims the ray; around a vertex, exactly the triangles a generic nearby ray would cross.
// A triangle whose projection has no area (an edge parallel to the ray, or the ray in its plane)
// is never crossed by the perturbed ray and is skipped.
//
// So the crossings are those of a generic line with a closed polyhedral surface: a ray through
// an edge or vertex where the surface is crossed counts once, one that merely grazes it there
// gets 0 or 2 crossings (entering and leaving at the same t, which cancel), and the signs over
// the whole line sum to zero. Spans follow from the running sum of the signs (see Spans).
[[gnu::noinline]] int EdgeSignOfZero(double px, double py, double qx, double qy) {
  if (const int s = ExactSignOfDifferenceOfProducts(qx, py, qy, px)) return s;
  if (const int s = Sign(qy - py)) return s;
  return Sign(px - qx);
}

// Small enough to inline into the per-triangle test; the rare zero goes out of line.
inline int EdgeSign(double value, double px, double py, double qx, double qy) {
  return value != 0 ? Sign(value) : EdgeSignOfZero(px, py, qx, qy);
}

struct RayFrame {
  int kx, ky, kz;
  double sx, sy, sz;
  Vec3 o, d;

  explicit RayFrame(const Ray& r) : o(r.o), d(r.d) {
    const Vec3 a = r.d.cwiseAbs();
    kz = a.x() >= a.y() ? (a.x() >= a.z() ? 0 : 2) : (a.y() >= a.z() ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (r.d[kz] < 0) std::swap(kx, ky);  // keep the winding
    sx = r.d[kx] / r.d[kz];
    sy = r.d[ky] / r.d[kz];
    sz = 1.0 / r.d[kz];
  }
};

// A vertex in the ray's frame: (x, y) sheared so the ray is the origin, z = t of its kz plane.
struct Projected {
  double x, y, z;
  double scale;  // |v - o|_inf: the size its rounding errors scale with
};

Projected Project(const RayFrame& f, const Vec3& v) {
  const Vec3 a = v - f.o;
  return {a[f.kx] - f.sx * a[f.kz], a[f.ky] - f.sy * a[f.kz], f.sz * a[f.kz],
          a.cwiseAbs().maxCoeff()};
}

// Bound on the error of the edge function of (p, q) against the exact vertices and ray: each
// sheared coordinate is a few operations on |v - o| (8 roundings of scale cover v - o, the
// rounded shear factor, its product and the difference), plus the products' own rounding.
// It depends on the edge alone, so both triangles sharing the edge agree on it.
double EdgeFunctionError(const Projected& p, const Projected& q) {
  const double delta = Gamma(8) * std::max(p.scale, q.scale);
  return delta * (std::abs(p.x) + std::abs(p.y) + std::abs(q.x) + std::abs(q.y)) +
         Gamma(3) * (std::abs(q.x * p.y) + std::abs(q.y * p.x));
}

// A triangle seen along the ray. Edge k is the one opposite vertex k, from vertex k+1 to k+2;
// its edge function e[k] is the (unnormalized) weight of vertex k.
struct FrameTriangle {
  Projected p[3];
  double e[3];
  double det;
  double t;             // Woop's t: the mean of the z's weighted by e
  double error;         // its bound: the weights' errors times the spread of the z's
  double edgeError[3];  // EdgeFunctionError of each edge
};

void Weigh(FrameTriangle& x) {
  x.det = x.e[0] + x.e[1] + x.e[2];
  x.t = (x.e[0] * x.p[0].z + x.e[1] * x.p[1].z + x.e[2] * x.p[2].z) / x.det;
  const double zLo = std::min({x.p[0].z, x.p[1].z, x.p[2].z});
  const double zHi = std::max({x.p[0].z, x.p[1].z, x.p[2].z});
  for (int k = 0; k < 3; ++k)
    x.edgeError[k] = EdgeFunctionError(x.p[(k + 1) % 3], x.p[(k + 2) % 3]);
  const double weightError = x.edgeError[0] + x.edgeError[1] + x.edgeError[2];
  x.error = weightError / std::abs(x.det) * (zHi - zLo) + Gamma(4) * std::max(-zLo, zHi);
}

double EdgeFunction(const Projected& p, const Projected& q) { return q.x * p.y - q.y * p.x; }

int EdgeSignOf(const Projected& p, const Projected& q) {
  return EdgeSign(EdgeFunction(p, q), p.x, p.y, q.x, q.y);
}

// t where the ray's line meets edge (p, q) as seen along the ray (the foot of the origin on the
// projected edge) and its error bound: the foot is off by about delta / |q - p| along the edge,
// which moves t by that times the edge's slope |dz| / |q - p|. False when the foot is off the
// segment by more than that (the ray does not pass the edge itself).
bool AlongEdge(const Projected& p, const Projected& q, double* t, double* err) {
  const double ex = q.x - p.x, ey = q.y - p.y;
  const double len2 = ex * ex + ey * ey;
  if (!(len2 > 0)) return false;
  const double len = std::sqrt(len2);
  const double s = -(p.x * ex + p.y * ey) / len2;
  const double sError = Gamma(16) * std::max(p.scale, q.scale) / len;
  if (!(s >= -sError && s <= 1 + sError)) return false;
  *t = p.z + std::clamp(s, 0.0, 1.0) * (q.z - p.z);
  *err = sError * std::abs(q.z - p.z) + Gamma(8) * std::max(std::abs(p.z), std::abs(q.z));
  return std::isfinite(*t);
}

// The mesh's arrays as raw pointers: the per-triangle test loads through them directly.
struct MeshView {
  const Vec3* vertices;
  const std::array<uint32_t, 3>* triangles;
  const Vec3* normals;
  const std::array<uint32_t, 3>* neighbours;  // across edge k of each triangle
};

// The crossing of the ray with a triangle, if any: t, +1 (entering) / -1, the face and err (see
// Mesh::Crossing).
//
// t is normally Woop's weighted mean of the vertices' z. Its error is that of the weights,
// (sum of the edge functions' errors) / |det| times the z spread, which explodes in two cases:
//  - The ray passes within rounding of an edge of a triangle nearly parallel to it (or lying in
//    its plane). Rounding may then give the crossing to that triangle while the exact ray
//    crosses its neighbour, and the weights put it anywhere along the nearly parallel face. If
//    the neighbour across such an edge contains the origin by its two other edges and faces
//    the same way, the crossing is the neighbour's: its t and face. Failing that, the edge's
//    own t (AlongEdge) where the ray passes that edge.
//  - A sliver (a vertex within a tiny distance of the opposite edge's line): t is the edge's t
//    at the origin's foot plus the opposite vertex's weight times that vertex's height in z
//    over its own foot on the edge. That is exact in exact arithmetic and has the error of the
//    small height, not of the long sides.
// Another form is used only when its bound is clearly (8x) below the weighted mean's, so
// ordinary triangles keep Woop's t. The crossing rule (which triangles claim the ray, and the
// sign) is unchanged by this: only t and the face reported move.
bool FinishCrossing(const RayFrame& f, const MeshView& m, FrameTriangle& x, Mesh::Crossing* out);

bool CrossTriangle(const RayFrame& f, const MeshView& m, uint32_t face, Mesh::Crossing* out) {
  const auto& tri = m.triangles[face];
  const Vec3 a = m.vertices[tri[0]] - f.o, b = m.vertices[tri[1]] - f.o,
             c = m.vertices[tri[2]] - f.o;
  const double ax = a[f.kx] - f.sx * a[f.kz], ay = a[f.ky] - f.sy * a[f.kz];
  const double bx = b[f.kx] - f.sx * b[f.kz], by = b[f.ky] - f.sy * b[f.kz];
  const double cx = c[f.kx] - f.sx * c[f.kz], cy = c[f.ky] - f.sy * c[f.kz];
  const double u = cx * by - cy * bx;  // edge (b, c)
  const double v = ax * cy - ay * cx;  // edge (c, a)
  const double w = bx * ay - by * ax;  // edge (a, b)
  const int su = EdgeSign(u, bx, by, cx, cy);
  if (su == 0) return false;
  const int sv = EdgeSign(v, cx, cy, ax, ay);
  if (sv != su) return false;
  const int sw = EdgeSign(w, ax, ay, bx, by);
  if (sw != su) return false;
  // With the axes kept right-handed, a positive projected orientation means d . n < 0.
  *out = Mesh::Crossing{0, face, su, 0};
  if (u + v + w == 0) {
    // The edge functions all rounded to 0 (a triangle tiny against its distance): intersect the
    // plane instead; d . n is not 0 here because the projection has area.
    out->t = m.normals[face].dot(a) / m.normals[face].dot(f.d);
    return std::isfinite(out->t);
  }
  FrameTriangle x;
  x.p[0] = {ax, ay, f.sz * a[f.kz], a.cwiseAbs().maxCoeff()};
  x.p[1] = {bx, by, f.sz * b[f.kz], b.cwiseAbs().maxCoeff()};
  x.p[2] = {cx, cy, f.sz * c[f.kz], c.cwiseAbs().maxCoeff()};
  x.e[0] = u, x.e[1] = v, x.e[2] = w;
  return FinishCrossing(f, m, x, out);
}

// The t of a crossing CrossTriangle found (out has its face and sign): kept out of line, so the
// test every candidate triangle goes through stays small.
[[gnu::noinline]] bool FinishCrossing(const RayFrame& f, const MeshView& m, FrameTriangle& x,
                                      Mesh::Crossing* out) {
  const uint32_t face = out->face;
  const int su = out->sign;
  const auto& tri = m.triangles[face];
  Weigh(x);
  out->t = x.t;
  if (!std::isfinite(x.t)) return false;

  double best = x.error / 8;
  for (int k = 0; k < 3; ++k) {
    const Projected &r = x.p[k], &p = x.p[(k + 1) % 3], &q = x.p[(k + 2) % 3];
    // No form over this edge can beat the rounding of its vertices' z (an ordinary triangle):
    // the neighbour's bound has Gamma(4) of it, the forms over the edge twice Gamma(8).
    const double zRounding = std::max(std::abs(p.z), std::abs(q.z));
    if (best <= Gamma(4) * zRounding) continue;
    const bool nearEdge = std::abs(x.e[k]) <= x.edgeError[k];
    if (!nearEdge && best <= 2 * Gamma(8) * zRounding) continue;
    const Vec3 &vp = m.vertices[tri[(k + 1) % 3]], &vq = m.vertices[tri[(k + 2) % 3]];
    // Within rounding of the edge, and the exact ray passes it on the other side: the exact
    // crossing is not this triangle's.
    if (nearEdge && ExactEdgeSign(f.d, f.o, vp, vq) != su) {
      // The neighbour: its vertex off the edge, the edge's other end, then this edge's start,
      // so its edge 0 is the shared one and its edges 1 and 2 must claim the origin with this
      // crossing's sign.
      const uint32_t n = m.neighbours[face][k];
      const auto& nt = m.triangles[n];
      int j = 0;
      while (nt[j] == tri[(k + 1) % 3] || nt[j] == tri[(k + 2) % 3]) ++j;
      FrameTriangle y;
      y.p[0] = Project(f, m.vertices[nt[j]]), y.p[1] = q, y.p[2] = p;
      if (EdgeSignOf(y.p[2], y.p[0]) == su && EdgeSignOf(y.p[0], y.p[1]) == su) {
        y.e[0] = EdgeFunction(y.p[1], y.p[2]);
        y.e[1] = EdgeFunction(y.p[2], y.p[0]);
        y.e[2] = EdgeFunction(y.p[0], y.p[1]);
        Weigh(y);
        if (y.error < best && std::isfinite(y.t)) {
          best = y.error;
          *out = Mesh::Crossing{y.t, n, su, 0};
          continue;
        }
      }
      // Both triangles sharing the edge compute its t from the same vertices in index order.
      const bool inOrder = tri[(k + 1) % 3] < tri[(k + 2) % 3];
      double te, err;
      if ((inOrder ? AlongEdge(p, q, &te, &err) : AlongEdge(q, p, &te, &err)) && err < best) {
        best = err;
        *out = Mesh::Crossing{te, face, su, err};
      }
      continue;
    }
    // The sliver form over edge k.
    double tFoot, err;
    if (!AlongEdge(p, q, &tFoot, &err)) continue;
    const double ex = q.x - p.x, ey = q.y - p.y;
    const double sR = ((r.x - p.x) * ex + (r.y - p.y) * ey) / (ex * ex + ey * ey);
    const double height = r.z - (p.z + sR * (q.z - p.z));
    const double te = tFoot + x.e[k] / x.det * height;
    const double sliverErr = 2 * err + x.edgeError[k] / std::abs(x.det) * std::abs(height);
    if (sliverErr < best && std::isfinite(te)) {
      best = sliverErr;
      *out = Mesh::Crossing{te, face, su, sliverErr};
    }
  }
  return true;
}

// Crossings of one query: an inline buffer that covers every ordinary ray, with a heap fallback
// (counted) for rays through very many layers.
class CrossingBuffer {
 public:
  static constexpr size_t kInline = 64;
  explicit CrossingBuffer(std::atomic<uint64_t>& fallbacks) : fallbacks_(fallbacks) {}
  void push_back(const Mesh::Crossing& c) {
    if (size_ < kInline) {
      inline_[size_++] = c;
      return;
    }
    if (heap_.empty()) {
      fallbacks_.fetch_add(1, std::memory_order_relaxed);
      heap_.assign(inline_, inline_ + size_);
    }
    heap_.push_back(c);
    ++size_;
  }
  Mesh::Crossing* begin() { return heap_.empty() ? inline_ : heap_.data(); }
  Mesh::Crossing* end() { return begin() + size_; }
  size_t size() const { return size_; }

 private:
  Mesh::Crossing inline_[kInline];
  std::vector<Mesh::Crossing> heap_;
  size_t size_ = 0;
  std::atomic<uint64_t>& fallbacks_;
};

void SortCrossings(Mesh::Crossing* b, Mesh::Crossing* e) {
  // Leaving before entering at equal t, then by face: a deterministic order.
  std::sort(b, e, [](const Mesh::Crossing& x, const Mesh::Crossing& y) {
    if (x.t != y.t) return x.t < y.t;
    if (x.sign != y.sign) return x.sign < y.sign;
    return x.face < y.face;
  });
}

uint64_t EdgeKey(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }

// A leaf's triangles share one box test; the triangle test is cheap next to a traversal step.
constexpr int kTrianglesPerLeaf = 4;

}  // namespace

// ---- Construction
// ----------------------------------------------------------------------------------

Mesh::Mesh(PolyMesh mesh) : mesh_(std::move(mesh)) {
  const size_t nv = mesh_.vertices.size();
  for (size_t i = 0; i < nv; ++i)
    if (!mesh_.vertices[i].allFinite())
      throw std::invalid_argument("mesh: vertex " + std::to_string(i) + " is not finite");
  if (nv >= 0xffffffffu) throw std::invalid_argument("mesh: too many vertices");
  std::vector<std::array<uint32_t, 3>> kept;
  kept.reserve(mesh_.triangles.size());
  for (size_t i = 0; i < mesh_.triangles.size(); ++i) {
    const auto& t = mesh_.triangles[i];
    for (uint32_t k : t)
      if (k >= nv)
        throw std::invalid_argument("mesh: triangle " + std::to_string(i) + " uses vertex " +
                                    std::to_string(k) + " but there are only " +
                                    std::to_string(nv) + " vertices");
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      ++dropped_;
      continue;
    }
    kept.push_back(t);
  }
  mesh_.triangles = std::move(kept);
  const size_t nt = mesh_.triangles.size();
  if (nt == 0) throw std::invalid_argument("mesh: no triangles");
  if (nt >= 0x7fffffffu) throw std::invalid_argument("mesh: too many triangles");

  // Closed and consistently oriented: every directed edge once, and its reverse once.
  std::unordered_map<uint64_t, uint32_t> edges;
  edges.reserve(3 * nt);
  for (uint32_t i = 0; i < nt; ++i) {
    const auto& t = mesh_.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      auto [it, inserted] = edges.emplace(EdgeKey(a, b), i);
      if (!inserted)
        throw std::invalid_argument(
            "mesh: edge " + std::to_string(a) + "-" + std::to_string(b) +
            " is used in the same direction by triangles " + std::to_string(it->second) + " and " +
            std::to_string(i) +
            " (non-manifold edge or inconsistent orientation; a closed mesh has each edge in "
            "exactly two triangles, in opposite directions)");
    }
  }
  for (const auto& [key, tri] : edges) {
    const uint32_t a = uint32_t(key >> 32), b = uint32_t(key);
    if (!edges.count(EdgeKey(b, a)))
      throw std::invalid_argument("mesh: edge " + std::to_string(a) + "-" + std::to_string(b) +
                                  " of triangle " + std::to_string(tri) +
                                  " has no neighbour: the mesh is not closed");
  }

  // Orientation as a whole: the signed volume must be positive (flip an inside-out mesh).
  double volume = 0;
  for (const auto& t : mesh_.triangles) {
    const Vec3& a = mesh_.vertices[t[0]];
    volume += a.dot((mesh_.vertices[t[1]] - a).cross(mesh_.vertices[t[2]] - a));
  }
  if (!(volume != 0) || !std::isfinite(volume))
    throw std::invalid_argument("mesh: encloses no volume");
  if (volume < 0) {
    reoriented_ = true;
    for (auto& t : mesh_.triangles) std::swap(t[1], t[2]);
  }

  // Across edge k (from vertex k+1 to k+2) of each triangle: the triangle using it reversed
  // (the map holds the directions before any flip).
  neighbours_.resize(nt);
  for (uint32_t i = 0; i < nt; ++i)
    for (int k = 0; k < 3; ++k) {
      const uint32_t from = mesh_.triangles[i][(k + 1) % 3], to = mesh_.triangles[i][(k + 2) % 3];
      neighbours_[i][k] = edges.at(reoriented_ ? EdgeKey(from, to) : EdgeKey(to, from));
    }

  normals_.resize(nt);
  for (uint32_t i = 0; i < nt; ++i) {
    const auto& t = mesh_.triangles[i];
    const Vec3& a = mesh_.vertices[t[0]];
    normals_[i] = (mesh_.vertices[t[1]] - a).cross(mesh_.vertices[t[2]] - a);
  }
  // A zero-area triangle borrows a neighbour's normal (it is crossed only by rounding).
  for (uint32_t i = 0; i < nt; ++i) {
    if (normals_[i] != Vec3::Zero()) continue;
    ++zeroArea_;
    const auto& t = mesh_.triangles[i];
    for (int k = 0; k < 3 && normals_[i] == Vec3::Zero(); ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      for (uint64_t key : {EdgeKey(a, b), EdgeKey(b, a)}) {
        const uint32_t j = edges.at(key);
        if (j != i && normals_[i] == Vec3::Zero()) normals_[i] = normals_[j];
      }
    }
  }

  for (const Vec3& v : mesh_.vertices) {
    bounds_.Extend(v);
    maxAbs_ = std::max(maxAbs_, v.cwiseAbs().maxCoeff());
  }
  // Pad by a relative rounding bound so a tree's culling never drops a crossing this mesh reports.
  const Vec3 pad = Vec3::Constant(Gamma(4) * maxAbs_);
  bounds_ = Bounds3(bounds_.lo - pad, bounds_.hi + pad);

  // The triangles' own boxes: the query pads them per ray (Traverse), since the rounding of the
  // triangle test grows with the ray origin's distance too.
  std::vector<Bounds3> boxes(nt);
  for (uint32_t i = 0; i < nt; ++i) {
    const auto& t = mesh_.triangles[i];
    boxes[i] = Bounds3(mesh_.vertices[t[0]], mesh_.vertices[t[1]]).Extend(mesh_.vertices[t[2]]);
  }
  bvh_ = Bvh(boxes, kTrianglesPerLeaf);
}

// The padding covers the rounding of the transformed vertices in CrossTriangle (a few ulps of
// |v - o| <= maxAbs + |o|), so a crossing the triangle test reports is never culled here.
template <class Sink>
void Mesh::Traverse(const Ray& r, TRange range, Sink&& sink) const {
  const double pad = Gamma(8) * (maxAbs_ + r.o.cwiseAbs().maxCoeff());
  bvh_.Traverse(
      r, &range,
      [&](uint32_t i, double) {
        sink(i);
        return true;
      },
      pad);
}

namespace {
template <class Buffer>
void Collect(const MeshView& m, const Ray& r, TRange range, Buffer& buf, const auto& traverse) {
  const RayFrame f(r);
  traverse([&](uint32_t i) {
    Mesh::Crossing c;
    if (CrossTriangle(f, m, i, &c) && c.t >= range.min && c.t <= range.max) buf.push_back(c);
  });
}
}  // namespace

void Mesh::Crossings(const Ray& r, TRange range, std::vector<Crossing>& out) const {
  out.clear();
  if (!r.IsValid()) return;
  Collect(
      MeshView{mesh_.vertices.data(), mesh_.triangles.data(), normals_.data(), neighbours_.data()},
      r, range, out, [&](auto&& sink) { Traverse(r, range, sink); });
  SortCrossings(out.data(), out.data() + out.size());
}

// Spans from the running sum of crossing signs along the whole line (from t = -inf, where the
// sum is 0), so a ray starting inside needs no special case, and a range ending inside the mesh
// cannot split an event in two. A span opens where the sum goes from <= 0 to > 0 and closes where
// it drops back, so overlapping shells behave as a union.
//
// Events: the crossings of one vertex or edge by the ray come from triangles sharing that vertex,
// at t's that agree up to rounding, in any order. Consecutive crossings (sorted by t) are one
// event when their triangles share a vertex with the event's and their t's differ by no more
// than the rounding bound below; the event's net sign decides: +1 enters, -1 leaves, 0 is a graze
// (the surface is touched, not crossed) and toggles nothing. So no ulp-thin sliver span or gap
// appears where a ray passes through a vertex or edge.
//
// Rounding bound: t = T / det is computed from vertex coordinates taken relative to o, so its
// error is a few ulps of |v - o| <= maxAbs + |o| (in units of |d|), amplified by 1/cos of the
// angle between the ray and the triangle's normal. 16 ulps covers the dozen operations. A t
// taken from an edge instead (see CrossTriangle) carries its own bound, Crossing::err.
void Mesh::Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const {
  out.clear();
  if (!r.IsValid() || range.Empty()) return;
  CrossingBuffer buf(heapFallbacks_);
  const TRange line{-kInf, kInf};
  Collect(
      MeshView{mesh_.vertices.data(), mesh_.triangles.data(), normals_.data(), neighbours_.data()},
      r, line, buf, [&](auto&& sink) { Traverse(r, line, sink); });
  SortCrossings(buf.begin(), buf.end());
  const double dn = r.d.norm();
  const double base = Gamma(16) * (maxAbs_ + r.o.cwiseAbs().maxCoeff()) / dn;
  auto cosine = [&](uint32_t f) {
    return std::abs(normals_[f].dot(r.d)) / (normals_[f].norm() * dn);
  };
  auto bound = [&](const Crossing& x) { return x.err > 0 ? x.err : base / cosine(x.face); };
  auto sharesVertex = [&](uint32_t f, uint32_t g) {
    const auto &a = mesh_.triangles[f], &b = mesh_.triangles[g];
    for (uint32_t x : a)
      if (x == b[0] || x == b[1] || x == b[2]) return true;
    return false;
  };
  int sum = 0;
  Boundary in;
  const Crossing* c = buf.begin();
  const Crossing* const end = buf.end();
  while (c != end) {
    const Crossing* const first = c;
    const int before = sum;
    uint32_t enterFace = c->face, leaveFace = c->face;
    bool sawEnter = false, sawLeave = false;
    double tEnter = c->t, tLeave = c->t;
    for (;;) {
      sum += c->sign;
      if (c->sign > 0 && !sawEnter) enterFace = c->face, tEnter = c->t, sawEnter = true;
      if (c->sign < 0 && !sawLeave) leaveFace = c->face, tLeave = c->t, sawLeave = true;
      const Crossing* const prev = c++;
      if (c == end) break;
      if (c->t != prev->t) {
        const double tol = std::max(bound(*c), bound(*prev));
        if (!(c->t - prev->t <= tol)) break;
        bool adjacent = false;
        for (const Crossing* g = first; g != c && !adjacent; ++g)
          adjacent = sharesVertex(g->face, c->face);
        if (!adjacent) break;
      }
    }
    if (before <= 0 && sum > 0) {
      in = Boundary{tEnter, leaf, enterFace};
    } else if (before > 0 && sum <= 0) {
      Boundary o{tLeave, leaf, leaveFace};
      if (o.t > range.min && in.t < range.max) {
        if (in.t < range.min) in = Boundary{range.min};
        if (o.t > range.max) o = Boundary{range.max};
        out.Append(in, o);
      }
    }
  }
}

// Inside when the crossings ahead of p along a fixed generic direction sum to less than zero
// (the sum behind p, which is the winding count at p, is minus that on a closed mesh).
bool Mesh::Contains(const Vec3& p) const {
  if (!p.allFinite()) return false;
  const Ray r{p, Vec3(0.5257311121191336, 0.6881909602355868, 0.4996491502962813)};
  const TRange ahead{0, kInf};
  CrossingBuffer buf(heapFallbacks_);
  Collect(
      MeshView{mesh_.vertices.data(), mesh_.triangles.data(), normals_.data(), neighbours_.data()},
      r, ahead, buf, [&](auto&& sink) { Traverse(r, ahead, sink); });
  int sum = 0;
  for (const Crossing& c : buf)
    if (c.t > 0) sum += c.sign;
  return sum < 0;
}

Vec3 Mesh::Normal(const Vec3&, uint32_t face) const {
  return face < normals_.size() ? normals_[face] : Vec3(0, 0, 1);
}

std::string Mesh::ToString() const {
  return "mesh{" + std::to_string(mesh_.vertices.size()) + " vertices, " +
         std::to_string(mesh_.triangles.size()) + " triangles}";
}

Tessellation Mesh::Tessellate(int, TessellationSide, const Bounds3&) const {
  Tessellation out;
  out.exact = true;
  out.mesh = mesh_;
  return out;
}

}  // namespace csgrt
