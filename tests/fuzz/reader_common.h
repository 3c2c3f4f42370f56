// What every reader harness does with a parsed scene: compile it (a malformed tree must have
// been rejected by the reader as an InputError) and shoot a few rays through it. Limits are
// lowered so one input stays fast; the limit checks themselves are what the low values test.
#pragma once

#include "render/readers/scene_load.h"
#include "tests/fuzz/fuzz_util.h"

namespace csgrt::fuzz {

inline SceneLimits FuzzLimits() {
  SceneLimits l;
  l.maxDepth = 200;
  l.maxNodes = 2000;
  l.maxMeshVertices = 20000;
  l.maxMeshTriangles = 40000;
  return l;
}

// A folder that does not exist, so relative mesh references in fuzzed scenes fail to open
// instead of reading whatever lies beside the harness.
inline const char* kFuzzScenePath = "/nonexistent-csgrt-fuzz/scene";

inline void CompileAndShoot(const Scene& scene) {
  const CsgTree tree = CompileSceneTree(scene);
  ShootRays(tree);
}

}  // namespace csgrt::fuzz
