// Where a thing came from in an input file: file, 1-based line and column (0 = unknown). Readers
// attach one to every node they build, so that errors found later (at compile time, in the
// renderer) still point at the text that caused them.
#pragma once

#include <string>

namespace csgrt {

struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;

  bool empty() const { return file.empty() && line == 0; }
  // "file:line:col", "file:line", "file", or "<input>" when nothing is known.
  std::string ToString() const {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) {
      s += ":" + std::to_string(line);
      if (column > 0) s += ":" + std::to_string(column);
    }
    return s;
  }
  friend bool operator==(const SourceLoc&, const SourceLoc&) = default;
};

}  // namespace csgrt
