#include "render/readers/openscad_syntax.h"

#include <cctype>
#include <cmath>
#include <sstream>

#include "render/readers/lexer.h"
#include "render/readers/numbers.h"

namespace csgrt::scad {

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

}  // namespace

std::vector<Statement> ParseCsg(const std::string& text, const std::string& path,
                                SceneBuilder& builder) {
  Parser parser(text, path, builder);
  return parser.File();
}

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

}  // namespace csgrt::scad
