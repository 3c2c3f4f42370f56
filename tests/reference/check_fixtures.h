// Scene builders and report text shared by the CGAL reference suites.
#pragma once

#include <memory>
#include <sstream>
#include <string>

#include "csg/node.h"
#include "csg/reference/check.h"
#include "primitives/box.h"
#include "primitives/sphere.h"

namespace csgrt::reference::fixtures {

inline NodePtr Box(Vec3 lo, Vec3 hi) { return MakePrimitive(std::make_shared<csgrt::Box>(lo, hi)); }
inline NodePtr Ball(Vec3 c, double r) { return MakePrimitive(std::make_shared<Sphere>(c, r)); }

// The check's table and rays, for a failure message.
inline std::string Describe(const CheckReport& r) {
  std::ostringstream s;
  PrintTable(r, s);
  WriteRays(r, s);
  return s.str();
}

}  // namespace csgrt::reference::fixtures
