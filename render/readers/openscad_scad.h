// OpenSCAD .scad models: converted to the .csg node tree by the installed `openscad` (a
// temporary file, removed afterwards), then read by render/readers/openscad_csg.h.
#pragma once

#include <string>

#include "render/readers/openscad_csg.h"
#include "render/readers/scene_load.h"
#include "render/scene.h"

namespace csgrt {

// The full path of `openscad` found on PATH, or empty.
std::string FindOpenScad();

// Runs `openscad -o TMP.csg path` and reads the result. Errors: InputError on the .scad when
// openscad is not on the PATH (one line saying so), when it fails (with its first ERROR line),
// or for anything the .csg reader rejects (named "model.scad (as .csg)":LINE:COL, the line of
// the converted tree).
Scene LoadOpenScadScadFile(const std::string& path, OpenScadFacets facets = OpenScadFacets::kExact,
                           const SceneLimits& limits = {});

}  // namespace csgrt
