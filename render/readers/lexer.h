// The readers' one lexer: tokens with line and column, configured per format.
//
//   MIT 6.837      words between blanks; '{' and '}' split off the words they touch
//   OpenSCAD .csg  identifiers, numbers, "strings" and punctuation; // and /* */ comments
//   OBJ, OFF       line by line, words; '#' starts a comment
//   STL (ASCII)    words, across lines
//   rays (spans)   line by line, words
//
// Tokens point into the text (no copy per token), so a 10-million-triangle OBJ file costs no
// allocation per word. Numbers are read by the consumer with Number(), which goes through the
// one number parser (render/readers/numbers.h) and reports at the token's place.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "csg/base/source_loc.h"

namespace csgrt {

struct LexerOptions {
  // Characters that are tokens of their own even when they touch a word ("{}" for MIT 6.837).
  std::string_view punctuation = {};
  // A character that comments out the rest of the line ('#' for OBJ and OFF; 0: none).
  char lineComment = 0;
  // "//" to the end of the line and "/* ... */" (OpenSCAD).
  bool cComments = false;
  // Identifiers ([A-Za-z_$][A-Za-z0-9_]*), numbers (digits, '.', an exponent; no sign) and
  // "strings" with \ escapes are told apart; anything else must be in `punctuation`. Otherwise a
  // token is a word: everything between blanks and punctuation.
  bool cTokens = false;
};

enum class TokenKind { kWord, kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string_view text;  // as written (a string with its quotes: Lexer::StringValue)
  int line = 0, column = 0;
  bool Is(std::string_view s) const { return kind != TokenKind::kEnd && text == s; }
};

class Lexer {
 public:
  // `file` names the text in locations; `firstLine` numbers its first line.
  Lexer(std::string_view text, std::string file, LexerOptions options, int firstLine = 1);

  // Starts over on another text of the same file (the ray protocol reads line by line).
  void Reset(std::string_view text, int firstLine) {
    text_ = text;
    i_ = lineStart_ = 0;
    line_ = firstLine;
  }

  // The next token; kEnd (placed after the last one) at the end of the text.
  Token Next();
  // Line by line: the tokens of the next line into `out` (comments dropped). False at the end.
  bool NextLine(std::vector<Token>& out);
  // Skips the rest of the current line.
  void SkipLine();

  SourceLoc Loc(const Token& t) const { return SourceLoc{file_, t.line, t.column}; }
  SourceLoc Loc(int line, int column) const { return SourceLoc{file_, line, column}; }
  // The place just after a token (for "expected more after this").
  SourceLoc After(const Token& t) const {
    return SourceLoc{file_, t.line, t.column + static_cast<int>(t.text.size())};
  }
  [[noreturn]] void Fail(const Token& t, const std::string& message) const;
  // The token as a finite number (render/readers/numbers.h), or an InputError at it.
  double Number(const Token& t, std::string_view what) const;
  // A kString token's contents, escapes resolved.
  static std::string StringValue(const Token& t);
  // The token as a whole number in [0, max].
  uint64_t Count(const Token& t, std::string_view what, uint64_t max = UINT64_MAX) const;

  const std::string& file() const { return file_; }
  // The line the scan is on (after NextLine: the line after the one returned).
  int line() const { return line_; }
  // After NextLine: the number of the line it returned.
  int lastLine() const { return lastLine_; }
  bool AtEnd();

 private:
  // Character classes, looked up once per character (a mesh file has hundreds of millions).
  enum : uint8_t { kBlank = 1, kPunct = 2, kLineComment = 4, kSlash = 8 };
  uint8_t Class(char c) const { return class_[static_cast<unsigned char>(c)]; }
  bool IsBlank(char c) const { return Class(c) & kBlank; }
  bool IsPunct(char c) const { return Class(c) & kPunct; }
  int Column(size_t at) const { return static_cast<int>(at - lineStart_) + 1; }
  void Advance(size_t n);
  // Skips blanks (not '\n' when stopAtNewline) and comments.
  void SkipBlank(bool stopAtNewline);
  // The token at i_ (blanks and comments already skipped).
  Token Scan();
  void LexCToken(Token& tok);

  std::string_view text_;
  std::string file_;
  LexerOptions options_;
  size_t i_ = 0;
  size_t lineStart_ = 0;
  int line_;
  int lastLine_ = 0;
  uint8_t class_[256] = {};
};

}  // namespace csgrt
