#include "render/readers/limits.h"

#include "csg/base/input_error.h"

namespace csgrt {

MeshLimits MeshLimitsOf(const SceneLimits& limits) {
  MeshLimits m;
  m.maxVertices = limits.maxMeshVertices;
  m.maxTriangles = limits.maxMeshTriangles;
  m.maxFileBytes = limits.maxFileBytes;
  return m;
}

std::string LimitMessage(std::string_view what, std::string_view name, uint64_t limit) {
  const std::string n(name);
  return std::string(what) + ": limit " + n + " = " + std::to_string(limit) +
         " exceeded (raise with --limit " + n + "=...)";
}

void ThrowLimitExceeded(const SourceLoc& where, std::string_view what, std::string_view name,
                        uint64_t limit) {
  throw InputError(where, LimitMessage(what, name, limit));
}

}  // namespace csgrt
