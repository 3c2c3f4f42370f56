#include "primitives/primitive.h"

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

}  // namespace csgrt
