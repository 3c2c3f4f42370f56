// The command line's --limit NAME=VALUE: raises or lowers one of SceneLimits
// (render/readers/scene_load.h) for a run, e.g. `csgrt render big.json -o big.png --limit
// maxNodes=1e7`.
#pragma once

#include <string>

#include "render/readers/scene_load.h"

namespace csgrt {

// Applies one "name=value" to limits. Throws InputError("<command line>", ...) naming the
// accepted names for an unknown name, and for a value that is not a positive whole number in
// the limit's range.
void SetSceneLimit(const std::string& assignment, SceneLimits* limits);

// "maxFileBytes, maxWidth, ..." for help texts.
std::string SceneLimitNames();

}  // namespace csgrt
