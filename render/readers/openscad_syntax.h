// The OpenSCAD .csg language as the reader sees it: the statement tree a .csg file parses into,
// a node's arguments matched to its parameters, and the literal forms (colour names, numbers as
// OpenSCAD prints them). render/readers/openscad_csg.cpp builds the scene from it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "csg/base/math.h"
#include "render/readers/openscad_facets.h"
#include "render/readers/scene_builder.h"

namespace csgrt::scad {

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

// Parses .csg text (errors at FILE:LINE:COL of `path`), under the builder's depth limit.
std::vector<Statement> ParseCsg(const std::string& text, const std::string& path,
                                SceneBuilder& builder);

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

// A few of the SVG colour names OpenSCAD accepts in color("name"), and #rgb[a] / #rrggbb[aa].
bool NamedColor(const std::string& written, Vec3* rgb);

// 6 significant digits, as OpenSCAD prints them (not the toolkit's shortest round trip: the
// names must match the ones OpenSCAD writes).
std::string OpenScadNumber(double x);

}  // namespace csgrt::scad
