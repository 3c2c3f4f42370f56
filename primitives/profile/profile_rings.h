// A profile as closed rings and a triangulated cap, for the extrusions' tessellations.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "primitives/polymesh.h"
#include "primitives/profile/profile2d.h"

namespace csgrt {

// A planar region bounded by simple rings that do not cross and meet at most at shared vertices
// (then `touching`): outlines counter-clockwise, holes clockwise (so the region is on the left of
// every edge).
struct ProfileRings {
  std::vector<std::vector<Vec2>> rings;
  // Some rings share a vertex: an extrusion's mesh is closed but not a manifold there.
  bool touching = false;
  // A counter-clockwise triangulation of the region, indexing the rings' vertices concatenated
  // in order, then capPoints (points inside the region that only the cap uses).
  std::vector<std::array<uint32_t, 3>> cap;
  std::vector<Vec2> capPoints;
  size_t VertexCount() const;  // of the rings (capPoints not counted)
  double Area() const;         // from the rings (the shoelace formula)
};

// The rings of a profile that is one polygon leaf (its paths filled by the even-odd rule), each
// path oriented by its nesting depth, and the cap. Paths that touch (a vertex on another path, a
// path through one point twice) are split there into simple rings sharing that vertex (the
// region is the same). False, with the reason in *why, for a composite profile, an ellipse, or
// paths that cross or overlap.
bool PolygonProfileRings(const Profile2D& profile, ProfileRings* out, std::string* why);

// Orients (by nesting) and triangulates rings known not to cross, and (unless `touching`) not to
// touch; with `touching` they may share vertices (and nothing else).
bool TriangulateRings(std::vector<std::vector<Vec2>> rings, ProfileRings* out, std::string* why,
                      bool touching = false);

// Makes the vertices at one position one (the first), and drops the triangles that then repeat a
// vertex: an extrusion of touching rings is closed through its shared vertices (an edge there may
// have four faces: the solid pinches along it).
void WeldCoincidentVertices(PolyMesh& m);

// The region as convex polygons (counter-clockwise) with disjoint interiors: the cap's triangles
// merged greedily across shared sides while the union stays convex.
std::vector<std::vector<Vec2>> ConvexPieces(const ProfileRings& rings);

// The same region with every ring edge cut into equal pieces of at most maxPiece (> 0). The cap
// is refined without slivers: a triangle with one cut side becomes a fan from the opposite
// corner, one with more a fan from its centroid (added to capPoints).
ProfileRings CutEdges(const ProfileRings& in, double maxPiece);

}  // namespace csgrt
