// An exact 2-D region for the extrusions: polygons with holes and true ellipses, combined by 2-D
// union, difference and intersection, evaluated along a 2-D line as sorted inside-intervals in
// the line's parameter -- the same SpanList and merges (with their tie rules) as the 3-D tree.
//
// No polygon is clipped: a polygon's paths are filled by the even-odd rule, which is what
// OpenSCAD gets by uniting a polygon's paths through Clipper with its even-odd fill type, and
// along a line even-odd is the parity of the edge crossings. The CSG of the leaves is evaluated
// per line. Every boundary element (a polygon edge, an ellipse) has an id; a line's span ends
// carry it, so an extrusion can compute its wall normal.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "csg/base/span.h"

namespace csgrt {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

struct Bounds2 {
  Vec2 lo = Vec2::Constant(kInf), hi = Vec2::Constant(-kInf);
  bool Empty() const { return lo.x() > hi.x() || lo.y() > hi.y(); }
  Vec2 Center() const { return 0.5 * (lo + hi); }
  Bounds2& Extend(const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    return *this;
  }
  Bounds2& Extend(const Bounds2& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
    return *this;
  }
};

// One boundary element: a directed polygon edge a -> b, or the ellipse {c + M u : |u| = 1}.
struct ProfileElement {
  enum Kind : uint8_t { kSegment, kEllipse } kind;
  Vec2 a, b;      // segment ends
  Vec2 c;         // ellipse centre
  Mat2 m, inv;    // ellipse map and its inverse
  uint32_t leaf;  // the leaf (polygon or ellipse) it belongs to
};

// A 2-D region as an immutable value (copies share the tree). Build it from the factories.
class Profile2D {
 public:
  // A polygon's paths (outlines and holes, any orientation, self-intersections allowed), filled
  // by the even-odd rule over all paths together. Each path needs at least 3 finite points;
  // at least one path. Throws std::invalid_argument otherwise.
  static Profile2D Polygon(const std::vector<std::vector<Vec2>>& paths);
  // The axis-aligned rectangle [lo, hi] (lo < hi componentwise): OpenSCAD's square.
  static Profile2D Rectangle(const Vec2& lo, const Vec2& hi);
  // The filled ellipse {c + M u : |u| <= 1}: a circle under a 2-D affine map. M must be finite
  // and invertible.
  static Profile2D Ellipse(const Vec2& c, const Mat2& m);
  static Profile2D Circle(const Vec2& c, double r);
  // n-ary booleans (at least one operand); Difference is first minus the union of the rest.
  static Profile2D Union(const std::vector<Profile2D>& parts);
  static Profile2D Intersection(const std::vector<Profile2D>& parts);
  static Profile2D Difference(const std::vector<Profile2D>& parts);

  // The region under p -> a p + b (a invertible): polygon points are mapped, ellipses compose
  // their maps, so the result is exact up to the rounding of the mapped coordinates.
  Profile2D Transformed(const Mat2& a, const Vec2& b) const;

  // Spans of the region along p(s) = o + s d (d != 0), s in (-inf, inf). Each end carries
  // `leaf` and face = 2 * element + flip, where flip says the element's own normal
  // (ElementNormal) points inward there; Normal(p, face) is the outward normal. A line along an
  // edge or tangent to an ellipse touches a measure-zero set and gets nothing from it. A zero
  // d gives the whole line (ends kNoLeaf) when o is inside, else nothing. Thread-safe; does not
  // allocate once a thread has warmed up.
  void Spans(const Vec2& o, const Vec2& d, uint32_t leaf, SpanList& out) const;
  bool Contains(const Vec2& p) const;
  Bounds2 Bounds() const;
  // Outward normal (not unit) at a boundary point p of the face a span end carries.
  Vec2 Normal(const Vec2& p, uint32_t face) const;
  // The element's own normal: the right of a segment's direction, an ellipse's outward gradient.
  Vec2 ElementNormal(const Vec2& p, uint32_t element) const;
  size_t ElementCount() const;
  const ProfileElement& Element(uint32_t e) const;
  std::string ToString() const;

  // The tree evaluated with caller-supplied leaf spans: leafSpans(ctx, leaf, out) must write the
  // leaf's spans (ends: any leaf id but kNoLeaf, face = element id) along whatever curve the
  // caller follows (a line for linear_extrude, the ray's (r, z) trace for rotate_extrude).
  // The result's ends keep the faces the leaves gave.
  using LeafSpansFn = void (*)(const void* ctx, uint32_t leaf, SpanList& out);
  void Evaluate(LeafSpansFn leafSpans, const void* ctx, SpanList& out) const;
  // Leaf count and each leaf's element range [first, first + count).
  size_t LeafCount() const;
  void LeafElements(uint32_t leaf, uint32_t* first, uint32_t* count) const;
  // When the region is one polygon leaf with one closed, convex path wound once: its vertices,
  // counter-clockwise, collinear ones dropped (true). Otherwise false, with a reason in *why.
  bool ConvexPolygonRing(std::vector<Vec2>* ring, std::string* why) const;
  // The tree's top: a leaf, or a boolean whose operands (sub-profiles, in order) Operands gives
  // (empty for a leaf). With UnionParts (the operands of nested unions at the top, flattened;
  // the profile itself when its top is not a union) a caller can compute the region by other
  // means, e.g. as polygons.
  enum class Op { kLeaf, kUnion, kIntersection, kDifference };
  Op TopOp() const;
  std::vector<Profile2D> Operands() const;
  std::vector<Profile2D> UnionParts() const;
  // Point membership of one leaf alone (its even-odd fill, or its ellipse).
  bool LeafContains(uint32_t leaf, const Vec2& p) const;
  // Raw spans of one leaf along a line (face = element id, no flip bit).
  void LeafLineSpans(uint32_t leaf, const Vec2& o, const Vec2& d, SpanList& out) const;

  struct Data;

 private:
  explicit Profile2D(std::shared_ptr<const Data> d) : data_(std::move(d)) {}
  std::shared_ptr<const Data> data_;
};

// The n-gon inscribed in ellipse e scaled by rho about its centre (rho = 1: vertices on the
// ellipse), wound as the ellipse is, appended to ring. Returns the polygon's largest distance from
// the unscaled ellipse, measured in the ellipse's unit frame (times the map's largest stretch, a
// bound in the plane).
double AppendEllipseRing(const ProfileElement& e, int n, double rho, std::vector<Vec2>* ring);

}  // namespace csgrt
