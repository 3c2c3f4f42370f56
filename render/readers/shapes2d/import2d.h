// OpenSCAD's import() of 2-D files: DXF (through dxflib) and SVG (through libxml2), read into
// closed outlines as OpenSCAD 2021 reads them.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/base/source_loc.h"
#include "render/readers/openscad_facets.h"
#include "render/readers/shapes2d/polygons.h"

namespace csgrt {

struct Import2DSpec {
  std::string path;            // the file, already resolved against the model's folder
  std::string layer;           // DXF: only this layer (empty: all layers)
  Vec2 origin = Vec2::Zero();  // DXF: this point of the drawing goes to (0, 0)
  double scale = 1;            // DXF: applied after origin
  double dpi = 72;             // SVG: user units per inch, as OpenSCAD's import(dpi = ...)
  bool center = false;         // SVG: centre the drawing's bounds on the origin
  // DXF arcs, circles and ellipses are divided as OpenSCAD divides them from res; SVG curves
  // are not (OpenSCAD 2021 divides them into fixed counts, whatever $fn/$fa/$fs say).
  OpenScadResolution res;
  double maxDeviation = 0;  // > 0: divide curves to this deviation instead (model units)
  size_t maxFileBytes = 0;  // 0: no limit
};

struct Import2DResult {
  Paths2 paths;
  // How OpenSCAD fills the paths: DXF kEvenOdd (the chains as OpenSCAD joins them, not yet
  // cleaned); SVG kNonZero (already united at OpenSCAD's Clipper scale: outlines
  // counter-clockwise, holes clockwise).
  FillRule fill = FillRule::kEvenOdd;
  // Said once each, at a location in the imported file (what OpenSCAD warns about, and what it
  // does silently that a user should know: open DXF outlines it closes, entities and elements
  // it does not read).
  std::vector<std::pair<SourceLoc, std::string>> warnings;
};

// Before reading: spec.path is a regular file within spec.maxFileBytes, or InputError at the
// file ("cannot open DXF file", "DXF file is N bytes, over the limit of M"); `format` names the
// kind in the messages.
inline void CheckImportFile(const Import2DSpec& spec, const std::string& format) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec.path, ec))
    throw InputError(spec.path, 0, 0, "cannot open " + format + " file");
  const auto size = std::filesystem::file_size(spec.path, ec);
  if (ec) throw InputError(spec.path, 0, 0, "cannot read " + format + " file: " + ec.message());
  if (spec.maxFileBytes > 0 && size > spec.maxFileBytes)
    throw InputError(spec.path, 0, 0,
                     format + " file is " + std::to_string(size) + " bytes, over the limit of " +
                         std::to_string(spec.maxFileBytes));
}

// A file that cannot be read or is malformed throws InputError at its own FILE:LINE:COL (line 0
// where the library gives no line).
Import2DResult ImportDxf(const Import2DSpec& spec);
Import2DResult ImportSvg(const Import2DSpec& spec);

}  // namespace csgrt
