// OpenSCAD 2021.01's text() (its FreetypeRenderer, FontCache, DrawingCallback and text module),
// rebuilt on the same libraries so that the outlines are the ones openscad computes:
//
//   font:     fontconfig's best match for the pattern (empty: "Liberation Sans:style=Regular"),
//             with outline and scalable required, the Unicode charmap selected.
//   scale:    FreeType at a character height of 1e5 (26.6 units) and 100 dpi, hinted
//             (FT_LOAD_DEFAULT); outline points divided by 1e5, HarfBuzz's advances, offsets and
//             the glyph boxes multiplied by 1 / 1.024e5 (OpenSCAD's two factors differ by 2.4%:
//             it keeps them for compatibility), everything finally multiplied by `size`. Text of
//             size 10 in Liberation Sans has capitals 9.555 tall (1409 / 2048 em * 10 * 100 / 72).
//   shaping:  HarfBuzz with the direction, script and language given; an empty or unknown
//             direction is the detected script's own; an empty script is the script of the text's
//             letters.
//   placing:  halign from the summed advances (times spacing) of horizontal text or the widest
//             grid-fitted glyph box of vertical text; valign from the highest and lowest
//             grid-fitted glyph boxes, or the summed vertical advances.
//   curves:   each conic or cubic Bezier divided into n equal parameter steps,
//             n = max(fragments(size) / 8 + 1, 2) with OpenSCAD's fragments from $fn/$fa/$fs.
#include "render/readers/shapes2d/text.h"

#include <fontconfig/fontconfig.h>
#include <ft2build.h>
#include <hb-ft.h>
#include <hb.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include FT_FREETYPE_H
#include FT_GLYPH_H
#include FT_OUTLINE_H
#include FT_TRUETYPE_IDS_H

namespace csgrt {
namespace {

constexpr double kOutlineScale = 1e5;             // FreeType's character height and divisor
constexpr double kPositionScale = 1.0 / 1.024e5;  // HarfBuzz positions and glyph boxes
const char* const kDefaultFont = "Liberation Sans:style=Regular";

// One fontconfig configuration for the process, built on first use (a function-local static is
// initialised once even when threads race to it; fontconfig's matching on a built configuration
// is thread-safe). Like OpenSCAD, the user's ~/.fonts and OPENSCAD_FONT_PATH's folders are added
// to the system's configuration; OpenSCAD's own bundled font folder is not there.
FcConfig* Fontconfig() {
  static FcConfig* const config = [] {
    FcConfig* c = FcInitLoadConfig();
    if (c == nullptr) return c;
    auto addDir = [c](const std::string& dir) {
      std::error_code ec;
      if (std::filesystem::is_directory(dir, ec)) {
        FcConfigAppFontAddDir(c, reinterpret_cast<const FcChar8*>(dir.c_str()));
      }
    };
    if (const char* home = std::getenv("HOME")) addDir(std::string(home) + "/.fonts");
    if (const char* env = std::getenv("OPENSCAD_FONT_PATH")) {
      std::stringstream paths(env);
      std::string dir;
      while (std::getline(paths, dir, ':')) {
        if (!dir.empty()) addDir(std::filesystem::absolute(dir).string());
      }
    }
    if (!FcConfigBuildFonts(c)) {
      FcConfigDestroy(c);
      return static_cast<FcConfig*>(nullptr);
    }
    return c;
  }();
  return config;
}

// Owners: every handle is released on every path, in the order the libraries need (the HarfBuzz
// font refers to the FreeType face, the face to its library).
struct PatternDeleter {
  void operator()(FcPattern* p) const { FcPatternDestroy(p); }
};
using PatternPtr = std::unique_ptr<FcPattern, PatternDeleter>;
struct LibraryDeleter {
  void operator()(FT_Library l) const { FT_Done_FreeType(l); }
};
using LibraryPtr = std::unique_ptr<FT_LibraryRec_, LibraryDeleter>;
struct FaceDeleter {
  void operator()(FT_Face f) const { FT_Done_Face(f); }
};
using FacePtr = std::unique_ptr<FT_FaceRec_, FaceDeleter>;
struct HbFontDeleter {
  void operator()(hb_font_t* f) const { hb_font_destroy(f); }
};
using HbFontPtr = std::unique_ptr<hb_font_t, HbFontDeleter>;
struct HbBufferDeleter {
  void operator()(hb_buffer_t* b) const { hb_buffer_destroy(b); }
};
using HbBufferPtr = std::unique_ptr<hb_buffer_t, HbBufferDeleter>;
struct GlyphDeleter {
  void operator()(FT_Glyph g) const { FT_Done_Glyph(g); }
};
using GlyphPtr = std::unique_ptr<FT_GlyphRec_, GlyphDeleter>;

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

// Names compared as fontconfig compares family names: ignoring case and blanks.
std::string NameKey(const FcChar8* s) {
  std::string k;
  for (const char* c = reinterpret_cast<const char*>(s); *c != 0; ++c) {
    if (*c != ' ' && *c != '\t')
      k += static_cast<char>(std::tolower(static_cast<unsigned char>(*c)));
  }
  return k;
}

// Whether `match` has the value `want` among its values of `object` (compared as fontconfig
// compares names: ignoring case and blanks).
bool HasString(FcPattern* match, const char* object, const FcChar8* want) {
  FcChar8* s = nullptr;
  for (int i = 0; FcPatternGetString(match, object, i, &s) == FcResultMatch; ++i) {
    if (NameKey(s) == NameKey(want)) return true;
  }
  return false;
}

// Whether the match is the font the pattern asks for: its family, and its style, weight and
// slant where the pattern names them.
bool ExactMatch(FcPattern* asked, FcPattern* match) {
  bool exact = true;
  FcChar8* s = nullptr;
  if (FcPatternGetString(asked, FC_FAMILY, 0, &s) == FcResultMatch) {
    exact = exact && HasString(match, FC_FAMILY, s);
  }
  if (FcPatternGetString(asked, FC_STYLE, 0, &s) == FcResultMatch) {
    exact = exact && HasString(match, FC_STYLE, s);
  }
  for (const char* object : {FC_WEIGHT, FC_SLANT}) {
    int want = 0, got = 0;
    if (FcPatternGetInteger(asked, object, 0, &want) == FcResultMatch) {
      exact = exact && FcPatternGetInteger(match, object, 0, &got) == FcResultMatch && got == want;
    }
  }
  return exact;
}

// fontconfig's answer for a pattern: the file and face index of its best match.
struct FontChoice {
  bool found = false;
  std::string file;
  int index = 0;
  bool exact = false;
};

FontChoice MatchFont(FcConfig* config, const std::string& pattern) {
  PatternPtr asked(FcNameParse(reinterpret_cast<const FcChar8*>(pattern.c_str())));
  if (!asked) {
    throw std::invalid_argument("text(): font: " + Quoted(pattern) +
                                " is not a fontconfig pattern (family:style=...)");
  }
  PatternPtr query(FcPatternDuplicate(asked.get()));
  if (!query) throw std::bad_alloc();
  FcPatternAddBool(query.get(), FC_OUTLINE, FcTrue);
  FcPatternAddBool(query.get(), FC_SCALABLE, FcTrue);
  FcConfigSubstitute(config, query.get(), FcMatchPattern);
  FcDefaultSubstitute(query.get());
  FcResult fcResult = FcResultNoMatch;
  PatternPtr match(FcFontMatch(config, query.get(), &fcResult));
  FcChar8* file = nullptr;
  FontChoice choice;
  if (!match || FcPatternGetString(match.get(), FC_FILE, 0, &file) != FcResultMatch ||
      FcPatternGetInteger(match.get(), FC_INDEX, 0, &choice.index) != FcResultMatch) {
    return choice;
  }
  choice.found = true;
  choice.file = reinterpret_cast<const char*>(file);
  choice.exact = ExactMatch(asked.get(), match.get());
  return choice;
}

// The configuration never changes once built, so each pattern's match is looked up once (the
// lookup is a good part of the cost of a short text).
FontChoice CachedMatchFont(FcConfig* config, const std::string& pattern) {
  static std::mutex mutex;
  static std::map<std::string, FontChoice> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(pattern);
    if (it != cache.end()) return it->second;
  }
  FontChoice choice = MatchFont(config, pattern);
  std::lock_guard<std::mutex> lock(mutex);
  // Bounded: a model has a handful of fonts; a generated one with thousands starts over.
  if (cache.size() >= 256) cache.clear();
  cache.emplace(pattern, choice);
  return choice;
}

// OpenSCAD's charmap choice: Unicode, else the first of its list of platform/encoding pairs.
void SelectCharmap(FT_Face face, std::vector<std::string>& warnings) {
  if (FT_Select_Charmap(face, FT_ENCODING_UNICODE) == 0) return;
  const int pairs[][2] = {{TT_PLATFORM_MICROSOFT, TT_MS_ID_UNICODE_CS},
                          {TT_PLATFORM_ISO, TT_ISO_ID_10646},
                          {TT_PLATFORM_APPLE_UNICODE, -1},
                          {TT_PLATFORM_MICROSOFT, TT_MS_ID_SYMBOL_CS},
                          {TT_PLATFORM_MACINTOSH, TT_MAC_ID_ROMAN},
                          {TT_PLATFORM_ISO, TT_ISO_ID_8859_1},
                          {TT_PLATFORM_ISO, TT_ISO_ID_7BIT_ASCII}};
  for (const auto& pair : pairs) {
    for (int i = 0; i < face->num_charmaps; ++i) {
      FT_CharMap cm = face->charmaps[i];
      if (cm->platform_id == pair[0] && (pair[1] < 0 || cm->encoding_id == pair[1]) &&
          FT_Set_Charmap(face, cm) == 0) {
        return;
      }
    }
  }
  warnings.push_back(std::string("could not select a character map for font ") +
                     (face->family_name ? face->family_name : "?") + " " +
                     (face->style_name ? face->style_name : ""));
}

// A Microsoft symbol font whose characters sit in the private use area at U+F000 (Webdings):
// OpenSCAD moves the string's characters below U+0100 there.
bool IsWindowsSymbolFont(FT_Face face) {
  if (face->charmap == nullptr || face->charmap->platform_id != TT_PLATFORM_MICROSOFT ||
      face->charmap->encoding_id != TT_MS_ID_SYMBOL_CS) {
    return false;
  }
  FT_UInt glyph = 0;
  const FT_ULong first = FT_Get_First_Char(face, &glyph);
  return glyph != 0 && first >= 0xf000;
}

// Strict UTF-8 decoding (no overlongs, surrogates or code points above U+10FFFF); false when the
// bytes are not UTF-8.
bool DecodeUtf8(const std::string& s, std::vector<uint32_t>& out) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + len > s.size()) return false;
    uint32_t cp = len == 1 ? c : len == 2 ? c & 0x1f : len == 3 ? c & 0x0f : c & 0x07;
    for (int k = 1; k < len; ++k) {
      const unsigned char d = s[i + k];
      if ((d >> 6) != 2) return false;
      cp = (cp << 6) | (d & 0x3f);
    }
    static const uint32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    out.push_back(cp);
    i += len;
  }
  return true;
}

bool IsIgnoredScript(hb_script_t s) {
  return s == HB_SCRIPT_COMMON || s == HB_SCRIPT_INHERITED || s == HB_SCRIPT_UNKNOWN ||
         s == HB_SCRIPT_INVALID;
}

// The text up to its first NUL, as OpenSCAD hands it to HarfBuzz (by strlen).
std::string CString(const std::string& s) { return std::string(s.c_str()); }

// OpenSCAD's script detection: the one script all the text's letters share (ignoring common and
// inherited characters), UNKNOWN when they mix scripts, INVALID when there are none.
hb_script_t DetectScript(const std::string& text) {
  HbBufferPtr buf(hb_buffer_create());
  hb_buffer_add_utf8(buf.get(), text.c_str(), static_cast<int>(text.size()), 0,
                     static_cast<int>(text.size()));
  unsigned int n = 0;
  const hb_glyph_info_t* info = hb_buffer_get_glyph_infos(buf.get(), &n);
  hb_unicode_funcs_t* ufuncs = hb_unicode_funcs_get_default();
  hb_script_t script = HB_SCRIPT_INVALID;
  for (unsigned int i = 0; i < n; ++i) {
    const hb_script_t s = hb_unicode_script(ufuncs, info[i].codepoint);
    if (IsIgnoredScript(s)) continue;
    if (script == HB_SCRIPT_INVALID) {
      script = s;
    } else if (script != s && script != HB_SCRIPT_UNKNOWN) {
      script = HB_SCRIPT_UNKNOWN;
    }
  }
  return script;
}

std::string ScriptTag(hb_script_t s) {
  char tag[5] = {0, 0, 0, 0, 0};
  hb_tag_to_string(hb_script_to_iso15924_tag(s), tag);
  return tag;
}

// Builds the contours as OpenSCAD's DrawingCallback does: vertex = size * (point + glyph offset +
// pen advance), one contour per move_to, curves divided into equal parameter steps.
class OutlineBuilder {
 public:
  OutlineBuilder(double size, unsigned long segments, double maxDeviation, Paths2& out)
      : size_(size), segments_(segments), maxDeviation_(maxDeviation), out_(out) {}

  void SetGlyphOffset(double x, double y) { offset_ = Vec2(x, y); }
  void AddAdvance(double x, double y) { advance_ += Vec2(x, y); }
  void FinishGlyph() { Flush(); }

  static int MoveTo(const FT_Vector* to, void* user) {
    auto* self = static_cast<OutlineBuilder*>(user);
    self->Flush();
    self->Add(Scaled(to));
    self->pen_ = Scaled(to);
    return 0;
  }
  static int LineTo(const FT_Vector* to, void* user) {
    auto* self = static_cast<OutlineBuilder*>(user);
    self->Add(Scaled(to));
    self->pen_ = Scaled(to);
    return 0;
  }
  static int ConicTo(const FT_Vector* c1, const FT_Vector* to, void* user) {
    auto* self = static_cast<OutlineBuilder*>(user);
    self->Curve({self->pen_, Scaled(c1), Scaled(to)});
    return 0;
  }
  static int CubicTo(const FT_Vector* c1, const FT_Vector* c2, const FT_Vector* to, void* user) {
    auto* self = static_cast<OutlineBuilder*>(user);
    self->Curve({self->pen_, Scaled(c1), Scaled(c2), Scaled(to)});
    return 0;
  }

 private:
  static Vec2 Scaled(const FT_Vector* v) {
    return Vec2(v->x / kOutlineScale, v->y / kOutlineScale);
  }

  // The curve's points in outline units; the deviation bound applies after the multiplication
  // by size (a translation changes none of the differences it depends on).
  void Curve(const std::vector<Vec2>& controls) {
    for (const Vec2& v : DivideTextCurve(controls, segments_, maxDeviation_ / size_)) Add(v);
    pen_ = controls.back();
  }

  void Add(const Vec2& v) { current_.push_back(size_ * (v + offset_ + advance_)); }

  // FreeType closes every contour with a segment back to its first point: the contour's last
  // point repeats its first, which Paths2 leaves out.
  void Flush() {
    if (current_.size() > 1 && current_.back() == current_.front()) current_.pop_back();
    if (!current_.empty()) out_.push_back(std::move(current_));
    current_.clear();
  }

  double size_;
  unsigned long segments_;
  double maxDeviation_;
  Paths2& out_;
  std::vector<Vec2> current_;
  Vec2 pen_ = Vec2::Zero(), offset_ = Vec2::Zero(), advance_ = Vec2::Zero();
};

struct LoadedGlyph {
  GlyphPtr glyph;
  hb_glyph_position_t pos;
};

}  // namespace

// With maxDeviation: let e(t) = B(t) - L(t), L the chord from B(0) to B(1) at the same parameter.
// e(0) = e(1) = 0 and e'' = B'' = d (d - 1) sum_i b_i(t) (P_i - 2 P_i+1 + P_i+2) for a curve of
// degree d (a convex combination: the b_i are Bernstein weights of degree d - 2), so
// |e''| <= K = d (d - 1) M with M the largest second difference |P_i - 2 P_i+1 + P_i+2|. By
// Green's function of [0, 1], e(t) = -integral G(t, s) e''(s) ds with G >= 0 and
// integral G(t, s) ds = t (1 - t) / 2 <= 1/8, hence |e(t)| <= K / 8 (Wang's bound). On one of n
// equal steps the re-parametrised piece has second differences n^2 times smaller, so every point
// of the curve lies within d (d - 1) M / (8 n^2) of the polyline (the polyline's point at the same
// parameter lies on the step's chord) and every point of the polyline within as much of the
// curve: n = ceil(sqrt(d (d - 1) M / (8 maxDeviation))) keeps the deviation at most
// maxDeviation. The rounding of the evaluated points (a few ulps of the coordinates) is far below
// any useful maxDeviation.
std::vector<Vec2> DivideTextCurve(const std::vector<Vec2>& p, unsigned long steps,
                                  double maxDeviation) {
  if (p.size() != 3 && p.size() != 4) {
    throw std::invalid_argument("DivideTextCurve: a conic (3 control points) or a cubic (4)");
  }
  const int degree = static_cast<int>(p.size()) - 1;
  unsigned long n = std::max(steps, 1ul);
  if (maxDeviation > 0) {
    double m = 0;
    for (size_t i = 0; i + 2 < p.size(); ++i)
      m = std::max(m, (p[i] - 2 * p[i + 1] + p[i + 2]).norm());
    const double want = std::ceil(std::sqrt(degree * (degree - 1) * m / (8 * maxDeviation)));
    // A bound on the count, far above any real need, keeps the conversion defined.
    n = static_cast<unsigned long>(std::clamp(want, 1.0, 1e6));
  }
  std::vector<Vec2> out;
  out.reserve(n);
  // OpenSCAD's DrawingCallback's formulas, evaluated as it evaluates them.
  for (unsigned long i = 1; i <= n; ++i) {
    const double a = i * (1.0 / static_cast<double>(n));
    if (degree == 2) {
      out.push_back(p[0] * std::pow(1 - a, 2) + p[1] * 2 * std::pow(1 - a, 1) * a +
                    p[2] * std::pow(a, 2));
    } else {
      out.push_back(p[0] * std::pow(1 - a, 3) + p[1] * 3 * std::pow(1 - a, 2) * a +
                    p[2] * 3 * std::pow(1 - a, 1) * std::pow(a, 2) + p[3] * std::pow(a, 3));
    }
  }
  // The adaptive division is not OpenSCAD's: it ends exactly where the curve ends (n (1 / n) is
  // not always 1).
  if (maxDeviation > 0) out.back() = p.back();
  return out;
}

TextOutlines ShapeText(const TextSpec& spec) {
  if (!std::isfinite(spec.size) || spec.size <= 0) {
    throw std::invalid_argument("text(): size must be a positive finite number, not " +
                                std::to_string(spec.size));
  }
  if (!std::isfinite(spec.spacing)) {
    throw std::invalid_argument("text(): spacing must be a finite number");
  }
  if (!std::isfinite(spec.maxDeviation) || spec.maxDeviation < 0) {
    throw std::invalid_argument(
        "text(): the maximum deviation of the curves must be 0 (OpenSCAD's division) or a "
        "positive finite number");
  }
  TextOutlines result;
  std::vector<std::string>& warnings = result.warnings;

  // halign and valign as OpenSCAD reads them: an unknown value warns and acts as the default.
  std::string halign = spec.halign, valign = spec.valign;
  if (halign != "left" && halign != "center" && halign != "right") {
    warnings.push_back(
        "Unknown value for the halign parameter (use \"left\", \"right\" or \"center\"): '" +
        halign + "'; using \"left\"");
    halign = "left";
  }
  if (valign != "baseline" && valign != "top" && valign != "center" && valign != "bottom") {
    warnings.push_back(
        "Unknown value for the valign parameter (use \"baseline\", \"bottom\", \"top\" or "
        "\"center\"): '" +
        valign + "'; using \"baseline\"");
    valign = "baseline";
  }

  // Script and direction, detected as OpenSCAD detects them when not given (or not known).
  const std::string text = CString(spec.text);
  std::string script = spec.script;
  hb_script_t hbScript = hb_script_from_string(script.c_str(), -1);
  if (hbScript == HB_SCRIPT_INVALID) {
    hbScript = DetectScript(text);
    if (!IsIgnoredScript(hbScript)) script = ScriptTag(hbScript);
  } else if (hbScript == HB_SCRIPT_UNKNOWN) {
    warnings.push_back(
        "Unknown value for the script parameter (use an ISO 15924 code such as "
        "\"Latn\"): '" +
        script + "'; HarfBuzz shapes it as an unknown script");
  }
  hb_direction_t hbDirection = hb_direction_from_string(spec.direction.c_str(), -1);
  if (hbDirection == HB_DIRECTION_INVALID) {
    hbDirection = hb_script_get_horizontal_direction(hbScript);
    // HarfBuzz has no single direction for a few historic scripts; left to right then.
    if (hbDirection == HB_DIRECTION_INVALID) hbDirection = HB_DIRECTION_LTR;
    if (!spec.direction.empty()) {
      warnings.push_back(
          "Unknown value for the direction parameter (use \"ltr\", \"rtl\", \"ttb\" or "
          "\"btt\"): '" +
          spec.direction + "'; using the text's own direction, \"" +
          hb_direction_to_string(hbDirection) + "\"");
    }
  }

  // The font.
  FcConfig* config = Fontconfig();
  if (config == nullptr) {
    warnings.push_back("fontconfig could not be initialised; text() renders nothing");
    return result;
  }
  std::string pattern = spec.font;
  {
    const auto b = pattern.find_first_not_of(" \t\n\r\f\v");
    const auto e = pattern.find_last_not_of(" \t\n\r\f\v");
    pattern = b == std::string::npos ? std::string() : pattern.substr(b, e - b + 1);
  }
  if (pattern.empty()) pattern = kDefaultFont;
  const FontChoice choice = CachedMatchFont(config, pattern);
  if (!choice.found) {
    warnings.push_back("fontconfig found no font for " + Quoted(pattern) +
                       "; text() renders nothing");
    return result;
  }
  result.fontFile = choice.file;

  FT_Library libraryHandle = nullptr;
  if (FT_Init_FreeType(&libraryHandle) != 0) {
    warnings.push_back("FreeType could not be initialised; text() renders nothing");
    return result;
  }
  LibraryPtr library(libraryHandle);
  FT_Face faceHandle = nullptr;
  if (FT_New_Face(library.get(), result.fontFile.c_str(), choice.index, &faceHandle) != 0) {
    throw std::invalid_argument("text(): font: FreeType cannot read the font file " +
                                result.fontFile + " (fontconfig's match for " + Quoted(pattern) +
                                ")");
  }
  FacePtr face(faceHandle);
  result.fontName = std::string(face->family_name ? face->family_name : "") +
                    (face->style_name ? std::string(" ") + face->style_name : "");
  if (!choice.exact) {
    result.fallback = "font " + Quoted(pattern) + " not found; using " + Quoted(result.fontName) +
                      " (" + result.fontFile + ") instead";
  }
  SelectCharmap(face.get(), warnings);
  if (FT_Set_Char_Size(face.get(), 0, static_cast<FT_F26Dot6>(kOutlineScale), 100, 100) != 0) {
    throw std::invalid_argument("text(): font: FreeType cannot size the font " + result.fontFile);
  }

  // Shaping.
  HbFontPtr hbFont(hb_ft_font_create(face.get(), nullptr));
  HbBufferPtr buf(hb_buffer_create());
  hb_buffer_set_direction(buf.get(), hbDirection);
  hb_buffer_set_script(buf.get(), hb_script_from_string(script.c_str(), -1));
  hb_buffer_set_language(buf.get(), hb_language_from_string(spec.language.c_str(), -1));
  if (IsWindowsSymbolFont(face.get())) {
    std::vector<uint32_t> cps;
    if (DecodeUtf8(text, cps)) {
      for (uint32_t& c : cps) c = c < 0x100 ? 0xf000 + c : c;
      hb_buffer_add_utf32(buf.get(), cps.data(), static_cast<int>(cps.size()), 0,
                          static_cast<int>(cps.size()));
    } else {
      warnings.push_back("Ignoring text with invalid UTF-8 encoding: \"" + text + "\"");
    }
  } else {
    hb_buffer_add_utf8(buf.get(), text.c_str(), static_cast<int>(text.size()), 0,
                       static_cast<int>(text.size()));
  }
  hb_shape(hbFont.get(), buf.get(), nullptr, 0);
  unsigned int count = 0;
  const hb_glyph_info_t* info = hb_buffer_get_glyph_infos(buf.get(), &count);
  const hb_glyph_position_t* pos = hb_buffer_get_glyph_positions(buf.get(), &count);

  std::vector<LoadedGlyph> glyphs;
  for (unsigned int i = 0; i < count; ++i) {
    const FT_UInt glyphIndex = info[i].codepoint;
    FT_Glyph g = nullptr;
    if (FT_Load_Glyph(face.get(), glyphIndex, FT_LOAD_DEFAULT) != 0 ||
        FT_Get_Glyph(face->glyph, &g) != 0) {
      warnings.push_back("Could not load glyph " + std::to_string(glyphIndex) +
                         " for char at index " + std::to_string(i) + " in text '" + text + "'");
      continue;
    }
    GlyphPtr owned(g);
    if (g->format != FT_GLYPH_FORMAT_OUTLINE) {
      warnings.push_back("glyph " + std::to_string(glyphIndex) + " of " + result.fontName +
                         " has no outline; skipped");
      continue;
    }
    glyphs.push_back(LoadedGlyph{std::move(owned), pos[i]});
  }

  // The extents OpenSCAD aligns by.
  const bool horizontal = HB_DIRECTION_IS_HORIZONTAL(hb_buffer_get_direction(buf.get()));
  double width = 0, ascend = 0, descend = 0;
  for (const LoadedGlyph& g : glyphs) {
    FT_BBox box;
    FT_Glyph_Get_CBox(g.glyph.get(), FT_GLYPH_BBOX_GRIDFIT, &box);
    if (horizontal) {
      width += g.pos.x_advance * kPositionScale * spec.spacing;
      ascend = std::max(ascend, std::max(0.0, box.yMax * kPositionScale));
      descend = std::max(descend, std::max(0.0, -box.yMin * kPositionScale));
    } else {
      width = std::max(width, (box.xMax - box.xMin) * kPositionScale);
      ascend += g.pos.y_advance * kPositionScale * spec.spacing;
    }
  }
  const double xOffset = halign == "right" ? -width : halign == "center" ? -width / 2.0 : 0;
  const double yOffset = valign == "top"      ? -ascend
                         : valign == "center" ? descend / 2.0 - ascend / 2.0
                         : valign == "bottom" ? descend
                                              : 0;

  // The outlines.
  const int fragments = OpenScadFragments(spec.size, spec.res);
  const unsigned long segments = static_cast<unsigned long>(std::max(fragments / 8 + 1, 2));
  OutlineBuilder builder(spec.size, segments, spec.maxDeviation, result.contours);
  FT_Outline_Funcs funcs{};
  funcs.move_to = &OutlineBuilder::MoveTo;
  funcs.line_to = &OutlineBuilder::LineTo;
  funcs.conic_to = &OutlineBuilder::ConicTo;
  funcs.cubic_to = &OutlineBuilder::CubicTo;
  funcs.shift = 0;
  funcs.delta = 0;
  for (const LoadedGlyph& g : glyphs) {
    builder.SetGlyphOffset(xOffset + g.pos.x_offset * kPositionScale,
                           yOffset + g.pos.y_offset * kPositionScale);
    FT_Outline outline = reinterpret_cast<FT_OutlineGlyph>(g.glyph.get())->outline;
    FT_Outline_Decompose(&outline, &funcs, &builder);
    builder.AddAdvance(g.pos.x_advance * kPositionScale * spec.spacing,
                       g.pos.y_advance * kPositionScale * spec.spacing);
    builder.FinishGlyph();
  }
  // A size near the largest double overflows the coordinates.
  for (const auto& contour : result.contours) {
    for (const Vec2& v : contour) {
      if (!v.allFinite()) {
        throw std::invalid_argument("text(): size " + std::to_string(spec.size) +
                                    " is too large: the outline's coordinates overflow");
      }
    }
  }
  return result;
}

}  // namespace csgrt
