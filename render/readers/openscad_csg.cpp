#include "render/readers/openscad_csg.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "csg/base/input_error.h"
#include "primitives/box.h"
#include "primitives/cone.h"
#include "primitives/mesh.h"
#include "primitives/sphere.h"
#include "render/readers/lexer.h"
#include "render/readers/numbers.h"
#include "render/readers/openscad_camera.h"
#include "render/readers/openscad_facets.h"
#include "render/readers/scene_builder.h"
#include "render/readers/scene_load.h"
#include "render/readers/triangulate.h"

namespace csgrt {

OpenScadFacets ParseOpenScadFacets(const std::string& name) {
  if (name == "exact" || name.empty()) return OpenScadFacets::kExact;
  if (name == "openscad") return OpenScadFacets::kOpenScad;
  throw std::invalid_argument("--facets must be exact or openscad, not \"" + name + "\"");
}

namespace {

// ---- Lexer -------------------------------------------------------------------------------------

enum class Tok { kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  std::string text;  // identifier, string contents, or the punctuation character
  double number = 0;
  int line = 1, col = 1;
};

// The readers' lexer (render/readers/lexer.h) set up for the OpenSCAD language's tokens.
class Lexer {
 public:
  Lexer(const std::string& text, const std::string& path)
      : lex_(text, path,
             LexerOptions{.punctuation = "()[]{},;=%#!*-+", .cComments = true, .cTokens = true}) {}

  Token Next() {
    csgrt::Token t = lex_.Next();
    Token tok;
    tok.line = t.line;
    tok.col = t.column;
    switch (t.kind) {
      case TokenKind::kEnd:
        return tok;
      case TokenKind::kIdent:
      case TokenKind::kWord:
        tok.kind = Tok::kIdent;
        break;
      case TokenKind::kNumber:
        tok.kind = Tok::kNumber;
        tok.number = lex_.Number(t, "this value");
        break;
      case TokenKind::kString:
        tok.kind = Tok::kString;
        tok.text = csgrt::Lexer::StringValue(t);
        return tok;
      case TokenKind::kPunct:
        tok.kind = Tok::kPunct;
        break;
    }
    tok.text = std::string(t.text);
    return tok;
  }

 private:
  csgrt::Lexer lex_;
};

// ---- Syntax tree -------------------------------------------------------------------------------

struct Value {
  enum class Kind { kUndef, kNumber, kBool, kString, kVector };
  Kind kind = Kind::kUndef;
  double number = 0;
  bool boolean = false;
  std::string text;
  std::vector<Value> items;
  int line = 0, col = 0;
};

struct Argument {
  std::string name;  // empty: positional
  Value value;
  int line = 0, col = 0;
};

enum Modifier : unsigned { kBackground = 1, kHighlight = 2, kRoot = 4, kDisable = 8 };

struct Statement {
  std::string name;  // empty: a bare { ... } block (an implicit group)
  unsigned modifiers = 0;
  std::vector<Argument> args;
  std::vector<Statement> children;
  int line = 0, col = 0;
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& path, SceneBuilder& builder)
      : lex_(text, path), path_(path), builder_(builder) {
    tok_ = lex_.Next();
  }

  std::vector<Statement> File() {
    std::vector<Statement> out;
    while (tok_.kind != Tok::kEnd) {
      if (IsPunct(";")) {
        Advance();
        continue;
      }
      out.push_back(ParseStatement(1));
    }
    return out;
  }

 private:
  bool IsPunct(const char* p) const { return tok_.kind == Tok::kPunct && tok_.text == p; }
  void Advance() { tok_ = lex_.Next(); }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_, tok_.line, tok_.col, what + ", found " + Describe(tok_));
  }
  static std::string Describe(const Token& t) {
    switch (t.kind) {
      case Tok::kEnd:
        return "the end of the file";
      case Tok::kIdent:
        return "'" + t.text + "'";
      case Tok::kNumber:
        return "the number " + t.text;
      case Tok::kString:
        return "a string";
      case Tok::kPunct:
        return "'" + t.text + "'";
    }
    return "?";
  }
  void Expect(const char* p, const char* context) {
    if (!IsPunct(p)) Fail(std::string("expected '") + p + "' " + context);
    Advance();
  }
  void CheckDepth(size_t depth) const { builder_.CheckDepth(depth, tok_.line, tok_.col); }

  Statement ParseStatement(size_t depth) {
    CheckDepth(depth);
    Statement s;
    s.line = tok_.line;
    s.col = tok_.col;
    for (;;) {
      if (IsPunct("%"))
        s.modifiers |= kBackground;
      else if (IsPunct("#"))
        s.modifiers |= kHighlight;
      else if (IsPunct("!"))
        s.modifiers |= kRoot;
      else if (IsPunct("*"))
        s.modifiers |= kDisable;
      else
        break;
      Advance();
    }
    if (IsPunct("{")) {
      ParseBody(s, depth);
      return s;
    }
    if (tok_.kind != Tok::kIdent) Fail("expected a node such as cube(...) or union() { ... }");
    s.name = tok_.text;
    s.line = tok_.line;
    s.col = tok_.col;
    Advance();
    if (IsPunct("=")) {
      throw InputError(path_, s.line, s.col,
                       "assignments (\"" + s.name +
                           " = ...\") are OpenSCAD language, not the .csg node tree; convert the "
                           "model with openscad (or give the .scad file)");
    }
    Expect("(", ("after '" + s.name + "'").c_str());
    if (!IsPunct(")")) {
      for (;;) {
        s.args.push_back(ParseArgument(depth));
        if (IsPunct(",")) {
          Advance();
          if (IsPunct(")")) break;  // trailing comma
          continue;
        }
        break;
      }
    }
    Expect(")", ("to close the arguments of '" + s.name + "'").c_str());
    if (IsPunct(";")) {
      Advance();
    } else if (IsPunct("{")) {
      ParseBody(s, depth);
    } else if (tok_.kind == Tok::kIdent || IsPunct("%") || IsPunct("#") || IsPunct("!") ||
               IsPunct("*")) {
      // OpenSCAD syntax: a single child without braces, as in translate(...) cube(...);
      s.children.push_back(ParseStatement(depth + 1));
    } else {
      Fail("expected ';' or '{' after " + s.name + "(...)");
    }
    return s;
  }

  void ParseBody(Statement& s, size_t depth) {
    const int line = tok_.line, col = tok_.col;
    Advance();  // '{'
    while (!IsPunct("}")) {
      if (tok_.kind == Tok::kEnd)
        throw InputError(path_, line, col, "this '{' is never closed by '}'");
      if (IsPunct(";")) {
        Advance();
        continue;
      }
      s.children.push_back(ParseStatement(depth + 1));
    }
    Advance();
  }

  Argument ParseArgument(size_t depth) {
    Argument a;
    a.line = tok_.line;
    a.col = tok_.col;
    if (tok_.kind == Tok::kIdent) {
      // Either "name = value" or a value that is an identifier (true, false, undef, inf, nan).
      Token ident = tok_;
      Advance();
      if (IsPunct("=")) {
        Advance();
        a.name = ident.text;
        a.value = ParseValue(depth + 1);
        return a;
      }
      a.value = IdentValue(ident);
      return a;
    }
    a.value = ParseValue(depth + 1);
    return a;
  }

  Value IdentValue(const Token& t) const {
    Value v;
    v.line = t.line;
    v.col = t.col;
    if (t.text == "true" || t.text == "false") {
      v.kind = Value::Kind::kBool;
      v.boolean = t.text == "true";
    } else if (t.text == "undef") {
      v.kind = Value::Kind::kUndef;
    } else if (t.text == "inf" || t.text == "nan") {
      v.kind = Value::Kind::kNumber;
      v.number = t.text == "inf" ? kInf : std::nan("");
    } else {
      throw InputError(path_, t.line, t.col,
                       "expected a value (number, true, false, undef, string or [...]), found '" +
                           t.text + "' (.csg files hold literal values only)");
    }
    return v;
  }

  Value ParseValue(size_t depth) {
    CheckDepth(depth);
    Value v;
    v.line = tok_.line;
    v.col = tok_.col;
    if (IsPunct("-") || IsPunct("+")) {
      const bool neg = IsPunct("-");
      Advance();
      v = ParseValue(depth + 1);
      if (v.kind != Value::Kind::kNumber)
        throw InputError(path_, v.line, v.col, "a sign must be followed by a number");
      if (neg) v.number = -v.number;
      return v;
    }
    switch (tok_.kind) {
      case Tok::kNumber:
        v.kind = Value::Kind::kNumber;
        v.number = tok_.number;
        Advance();
        return v;
      case Tok::kString:
        v.kind = Value::Kind::kString;
        v.text = tok_.text;
        Advance();
        return v;
      case Tok::kIdent: {
        Token t = tok_;
        Advance();
        return IdentValue(t);
      }
      default:
        break;
    }
    if (!IsPunct("[")) Fail("expected a value (number, true, false, undef, string or [...])");
    Advance();
    v.kind = Value::Kind::kVector;
    if (!IsPunct("]")) {
      for (;;) {
        v.items.push_back(ParseValue(depth + 1));
        if (IsPunct(",")) {
          Advance();
          if (IsPunct("]")) break;
          continue;
        }
        break;
      }
    }
    Expect("]", "to close the vector");
    return v;
  }

  Lexer lex_;
  const std::string& path_;
  SceneBuilder& builder_;
  Token tok_;
};

// ---- Arguments ---------------------------------------------------------------------------------

// A node's arguments matched to its parameter list: positional ones in order, then named ones.
// Other $-variables are the language's ($t, $vpr, ...): the dump has already applied them, so
// they cannot change the model; $fe (an experimental discretiser) on a curved node would, and
// is warned about.
class Args {
 public:
  Args(const Statement& s, std::vector<std::string> params, const std::string& path,
       SceneBuilder* warnings = nullptr)
      : s_(s), path_(path) {
    size_t positional = 0;
    for (const Argument& a : s.args) {
      std::string name = a.name;
      if (name.empty()) {
        if (positional >= params.size() || params[positional][0] == '$')
          throw InputError(path, a.line, a.col,
                           s.name + "() takes at most " + std::to_string(Positional(params)) +
                               " unnamed argument(s) (" + List(params) + ")");
        name = params[positional++];
      } else if (!Contains(params, name)) {
        if (name[0] == '$') {
          if (name == "$fe" && warnings && Contains(params, "$fn"))
            warnings->NotRendered(SourceLoc{path, a.line, a.col}, "$fe",
                                  "csgrt divides curves by $fn, $fa and $fs only");
          continue;
        }
        throw InputError(
            path, a.line, a.col,
            s.name + "() has no parameter '" + name + "' (expected " + List(params) + ")");
      }
      values_[name] = &a.value;
    }
  }

  const Value* Get(const std::string& name) const {
    auto it = values_.find(name);
    return it == values_.end() || it->second->kind == Value::Kind::kUndef ? nullptr : it->second;
  }
  bool Has(const std::string& name) const { return Get(name) != nullptr; }

  double Number(const std::string& name, double fallback) const {
    const Value* v = Get(name);
    if (!v) return fallback;
    if (v->kind != Value::Kind::kNumber) Fail(*v, "expected a number for " + name);
    return v->number;
  }
  bool Bool(const std::string& name, bool fallback) const {
    const Value* v = Get(name);
    if (!v) return fallback;
    if (v->kind == Value::Kind::kBool) return v->boolean;
    if (v->kind == Value::Kind::kNumber) return v->number != 0;
    Fail(*v, "expected true or false for " + name);
  }
  // A vector of numbers of length in [minLen, maxLen].
  std::vector<double> Numbers(const Value& v, const std::string& what, size_t minLen,
                              size_t maxLen) const {
    if (v.kind != Value::Kind::kVector) Fail(v, "expected a vector of numbers for " + what);
    if (v.items.size() < minLen || v.items.size() > maxLen)
      Fail(v, "expected " +
                  (minLen == maxLen ? std::to_string(minLen)
                                    : std::to_string(minLen) + " to " + std::to_string(maxLen)) +
                  " numbers for " + what + ", got " + std::to_string(v.items.size()));
    std::vector<double> out;
    for (const Value& x : v.items) {
      if (x.kind != Value::Kind::kNumber) Fail(x, "expected a number in " + what);
      out.push_back(x.number);
    }
    return out;
  }
  OpenScadResolution Resolution() const {
    OpenScadResolution r;
    r.fn = Number("$fn", r.fn);
    r.fa = Number("$fa", r.fa);
    r.fs = Number("$fs", r.fs);
    // OpenSCAD clamps tiny $fa and $fs to 0.01.
    if (r.fa < 0.01) r.fa = 0.01;
    if (r.fs < 0.01) r.fs = 0.01;
    return r;
  }
  [[noreturn]] void Fail(const Value& v, const std::string& what) const {
    throw InputError(path_, v.line, v.col, s_.name + "(): " + what);
  }

 private:
  static bool Contains(const std::vector<std::string>& v, const std::string& s) {
    for (const std::string& x : v)
      if (x == s) return true;
    return false;
  }
  static size_t Positional(const std::vector<std::string>& v) {
    size_t n = 0;
    while (n < v.size() && v[n][0] != '$') ++n;
    return n;
  }
  static std::string List(const std::vector<std::string>& v) {
    if (v.empty()) return "no parameters";
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

  const Statement& s_;
  const std::string& path_;
  std::map<std::string, const Value*> values_;
};

// ---- Colours -----------------------------------------------------------------------------------

// A few of the SVG colour names OpenSCAD accepts in color("name"); dumps never contain names
// (OpenSCAD writes color([r, g, b, a])), only hand-written files do.
bool NamedColor(const std::string& written, Vec3* rgb) {
  const std::string name = Lower(written);
  static const std::map<std::string, uint32_t> kNames = {
      {"black", 0x000000},     {"white", 0xffffff},     {"red", 0xff0000},
      {"lime", 0x00ff00},      {"green", 0x008000},     {"blue", 0x0000ff},
      {"yellow", 0xffff00},    {"cyan", 0x00ffff},      {"aqua", 0x00ffff},
      {"magenta", 0xff00ff},   {"fuchsia", 0xff00ff},   {"gray", 0x808080},
      {"grey", 0x808080},      {"silver", 0xc0c0c0},    {"maroon", 0x800000},
      {"olive", 0x808000},     {"navy", 0x000080},      {"purple", 0x800080},
      {"teal", 0x008080},      {"orange", 0xffa500},    {"gold", 0xffd700},
      {"pink", 0xffc0cb},      {"brown", 0xa52a2a},     {"violet", 0xee82ee},
      {"indigo", 0x4b0082},    {"lightgray", 0xd3d3d3}, {"lightgrey", 0xd3d3d3},
      {"darkgray", 0xa9a9a9},  {"darkgrey", 0xa9a9a9},  {"steelblue", 0x4682b4},
      {"skyblue", 0x87ceeb},   {"tomato", 0xff6347},    {"coral", 0xff7f50},
      {"salmon", 0xfa8072},    {"tan", 0xd2b48c},       {"beige", 0xf5f5dc},
      {"ivory", 0xfffff0},     {"khaki", 0xf0e68c},     {"crimson", 0xdc143c},
      {"turquoise", 0x40e0d0}, {"chocolate", 0xd2691e}, {"orchid", 0xda70d6},
  };
  auto it = kNames.find(name);
  if (it != kNames.end()) {
    *rgb = Vec3((it->second >> 16) & 0xff, (it->second >> 8) & 0xff, it->second & 0xff) / 255.0;
    return true;
  }
  // "#rgb", "#rrggbb" (and with alpha: "#rgba", "#rrggbbaa").
  if (name.size() < 2 || name[0] != '#') return false;
  const std::string hex = name.substr(1);
  for (char c : hex)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  auto nib = [&](size_t i) { return std::stoi(hex.substr(i, 1), nullptr, 16); };
  auto byte = [&](size_t i) { return std::stoi(hex.substr(i, 2), nullptr, 16); };
  if (hex.size() == 3 || hex.size() == 4) {
    *rgb = Vec3(nib(0), nib(1), nib(2)) * (17.0 / 255.0);
    return true;
  }
  if (hex.size() == 6 || hex.size() == 8) {
    *rgb = Vec3(byte(0), byte(2), byte(4)) / 255.0;
    return true;
  }
  return false;
}

// 6 significant digits, as OpenSCAD prints them (not the toolkit's shortest round trip: the
// names must match the ones OpenSCAD writes).
std::string OpenScadNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// ---- Tree building -----------------------------------------------------------------------------

// OpenSCAD's rotate([x, y, z]) = Rz * Ry * Rx, with its exact sin/cos of multiples of 90 degrees.
Mat3 RotX(double a) {
  const double c = OpenScadCosDegrees(a), s = OpenScadSinDegrees(a);
  Mat3 m;
  m << 1, 0, 0, 0, c, -s, 0, s, c;
  return m;
}
Mat3 RotY(double a) {
  const double c = OpenScadCosDegrees(a), s = OpenScadSinDegrees(a);
  Mat3 m;
  m << c, 0, s, 0, 1, 0, -s, 0, c;
  return m;
}
Mat3 RotZ(double a) {
  const double c = OpenScadCosDegrees(a), s = OpenScadSinDegrees(a);
  Mat3 m;
  m << c, -s, 0, s, c, 0, 0, 0, 1;
  return m;
}

// A child as its parent sees it: absent (dropped by % or *) or present, possibly empty geometry
// (node == nullptr), which matters to difference and intersection.
struct Built {
  bool present = false;
  NodePtr node;
};

class Builder {
 public:
  Builder(const std::string& path, OpenScadFacets facets, SceneBuilder& builder)
      : path_(path), facets_(facets), builder_(builder) {}

  NodePtr BuildRoot(const std::vector<Statement>& top) {
    // The root modifier: the first '!' subtree (outside disabled ones), without its ancestors,
    // is the whole model (OpenSCAD warns about and ignores any later one).
    if (const Statement* root = FindRoot(top)) {
      Statement copy = CopyShallow(*root);
      copy.modifiers &= ~kRoot;
      return Build(copy).node;
    }
    std::vector<NodePtr> kids;
    for (const Statement& s : top) {
      Built b = Build(s);
      if (b.node) kids.push_back(std::move(b.node));
    }
    return Combine(NodeKind::kUnion, std::move(kids), top.empty() ? 1 : top.front().line,
                   top.empty() ? 1 : top.front().col);
  }

 private:
  // The tree is walked by pointer; this makes a modifiable copy of the root statement only.
  static Statement CopyShallow(const Statement& s) { return s; }

  static const Statement* FindRoot(const std::vector<Statement>& list) {
    for (const Statement& s : list) {
      if (s.modifiers & kDisable) continue;
      if (s.modifiers & kRoot) return &s;
      if (const Statement* r = FindRoot(s.children)) return r;
    }
    return nullptr;
  }

  SourceLoc Origin(int line, int col) const { return SourceLoc{path_, line, col}; }
  [[noreturn]] void Fail(const Statement& s, const std::string& what) const {
    throw InputError(path_, s.line, s.col, what);
  }

  void Count(const Statement& s) { builder_.CountNode(s.line, s.col); }

  // A leaf built at the statement; its constructor's errors are located there.
  template <class P, class... A>
  NodePtr Leaf(const Statement& s, const A&... args) {
    return builder_.Primitive(Origin(s.line, s.col), [&] { return std::make_shared<P>(args...); });
  }

  // An operator over the non-empty children; one child is returned as is.
  NodePtr Combine(NodeKind kind, std::vector<NodePtr> kids, int line, int col) {
    if (kids.empty()) return nullptr;
    if (kids.size() == 1) return std::move(kids.front());
    return builder_.Operator(kind, std::move(kids), Origin(line, col));
  }

  std::vector<Built> BuildChildren(const Statement& s) {
    std::vector<Built> out;
    for (const Statement& c : s.children) {
      Built b = Build(c);
      if (b.present) out.push_back(std::move(b));
    }
    return out;
  }

  NodePtr UnionOfChildren(const Statement& s) {
    std::vector<NodePtr> kids;
    for (Built& b : BuildChildren(s))
      if (b.node) kids.push_back(std::move(b.node));
    return Combine(NodeKind::kUnion, std::move(kids), s.line, s.col);
  }

  NodePtr WithTransform(NodePtr n, const Mat4& m, const Statement& s) {
    if (!n) return nullptr;
    // A singular map flattens its children to zero volume: nothing of the solid remains.
    if (m.allFinite() && m.row(3) == Eigen::RowVector4d(0, 0, 0, 1) &&
        m.topLeftCorner<3, 3>().determinant() == 0)
      return nullptr;
    return builder_.Transformed(std::move(n), m, Origin(s.line, s.col));
  }

  Built Build(const Statement& s) {
    Built result;
    // '%' (background) is drawn only by OpenSCAD's preview, transparent; '*' disables.
    if (s.modifiers & kBackground)
      builder_.NotRendered(Origin(s.line, s.col), "'%' (background)",
                           "the subtree is not part of the model, so it is not drawn");
    if (s.modifiers & (kDisable | kBackground)) return result;  // not part of the model
    if (s.modifiers & kHighlight)
      builder_.NotRendered(Origin(s.line, s.col), "'#' (highlight)",
                           "the subtree is drawn in its own colour, not highlighted");
    Count(s);
    result.present = true;
    const std::string& name = s.name;
    if (name.empty() || name == "group" || name == "union" || name == "render") {
      Args(s, name == "render" ? std::vector<std::string>{"convexity"} : std::vector<std::string>{},
           path_);
      result.node = UnionOfChildren(s);
    } else if (name == "difference") {
      Args(s, {}, path_);
      std::vector<Built> kids = BuildChildren(s);
      if (kids.empty() || !kids.front().node) return result;  // nothing to subtract from
      std::vector<NodePtr> ops;
      for (Built& b : kids)
        if (b.node) ops.push_back(std::move(b.node));
      result.node = Combine(NodeKind::kDifference, std::move(ops), s.line, s.col);
    } else if (name == "intersection") {
      Args(s, {}, path_);
      std::vector<Built> kids = BuildChildren(s);
      std::vector<NodePtr> ops;
      for (Built& b : kids) {
        if (!b.node) return result;  // intersecting with nothing gives nothing
        ops.push_back(std::move(b.node));
      }
      result.node = Combine(NodeKind::kIntersection, std::move(ops), s.line, s.col);
    } else if (name == "multmatrix") {
      Args a(s, {"m"}, path_);
      Mat4 m = Mat4::Identity();
      if (const Value* v = a.Get("m")) {
        if (v->kind != Value::Kind::kVector || v->items.size() > 4)
          a.Fail(*v, "expected a matrix of up to 4 rows");
        for (size_t r = 0; r < v->items.size(); ++r) {
          const std::vector<double> row = a.Numbers(v->items[r], "a matrix row", 0, 4);
          for (size_t c = 0; c < row.size(); ++c) m(r, c) = row[c];
        }
      }
      result.node = WithTransform(UnionOfChildren(s), m, s);
    } else if (name == "translate" || name == "scale" || name == "mirror" || name == "rotate") {
      result.node = BuildTransformShorthand(s);
    } else if (name == "color") {
      result.node = BuildColor(s);
    } else if (name == "cube") {
      result.node = BuildCube(s);
    } else if (name == "sphere") {
      result.node = BuildSphere(s);
    } else if (name == "cylinder") {
      result.node = BuildCylinder(s);
    } else if (name == "polyhedron") {
      result.node = BuildPolyhedron(s);
    } else {
      static const char* kUnsupported[] = {
          "hull",       "minkowski", "linear_extrude", "rotate_extrude", "resize",  "offset",
          "projection", "import",    "surface",        "text",           "square",  "circle",
          "polygon",    "roof",      "fill",           "child",          "children"};
      for (const char* u : kUnsupported)
        if (name == u)
          Fail(s, "unsupported OpenSCAD node '" + name + "' on line " + std::to_string(s.line) +
                      " (csgrt reads cube, sphere, cylinder, polyhedron, multmatrix, union, "
                      "difference, intersection, group, color, render)");
      Fail(s, "unknown OpenSCAD node '" + name + "' on line " + std::to_string(s.line));
    }
    return result;
  }

  NodePtr BuildTransformShorthand(const Statement& s) {
    Mat4 m = Mat4::Identity();
    if (s.name == "translate") {
      Args a(s, {"v"}, path_);
      if (const Value* v = a.Get("v")) {
        const std::vector<double> t = a.Numbers(*v, "v", 1, 3);
        for (size_t i = 0; i < t.size(); ++i) m(i, 3) = t[i];
      }
    } else if (s.name == "scale") {
      Args a(s, {"v"}, path_);
      if (const Value* v = a.Get("v")) {
        if (v->kind == Value::Kind::kNumber) {
          m.topLeftCorner<3, 3>() *= v->number;
        } else {
          const std::vector<double> k = a.Numbers(*v, "v", 1, 3);
          for (size_t i = 0; i < k.size(); ++i) m(i, i) = k[i];
        }
      }
    } else if (s.name == "mirror") {
      Args a(s, {"v"}, path_);
      if (const Value* v = a.Get("v")) {
        std::vector<double> k = a.Numbers(*v, "v", 1, 3);
        k.resize(3, 0.0);
        const Vec3 n(k[0], k[1], k[2]);
        if (n.squaredNorm() > 0)
          m.topLeftCorner<3, 3>() = Mat3::Identity() - 2 * n * n.transpose() / n.squaredNorm();
      }
    } else {  // rotate(a = [x, y, z]) or rotate(a = degrees, v = axis)
      Args a(s, {"a", "v"}, path_);
      const Value* angle = a.Get("a");
      if (angle && angle->kind == Value::Kind::kVector) {
        std::vector<double> r = a.Numbers(*angle, "a", 1, 3);
        r.resize(3, 0.0);
        m.topLeftCorner<3, 3>() = RotZ(r[2]) * RotY(r[1]) * RotX(r[0]);
      } else if (angle) {
        const double deg = a.Number("a", 0);
        Vec3 axis(0, 0, 1);
        if (const Value* v = a.Get("v")) {
          std::vector<double> k = a.Numbers(*v, "v", 3, 3);
          axis = Vec3(k[0], k[1], k[2]);
        }
        if (axis.squaredNorm() > 0 && axis.allFinite()) {
          axis.normalize();
          const double c = OpenScadCosDegrees(deg), sn = OpenScadSinDegrees(deg);
          Mat3 k;
          k << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
          m.topLeftCorner<3, 3>() =
              c * Mat3::Identity() + sn * k + (1 - c) * axis * axis.transpose();
        }
      }
    }
    return WithTransform(UnionOfChildren(s), m, s);
  }

  NodePtr BuildColor(const Statement& s) {
    Args a(s, {"c", "alpha"}, path_);
    NodePtr body = UnionOfChildren(s);
    const Value* c = a.Get("c");
    if (!body || !c) return body;
    Vec3 rgb;
    double alpha = 1;
    if (c->kind == Value::Kind::kString) {
      if (!NamedColor(c->text, &rgb))
        a.Fail(*c, "unknown colour name \"" + c->text +
                       "\" (csgrt knows the basic SVG names and #rrggbb)");
    } else {
      const std::vector<double> v = a.Numbers(*c, "c", 3, 4);
      rgb = Vec3(v[0], v[1], v[2]);
      if (v.size() == 4) alpha = v[3];
    }
    alpha = a.Number("alpha", alpha);
    // Named by its rgba, as OpenSCAD writes it; the alpha is kept in the name only (the
    // renderer draws opaque surfaces).
    if (alpha != 1)
      builder_.NotRendered(Origin(c->line, c->col), "colour alpha", "surfaces are drawn opaque");
    const std::string matName = "rgba(" + OpenScadNumber(rgb.x()) + ", " + OpenScadNumber(rgb.y()) +
                                ", " + OpenScadNumber(rgb.z()) + ", " + OpenScadNumber(alpha) + ")";
    if (body->material == kNoMaterial) body->material = MaterialIndex(matName, rgb);
    return body;
  }

  int MaterialIndex(const std::string& name, const Vec3& rgb) {
    Material m;
    m.name = name;
    m.diffuse = rgb.cwiseMax(0.0).cwiseMin(1.0);
    return builder_.InternMaterial(m);
  }

  NodePtr BuildCube(const Statement& s) {
    Args a(s, {"size", "center"}, path_);
    Vec3 size(1, 1, 1);
    if (const Value* v = a.Get("size")) {
      if (v->kind == Value::Kind::kNumber) {
        size = Vec3::Constant(v->number);
      } else {
        const std::vector<double> k = a.Numbers(*v, "size", 3, 3);
        size = Vec3(k[0], k[1], k[2]);
      }
    }
    const bool center = a.Bool("center", false);
    // OpenSCAD makes nothing of a zero, negative or infinite size.
    if (!size.allFinite() || !(size.minCoeff() > 0)) return nullptr;
    const Vec3 lo = center ? Vec3(-size / 2) : Vec3::Zero();
    const Vec3 hi = lo + size;
    return Leaf<Box>(s, lo, hi);
  }

  NodePtr BuildSphere(const Statement& s) {
    Args a(s, {"r", "d", "$fn", "$fa", "$fs"}, path_, &builder_);
    double r = a.Number("r", 1);
    if (a.Has("d")) r = a.Number("d", 2) / 2;
    if (!(r > 0) || std::isinf(r)) return nullptr;
    if (facets_ == OpenScadFacets::kOpenScad) {
      const int64_t n = OpenScadFragments(r, a.Resolution());
      CheckFacetCount(s, n * ((n + 1) / 2));
      return MeshLeaf(OpenScadSphereMesh(r, a.Resolution()), s);
    }
    return Leaf<Sphere>(s, Vec3::Zero(), r);
  }

  NodePtr BuildCylinder(const Statement& s) {
    Args a(s, {"h", "r1", "r2", "center", "r", "d", "d1", "d2", "$fn", "$fa", "$fs"}, path_,
           &builder_);
    const double h = a.Number("h", 1);
    double r1 = 1, r2 = 1;
    if (a.Has("r")) r1 = r2 = a.Number("r", 1);
    if (a.Has("d")) r1 = r2 = a.Number("d", 2) / 2;
    if (a.Has("r1")) r1 = a.Number("r1", 1);
    if (a.Has("r2")) r2 = a.Number("r2", 1);
    if (a.Has("d1")) r1 = a.Number("d1", 2) / 2;
    if (a.Has("d2")) r2 = a.Number("d2", 2) / 2;
    const bool center = a.Bool("center", false);
    // The cases OpenSCAD makes nothing of.
    if (!(h > 0) || std::isinf(h) || !(r1 >= 0) || !(r2 >= 0) || (r1 == 0 && r2 == 0) ||
        std::isinf(r1) || std::isinf(r2))
      return nullptr;
    if (facets_ == OpenScadFacets::kOpenScad) {
      CheckFacetCount(s, 2 * int64_t{OpenScadFragments(std::fmax(r1, r2), a.Resolution())});
      return MeshLeaf(OpenScadCylinderMesh(h, r1, r2, center, a.Resolution()), s);
    }
    const double z1 = center ? -h / 2 : 0, z2 = center ? h / 2 : h;
    const Vec3 p1(0, 0, z1), p2(0, 0, z2);
    if (r1 == r2) return Leaf<Cylinder>(s, p1, p2, r1);
    return Leaf<Cone>(s, p1, p2, r1, r2);
  }

  // Before tessellating: $fn = 1e9 in a few bytes of text must not allocate a mesh that size.
  void CheckFacetCount(const Statement& s, int64_t vertices) {
    CheckLimit(static_cast<uint64_t>(vertices), builder_.limits().maxMeshVertices,
               "maxMeshVertices", Origin(s.line, s.col),
               s.name + "(): $fn/$fa/$fs give " + std::to_string(vertices) + " vertices");
  }

  NodePtr MeshLeaf(PolyMesh mesh, const Statement& s) {
    return builder_.SolidMesh(std::move(mesh), Origin(s.line, s.col), s.name + "()");
  }

  NodePtr BuildPolyhedron(const Statement& s) {
    Args a(s, {"points", "faces", "convexity", "triangles"}, path_);
    const Value* pv = a.Get("points");
    if (!pv) Fail(s, "polyhedron(): points are missing");
    const Value* fv = a.Has("faces") ? a.Get("faces") : a.Get("triangles");
    if (!fv) Fail(s, "polyhedron(): faces are missing");
    if (pv->kind != Value::Kind::kVector) a.Fail(*pv, "points must be a vector of [x, y, z]");
    if (fv->kind != Value::Kind::kVector) a.Fail(*fv, "faces must be a vector of index lists");
    // Identical points are merged, so a solid written with repeated coordinates is still
    // closed.
    std::vector<Vec3> pts;
    std::vector<uint32_t> remap;
    std::map<std::array<double, 3>, uint32_t> seen;
    for (const Value& p : pv->items) {
      const std::vector<double> c = a.Numbers(p, "a point", 3, 3);
      const Vec3 v(c[0], c[1], c[2]);
      if (!v.allFinite()) a.Fail(p, "a point is not finite");
      auto [it, inserted] =
          seen.emplace(std::array<double, 3>{c[0], c[1], c[2]}, static_cast<uint32_t>(pts.size()));
      if (inserted) pts.push_back(v);
      remap.push_back(it->second);
    }
    builder_.CheckMeshSize(pts.size(), fv->items.size(), Origin(s.line, s.col), "polyhedron()");
    PolyMesh mesh;
    mesh.vertices = pts;
    PolygonTriangulator triangulator;
    for (const Value& f : fv->items) {
      if (f.kind != Value::Kind::kVector) a.Fail(f, "a face must be a list of point indices");
      std::vector<uint32_t> face;
      // OpenSCAD faces are clockwise seen from outside: reversed here to counter-clockwise.
      for (auto it = f.items.rbegin(); it != f.items.rend(); ++it) {
        if (it->kind != Value::Kind::kNumber || it->number < 0 ||
            it->number >= static_cast<double>(remap.size()) || it->number != std::floor(it->number))
          a.Fail(*it, "a face index must be a whole number from 0 to " +
                          std::to_string(remap.size()) + " - 1");
        const uint32_t idx = remap[static_cast<size_t>(it->number)];
        if (face.empty() || face.back() != idx) face.push_back(idx);
      }
      while (face.size() > 1 && face.front() == face.back()) face.pop_back();
      if (face.size() < 3) continue;  // a degenerate face bounds nothing
      triangulator.Triangulate(pts, face, mesh.triangles);
      builder_.CheckMeshSize(pts.size(), mesh.triangles.size(), Origin(s.line, s.col),
                             "polyhedron()");
    }
    if (mesh.triangles.empty()) Fail(s, "polyhedron(): no faces with 3 or more points");
    return builder_.SolidMesh(std::move(mesh), Origin(s.line, s.col), "polyhedron()");
  }

  const std::string& path_;
  OpenScadFacets facets_;
  SceneBuilder& builder_;
};

}  // namespace

Scene ReadOpenScadCsg(const std::string& text, const std::string& path, OpenScadFacets facets,
                      const SceneLimits& limits) {
  SceneBuilder sceneBuilder(path, "openscad", limits);
  Scene& scene = sceneBuilder.scene();
  scene.linearOutput = true;  // OpenSCAD's colours are shown as they are
  Parser parser(text, path, sceneBuilder);
  const std::vector<Statement> top = parser.File();
  // OpenSCAD's default colour for uncoloured solids (Cornfield scheme: CGAL_FACE_FRONT_COLOR).
  Material base;
  base.name = "openscad-default";
  base.diffuse = Vec3(0xf9, 0xd7, 0x2c) / 255.0;
  sceneBuilder.AddMaterial(base);
  Builder builder(path, facets, sceneBuilder);
  scene.root = builder.BuildRoot(top);
  if (scene.root && scene.root->material == kNoMaterial) scene.root->material = 0;
  SetOpenScadDefaults(scene);
  return sceneBuilder.Finish();
}

Scene LoadOpenScadCsgFile(const std::string& path, OpenScadFacets facets,
                          const SceneLimits& limits) {
  return ReadOpenScadCsg(ReadSceneFile(path, limits.maxFileBytes), path, facets, limits);
}

}  // namespace csgrt
