// OpenSCAD's text(): a string shaped by HarfBuzz with a font fontconfig finds, its glyph outlines
// read by FreeType and placed as OpenSCAD 2021 places them (size, spacing, direction,
// alignment).
#pragma once

#include <string>
#include <vector>

#include "render/readers/openscad_facets.h"
#include "render/readers/shapes2d/polygons.h"

namespace csgrt {

struct TextSpec {
  std::string text;
  double size = 10;
  std::string font;  // a fontconfig pattern as OpenSCAD takes it ("Liberation Sans:style=Bold");
                     // empty: OpenSCAD's default, Liberation Sans
  std::string halign = "left";      // left, center, right
  std::string valign = "baseline";  // top, center, baseline, bottom
  double spacing = 1;
  std::string direction = "ltr";  // ltr, rtl, ttb, btt
  std::string language = "en";
  std::string script = "latin";
  // How the glyphs' Bezier curves become segments: as OpenSCAD divides them (from $fn/$fa/$fs),
  // or, with maxDeviation > 0, finely enough that no point of the outline is farther than
  // maxDeviation (model units) from the true curve.
  OpenScadResolution res;
  double maxDeviation = 0;
};

struct TextOutlines {
  Paths2 contours;       // the glyphs' contours, placed; filled by the non-zero rule
  std::string fontFile;  // the font file used
  std::string fontName;  // its family and style
  // Empty when fontconfig found the font asked for; otherwise what was used instead, to warn
  // with (OpenSCAD falls back silently).
  std::string fallback;
};

// Throws std::invalid_argument for a parameter value OpenSCAD refuses or a font file FreeType
// cannot read (the message names the parameter or the file).
TextOutlines ShapeText(const TextSpec& spec);

}  // namespace csgrt
