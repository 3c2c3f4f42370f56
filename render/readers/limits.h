// The readers' one limits type and the one place that says a limit was exceeded.
//
// Each limit is named once, by its field name here; the same name is what `--limit NAME=VALUE`
// takes, and every reader reports an excess in one wording:
//   FILE:LINE:COL: WHAT: limit maxNodes = 2000000 exceeded (raise with --limit maxNodes=...)
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "csg/base/source_loc.h"

namespace csgrt {

// Limits that keep a hostile or mistaken file from exhausting memory or time.
struct SceneLimits {
  uint64_t maxFileBytes = uint64_t{1} << 30;  // any file read: the scene and each mesh (1 GiB)
  int maxWidth = 16384;                       // image.width
  int maxHeight = 16384;                      // image.height
  int64_t maxPixels = int64_t{1} << 26;       // width * height (67 M, e.g. 8192 x 8192)
  int maxSamples = 4096;                      // image.samples (per pixel)
  size_t maxDepth = 1000;                     // nesting depth of the document
  size_t maxJsonValues = 2'000'000;           // numbers, strings, arrays... in a JSON document
  size_t maxNodes = 2'000'000;                // shapes and operators in the scene tree
  size_t maxMeshVertices = 10'000'000;        // per mesh (file, polyhedron or tessellation)
  size_t maxMeshTriangles = 10'000'000;       // per mesh
};

// The limits a mesh file is read under: SceneLimits' mesh and file-size limits, by the same names.
struct MeshLimits {
  size_t maxVertices = 10'000'000;            // maxMeshVertices
  size_t maxTriangles = 10'000'000;           // maxMeshTriangles
  uint64_t maxFileBytes = uint64_t{1} << 30;  // maxFileBytes (also stops /dev/zero)
};
MeshLimits MeshLimitsOf(const SceneLimits& limits);

// The message for a limit that was exceeded (WHAT: limit NAME = N exceeded (raise with ...)).
std::string LimitMessage(std::string_view what, std::string_view name, uint64_t limit);
[[noreturn]] void ThrowLimitExceeded(const SourceLoc& where, std::string_view what,
                                     std::string_view name, uint64_t limit);
// Throws the limit's InputError when value > limit.
inline void CheckLimit(uint64_t value, uint64_t limit, std::string_view name,
                       const SourceLoc& where, std::string_view what) {
  if (value > limit) ThrowLimitExceeded(where, what, name, limit);
}

}  // namespace csgrt
