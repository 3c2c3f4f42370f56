// Using csgrt as a library: build a small CSG tree, shoot one ray, read its spans.
//
// Every primitive answers "along this ray, where am I inside?" as a sorted list of spans; the
// tree combines them by union, intersection and difference. This program checks the answer it
// prints, so it doubles as a test of the installed package.
#include <cstdio>
#include <memory>

#include "csg/tree.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

int main() {
  using namespace csgrt;
  // A unit cube with a ball of radius 0.5 carved out of its centre.
  NodePtr solid =
      MakeDifference(Nodes(MakePrimitive(std::make_shared<Box>(Vec3(-1, -1, -1), Vec3(1, 1, 1))),
                           MakePrimitive(std::make_shared<Sphere>(Vec3(0, 0, 0), 0.5))));
  CsgTree tree(*solid);  // compile: bounds, flattening, BVHs

  EvalScratch scratch;  // one per thread; reused across rays
  SpanList spans;
  const Ray ray{Vec3(0, 0, -3), Vec3(0, 0, 1)};
  tree.Spans(ray, TRange{0, kInf}, spans, scratch);

  std::printf("%zu spans:", spans.size());
  for (const Span& s : spans) std::printf(" [%g, %g]", s.in.t, s.out.t);
  std::printf("\n");
  // Expected: [2, 2.5] and [3.5, 4]; the inner ends are the ball's surface, seen from inside.
  const bool ok = spans.size() == 2 && spans[0].in.t == 2 && spans[0].out.t == 2.5 &&
                  spans[1].in.t == 3.5 && spans[1].out.t == 4 && spans[0].out.flipped;
  return ok ? 0 : 1;
}
