// A closed triangle mesh as a solid: watertight ray/triangle tests in double, a BVH over its
// triangles (the shared csg/base one, with conservative padding), and
// spans from the signed crossings of the ray, where a ray through a shared edge or vertex counts
// once (see the crossing rule in mesh.cpp).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "csg/base/bvh.h"
#include "primitives/polymesh.h"
#include "primitives/primitive.h"

namespace csgrt {

class Mesh final : public Primitive {
 public:
  // One signed crossing of the surface by the ray's line: +1 entering (d . n < 0), -1 leaving.
  struct Crossing {
    double t;
    uint32_t face;
    int sign;
    // Bound on |t - exact| when t was not taken from the face's own plane (a crossing within
    // rounding of an edge, or of a sliver); 0 means the face's bound (see Mesh::Spans).
    double err = 0;
  };

  // The mesh must be closed: every edge shared by exactly two triangles that use it in opposite
  // directions. Triangles with a repeated vertex index are dropped (counted); a mesh oriented
  // inward as a whole (negative volume) is flipped. Throws std::invalid_argument with a message
  // naming the offending triangle or edge for indices out of range, non-finite vertices, open or
  // non-manifold edges, inconsistent orientation, or no enclosed volume.
  explicit Mesh(PolyMesh mesh);

  const char* Name() const override { return "mesh"; }
  Bounds3 Bounds() const override { return bounds_; }
  void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const override;
  bool Contains(const Vec3& p) const override;
  Vec3 Normal(const Vec3& p, uint32_t face) const override;
  std::string ToString() const override;

  // All crossings of the ray's line with t in [range.min, range.max], sorted by t: the raw input
  // of Spans, for tests. On a closed mesh the signs over the whole line sum to zero.
  void Crossings(const Ray& r, TRange range, std::vector<Crossing>& out) const;

  const PolyMesh& polymesh() const { return mesh_; }
  size_t TriangleCount() const { return mesh_.triangles.size(); }
  // Triangles with a repeated vertex index, dropped at construction.
  size_t DroppedTriangles() const { return dropped_; }
  // Triangles with distinct vertices but zero area: kept (the mesh needs them to stay closed);
  // they take the normal of a neighbour.
  size_t ZeroAreaTriangles() const { return zeroArea_; }
  // True when the input was oriented inward and was flipped.
  bool Reoriented() const { return reoriented_; }
  size_t BvhNodeCount() const { return bvh_.NodeCount(); }

  // How many Spans/Contains calls (process-wide) met more crossings than the inline buffer holds
  // and used the heap: the one allocation path of a query. Tests check it stays 0.
  static uint64_t HeapFallbacks() { return heapFallbacks_.load(std::memory_order_relaxed); }

 private:
  // Visits every triangle whose box, padded by the rounding bound of the triangle test, the
  // ray's line touches within range.
  template <class Sink>
  void Traverse(const Ray& r, TRange range, Sink&& sink) const;

  PolyMesh mesh_;
  std::vector<Vec3> normals_;
  std::vector<std::array<uint32_t, 3>> neighbours_;  // across edge k (vertex k+1 to k+2)
  Bvh bvh_;                                          // over the triangles' boxes
  Bounds3 bounds_;
  double maxAbs_ = 0;  // largest |coordinate|: scales the BVH's conservative padding
  size_t dropped_ = 0, zeroArea_ = 0;
  bool reoriented_ = false;

  static std::atomic<uint64_t> heapFallbacks_;

  // Exact: the mesh itself.
  Tessellation Tessellate(int level, TessellationSide side, const Bounds3& clip) const override;
};

}  // namespace csgrt
