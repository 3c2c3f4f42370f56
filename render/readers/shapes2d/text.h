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
  double size = 10;  // positive and finite
  std::string font;  // a fontconfig pattern as OpenSCAD takes it ("Liberation Sans:style=Bold");
                     // empty: OpenSCAD's default, "Liberation Sans:style=Regular"
  std::string halign = "left";      // left, center, right
  std::string valign = "baseline";  // top, center, baseline, bottom
  double spacing = 1;               // finite; multiplies every glyph's advance
  // direction and script as OpenSCAD passes them to HarfBuzz: ltr, rtl, ttb, btt (HarfBuzz reads
  // the first letter) and an ISO 15924 code ("Latn", "Arab"; "latin" is what OpenSCAD's
  // documentation writes, which HarfBuzz takes as the unknown script "Lati"). Empty, which is what
  // OpenSCAD uses when the model does not give them: detected from the text as OpenSCAD detects
  // them (the script of its letters, and that script's writing direction).
  std::string direction;
  std::string language = "en";
  std::string script;
  // How the glyphs' Bezier curves become segments: as OpenSCAD divides them (from $fn/$fa/$fs),
  // or, with maxDeviation > 0, finely enough that no point of the outline is farther than
  // maxDeviation (model units) from the true curve.
  OpenScadResolution res;
  double maxDeviation = 0;
};

struct TextOutlines {
  // The glyphs' contours, placed, as FreeType gives them (not united: outer contours and holes
  // wind opposite ways). Filled by the non-zero rule they are the union of the glyphs, which is
  // what OpenSCAD computes: a font winds the filled parts of all its glyphs the same way, so
  // overlapping glyphs never cancel.
  Paths2 contours;
  std::string fontFile;  // the font file used
  std::string fontName;  // its family and style
  // Empty when fontconfig found the font asked for; otherwise what was used instead, to warn
  // with (OpenSCAD falls back silently).
  std::string fallback;
  // What OpenSCAD would warn about and then render anyway (an unknown halign or valign, which
  // OpenSCAD replaces by left / baseline; a glyph FreeType cannot load, which it skips), and what
  // OpenSCAD silently replaces (an unknown direction or script, replaced by the detected one).
  std::vector<std::string> warnings;
};

// Throws std::invalid_argument for a parameter value OpenSCAD refuses or csgrt cannot use (a
// size that is not positive and finite, a spacing or maxDeviation that is not finite, a negative
// maxDeviation, a font pattern fontconfig cannot parse) or a font file FreeType cannot read (the
// message names the parameter or the file). Thread-safe: fontconfig is initialised once per
// process, FreeType and HarfBuzz objects are made and released per call.
TextOutlines ShapeText(const TextSpec& spec);

// How ShapeText divides one of the glyphs' curves: a conic (3 control points p) or a cubic (4),
// divided into `steps` equal parameter steps (OpenSCAD's division) or, with maxDeviation > 0,
// into as many as keep every point of the curve within maxDeviation of the polyline (the proof
// is in text.cpp). Returns the points after p[0] at parameters i / n, i = 1..n, computed as
// OpenSCAD computes them (the last one is p.back() up to rounding; exactly, with maxDeviation).
std::vector<Vec2> DivideTextCurve(const std::vector<Vec2>& p, unsigned long steps,
                                  double maxDeviation);

}  // namespace csgrt
