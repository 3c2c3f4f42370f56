// import() of an SVG file as OpenSCAD 2021.01 reads it (src/libsvg and src/import_svg.cc there),
// parsed with libxml2's tree API.
//
//   Shapes: path (every command, absolute and relative), rect (rx/ry corners as arcs), circle,
//   ellipse, line, polyline, polygon, inside g (and nested svg, read as a group). Transforms
//   (matrix, translate, scale, rotate, skewX, skewY) of the shape and its g ancestors apply; the
//   root's own transform does not, nor that of other elements (a, switch: OpenSCAD skips them).
//   defs are not drawn; symbol, clipPath, mask, marker and pattern contents are drawn in place
//   and use, text and image are not drawn (each with a warning), all as OpenSCAD 2021 does.
//   Curves are divided as OpenSCAD 2021 divides them, ignoring $fn/$fa/$fs: circles and
//   ellipses into 40 chords, each Bezier into 20, an arc of angle d into floor(|d| 10 / pi) + 4
//   (or to maxDeviation when it is > 0).
//   Every shape is filled whatever its fill/stroke style says; an open path, a line and a
//   polyline become their stroke outline instead (stroke-width, default 1, and stroke-linecap,
//   default square, mitred joins), as OpenSCAD makes them. Each shape fills even-odd (its
//   fill-rule is not read: OpenSCAD does not), and the shapes are united (Clipper at 2^16).
//   Page: user units are mm unless the root has a viewBox; then the viewBox maps onto the
//   root's width/height (unit-less: dpi per inch; px at 96 dpi, pt, pc, in, cm, mm; absent: the
//   viewBox size at dpi) with preserveAspectRatio (default xMidYMid meet). y is flipped about
//   the page height in mm (0 without one), or, with center, about the drawing's centre, which
//   moves to the origin. As in OpenSCAD 2021, the viewBox's y offset is applied with the wrong
//   sign (the drawing lands twice the scaled offset lower) and center ignores the viewBox offset.
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <polyclipping/clipper.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "csg/base/input_error.h"
#include "render/readers/shapes2d/import2d.h"

namespace csgrt {
namespace {

using Mat3 = Eigen::Matrix3d;
using SvgPath = std::vector<Vec2>;

constexpr double kClipperScale = 65536;  // OpenSCAD 2021's fixed Clipper scale (2^16)
constexpr double kStrokeScale = 10000;   // libsvg's own scale for stroke outlines

std::string Attr(xmlNode* n, const char* name) {
  xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name));
  if (!v) return {};
  std::string s(reinterpret_cast<const char*>(v));
  xmlFree(v);
  return s;
}

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// A number that must fill the whole text (OpenSCAD reads anything else, units included, as 0).
bool ParseWhole(const std::string& text, double* out) {
  const std::string s = Trim(text);
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

enum class Unit { kUndefined, kNone, kPx, kPt, kPc, kIn, kCm, kMm, kOther };
struct Length {
  double number = 0;
  Unit unit = Unit::kUndefined;
};

Length ParseLength(const std::string& text) {
  const std::string s = Trim(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str()) return {};
  std::string u = Trim(std::string(end));
  static const std::map<std::string, Unit> units = {
      {"", Unit::kNone},    {"px", Unit::kPx},  {"pt", Unit::kPt}, {"pc", Unit::kPc},
      {"in", Unit::kIn},    {"cm", Unit::kCm},  {"mm", Unit::kMm}, {"em", Unit::kOther},
      {"ex", Unit::kOther}, {"%", Unit::kOther}};
  const auto it = units.find(u);
  if (it == units.end()) return {};
  return {v, it->second};
}

// The page size in mm, as OpenSCAD's to_mm.
double ToMm(const Length& l, double viewbox, bool viewboxValid, double dpi) {
  switch (l.unit) {
    case Unit::kNone:
      return 25.4 * l.number / dpi;
    case Unit::kPx:
      return 25.4 * l.number / 96.0;
    case Unit::kPt:
      return 25.4 * l.number / 72.0;
    case Unit::kPc:
      return 25.4 * l.number / 6.0;
    case Unit::kIn:
      return 25.4 * l.number;
    case Unit::kCm:
      return 10 * l.number;
    case Unit::kMm:
      return l.number;
    case Unit::kUndefined:
      return viewboxValid ? 25.4 * viewbox / dpi : 0.0;
    default:
      return viewboxValid ? viewbox : 0.0;
  }
}

// Numbers of a list ("1,2 3-4e1"), as SVG writes them.
class NumberScanner {
 public:
  explicit NumberScanner(const std::string& s) : s_(s) {}
  void SkipSeparators() {
    while (i_ < s_.size() && (std::isspace(static_cast<unsigned char>(s_[i_])) || s_[i_] == ','))
      ++i_;
  }
  bool AtNumber() {
    SkipSeparators();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.';
  }
  bool Number(double* out) {
    if (!AtNumber()) return false;
    const char* b = s_.c_str() + i_;
    char* end = nullptr;
    const double v = std::strtod(b, &end);
    if (end == b || !std::isfinite(v)) return false;
    i_ += static_cast<size_t>(end - b);
    *out = v;
    return true;
  }
  // An arc flag: one 0 or 1 character, which may run into the next number.
  bool Flag(bool* out) {
    SkipSeparators();
    if (i_ >= s_.size() || (s_[i_] != '0' && s_[i_] != '1')) return false;
    *out = s_[i_++] == '1';
    return true;
  }
  bool AtEnd() {
    SkipSeparators();
    return i_ >= s_.size();
  }
  char Peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  char Take() { return s_[i_++]; }
  size_t pos() const { return i_; }

 private:
  const std::string& s_;
  size_t i_ = 0;
};

struct Located {
  int line;
  std::string message;
};

class SvgReader {
 public:
  SvgReader(const Import2DSpec& spec, std::vector<std::pair<SourceLoc, std::string>>* warnings)
      : spec_(spec), warnings_(warnings) {}

  // Every shape: its outlines in page user units (transforms applied), before the page map.
  struct Shape {
    std::vector<SvgPath> paths;
  };
  std::vector<Shape> shapes;
  // The root's page: scale from user units to mm, alignment and viewBox origin.
  Vec2 scale{1, 1}, align{0, 0}, viewboxOrigin{0, 0};
  double heightMm = 0;

  void ReadRoot(xmlNode* root) {
    double vb[4] = {0, 0, 0, 0};
    bool vbValid = false;
    {
      const std::string text = Attr(root, "viewBox");
      NumberScanner sc(text);
      int k = 0;
      while (k < 4 && sc.Number(&vb[k])) ++k;
      vbValid = k == 4 && sc.AtEnd() && vb[2] >= 0 && vb[3] >= 0;
    }
    const Length w = ParseLength(Attr(root, "width"));
    const Length h = ParseLength(Attr(root, "height"));
    const double widthMm = ToMm(w, vb[2], vbValid, spec_.dpi);
    heightMm = ToMm(h, vb[3], vbValid, spec_.dpi);
    if (vbValid) {
      viewboxOrigin = Vec2(vb[0], vb[1]);
      scale = Vec2(widthMm / vb[2], heightMm / vb[3]);
      // preserveAspectRatio: default xMidYMid meet.
      std::string par = Trim(Attr(root, "preserveAspectRatio"));
      if (par.rfind("defer", 0) == 0) par = Trim(par.substr(5));
      int ax = 1, ay = 1;  // 0 min, 1 mid, 2 max
      bool none = false, meet = true;
      if (!par.empty()) {
        const std::string a = par.substr(0, par.find(' '));
        const std::string rest = Trim(par.substr(a.size()));
        if (a == "none") {
          none = true;
        } else if (a.size() == 8 && a[0] == 'x' && a[4] == 'Y') {
          auto pos = [](const std::string& t) { return t == "Min" ? 0 : t == "Mid" ? 1 : 2; };
          ax = pos(a.substr(1, 3));
          ay = pos(a.substr(5, 3));
        }
        if (!rest.empty()) meet = rest == "meet";
      }
      if (!none) {
        const double s = meet ? std::min(scale.x(), scale.y()) : std::max(scale.x(), scale.y());
        scale = Vec2(s, s);
        auto place = [](int a, double pageMm, double k, double vbSize) {
          return a == 1 ? pageMm / 2.0 - k * vbSize / 2.0 : a == 2 ? pageMm - k * vbSize : 0.0;
        };
        align = Vec2(place(ax, widthMm, s, vb[2]), place(ay, heightMm, s, vb[3]));
      }
    }
    // Model units per user unit, to divide curves to a deviation in model units.
    pageScale_ = std::max(std::fabs(scale.x()), std::fabs(scale.y()));
    Walk(root, Mat3::Identity());
  }

 private:
  void Warn(xmlNode* n, const std::string& msg) {
    warnings_->push_back({SourceLoc{spec_.path, static_cast<int>(xmlGetLineNo(n)), 0}, msg});
  }
  void WarnOnce(xmlNode* n, const std::string& key, const std::string& msg) {
    if (warned_.insert(key).second) Warn(n, msg);
  }
  [[noreturn]] void Fail(xmlNode* n, const std::string& msg) {
    throw InputError(spec_.path, static_cast<int>(xmlGetLineNo(n)), 0, msg);
  }

  double Num(xmlNode* n, const char* name) {
    const std::string v = Attr(n, name);
    double d = 0;
    if (v.empty()) return 0;
    if (!ParseWhole(v, &d))
      WarnOnce(n, std::string("num:") + name,
               std::string("attribute ") + name + "=\"" + v +
                   "\" is not a plain number: read as 0, as OpenSCAD 2021 reads it");
    return d;
  }

  Mat3 Transform(xmlNode* n) {
    const std::string text = Attr(n, "transform");
    Mat3 m = Mat3::Identity();
    size_t i = 0;
    while (true) {
      while (i < text.size() &&
             (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ','))
        ++i;
      if (i >= text.size()) break;
      size_t j = i;
      while (j < text.size() && std::isalpha(static_cast<unsigned char>(text[j]))) ++j;
      const std::string op = text.substr(i, j - i);
      const size_t open = text.find('(', j), close = text.find(')', j);
      if (op.empty() || open == std::string::npos || close == std::string::npos || close < open ||
          !Trim(text.substr(j, open - j)).empty())
        Fail(n, "malformed transform \"" + text + "\"");
      const std::string argText = text.substr(open + 1, close - open - 1);
      NumberScanner sc(argText);
      std::vector<double> a;
      double v;
      while (sc.Number(&v)) a.push_back(v);
      if (!sc.AtEnd()) Fail(n, "malformed arguments in transform \"" + text + "\"");
      Mat3 t = Mat3::Identity();
      const size_t k = a.size();
      auto bad = [&] { Fail(n, "wrong number of arguments for " + op + " in \"" + text + "\""); };
      if (op == "matrix") {
        if (k != 6) bad();
        t << a[0], a[2], a[4], a[1], a[3], a[5], 0, 0, 1;
      } else if (op == "translate") {
        if (k < 1 || k > 2) bad();
        t(0, 2) = a[0];
        t(1, 2) = k > 1 ? a[1] : 0;
      } else if (op == "scale") {
        if (k < 1 || k > 2) bad();
        t(0, 0) = a[0];
        t(1, 1) = k > 1 ? a[1] : a[0];
      } else if (op == "rotate") {
        if (k != 1 && k != 3) bad();
        const double c = OpenScadCosDegrees(a[0]), s = OpenScadSinDegrees(a[0]);
        Mat3 r = Mat3::Identity();
        r << c, -s, 0, s, c, 0, 0, 0, 1;
        if (k == 3) {
          Mat3 to = Mat3::Identity(), back = Mat3::Identity();
          to(0, 2) = a[1], to(1, 2) = a[2];
          back(0, 2) = -a[1], back(1, 2) = -a[2];
          t = to * r * back;
        } else {
          t = r;
        }
      } else if (op == "skewX" || op == "skewY") {
        if (k != 1) bad();
        const double tn = std::tan(a[0] * M_PI / 180.0);
        if (op == "skewX")
          t(0, 1) = tn;
        else
          t(1, 0) = tn;
      } else {
        Fail(n, "unknown transform \"" + op + "\"");
      }
      m = m * t;
      i = close + 1;
    }
    return m;
  }

  // Chords for a curve of radius r (user units, under the linear map with norm `norm`).
  int DeviationSteps(double r, double angle, double norm) const {
    const double rr = std::fabs(r) * norm * pageScale_;
    const double d = spec_.maxDeviation;
    if (rr <= d) return std::max(1, static_cast<int>(std::ceil(std::fabs(angle) / (2 * M_PI) * 3)));
    const double step = 2 * std::acos(1 - d / rr);
    return std::max(1, static_cast<int>(std::ceil(std::fabs(angle) / step)));
  }

  static double Norm(const Mat3& m) {
    Eigen::JacobiSVD<Eigen::Matrix2d> svd(m.topLeftCorner<2, 2>());
    return svd.singularValues()(0);
  }

  // Element walk: g and nested svg carry transforms; other unknown elements are looked into
  // (their transforms ignored, as OpenSCAD ignores them); only defs are not drawn.
  void Walk(xmlNode* parent, const Mat3& m) {
    for (xmlNode* n = parent->children; n; n = n->next) {
      if (n->type != XML_ELEMENT_NODE) continue;
      const std::string name = reinterpret_cast<const char*>(n->name);
      if (name == "g" || name == "svg") {
        if (name == "svg")
          WarnOnce(n, "svg", "nested <svg> read as a group: its viewport is not applied");
        Walk(n, m * Transform(n));
      } else if (name == "path" || name == "rect" || name == "circle" || name == "ellipse" ||
                 name == "line" || name == "polyline" || name == "polygon") {
        ReadShape(n, name, m * Transform(n));
      } else if (name == "defs") {
        // not drawn
      } else if (name == "symbol" || name == "clipPath" || name == "mask" || name == "marker" ||
                 name == "pattern") {
        // OpenSCAD 2021 knows only defs as not drawn: the contents of these are drawn in place.
        WarnOnce(n, name,
                 "SVG <" + name + "> contents drawn in place, as OpenSCAD 2021 draws them");
        Walk(n, m);
      } else if (name == "text" || name == "tspan" || name == "use" || name == "image") {
        WarnOnce(n, name, "SVG <" + name + "> is not imported (OpenSCAD 2021 draws none)");
      } else {
        Walk(n, m);
      }
    }
  }

  double StrokeWidth(xmlNode* n) {
    std::string w = Attr(n, "stroke-width");
    if (w.empty()) w = Style(n, "stroke-width");
    double v = 0;
    if (!ParseWhole(w, &v)) v = 0;
    return v < 0.01 ? 1 : v;
  }
  ClipperLib::EndType LineCap(xmlNode* n) {
    std::string c = Attr(n, "stroke-linecap");
    if (c.empty()) c = Style(n, "stroke-linecap");
    if (c == "butt") return ClipperLib::etOpenButt;
    if (c == "round") return ClipperLib::etOpenRound;
    return ClipperLib::etOpenSquare;
  }
  static std::string Style(xmlNode* n, const std::string& key) {
    const std::string style = Attr(n, "style");
    size_t i = 0;
    while (i <= style.size()) {
      size_t j = style.find(';', i);
      if (j == std::string::npos) j = style.size();
      const std::string item = style.substr(i, j - i);
      const size_t colon = item.find(':');
      if (colon != std::string::npos && item.find(':', colon + 1) == std::string::npos &&
          item.substr(0, colon) == key)
        return item.substr(colon + 1);
      i = j + 1;
    }
    return {};
  }

  // The stroke outline of an open polyline, as libsvg makes it (Clipper at 1e-4, mitred).
  static void Stroke(std::vector<SvgPath>* out, const SvgPath& line, double width,
                     ClipperLib::EndType cap) {
    ClipperLib::Path p;
    for (const Vec2& v : line)
      p.push_back(ClipperLib::IntPoint(static_cast<ClipperLib::cInt>(v.x() * kStrokeScale),
                                       static_cast<ClipperLib::cInt>(v.y() * kStrokeScale)));
    ClipperLib::ClipperOffset co;
    co.AddPath(p, ClipperLib::jtMiter, cap);
    ClipperLib::Paths result;
    co.Execute(result, width * kStrokeScale / 2);
    for (const auto& r : result) {
      SvgPath q;
      for (const auto& ip : r) q.push_back(Vec2(ip.X / kStrokeScale, ip.Y / kStrokeScale));
      out->push_back(std::move(q));
    }
  }

  void Ellipse(SvgPath* p, double cx, double cy, double rx, double ry, double norm) {
    const int n =
        spec_.maxDeviation > 0 ? std::max(3, DeviationSteps(std::max(rx, ry), 2 * M_PI, norm)) : 40;
    for (int i = 1; i <= n; ++i) {
      const double a = i * (2 * M_PI / n);
      p->push_back(Vec2(rx * std::sin(a) + cx, ry * std::cos(a) + cy));
    }
  }

  void ReadShape(xmlNode* n, const std::string& name, const Mat3& m) {
    const double norm = Norm(m);
    std::vector<SvgPath> paths;
    if (name == "rect") {
      const double x = Num(n, "x"), y = Num(n, "y"), w = Num(n, "width"), h = Num(n, "height");
      double rx = Num(n, "rx"), ry = Num(n, "ry");
      const bool hasRx = !(std::fabs(rx) < 1e-8), hasRy = !(std::fabs(ry) < 1e-8);
      if (hasRx || hasRy) {
        if (!hasRx)
          rx = ry;
        else if (!hasRy)
          ry = rx;
        rx = std::min(rx, w / 2);
        ry = std::min(ry, h / 2);
        SvgPath p{Vec2(x + rx, y)};
        p.push_back(Vec2(x + w - rx, y));
        Arc(&p, p.back(), rx, ry, Vec2(x + w, y + ry), 0, false, true, norm);
        p.push_back(Vec2(x + w, y + h - ry));
        Arc(&p, p.back(), rx, ry, Vec2(x + w - rx, y + h), 0, false, true, norm);
        p.push_back(Vec2(x + rx, y + h));
        Arc(&p, p.back(), rx, ry, Vec2(x, y + h - ry), 0, false, true, norm);
        p.push_back(Vec2(x, y + ry));
        Arc(&p, p.back(), rx, ry, Vec2(x + rx, y), 0, false, true, norm);
        paths.push_back(std::move(p));
      } else {
        paths.push_back({Vec2(x, y), Vec2(x + w, y), Vec2(x + w, y + h), Vec2(x, y + h)});
      }
    } else if (name == "circle") {
      const double r = Num(n, "r");
      SvgPath p;
      Ellipse(&p, Num(n, "cx"), Num(n, "cy"), r, r, norm);
      paths.push_back(std::move(p));
    } else if (name == "ellipse") {
      SvgPath p;
      Ellipse(&p, Num(n, "cx"), Num(n, "cy"), Num(n, "rx"), Num(n, "ry"), norm);
      paths.push_back(std::move(p));
    } else if (name == "line") {
      Stroke(&paths, {Vec2(Num(n, "x1"), Num(n, "y1")), Vec2(Num(n, "x2"), Num(n, "y2"))},
             StrokeWidth(n), LineCap(n));
    } else if (name == "polyline" || name == "polygon") {
      const std::string text = Attr(n, "points");
      NumberScanner sc(text);
      SvgPath p;
      double a, b;
      while (sc.Number(&a)) {
        if (!sc.Number(&b)) Fail(n, "odd number of coordinates in points=\"" + text + "\"");
        p.push_back(Vec2(a, b));
      }
      if (!sc.AtEnd()) Fail(n, "malformed points=\"" + text + "\"");
      if (name == "polyline")
        Stroke(&paths, p, StrokeWidth(n), LineCap(n));
      else
        paths.push_back(std::move(p));
    } else {
      ReadPathData(n, &paths, norm);
    }
    Shape s;
    for (SvgPath& p : paths) {
      for (Vec2& v : p) v = (m * Eigen::Vector3d(v.x(), v.y(), 1)).head<2>();
      if (!p.empty()) s.paths.push_back(std::move(p));
    }
    shapes.push_back(std::move(s));
  }

  // The SVG arc (F.6.5 of the SVG implementation notes) from `from` to `to`, as libsvg divides
  // it (its first point repeats `from`).
  void Arc(SvgPath* p, Vec2 from, double rx, double ry, Vec2 to, double angle, bool large,
           bool sweep, double norm) {
    if (rx == 0 || ry == 0 || from == to) {
      p->push_back(to);  // a degenerate arc is a line (SVG's rule)
      return;
    }
    const double c = std::cos(M_PI * angle / 180.0), s = std::sin(M_PI * angle / 180.0);
    const double dx = (from.x() - to.x()) / 2, dy = (from.y() - to.y()) / 2;
    const double x1 = c * dx + s * dy, y1 = -s * dx + c * dy;
    const double d = (x1 * x1) / (rx * rx) + (y1 * y1) / (ry * ry);
    if (d > 1) rx = std::fabs(std::sqrt(d) * rx), ry = std::fabs(std::sqrt(d) * ry);
    double t1 = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    const double t2 = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    if (t1 < 0) t1 = 0;
    double t3 = std::sqrt(t1 / t2);
    if (large == sweep) t3 = -t3;
    const double cx1 = t3 * rx * y1 / ry, cy1 = t3 * -ry * x1 / rx;
    const double cx = c * cx1 - s * cy1 + (from.x() + to.x()) / 2.0;
    const double cy = s * cx1 + c * cy1 + (from.y() + to.y()) / 2.0;
    auto vecAngle = [](double ux, double uy, double vx, double vy) {
      double a = std::atan2(vy, vx) - std::atan2(uy, ux);
      return a < 0 ? a + 2 * M_PI : a;
    };
    const double ux = (x1 - cx1) / rx, uy = (y1 - cy1) / ry;
    const double vx = (-x1 - cx1) / rx, vy = (-y1 - cy1) / ry;
    const double theta = vecAngle(1, 0, ux, uy);
    double delta = vecAngle(ux, uy, vx, vy);
    if (!sweep) delta -= 2 * M_PI;
    const int steps = spec_.maxDeviation > 0 ? DeviationSteps(std::max(rx, ry), delta, norm)
                                             : static_cast<int>(std::fabs(delta) * 10.0 / M_PI + 4);
    for (int a = 0; a <= steps; ++a) {
      const double phi = theta + delta * a / steps;
      p->push_back(Vec2(c * std::cos(phi) * rx - s * std::sin(phi) * ry + cx,
                        s * std::cos(phi) * rx + c * std::sin(phi) * ry + cy));
    }
  }

  int BezierSteps(const std::vector<Vec2>& ctrl, double norm) const {
    if (spec_.maxDeviation <= 0) return 20;
    // Chord error over a parameter step h is at most h^2 max|B''| / 8.
    const int deg = static_cast<int>(ctrl.size()) - 1;
    double m = 0;
    for (int i = 0; i + 2 <= deg; ++i)
      m = std::max(m, (ctrl[i] - 2 * ctrl[i + 1] + ctrl[i + 2]).norm());
    const double bound = deg * (deg - 1) * m * norm * pageScale_;
    return std::max(1, static_cast<int>(std::ceil(std::sqrt(bound / (8 * spec_.maxDeviation)))));
  }
  void Bezier(SvgPath* p, const std::vector<Vec2>& c, double norm) {
    const int n = BezierSteps(c, norm);
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n, u = 1 - t;
      if (c.size() == 3)
        p->push_back(u * u * c[0] + 2 * u * t * c[1] + t * t * c[2]);
      else
        p->push_back(u * u * u * c[0] + 3 * u * u * t * c[1] + 3 * u * t * t * c[2] +
                     t * t * t * c[3]);
    }
  }

  static bool IsOpen(const SvgPath& p) { return (p.front() - p.back()).norm() > 0.1; }

  void ReadPathData(xmlNode* n, std::vector<SvgPath>* out, double norm) {
    const std::string d = Attr(n, "d");
    const double width = StrokeWidth(n);
    const ClipperLib::EndType cap = LineCap(n);
    std::vector<SvgPath> list(1);
    bool closedAny = false;
    Vec2 cur(0, 0), lastCubic(0, 0), lastQuad(0, 0);
    bool prevCubic = false, prevQuad = false;
    NumberScanner sc(d);
    char cmd = 0;
    auto num = [&](double* v) {
      if (!sc.Number(v))
        Fail(n,
             "malformed path data near offset " + std::to_string(sc.pos()) + " of d=\"" + d + "\"");
    };
    auto flag = [&](bool* v) {
      if (!sc.Flag(v)) Fail(n, "malformed arc flag in d=\"" + d + "\"");
    };
    while (!sc.AtEnd()) {
      if (std::isalpha(static_cast<unsigned char>(sc.Peek()))) {
        cmd = sc.Take();
        if (std::string("MmLlHhVvCcSsQqTtAaZz").find(cmd) == std::string::npos)
          Fail(n, std::string("unknown path command '") + cmd + "' in d=\"" + d + "\"");
      } else if (cmd == 0) {
        Fail(n, "path data does not start with a command: d=\"" + d + "\"");
      }
      const bool rel = std::islower(static_cast<unsigned char>(cmd));
      const Vec2 base = rel ? cur : Vec2(0, 0);
      double a, b;
      bool endCubic = false, endQuad = false;
      switch (std::tolower(cmd)) {
        case 'm': {
          num(&a), num(&b);
          const Vec2 q = base + Vec2(a, b);
          if (!list.back().empty()) {
            if (IsOpen(list.back())) {
              SvgPath open = list.back();
              list.pop_back();
              Stroke(&list, open, width, cap);
            }
            list.emplace_back();
          }
          list.back().push_back(q);
          cur = q;
          cmd = rel ? 'l' : 'L';  // further pairs are lines
          break;
        }
        case 'l':
          num(&a), num(&b);
          cur = base + Vec2(a, b);
          list.back().push_back(cur);
          break;
        case 'h':
          num(&a);
          cur.x() = (rel ? cur.x() : 0) + a;
          list.back().push_back(cur);
          break;
        case 'v':
          num(&a);
          cur.y() = (rel ? cur.y() : 0) + a;
          list.back().push_back(cur);
          break;
        case 'c': {
          double v[6];
          for (double& x : v) num(&x);
          const Vec2 c1 = base + Vec2(v[0], v[1]), c2 = base + Vec2(v[2], v[3]);
          const Vec2 e = base + Vec2(v[4], v[5]);
          Bezier(&list.back(), {cur, c1, c2, e}, norm);
          lastCubic = c2, cur = e, endCubic = true;
          break;
        }
        case 's': {
          double v[4];
          for (double& x : v) num(&x);
          const Vec2 c1 = prevCubic ? Vec2(2 * cur - lastCubic) : cur;
          const Vec2 c2 = base + Vec2(v[0], v[1]), e = base + Vec2(v[2], v[3]);
          Bezier(&list.back(), {cur, c1, c2, e}, norm);
          lastCubic = c2, cur = e, endCubic = true;
          break;
        }
        case 'q': {
          double v[4];
          for (double& x : v) num(&x);
          const Vec2 c1 = base + Vec2(v[0], v[1]), e = base + Vec2(v[2], v[3]);
          Bezier(&list.back(), {cur, c1, e}, norm);
          lastQuad = c1, cur = e, endQuad = true;
          break;
        }
        case 't': {
          num(&a), num(&b);
          const Vec2 c1 = prevQuad ? Vec2(2 * cur - lastQuad) : cur;
          const Vec2 e = base + Vec2(a, b);
          Bezier(&list.back(), {cur, c1, e}, norm);
          lastQuad = c1, cur = e, endQuad = true;
          break;
        }
        case 'a': {
          double rx, ry, ang;
          bool large, sweep;
          num(&rx), num(&ry), num(&ang), flag(&large), flag(&sweep), num(&a), num(&b);
          const Vec2 e = base + Vec2(a, b);
          Arc(&list.back(), cur, std::fabs(rx), std::fabs(ry), e, ang, large, sweep, norm);
          cur = e;
          break;
        }
        case 'z':
          if (!list.back().empty()) {
            const Vec2 first = list.back().front();
            list.back().push_back(first);
            cur = first;
          }
          list.emplace_back();
          closedAny = true;
          break;
      }
      prevCubic = endCubic;
      prevQuad = endQuad;
    }
    while (!list.empty() && list.back().empty()) list.pop_back();
    // As libsvg: the last subpath is stroked only when no 'z' occurred anywhere in the path.
    if (!closedAny && !list.empty() && IsOpen(list.back())) {
      SvgPath open = list.back();
      list.pop_back();
      Stroke(&list, open, width, cap);
    }
    for (SvgPath& p : list)
      if (!p.empty()) out->push_back(std::move(p));
  }

  const Import2DSpec& spec_;
  std::vector<std::pair<SourceLoc, std::string>>* warnings_;
  std::set<std::string> warned_;
  double pageScale_ = 1;
};

struct XmlDocDeleter {
  void operator()(xmlDoc* d) const { xmlFreeDoc(d); }
};

ClipperLib::IntPoint ToClipper(const Vec2& v) {
  // OpenSCAD converts by truncation toward zero.
  return ClipperLib::IntPoint(static_cast<ClipperLib::cInt>(v.x() * kClipperScale),
                              static_cast<ClipperLib::cInt>(v.y() * kClipperScale));
}

}  // namespace

Import2DResult ImportSvg(const Import2DSpec& spec) {
  CheckImportFile(spec, "SVG");
  if (!(spec.dpi > 0) || !std::isfinite(spec.dpi))
    throw InputError(spec.path, 0, 0, "dpi must be a positive number");

  xmlResetLastError();
  std::unique_ptr<xmlDoc, XmlDocDeleter> doc(xmlReadFile(
      spec.path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING));
  if (!doc) {
    const xmlError* e = xmlGetLastError();
    std::string msg = e && e->message ? Trim(e->message) : "cannot parse";
    throw InputError(spec.path, e ? e->line : 0, e ? e->int2 : 0, "malformed SVG: " + msg);
  }
  xmlNode* root = xmlDocGetRootElement(doc.get());
  if (!root || std::string(reinterpret_cast<const char*>(root->name)) != "svg")
    throw InputError(spec.path, root ? static_cast<int>(xmlGetLineNo(root)) : 0, 0,
                     "not an SVG file: the root element is not <svg>");

  Import2DResult result;
  SvgReader reader(spec, &result.warnings);
  reader.ReadRoot(root);

  // OpenSCAD's page map: x' = sx (x - vx) - cx, y' = sy (-vy - y) + cy, with the centre taken
  // from the scaled bounds when centring.
  Bounds2 bounds;
  for (const auto& s : reader.shapes)
    for (const auto& p : s.paths)
      for (const Vec2& v : p)
        bounds.Extend(Vec2(reader.scale.x() * v.x(), reader.scale.y() * v.y()));
  const double cx = spec.center ? bounds.Center().x() : -reader.align.x();
  const double cy = spec.center ? bounds.Center().y() : reader.heightMm - reader.align.y();

  // Each shape sanitized even-odd, then all united (nonzero), at OpenSCAD's Clipper scale.
  ClipperLib::Clipper all;
  bool first = true;
  for (const auto& s : reader.shapes) {
    ClipperLib::Paths in;
    for (const auto& p : s.paths) {
      ClipperLib::Path q;
      for (const Vec2& v : p) {
        const double x = reader.scale.x() * (-reader.viewboxOrigin.x() + v.x()) - cx;
        const double y = reader.scale.y() * (-reader.viewboxOrigin.y() - v.y()) + cy;
        q.push_back(ToClipper(Vec2(x, y)));
      }
      if (!ClipperLib::Orientation(q)) std::reverse(q.begin(), q.end());
      in.push_back(std::move(q));
    }
    ClipperLib::Clipper c;
    c.AddPaths(in, ClipperLib::ptSubject, true);
    ClipperLib::PolyTree tree;
    c.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftEvenOdd);
    ClipperLib::Paths clean;
    ClipperLib::PolyTreeToPaths(tree, clean);
    all.AddPaths(clean, first ? ClipperLib::ptSubject : ClipperLib::ptClip, true);
    first = false;
  }
  ClipperLib::PolyTree united;
  all.Execute(ClipperLib::ctUnion, united, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  // OpenSCAD 2021 keeps Clipper's vertices as they are (no CleanPolygon pass).
  for (ClipperLib::PolyNode* node = united.GetFirst(); node; node = node->GetNext()) {
    if (node->Contour.size() < 3) continue;
    std::vector<Vec2> path;
    for (const auto& ip : node->Contour)
      path.push_back(Vec2(ip.X / kClipperScale, ip.Y / kClipperScale));
    result.paths.push_back(std::move(path));
  }
  // Already united: outlines counter-clockwise, holes clockwise, none crossing.
  result.fill = FillRule::kNonZero;
  return result;
}

}  // namespace csgrt
