// The one error type for bad input: every reader (scenes, meshes, rays) throws it, and the
// command prints it as FILE:LINE:COL: message and exits with status 2.
#pragma once

#include <stdexcept>
#include <string>

namespace csgrt {

class InputError : public std::runtime_error {
 public:
  // line and column are 1-based; 0 means unknown (then they are not printed).
  InputError(std::string file, int line, int column, const std::string& message)
      : std::runtime_error(Format(file, line, column, message)),
        file_(std::move(file)),
        line_(line),
        column_(column),
        message_(message) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

  static std::string Format(const std::string& file, int line, int column,
                            const std::string& message) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) {
      s += ":" + std::to_string(line);
      if (column > 0) s += ":" + std::to_string(column);
    }
    return s + ": " + message;
  }

 private:
  std::string file_;
  int line_, column_;
  std::string message_;
};

}  // namespace csgrt
