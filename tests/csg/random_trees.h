// Random CSG trees for the tests: every solid primitive, union / intersection / difference,
// random transforms with non-uniform scale, shear and mirror.
#pragma once

#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "csg/node.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/halfspace.h"
#include "primitives/property_check.h"
#include "primitives/sphere.h"
#include "primitives/torus.h"

namespace csgrt::testing {

// A random solid leaf with parameters in about [-1.5, 1.5]^3.
inline NodePtr RandomLeaf(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1), size(0.2, 1.2);
  auto point = [&] { return Vec3(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng)); };
  std::shared_ptr<const Primitive> p;
  switch (std::uniform_int_distribution<int>(0, 9)(rng)) {
    case 0:
    case 1:
      p = std::make_shared<Sphere>(point(), size(rng));
      break;
    case 2:
    case 3: {
      const Vec3 c = point(), h(size(rng), size(rng), size(rng));
      p = std::make_shared<Box>(c - h, c + h);
      break;
    }
    case 4:
      p = std::make_shared<Cylinder>(point(), point(), 0.5 * size(rng));
      break;
    case 5:
    case 6:
      p = std::make_shared<Cone>(point(), point(), u(rng) < 0 ? 0 : size(rng), size(rng));
      break;
    case 7:
    case 8: {
      const double major = size(rng);
      p = std::make_shared<Torus>(point(), Vec3(u(rng), u(rng), u(rng) + 1e-3), major,
                                  major * (0.1 + 0.8 * (u(rng) + 1) / 2));
      break;
    }
    default:
      p = std::make_shared<HalfSpace>(Vec3(u(rng), u(rng), u(rng) + 1e-3), 0.5 * u(rng));
      break;
  }
  NodePtr n = MakePrimitive(p);
  if (u(rng) < 0) n = Transformed(std::move(n), RandomTransform(rng, u(rng) < 0));
  return n;
}

// wide > 0: every operator takes 2 to wide children (wide ones get a BVH, and a difference with
// more than CsgTree's sequential limit unites its subtrahends first).
inline NodePtr RandomTree(std::mt19937_64& rng, int depth, int wide = 0) {
  std::uniform_real_distribution<double> u01(0, 1);
  if (depth == 0 || u01(rng) < 0.25) return RandomLeaf(rng);
  const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
  const int count = std::uniform_int_distribution<int>(2, wide > 0 ? wide : kind == 0 ? 5 : 3)(rng);
  std::vector<NodePtr> children;
  for (int i = 0; i < count; ++i) children.push_back(RandomTree(rng, depth - 1, wide));
  NodePtr n = kind == 0   ? MakeUnion(std::move(children))
              : kind == 1 ? MakeIntersection(std::move(children))
                          : MakeDifference(std::move(children));
  if (u01(rng) < 0.3) n = Transformed(std::move(n), RandomTransform(rng, u01(rng) < 0.5));
  return n;
}

}  // namespace csgrt::testing
