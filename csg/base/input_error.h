// The one error type for bad input: every reader (scenes, meshes, rays) throws it, and the
// command prints it as FILE:LINE:COL: message and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

#include "csg/base/source_loc.h"

namespace csgrt {

class InputError : public std::runtime_error {
 public:
  InputError(SourceLoc where, const std::string& message)
      : std::runtime_error(where.ToString() + ": " + message),
        where_(std::move(where)),
        message_(message) {}
  // line and column are 1-based; 0 means unknown (then they are not printed).
  InputError(std::string file, int line, int column, const std::string& message)
      : InputError(SourceLoc{std::move(file), line, column}, message) {}

  const SourceLoc& where() const { return where_; }
  const std::string& file() const { return where_.file; }
  int line() const { return where_.line; }
  int column() const { return where_.column; }
  const std::string& message() const { return message_; }

  static std::string Format(const std::string& file, int line, int column,
                            const std::string& message) {
    return SourceLoc{file, line, column}.ToString() + ": " + message;
  }

 private:
  SourceLoc where_;
  std::string message_;
};

// A tree that cannot be compiled (a non-solid leaf used as a CSG operand, ...): thrown by
// CsgTree with the offending node's location, which may be empty for trees built in code.
class CompileError : public std::invalid_argument {
 public:
  CompileError(SourceLoc where, const std::string& message)
      : std::invalid_argument(where.empty() ? message : where.ToString() + ": " + message),
        where_(std::move(where)),
        message_(message) {}
  const SourceLoc& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLoc where_;
  std::string message_;
};

}  // namespace csgrt
