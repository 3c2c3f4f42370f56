// The native JSON scene reader (render/readers/scene-json.md plus the extensions listed at
// the top of scene_json.cpp and in the README's "Scene format" section).
#pragma once

#include <string>

#include "render/readers/scene_load.h"
#include "render/scene.h"

namespace csgrt {

// Parses a JSON scene held in `text`. `path` names it in error messages and is the base for
// relative mesh paths. Throws csgrt::InputError (FILE:LINE:COL: message) on any problem.
Scene ReadJsonScene(const std::string& text, const std::string& path,
                    const LoadOptions& options = {});

// Converts a byte offset in `text` to a 1-based line and column (columns count bytes).
void OffsetToLineColumn(const std::string& text, size_t offset, int* line, int* column);

}  // namespace csgrt
