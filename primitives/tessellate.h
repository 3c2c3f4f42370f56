// Polyhedral leaves for the CGAL reference (csg/reference): every solid primitive as a closed,
// outward-oriented triangle mesh, with a computed bound on how far it is from the true surface.
//
// Boxes and meshes are exact. A half-space becomes the convex polytope it cuts from a clip box
// (exact up to the rounding of the cut points, which is measured). Curved solids (sphere,
// cylinder/cone, torus) come as an inner or an outer tessellation at a level; each level halves
// the edge length, so the deviation falls about 4x per level (it is O(edge^2)). The types
// (Tessellation, TessellationSide) are in primitives/primitive.h, beside the virtual.
#pragma once

#include <stdexcept>

#include "csg/base/math.h"
#include "primitives/polymesh.h"
#include "primitives/primitive.h"

namespace csgrt {

// The entry point: checks the arguments, then asks the primitive (each one's Tessellate override,
// in its own .cpp, says how it is built and how its deviation is bounded).
// Level L: an icosphere subdivided L times (20 * 4^L triangles); cones and cylinders with
// 8 * 2^L sides; tori with 8 * 2^L segments around the axis and 4 * 2^L around the tube.
// `clip` is the object-space box a half-space is clipped to (it must contain the region the
// caller cares about); other primitives ignore it.
// Throws std::invalid_argument for a non-solid primitive, a solid with no tessellation, a level
// outside [0, kMaxTessellationLevel], a half-space that does not meet the clip box, or an inner
// torus at a level too coarse for its tube (the shrunken cross-section would vanish).
inline constexpr int kMaxTessellationLevel = 8;
Tessellation Tessellate(const Primitive& p, int level, TessellationSide side, const Bounds3& clip);

// The part of the box [lo, hi] where normal . x <= offset, as a closed mesh; pass a zero normal
// for the whole box (12 triangles). Shared vertices are shared indices, so the mesh is closed.
PolyMesh ClippedBox(const Vec3& lo, const Vec3& hi, const Vec3& normal, double offset);

}  // namespace csgrt
