// The CGAL reference: the same CSG tree over polyhedral leaves, evaluated with exact Nef
// booleans, and compared ray by ray with csgrt's own spans.
//
// This header includes no CGAL: only csg/reference/nef.cpp does (one translation unit costs
// ~70 s and 3.4 GB to compile), so the command and the tests that use it compile fast.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "csg/base/math.h"
#include "csg/base/span.h"
#include "csg/node.h"
#include "primitives/mesh.h"
#include "primitives/tessellate.h"

namespace csgrt {
class CsgTree;
}

namespace csgrt::reference {

// One inside interval along a ray, with |cos| of the angle between the ray and the surface at
// each end (1 where no surface is known, e.g. an end clipped by the ray's window). The cosines
// turn a positional tolerance into a tolerance in t: an end moves by delta / (|d| cos).
struct RaySpan {
  double tIn, tOut;
  double cosIn = 1, cosOut = 1;
};
using RaySpans = std::vector<RaySpan>;

// Which tessellation every curved leaf gets.
enum class LeafChoice {
  kOnSurface,  // vertices on the surface everywhere (inner meshes for spheres and cones)
  // The operators are monotone (union, intersection increasing; a difference increasing in its
  // first operand and decreasing in the rest), so these two bracket the true solid:
  kLowerBracket,  // inner for leaves that add, outer for leaves that are subtracted: inside it
  kUpperBracket,  // swapped: contains the true solid
};

// A leaf of the polyhedral tree. The Mesh object is the very one csgrt-polyhedral evaluates and
// the one Nef reads its triangles from.
struct PolyLeaf {
  std::shared_ptr<const Mesh> mesh;
  Transform worldFromObject;  // the full transform, composed the way CsgTree composes it
  double deviation = 0;       // world-space bound (object bound times the largest stretch)
  bool exact = false;
  SourceLoc origin;
};

// The tree's shape over PolyScene::leaves. A union with no children is empty.
struct PolyNode {
  NodeKind kind = NodeKind::kUnion;
  int leaf = -1;  // kPrimitive only
  std::vector<PolyNode> children;
};

struct PolyScene {
  int level = 0;
  LeafChoice choice = LeafChoice::kOnSurface;
  std::vector<PolyLeaf> leaves;
  PolyNode root;
  size_t Facets() const;        // triangles over all leaves
  double MaxDeviation() const;  // the largest leaf deviation (world space)
  // The same tree as csgrt nodes: Mesh leaves carrying their full transforms.
  NodePtr ToNode() const;
};

// Replaces every solid leaf of root by its tessellation (non-solid leaves, which have no spans,
// are dropped). Half-spaces are clipped to worldClip, enlarged, in their own object space.
// Throws std::invalid_argument for a primitive that has no tessellation.
PolyScene Polyhedralize(const Node& root, int level, LeafChoice choice, const Bounds3& worldClip);

// The Nef evaluation of a PolyScene: each leaf's triangles with its transform applied exactly
// (Epeck), the booleans regularized (csgrt's operators are regularized too; unions are merged
// pairwise, subtrahends united first), the result's facets (polygons with holes, not
// triangulated) in a bounding volume hierarchy. Construction does all of that; Spans casts.
class NefSolid {
 public:
  explicit NefSolid(const PolyScene& scene);
  ~NefSolid();
  NefSolid(NefSolid&&) noexcept;
  NefSolid& operator=(NefSolid&&) noexcept;

  // The exact spans along r within range, rounded to double at the end: all crossings with the
  // facets (exact ray/plane points, exact point-in-polygon-with-holes) sorted and deduplicated
  // exactly, every gap classified at its midpoint by Nef point location (a point on the
  // boundary counts as outside: regularized). Not thread-safe (CGAL's lazy numbers).
  void Spans(const Ray& r, TRange range, RaySpans& out) const;
  size_t ResultFacets() const;  // facets of the result's boundary (polygons, maybe with holes)
  bool Empty() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// csgrt's spans as RaySpans, with the cosines from the tree's world normals.
void ToRaySpans(const CsgTree& tree, const Ray& r, const SpanList& spans, RaySpans& out);

// How two answers along one ray differ. Lengths are world lengths (t times |d|).
struct RayComparison {
  double symdiff = 0;       // total length of the symmetric difference
  double longestPiece = 0;  // its longest piece: the largest endpoint distance when the spans
                            // pair up, else the length of a span the other answer lacks
  bool disagree = false;    // some piece is longer than the tolerance at its two ends
};
// delta: positional tolerance (world length). A piece [x, y] of the symmetric difference is
// within tolerance when (y - x)|d| <= delta (1/cos_x + 1/cos_y), cos_* from the ends bounding it.
RayComparison Compare(const RaySpans& a, const RaySpans& b, const Ray& r, double delta);
// The part of a that is not in b, with the bounding ends' cosines.
void SetDifference(const RaySpans& a, const RaySpans& b, RaySpans& out);

}  // namespace csgrt::reference
