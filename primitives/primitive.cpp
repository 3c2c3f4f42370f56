#include "primitives/primitive.h"

#include <stdexcept>

namespace csgrt {

bool Primitive::Hit(const Ray& r, TRange range, double* t, uint32_t* face) const {
  SpanList s;
  Spans(r, range, 0, s);
  for (const Span& sp : s) {
    for (const Boundary* b : {&sp.in, &sp.out})
      if (b->IsSurface()) {
        *t = b->t;
        *face = b->face;
        return true;
      }
  }
  return false;
}

Tessellation Primitive::Tessellate(int, TessellationSide, const Bounds3&) const {
  throw std::invalid_argument(std::string("tessellate: no tessellation for ") + Name());
}

}  // namespace csgrt
