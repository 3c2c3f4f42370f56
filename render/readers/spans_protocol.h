// The ray/span text protocol of `csgrt spans` (scene-json.md, "Rays in, spans out"):
//   in:  one ray per line, "ox oy oz dx dy dz"; blank lines and lines starting with '#' skipped
//   out: one line per ray, "N t_in1 t_out1 ... t_inN t_outN", 17 significant digits, inf/-inf
// A malformed line is an InputError "<name>:LINE:COL: expected ..."; the answers to the lines
// before it have been written by then.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "csg/tree.h"
#include "render/readers/lexer.h"

namespace csgrt {

class SpansProtocol {
 public:
  // Lines longer than this are an error (a ray line is about 150 bytes).
  static constexpr size_t kMaxLineBytes = size_t{1} << 20;

  SpansProtocol(const CsgTree& tree, TRange range, std::string inputName)
      : tree_(tree), range_(range), inputName_(inputName), lexer_({}, std::move(inputName), {}) {}

  // Answers one input line (without its '\n'), appending the answer (with '\n') to out; blank and
  // comment lines append nothing. lineNumber is 1-based, for error messages.
  void AnswerLine(std::string_view line, size_t lineNumber, std::string& out);

  // Reads rays from file descriptor inFd until end of input and writes the answers to outFd.
  // Output is buffered and flushed whenever the input has nothing more to read at once, so a
  // script can talk to it line by line through pipes. Returns the number of rays answered.
  size_t Run(int inFd, int outFd);

  // For tests: the answers to a whole text.
  std::string Answer(std::string_view text);

 private:
  const CsgTree& tree_;
  TRange range_;
  std::string inputName_;
  SpanList spans_;
  EvalScratch scratch_;
  size_t rays_ = 0;
  Lexer lexer_;                // reset to each line
  std::vector<Token> tokens_;  // one line's, reused
};

// Appends d with 17 significant digits (enough to read the same double back); inf and -inf as
// "inf" and "-inf".
void AppendNumber(double d, std::string& out);

}  // namespace csgrt
