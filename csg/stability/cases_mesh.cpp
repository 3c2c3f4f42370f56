// Closed meshes shot exactly through their edges and vertices (no leaks, no double counts), and
// nearly degenerate (sliver) triangles. References: the convex solids' face planes in
// __float128 (Cyrus-Beck), independent of any triangle test.
#include <memory>

#include "csg/stability/cases.h"
#include "primitives/mesh.h"

namespace csgrt::stability {
namespace {

using ref::QVec;

void Add(std::vector<StabilityCase>& v, std::string name, std::string quantity,
         std::function<StabilityMeasurement()> run, std::string note = "", bool known = false) {
  AddCase(v, "mesh", std::move(name), std::move(quantity), std::move(run), std::move(note), known);
}

PolyMesh CubeMesh(bool sliver) {
  PolyMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  // Faces as quads (counter-clockwise from outside), each split along one diagonal.
  const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    const auto& q = quads[f];
    if (sliver && f == 1) {
      // +z face: a vertex 1e-12 inside the edge 4-5 fans the first triangle into a sliver.
      m.vertices.push_back(Vec3(0.25, -1 + 1e-12, 1));
      const uint32_t p = static_cast<uint32_t>(m.vertices.size() - 1);
      m.triangles.push_back({q[0], q[1], p});
      m.triangles.push_back({q[1], q[2], p});
      m.triangles.push_back({q[2], q[0], p});
      m.triangles.push_back({q[0], q[2], q[3]});
      continue;
    }
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

PolyMesh Octahedron() {
  PolyMesh m;
  m.vertices = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        uint32_t a = sx, b = 2 + sy, c = 4 + sz;
        // Outward by the right-hand rule: flip when an odd number of axes are negative.
        if ((sx + sy + sz) % 2) std::swap(b, c);
        m.triangles.push_back({a, b, c});
      }
  return m;
}

ref::SolidPtr OctahedronRef() {
  std::vector<ref::Plane> p;
  for (int s = 0; s < 8; ++s)
    p.push_back({QVec(s & 1 ? -1 : 1, s & 2 ? -1 : 1, s & 4 ? -1 : 1), 1});
  return ref::MakeConvex(p);
}

// Rays aimed exactly at the given points (vertices, points on edges), from random directions,
// plus axis-aligned rays through the face diagonals.
std::vector<Ray> AimedAt(const std::vector<Vec3>& pts, uint64_t seed, int perPoint) {
  std::mt19937_64 rng(seed);
  std::vector<Ray> rays;
  for (const Vec3& p : pts)
    for (int i = 0; i < perPoint; ++i) {
      const Vec3 d = RandomDirection(rng);
      rays.push_back(Ray{p - 4 * d, d});
    }
  return rays;
}

StabilityMeasurement MeshVersus(const PolyMesh& mesh, const ref::Solid& solid,
                                const std::vector<Ray>& rays) {
  const CsgTree tree(*MakePrimitive(std::make_shared<Mesh>(mesh)));
  // Exactly through an edge or vertex the line may only touch the solid there: mergeSlivers.
  return MismatchMeasurement(
      CompareWithReference(tree, solid, rays, TRange{0, kInf}, 4, kRoundings, true));
}

}  // namespace

void AddMeshCases(std::vector<StabilityCase>& v) {
  Add(v, "mesh_cube_rays_through_edges_vertices", "rays wrong (leak or double count) of 4096", [] {
    std::vector<Vec3> pts;
    for (int i = 0; i < 8; ++i) pts.push_back(Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
    for (double s : {-0.5, 0.0, 0.5}) {  // on face diagonals (shared triangle edges) and edges
      pts.push_back(Vec3(s, s, 1));
      pts.push_back(Vec3(1, s, -s));
      pts.push_back(Vec3(s, -1, s));
      pts.push_back(Vec3(1, 1, s));
      pts.push_back(Vec3(-1, s, -1));
    }
    std::vector<Ray> rays = AimedAt(pts, 71, 4096 / static_cast<int>(pts.size()));
    // Axis-aligned rays along face diagonals' verticals: through shared edges head-on.
    for (double s : {-0.75, -0.5, 0.0, 0.5, 0.75}) {
      rays.push_back(Ray{Vec3(s, s, 3), Vec3(0, 0, -1)});
      rays.push_back(Ray{Vec3(3, s, -s), Vec3(-1, 0, 0)});
    }
    return MeshVersus(CubeMesh(false), *ref::MakeBox(QVec(-1, -1, -1), QVec(1, 1, 1)), rays);
  });
  Add(v, "mesh_octahedron_rays_through_edges_vertices", "rays wrong (leak or double count)", [] {
    std::vector<Vec3> pts{Vec3(1, 0, 0),       Vec3(-1, 0, 0),     Vec3(0, 1, 0),
                          Vec3(0, -1, 0),      Vec3(0, 0, 1),      Vec3(0, 0, -1),
                          Vec3(0.5, 0.5, 0),   Vec3(0, -0.5, 0.5), Vec3(-0.25, 0, 0.75),
                          Vec3(0.75, -0.25, 0)};
    std::vector<Ray> rays = AimedAt(pts, 72, 300);
    for (double s : {-0.5, -0.25, 0.0, 0.25, 0.5})
      rays.push_back(Ray{Vec3(s, 0, 3), Vec3(0, 0, -1)});  // through the edges in y = 0
    return MeshVersus(Octahedron(), *OctahedronRef(), rays);
  });
  Add(
      v, "mesh_sliver_triangle_1e-12", "rays wrong (leak or double count) near a 1e-12 sliver",
      [] {
        std::vector<Vec3> pts;
        for (double x : {-0.75, -0.5, 0.0, 0.25, 0.5, 0.9}) {
          pts.push_back(Vec3(x, -1, 1));          // the cube edge under the sliver
          pts.push_back(Vec3(x, -1 + 1e-12, 1));  // the sliver's long edges
          pts.push_back(Vec3(x, -1 + 5e-13, 1));  // inside the sliver
        }
        pts.push_back(Vec3(0.25, -1 + 1e-12, 1));  // its apex
        return MeshVersus(CubeMesh(true), *ref::MakeBox(QVec(-1, -1, -1), QVec(1, 1, 1)),
                          AimedAt(pts, 73, 200));
      },
      "was a known failure: t from the 1e-12-area triangle's weights (U*Az+V*Bz+W*Cz over a tiny "
      "det) lost ~1e-6, e.g. o=(2.8425131160376065,-1.779841151020096,2.5766094285755821), "
      "d=(-0.89812827900940162,0.194960287755024,-0.39415235714389552) entered at "
      "4.0000033011286931 for 4; primitives/mesh.cpp now takes such a t over the sliver's long "
      "edge");
}

}  // namespace csgrt::stability
