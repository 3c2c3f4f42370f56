// Polyhedral leaves for the CGAL reference (csg/reference): every solid primitive as a closed,
// outward-oriented triangle mesh, with a computed bound on how far it is from the true surface.
//
// Boxes and meshes are exact. A half-space becomes the convex polytope it cuts from a clip box
// (exact up to the rounding of the cut points, which is measured). Curved solids (sphere,
// cylinder/cone, torus) come as an inner or an outer tessellation at a level; each level halves
// the edge length, so the deviation falls about 4x per level (it is O(edge^2)).
#pragma once

#include <stdexcept>

#include "csg/base/math.h"
#include "primitives/polymesh.h"
#include "primitives/primitive.h"

namespace csgrt {

// Which side of a curved surface the mesh lies on: kOnSurface puts the vertices on the surface
// (for the convex sphere and cone that is also an inner mesh; a torus grid is neither); kInner
// meshes enclose a subset of the solid, kOuter meshes a superset (both up to the rounding of the
// vertex coordinates). Exact leaves ignore it.
enum class TessellationSide { kOnSurface, kInner, kOuter };

struct Tessellation {
  PolyMesh mesh;
  // Bound on the Hausdorff distance between the mesh surface and the primitive's surface, in
  // object space, computed from the vertex coordinates actually produced (see tessellate.cpp for
  // each kind). For exact leaves it is 0 (box, mesh) or the measured rounding of the cut points
  // (half-space).
  double deviation = 0;
  bool exact = false;  // box, mesh, half-space: the same at every level and side
};

// Level L: an icosphere subdivided L times (20 * 4^L triangles); cones and cylinders with
// 8 * 2^L sides; tori with 8 * 2^L segments around the axis and 4 * 2^L around the tube.
// `clip` is the object-space box a half-space is clipped to (it must contain the region the
// caller cares about); other primitives ignore it.
// Throws std::invalid_argument for a non-solid primitive, an unknown kind, a level outside
// [0, kMaxTessellationLevel], a half-space that does not meet the clip box, or an inner torus
// at a level too coarse for its tube (the shrunken cross-section would vanish).
inline constexpr int kMaxTessellationLevel = 8;
Tessellation Tessellate(const Primitive& p, int level, TessellationSide side, const Bounds3& clip);

// The part of the box [lo, hi] where normal . x <= offset, as a closed mesh; pass a zero normal
// for the whole box (12 triangles). Shared vertices are shared indices, so the mesh is closed.
PolyMesh ClippedBox(const Vec3& lo, const Vec3& hi, const Vec3& normal, double offset);

}  // namespace csgrt
