// The interface every primitive implements: bounds, spans within a t-range, point containment and
// the outward normal at a boundary. All in the primitive's own object space; the CSG tree carries
// rays in and normals out (csg/tree.h).
#pragma once

#include <cstdint>
#include <string>

#include "csg/base/math.h"
#include "csg/base/span.h"

namespace csgrt {

class Primitive {
 public:
  virtual ~Primitive() = default;

  // "sphere", "box", ...: the scene format's name for it.
  virtual const char* Name() const = 0;
  // Object-space bounds; infinite for unbounded solids (half-space).
  virtual Bounds3 Bounds() const = 0;
  // Overwrites out with the solid's spans along r, clipped to range (a clipped end has leaf
  // kNoLeaf). Every surface end carries `leaf` and a primitive-defined face id. Never throws;
  // a miss (or an invalid ray) gives an empty list. Must not allocate once out has capacity.
  virtual void Spans(const Ray& r, TRange range, uint32_t leaf, SpanList& out) const = 0;
  // The point-membership oracle the tests check spans against (closed or open: boundary points
  // are measure zero for the checks).
  virtual bool Contains(const Vec3& p) const = 0;
  // Outward normal (not necessarily unit length) at a boundary point p of the given face.
  virtual Vec3 Normal(const Vec3& p, uint32_t face) const = 0;
  // False for surfaces that bound no volume (a lone triangle): they render, but they are not CSG
  // operands and have no spans; they answer Hit instead.
  virtual bool IsSolid() const { return true; }
  // Closest surface crossing in range (surfaces and solids alike). The default reads Spans.
  virtual bool Hit(const Ray& r, TRange range, double* t, uint32_t* face) const;

  virtual std::string ToString() const = 0;
};

}  // namespace csgrt
